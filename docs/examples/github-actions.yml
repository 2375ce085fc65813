# .github/workflows/motion-regression.yml: render every scene of scenes.csv with kinema,
# compare the frames with the goldens committed in golden/, and publish the verdicts as a
# test report (JUnit) and the pictures as an artifact (HTML). Copy it and change the paths.
name: motion regression
on: [push, pull_request]

jobs:
  frames:
    runs-on: ubuntu-latest
    container: debian:bookworm  # kinema's packages are Debian's (scripts/bootstrap.sh)
    permissions:
      contents: read
      checks: write  # for the test report
    steps:
      - uses: actions/checkout@v4
      - name: Install kinema's dependencies and build it
        run: |
          apt-get update -q && apt-get install -y -q git sudo
          git clone --depth 1 https://example.org/your-fork/kinema.git /opt/kinema
          /opt/kinema/scripts/bootstrap.sh
          cmake -S /opt/kinema -B /opt/kinema/build -DCMAKE_BUILD_TYPE=Release \
                -DKINEMA_BUILD_TESTS=OFF -DKINEMA_BUILD_BENCH=OFF
          cmake --build /opt/kinema/build -j"$(nproc)" --target kinema
          echo /opt/kinema/build >> "$GITHUB_PATH"
      - name: Render the scenes
        run: kinema batch scenes.csv  # each line: skeleton,motion,out/<scene>/f_%05d.png
      - name: Compare with the goldens
        run: |
          kinema diff golden out --fail 0.02 --failpercent 0.05 \
                     --junit reports/frames.xml --html reports/frames
      - name: Test report
        if: always()
        uses: mikepenz/action-junit-report@v4
        with:
          report_paths: reports/frames.xml
          check_name: motion regression frames
      - name: HTML report of the differences
        if: failure()
        uses: actions/upload-artifact@v4
        with:
          name: frames-report
          path: reports/frames
