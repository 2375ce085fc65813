"""Calls from several threads, and Ctrl-C during a long render."""

import os
import re
import signal
import subprocess
import sys
import textwrap
import threading

import numpy as np
import pytest

from conftest import SAMPLE_AMC, SAMPLE_ASF


def test_threads_render_what_one_thread_renders(kinema, sample):
    renderers = [kinema.Renderer(size=(48, 36)), kinema.Renderer(size=(48, 36), view="front")]
    frames = list(range(1, 400, 15))
    expected = {(r, f): renderers[r].render_frame(sample, f) for r in (0, 1) for f in frames}
    results, errors = {}, []

    def work(worker):
        try:
            for i, f in enumerate(frames):
                r = (worker + i) % 2
                results[(worker, r, f)] = renderers[r].render_frame(sample, f)
            results[(worker, "positions")] = sample.warp(speed=1.5).positions()
        except Exception as e:  # reported below, with the thread's error
            errors.append(e)

    threads = [threading.Thread(target=work, args=(w,)) for w in range(4)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert not errors
    for (worker, r, f), pixels in ((k, v) for k, v in results.items() if k[1] != "positions"):
        np.testing.assert_array_equal(pixels, expected[(r, f)])
    warped = sample.warp(speed=1.5).positions()
    for w in range(4):
        np.testing.assert_array_equal(results[(w, "positions")], warped)


def test_jobs_from_threads(kinema, sample, tmp_path):
    def job(name):
        kinema.render(sample, str(tmp_path / name / "f_%05d.png"), size=(32, 24), frames="1:40")

    threads = [threading.Thread(target=job, args=(n,)) for n in ("a", "b", "c")]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    names = [sorted(p.name for p in (tmp_path / n).iterdir()) for n in ("a", "b", "c")]
    assert names[0] == names[1] == names[2] and len(names[0]) == 40
    for n in ("b", "c"):
        for name in names[0]:
            assert (tmp_path / n / name).read_bytes() == (tmp_path / "a" / name).read_bytes()


CHILD = textwrap.dedent(
    """
    import sys, kinema
    clip = kinema.read(sys.argv[1], sys.argv[2]).warp(speed=0.05)
    told = []
    def progress(done, total):
        if not told:
            told.append(1)
            print("started", total, flush=True)
    try:
        kinema.render(clip, sys.argv[3], size=(320, 240), progress=progress, threads=1)
        print("finished", flush=True)
    except KeyboardInterrupt:
        print("interrupted", flush=True)
    """
)


@pytest.mark.parametrize("output", ["frames/f_%05d.png", "walk.mp4"])
def test_ctrl_c_raises_keyboard_interrupt_and_leaves_no_temporary_file(tmp_path, output):
    os.makedirs(tmp_path / "frames")
    child = subprocess.Popen([sys.executable, "-c", CHILD, SAMPLE_ASF, SAMPLE_AMC,
                              str(tmp_path / output)], stdout=subprocess.PIPE, text=True)
    try:
        line = child.stdout.readline()
        assert line.startswith("started"), line
        total = int(line.split()[1])
        child.send_signal(signal.SIGINT)
        rest = child.communicate(timeout=60)[0]
    finally:
        child.kill()
    assert child.returncode == 0
    assert rest.strip() == "interrupted"
    left = sorted(p.name for p in (tmp_path / "frames").iterdir())
    if output.endswith(".png"):
        assert all(re.fullmatch(r"f_\d{5}\.png", name) for name in left), left
        assert len(left) < total
    else:
        assert left == [] and sorted(p.name for p in tmp_path.iterdir()) == ["frames"]


STRIP_CHILD = textwrap.dedent(
    """
    import sys, kinema
    clip = kinema.read(sys.argv[1], sys.argv[2])
    told = []
    def progress(done, total):
        if not told:
            told.append(1)
            print("started", total, flush=True)
    try:
        kinema.strip(clip, sys.argv[3], speed=0.1, cell=(160, 120), progress=progress)
        print("finished", flush=True)
    except KeyboardInterrupt:
        print("interrupted", flush=True)
    """
)


# A strip's video stops at the next frame (it was raised only once the strip was written).
def test_ctrl_c_stops_a_strip_video_with_nothing_written(tmp_path):
    child = subprocess.Popen([sys.executable, "-c", STRIP_CHILD, SAMPLE_ASF, SAMPLE_AMC,
                              str(tmp_path / "strip.mp4")], stdout=subprocess.PIPE, text=True)
    try:
        line = child.stdout.readline()
        assert line.startswith("started"), line
        assert int(line.split()[1]) > 100
        child.send_signal(signal.SIGINT)
        rest = child.communicate(timeout=60)[0]
    finally:
        child.kill()
    assert child.returncode == 0
    assert rest.strip() == "interrupted"
    assert list(tmp_path.iterdir()) == []


def test_the_gil_is_released_while_rendering(kinema, sample):
    renderer = kinema.Renderer(size=(160, 120))
    done = threading.Event()
    counted = [0]

    def count():
        while not done.is_set():
            counted[0] += 1

    counter = threading.Thread(target=count)
    counter.start()
    before = counted[0]
    renderer.render(sample, "1:396:4")
    during = counted[0] - before
    done.set()
    counter.join()
    # Python's switch interval (5 ms) would let the counter run now and then even with the
    # GIL held; released, it runs all along.
    assert during > 10000, during


def test_a_forked_child_is_refused_not_frozen(kinema, sample):
    kinema.Renderer(size=(16, 12)).render_frame(sample, 1)  # the render thread runs
    pid = os.fork()
    if pid == 0:
        try:
            kinema.Renderer(size=(16, 12)).render_frame(sample, 1)
            os._exit(1)
        except RuntimeError as e:
            os._exit(0 if "forked" in str(e) else 2)
        except BaseException:
            os._exit(3)
    _, status = os.waitpid(pid, 0)
    assert os.WIFEXITED(status) and os.WEXITSTATUS(status) == 0, status
