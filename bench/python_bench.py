"""The Python module's figures, measured side by side in one run (bench/RESULTS.md, "The
Python module"): Clip.positions() against the C++ forward kinematics (kinema_bench's
BM_ForwardKinematicsWalk, the same clip), Renderer.render into arrays against the PNG
pipeline (`kinema render`), and render_frame's cost per call on a 64x48 frame.

Usage: PYTHONPATH=build/python /usr/bin/python3 bench/python_bench.py [BUILD_DIR]
(scripts/build.sh Release kinema kinema_python kinema_bench first; the CMU walk is in
../shared/mocap/cmu)."""

import json
import os
import pathlib
import re
import subprocess
import sys
import tempfile
import time

import kinema

ROOT = pathlib.Path(__file__).resolve().parents[1]
BUILD = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else ROOT / "build")
ASF = ROOT.parent / "shared" / "mocap" / "cmu" / "07-walk.asf"
AMC = ROOT.parent / "shared" / "mocap" / "cmu" / "07_05-walk.amc"


def best_of(rounds, function):
    times = []
    for _ in range(rounds):
        started = time.perf_counter()
        function()
        times.append(time.perf_counter() - started)
    return min(times)


def cxx_bone_transforms_per_second():
    out = subprocess.run([str(BUILD / "bench" / "kinema_bench"),
                          "--benchmark_filter=BM_ForwardKinematicsWalk$",
                          "--benchmark_repetitions=5", "--benchmark_format=json"],
                         capture_output=True, text=True, check=True).stdout
    runs = [b for b in json.loads(out)["benchmarks"] if b.get("run_type") == "iteration"]
    return max(b["bone transforms/s"] for b in runs)


def python_bone_transforms_per_second(clip):
    seconds = best_of(20, clip.positions)
    return clip.frame_count * len(clip.joint_names) / seconds


def png_pipeline_frames_per_second(directory):
    result = subprocess.run([str(BUILD / "kinema"), "render", str(ASF), str(AMC), "-o",
                             f"{directory}/f_%05d.png"], capture_output=True, text=True, check=True)
    return float(re.search(r"([0-9.]+) frames/s", result.stderr).group(1))


def arrays_frames_per_second(clip):
    renderer = kinema.Renderer()
    renderer.render_frame(clip, clip.first_frame)  # the context and the clip's analysis
    chunk = 100
    first, last = clip.first_frame, clip.first_frame + clip.frame_count - 1
    started = time.perf_counter()
    for start in range(first, last + 1, chunk):
        renderer.render(clip, f"{start}:{min(start + chunk - 1, last)}")
    return clip.frame_count / (time.perf_counter() - started)


def render_frame_cost(clip):
    renderer = kinema.Renderer(size=(64, 48))
    frames = list(range(clip.first_frame, clip.first_frame + 200))
    renderer.render(clip, frames)  # warm
    batch = best_of(5, lambda: renderer.render(clip, frames)) / len(frames)
    single = best_of(5, lambda: [renderer.render_frame(clip, f) for f in frames]) / len(frames)
    return single, batch


def main():
    clip = kinema.read(str(ASF), str(AMC))
    # Interleaved rounds: the host's load changes from minute to minute.
    for round in range(3):
        cxx = cxx_bone_transforms_per_second()
        py = python_bone_transforms_per_second(clip)
        print(f"positions, round {round + 1}: Clip.positions() {py / 1e6:.1f} M bone "
              f"transforms/s, C++ forward kinematics {cxx / 1e6:.1f} M ({100 * py / cxx:.0f}%)")
    ratios = []
    for round in range(3):
        with tempfile.TemporaryDirectory() as directory:
            png = png_pipeline_frames_per_second(directory)
        arrays = arrays_frames_per_second(clip)
        ratios.append(arrays / png)
        print(f"640x480, round {round + 1}: Renderer.render into arrays {arrays:.1f} frames/s, "
              f"PNG pipeline {png:.1f} frames/s ({arrays / png:.2f}x)")
    print(f"640x480: arrays against PNG, median {sorted(ratios)[1]:.2f}x")
    single, batch = render_frame_cost(clip)
    print(f"64x48: render_frame {1e3 * single:.3f} ms a call, render() {1e3 * batch:.3f} ms a "
          f"frame: {1e3 * (single - batch):.3f} ms overhead per call")


if __name__ == "__main__":
    main()
