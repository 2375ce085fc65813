"""Several clips from Python: kinema.render of a list (a scene), kinema.still and
kinema.align write and find what `kinema render A B`, `kinema still` and `kinema align` do."""

import csv

import numpy as np
import pytest

from conftest import SAMPLE_AMC, SAMPLE_ASF, png_pixels, run_kinema


@pytest.fixture(scope="module")
def slow(kinema, sample, tmp_path_factory):
    """The sample at half speed, as a file and as a clip read back from it."""
    path = tmp_path_factory.mktemp("slow") / "slow.amc"
    run_kinema("warp", SAMPLE_ASF, SAMPLE_AMC, "--speed", "0.5", "-o", path)
    return path, kinema.read(SAMPLE_ASF, str(path))


def files_of(directory):
    return {p.name: p.read_bytes() for p in sorted(directory.iterdir())}


@pytest.mark.parametrize("layout", [["--layout", "side", "--columns", "2"],
                                    ["--layout", "overlay", "--offset", "20"]])
def test_a_list_of_clips_renders_the_cli_scene(kinema, sample, slow, tmp_path, layout):
    path, clip = slow
    flags = ["--size", "160x80", "--frames", "0:600:150", "--label", *layout]
    run_kinema("render", SAMPLE_ASF, SAMPLE_AMC, SAMPLE_ASF, path, "--names", "truth,slow",
               *flags, "-o", tmp_path / "cli" / "f_%04d.png")
    keywords = dict(zip([f[2:].replace("-", "_") for f in layout[::2]], layout[1::2]))
    keywords = {k: (int(v) if k == "columns" else float(v) if k == "offset" else v)
                for k, v in keywords.items()}
    summary = kinema.render([sample, clip], str(tmp_path / "py" / "f_%04d.png"), size=(160, 80),
                            frames="0:600:150", label=True, names=["truth", "slow"], **keywords)
    assert files_of(tmp_path / "py") == files_of(tmp_path / "cli")
    assert summary["frames_written"] == 5


def test_the_scene_is_a_video_too(kinema, sample, slow, tmp_path):
    from PIL import Image

    summary = kinema.render([sample, slow[1]], str(tmp_path / "cmp.gif"), size=(160, 64),
                            layout="side", fps_out=10)
    with Image.open(tmp_path / "cmp.gif") as gif:
        assert gif.size == (160, 64) and gif.n_frames == summary["frames_written"]
    # As long as the longer motion, the slow one.
    assert abs(summary["frames_written"] - slow[1].duration * 10) <= 1


def test_a_list_of_one_clip_renders_as_the_clip(kinema, sample, tmp_path):
    kinema.render(sample, str(tmp_path / "a" / "%04d.png"), size=(64, 48), frames="1,200")
    kinema.render([sample], str(tmp_path / "b" / "%04d.png"), size=(64, 48), frames="1,200")
    assert files_of(tmp_path / "a") == files_of(tmp_path / "b")


def test_scene_keywords_are_checked_before_anything_is_written(kinema, sample, slow, tmp_path):
    out = tmp_path / "none" / "%04d.png"
    with pytest.raises(ValueError, match="^names: 1 names for 2 clips"):
        kinema.render([sample, slow[1]], str(out), names=["one"])
    with pytest.raises(ValueError, match="^layout: 'grid' is not"):
        kinema.render([sample, slow[1]], str(out), layout="grid")
    with pytest.raises(kinema.InputError, match="offset") as error:
        kinema.render([sample, slow[1]], str(out), layout="side", offset=1.0)
    assert error.value.subject == "offset"
    with pytest.raises(kinema.InputError) as error:
        kinema.render([sample, slow[1]], str(out), speed=2)
    assert error.value.subject == "warp"
    with pytest.raises(ValueError, match="^clip: expected Clips"):
        kinema.render([sample, "walk.bvh"], str(out))
    with pytest.raises(ValueError, match="^clip: no clip"):
        kinema.render([], str(out))
    assert not (tmp_path / "none").exists()


def test_still_writes_the_cli_still(kinema, sample, slow, tmp_path):
    path, clip = slow
    run_kinema("still", SAMPLE_ASF, SAMPLE_AMC, SAMPLE_ASF, path, "--style", "filmstrip",
               "--poses", "5", "--trail", "root", "--label", "--size", "600x300", "-o",
               tmp_path / "cli.png")
    kinema.still([sample, clip], str(tmp_path / "py.png"), style="filmstrip", poses=5,
                 trail="root", label=True, size=(600, 300))
    assert (tmp_path / "py.png").read_bytes() == (tmp_path / "cli.png").read_bytes()


def test_still_defaults_and_transparency(kinema, sample, tmp_path):
    run_kinema("still", SAMPLE_ASF, SAMPLE_AMC, "--background", "none", "-o", tmp_path / "c.png")
    kinema.still(sample, str(tmp_path / "p.png"), background="none")
    assert (tmp_path / "p.png").read_bytes() == (tmp_path / "c.png").read_bytes()
    pixels = png_pixels(tmp_path / "p.png")
    assert pixels.shape == (400, 1200, 4)
    # The background is clear but for the floor's faint tint; the figures are opaque.
    assert np.median(pixels[:, :, 3]) < 32 and pixels[:, :, 3].max() == 255
    with pytest.raises(ValueError, match="^style:"):
        kinema.still(sample, str(tmp_path / "x.png"), style="onion")
    with pytest.raises(kinema.InputError) as error:
        kinema.still(sample, str(tmp_path / "x.png"), trail=["no_such_joint"])
    assert error.value.subject == "trail"
    assert not (tmp_path / "x.png").exists()


def test_align_finds_what_the_cli_writes(kinema, sample, slow, tmp_path):
    path, clip = slow
    run_kinema("align", SAMPLE_ASF, SAMPLE_AMC, SAMPLE_ASF, path, "-o", tmp_path / "map.csv")
    rows = [r for r in csv.reader(l for l in open(tmp_path / "map.csv") if not l.startswith("#"))]
    cli = np.array([[float(v) for v in r] for r in rows[1:]])
    found = kinema.align(sample, clip)
    assert np.array_equal(found["reference_frames"], cli[:, 0])
    assert np.allclose(found["motion_frames"], cli[:, 1], atol=0.5e-4)
    # Half speed: the motion's frame is twice the reference's, away from the ends.
    r = found["reference_frames"] - sample.first_frame
    m = found["motion_frames"] - clip.first_frame
    middle = slice(len(r) // 10, -len(r) // 10)
    assert np.abs(m[middle] - 2 * r[middle]).max() < 1.0
    assert found["largest_offset"] > 0 and found["cost"] >= 0


def test_the_aligned_clip_moves_as_the_reference(kinema, sample, slow):
    clip = slow[1]
    aligned = kinema.align(sample, clip)["aligned"]
    assert aligned.fps == sample.fps
    n = min(aligned.frame_count, sample.frame_count)
    gap = np.abs(aligned.positions()[:n] - sample.positions()[:n]).max(axis=2)
    # Unaligned the two are far apart; aligned, within a few per cent of the figure's size.
    before = np.abs(clip.positions()[:n] - sample.positions()[:n]).max(axis=2)
    assert np.median(gap) < 0.1 * np.median(before)


def test_align_refuses_bad_options(kinema, sample, slow):
    with pytest.raises(kinema.InputError) as error:
        kinema.align(sample, slow[1], max_speed=0.5)
    assert error.value.subject == "max_speed"
    with pytest.raises(kinema.InputError) as error:
        kinema.align(sample, slow[1], joints=["no_such_joint"])
    assert error.value.subject == "joints"
