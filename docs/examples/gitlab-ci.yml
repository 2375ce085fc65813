# .gitlab-ci.yml: render every scene of scenes.csv with kinema, compare the frames with
# the goldens committed in golden/; GitLab shows the JUnit report in the merge request's
# test summary, and the HTML report is kept as a browsable artifact. Copy it and change
# the paths.
motion-regression:
  image: debian:bookworm  # kinema's packages are Debian's (scripts/bootstrap.sh)
  before_script:
    - apt-get update -q && apt-get install -y -q git sudo
    - git clone --depth 1 https://example.org/your-fork/kinema.git /opt/kinema
    - /opt/kinema/scripts/bootstrap.sh
    - cmake -S /opt/kinema -B /opt/kinema/build -DCMAKE_BUILD_TYPE=Release
        -DKINEMA_BUILD_TESTS=OFF -DKINEMA_BUILD_BENCH=OFF
    - cmake --build /opt/kinema/build -j"$(nproc)" --target kinema
    - export PATH="/opt/kinema/build:$PATH"
  script:
    - kinema batch scenes.csv  # each line: skeleton,motion,out/<scene>/f_%05d.png
    - kinema diff golden out --fail 0.02 --failpercent 0.05
        --junit reports/frames.xml --html reports/frames
  artifacts:
    when: always
    expose_as: frames report
    paths:
      - reports/frames/
    reports:
      junit: reports/frames.xml
