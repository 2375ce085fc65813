"""kinema.render, kinema.strip and kinema.diff write the files the CLI writes."""

import os
import re
import subprocess

import pytest

from conftest import SAMPLE_AMC, SAMPLE_ASF, png_pixels, run_kinema


def files_of(directory):
    return {p.name: p.read_bytes() for p in sorted(directory.iterdir())}


def test_render_writes_the_cli_frames(kinema, sample, tmp_path):
    flags = ["--size", "96x72", "--frames", "1:300:50", "--label", "--png-level", "1"]
    run_kinema("render", SAMPLE_ASF, SAMPLE_AMC, *flags, "-o", tmp_path / "cli" / "f_%05d.png")
    calls = []
    summary = kinema.render(sample, str(tmp_path / "py" / "f_%05d.png"), size=(96, 72),
                            frames="1:300:50", label=True, png_level=1,
                            progress=lambda done, total: calls.append((done, total)))
    assert files_of(tmp_path / "py") == files_of(tmp_path / "cli")
    assert summary["frames_written"] == 6 and summary["frames_to_render"] == 6
    assert calls and calls[-1] == (6, 6)


def test_render_numbering_warps_and_skipping(kinema, sample, tmp_path):
    flags = ["--size", "48x36", "--frames", "10,20", "--number", "index", "--start-number", "7",
             "--speed", "2"]
    run_kinema("render", SAMPLE_ASF, SAMPLE_AMC, *flags, "-o", tmp_path / "cli" / "f_%d.png")
    kinema.render(sample, str(tmp_path / "py" / "f_%d.png"), size=(48, 36), frames=[10, 20],
                  number="index", start_number=7, speed=2)
    assert sorted(files_of(tmp_path / "py")) == ["f_7.png", "f_8.png"]
    assert files_of(tmp_path / "py") == files_of(tmp_path / "cli")
    again = kinema.render(sample, str(tmp_path / "py" / "f_%d.png"), size=(48, 36),
                          frames=[10, 20], number="index", start_number=7, speed=2,
                          skip_existing=True)
    assert again["skipped"] == 2 and again["frames_written"] == 0


def test_render_a_video(kinema, sample, tmp_path):
    out = tmp_path / "walk.mp4"
    summary = kinema.render(sample, str(out), size=(64, 48), fps_out=30)
    assert out.stat().st_size == summary["bytes_written"] > 0
    probe = subprocess.run(["ffprobe", "-v", "error", "-count_frames", "-show_entries",
                            "stream=nb_read_frames,width", "-of", "csv=p=0", str(out)],
                           capture_output=True, text=True, check=True).stdout.strip()
    assert probe == f"64,{summary['frames_written']}"


def write_sine_wav(path, seconds, frequency=440.0, rate=16000):
    import math
    import struct
    import wave

    with wave.open(str(path), "wb") as out:
        out.setnchannels(1)
        out.setsampwidth(2)
        out.setframerate(rate)
        out.writeframes(b"".join(
            struct.pack("<h", int(16000 * math.sin(2 * math.pi * frequency * i / rate)))
            for i in range(int(seconds * rate))))


def test_render_a_video_with_speech(kinema, sample, tmp_path):
    speech = tmp_path / "speech.wav"
    write_sine_wav(speech, 1.0)
    for name, audio in (("a.mp4", str(speech)), ("b.webm", [(speech, 0.5)])):
        out = tmp_path / name
        kinema.render(sample, str(out), size=(64, 48), audio=audio)
        probe = subprocess.run(["ffprobe", "-v", "error", "-show_entries",
                                "stream=codec_type,codec_name", "-of", "csv=p=0", str(out)],
                               capture_output=True, text=True, check=True).stdout.split()
        assert probe == ["h264,video" if name.endswith("mp4") else "vp9,video",
                         "aac,audio" if name.endswith("mp4") else "opus,audio"]
    with pytest.raises(kinema.InputError, match="^audio: audio goes into a video"):
        kinema.render(sample, str(tmp_path / "f_%05d.png"), audio=str(speech))
    with pytest.raises(kinema.InputError, match="not a sound file"):
        kinema.render(sample, str(tmp_path / "c.mp4"), size=(64, 48), audio=__file__)
    with pytest.raises(ValueError, match="^audio_channels:"):
        kinema.render(sample, str(tmp_path / "c.mp4"), audio=str(speech), audio_channels="left")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a.mp4", "b.webm", "speech.wav"]


def test_render_other_formats_through_the_oiio_module(kinema, sample, tmp_path):
    kinema.render(sample, str(tmp_path / "f_%05d.tif"), size=(32, 24), frames=[1])
    assert (tmp_path / "f_00001.tif").stat().st_size > 0


@pytest.mark.parametrize(
    "options,argument",
    [
        ({"png_level": 12}, "png_level"),
        ({"fps_out": 30}, "fps_out"),
        ({"crf": 20}, "crf"),
        ({"preset": "fast"}, "preset"),
        ({"frames": "1,1"}, "frames"),
        ({"frames": "abc"}, "frames"),
        ({"number": "count"}, "number"),
        ({"start_number": "one"}, "start_number"),
        ({"start_number": 3}, "start_number"),
        ({"speed": 2, "fps": 30}, None),
        ({"speed": -1}, "speed"),
        ({"map": "1:"}, None),
        ({"threads": 0}, "threads"),
        ({"shard": "3/2"}, "shard"),
        ({"gl": "glide"}, "gl"),
        ({"transparent": True, "size": (32, 24)}, None),
    ],
)
def test_render_refuses_bad_options_before_writing(kinema, sample, tmp_path, options, argument):
    out = tmp_path / "out"
    pattern = str(out / ("f_%05d.jpg" if options.get("transparent") else "f_%05d.png"))
    with pytest.raises(ValueError) as raised:
        kinema.render(sample, pattern, **options)
    if argument:
        assert str(raised.value).startswith(argument + ":"), str(raised.value)
    assert not out.exists() or not any(out.iterdir())


def test_render_refuses_video_options_for_a_video(kinema, sample, tmp_path):
    with pytest.raises(kinema.InputError, match="^png_level:"):
        kinema.render(sample, str(tmp_path / "v.mp4"), png_level=3)
    with pytest.raises(kinema.InputError, match="^size:.*even"):
        kinema.render(sample, str(tmp_path / "v.mp4"), size=(33, 24))
    assert list(tmp_path.iterdir()) == []


def test_strip_writes_the_cli_strip(kinema, sample, tmp_path):
    other = tmp_path / "slow.amc"
    run_kinema("warp", SAMPLE_ASF, SAMPLE_AMC, "--speed", "0.5", "-o", other)
    run_kinema("strip", SAMPLE_ASF, SAMPLE_AMC, "--after", other, "--columns", "3", "--cell",
               "80x60", "-o", tmp_path / "cli.png")
    kinema.strip(sample, str(tmp_path / "py.png"), after=str(other), columns=3, cell=(80, 60))
    assert (tmp_path / "py.png").read_bytes() == (tmp_path / "cli.png").read_bytes()


def test_strip_of_several_motions_writes_the_cli_strip(kinema, sample, tmp_path):
    slow, at30 = tmp_path / "slow.amc", tmp_path / "at30.amc"
    run_kinema("warp", SAMPLE_ASF, SAMPLE_AMC, "--speed", "0.5", "-o", slow)
    run_kinema("warp", SAMPLE_ASF, SAMPLE_AMC, "--fps", "30", "-o", at30)
    bvh = os.path.join(os.path.dirname(SAMPLE_ASF), "..", "tests", "data", "bvh_dialects",
                       "rokoko.bvh")
    small = ["--columns", "3", "--cell", "80x60"]
    run_kinema("strip", SAMPLE_ASF, SAMPLE_AMC, "--after", slow, "--after", at30, *small,
               "--names", "gt,half speed,30 fps", "-o", tmp_path / "cli.png")
    kinema.strip(sample, str(tmp_path / "py.png"), after=[str(slow), str(at30)], columns=3,
                 cell=(80, 60), names=["gt", "half speed", "30 fps"])
    assert (tmp_path / "py.png").read_bytes() == (tmp_path / "cli.png").read_bytes()
    # Clips of any skeleton, by their files' stems; a rate for each.
    run_kinema("strip", SAMPLE_ASF, SAMPLE_AMC, "--after", slow, "--after", bvh, *small,
               "--fps-after", "60", "--fps-after", "30", "-o", tmp_path / "cli2.png")
    kinema.strip(sample, str(tmp_path / "py2.png"),
                 after=[kinema.read(SAMPLE_ASF, str(slow)), kinema.read(bvh)], columns=3,
                 cell=(80, 60), fps_after=[60, 30])
    assert (tmp_path / "py2.png").read_bytes() == (tmp_path / "cli2.png").read_bytes()
    with pytest.raises(ValueError, match="^names: 2 names for 3 motions"):
        kinema.strip(sample, str(tmp_path / "no.png"), after=[str(slow), str(at30)],
                     names=["a", "b"])
    with pytest.raises(ValueError, match="^fps_after:"):
        kinema.strip(sample, str(tmp_path / "no.png"), after=[str(slow), str(at30)],
                     fps_after=[30, 60, 90])
    assert not (tmp_path / "no.png").exists()


def test_strip_of_a_warp(kinema, sample, tmp_path):
    kinema.strip(sample, str(tmp_path / "warp.png"), speed=2, columns=2, cell=(64, 48))
    pixels = png_pixels(tmp_path / "warp.png")
    assert pixels.shape[1] >= 128
    with pytest.raises(ValueError, match="^warp:"):
        kinema.strip(sample, str(tmp_path / "none.png"))
    with pytest.raises(ValueError, match="^columns:"):
        kinema.strip(sample, str(tmp_path / "none.png"), speed=2, columns=0)
    with pytest.raises(ValueError, match="^cell:"):
        kinema.strip(sample, str(tmp_path / "none.png"), speed=2, cell=(0, 1))
    with pytest.raises(TypeError):
        kinema.strip(sample, str(tmp_path / "none.png"), speed=2, size=(1, 1))
    assert not (tmp_path / "none.png").exists()


def test_diff_returns_the_numbers_the_cli_prints(kinema, sample, tmp_path):
    kinema.render(sample, str(tmp_path / "a_%d.png"), size=(64, 48), frames=[1, 100])
    a, b = str(tmp_path / "a_1.png"), str(tmp_path / "a_100.png")
    cli = run_kinema("diff", a, b, "--fail", "0.1", check=False)
    assert cli.returncode == 1
    result = kinema.diff(a, b, fail=0.1, output=str(tmp_path / "difference.png"))
    assert result["passed"] is False
    assert f"{result['pixels_over']} pixels" in cli.stdout or str(result["pixels_over"]) in cli.stdout
    mean = re.search(r"Mean error = ([0-9.e+-]+)", cli.stdout).group(1)
    assert result["mean_error"] == pytest.approx(float(mean), rel=1e-5)
    assert (tmp_path / "difference.png").exists()
    same = kinema.diff(a, a)
    assert same["passed"] and same["max_error"] == 0


def test_diff_of_directories_writes_the_reports(kinema, sample, tmp_path, monkeypatch):
    for name in ("a", "b"):
        kinema.render(sample, str(tmp_path / name / "f_%05d.png"), size=(32, 24), frames=[1, 2])
    result = kinema.diff(str(tmp_path / "a"), str(tmp_path / "b"), html=str(tmp_path / "html"),
                         junit=str(tmp_path / "junit.xml"))
    assert result["passed"] and result["pairs_passed"] == 2
    assert (tmp_path / "html" / "index.html").exists() and (tmp_path / "junit.xml").exists()
    with pytest.raises(ValueError, match="^junit:"):
        kinema.diff(str(tmp_path / "a" / "f_00001.png"), str(tmp_path / "b" / "f_00001.png"),
                    junit=str(tmp_path / "j.xml"))
    with pytest.raises(ValueError, match="^fail:"):
        kinema.diff(str(tmp_path / "a"), str(tmp_path / "b"), fail=2)
    with pytest.raises(ValueError, match="^hardfail: expected a number from 0 to 1"):
        kinema.diff(str(tmp_path / "a"), str(tmp_path / "b"), hardfail=3)
    with pytest.raises(ValueError, match="^output: writes one difference image"):
        kinema.diff(str(tmp_path / "a"), str(tmp_path / "b"), output=str(tmp_path / "d.png"))
    monkeypatch.setenv("CI", "true")
    with pytest.raises(ValueError, match="^update: refusing .* because CI is set"):
        kinema.diff(str(tmp_path / "a"), str(tmp_path / "b"), update=True)
    with pytest.raises(kinema.InputError, match="is a directory"):
        kinema.diff(str(tmp_path / "a"), str(tmp_path / "a" / "f_00001.png"))


def test_an_exception_in_the_progress_callback_stops_the_render(kinema, sample, tmp_path):
    def progress(done, total):
        if done >= 3:
            raise RuntimeError("enough")

    with pytest.raises(RuntimeError, match="enough"):
        kinema.render(sample, str(tmp_path / "f_%05d.png"), size=(64, 48), progress=progress)
    left = sorted(p.name for p in tmp_path.iterdir())
    assert 3 <= len(left) < sample.frame_count
    assert all(re.fullmatch(r"f_\d{5}\.png", name) for name in left), left
    with pytest.raises(RuntimeError, match="enough"):
        kinema.render(sample, str(tmp_path / "v.mp4"), size=(64, 48), progress=progress)
    assert not (tmp_path / "v.mp4").exists()
