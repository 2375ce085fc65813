"""Clip.from_positions: joint positions made into a clip, as motion models output them."""

import numpy as np
import pytest

from conftest import positions_from_csv, run_kinema, shared_path, ROOT, SAMPLE_ASF, SAMPLE_AMC


def test_positions_come_back(kinema, sample):
    xyz = sample.positions()
    clip = kinema.Clip.from_positions(xyz, sample.parents, names=sample.joint_names, fps=sample.fps)
    assert clip.format == "positions"
    assert clip.frame_count == sample.frame_count and clip.first_frame == 0
    assert clip.joint_names == sample.joint_names and clip.parents == sample.parents
    np.testing.assert_allclose(clip.positions(), xyz, rtol=0, atol=1e-12)


def test_any_float_array_is_converted_once(kinema, sample):
    xyz = sample.positions()
    expected = kinema.Clip.from_positions(xyz, sample.parents, fps=120).positions()
    for given in (xyz.astype(np.float32), np.asfortranarray(xyz), xyz[::1, :, :].copy()[:, :, ::1]):
        clip = kinema.Clip.from_positions(given, sample.parents, fps=120)
        np.testing.assert_allclose(clip.positions(), given.astype(np.float64), atol=1e-12)
    strided = np.repeat(xyz, 2, axis=0)[::2]
    np.testing.assert_allclose(kinema.Clip.from_positions(strided, sample.parents, fps=120).positions(),
                               expected, atol=1e-12)


def test_a_preset_chain(kinema):
    rng = np.random.default_rng(1)
    walk = np.cumsum(rng.normal(0, 0.01, (196, 22, 3)), axis=0) + np.linspace(0, 1.7, 22)[None, :, None]
    clip = kinema.Clip.from_positions(walk, chain="t2m", fps=20)
    assert len(clip.joint_names) == 22 and clip.parents[0] == -1
    assert clip.fps == 20 and clip.frame_count == 196
    frame = kinema.Renderer(size=(64, 48)).render_frame(clip, 0)
    assert frame.shape == (48, 64, 3)
    assert clip.warp(fps=40).frame_count == 391


# Not yet: the positions clip's default bone radius (from its figure height) and its ground
# and shadow differ from the original's (with bone_radius given and ground=False the pixels
# are the same; with the radius given and the ground, 0.95% of the pixels differ by up to
# 9/255). Strict, so that the fix shows here.
def test_a_cmu_walk_as_positions_renders_like_the_original(kinema, tmp_path):
    asf, amc = shared_path("mocap/cmu/07-walk.asf"), shared_path("mocap/cmu/07_05-walk.amc")
    names, xyz = positions_from_csv(run_kinema("positions", asf, amc).stdout)
    original = kinema.read(asf, amc)
    clip = kinema.Clip.from_positions(xyz, original.parents, names=names, fps=original.fps)
    renderer = kinema.Renderer(size=(320, 240))
    from PIL import Image

    for frame in (1, 250, 517):
        Image.fromarray(renderer.render_frame(original, frame)).save(tmp_path / f"a_{frame}.png")
        Image.fromarray(renderer.render_frame(clip, frame - 1)).save(tmp_path / f"b_{frame}.png")
        result = kinema.diff(str(tmp_path / f"a_{frame}.png"), str(tmp_path / f"b_{frame}.png"),
                             fail=0.02, failpercent=0.05)
        assert result["passed"], (frame, result)


def test_npy_round_trips(kinema, sample, tmp_path):
    clip = kinema.Clip.from_positions(sample.positions(), sample.parents, fps=120)
    clip.save(str(tmp_path / "joints.npy"))
    loaded = np.load(tmp_path / "joints.npy")
    assert loaded.dtype == np.float64
    np.testing.assert_array_equal(loaded, clip.positions())
    sample.save(str(tmp_path / "sample.npy"))
    np.testing.assert_array_equal(np.load(tmp_path / "sample.npy"), sample.positions())
    with pytest.raises(kinema.InputError, match="rotations"):
        clip.save(str(tmp_path / "joints.bvh"))
    assert sorted(p.name for p in tmp_path.iterdir()) == ["joints.npy", "sample.npy"]


PARENTS = [-1, 0, 1]
GOOD = np.zeros((4, 3, 3))


@pytest.mark.parametrize(
    "args,kwargs,argument",
    [
        ((np.zeros((4, 3)), PARENTS), {"fps": 20}, "array"),
        ((np.zeros((4, 3, 2)), PARENTS), {"fps": 20}, "array"),
        ((np.zeros((4, 3, 3), dtype=np.int64), PARENTS), {"fps": 20}, "array"),
        ((np.zeros((4, 3, 3), dtype=object), PARENTS), {"fps": 20}, "array"),
        (("abc", PARENTS), {"fps": 20}, "array"),
        ((np.full((4, 3, 3), np.nan), PARENTS), {"fps": 20}, "array"),
        ((np.zeros((4, 2, 3)), PARENTS), {"fps": 20}, "array"),
        ((GOOD,), {"fps": 20}, "parents"),
        ((GOOD, PARENTS), {"chain": "t2m", "fps": 20}, "parents"),
        ((GOOD, [-1, 2, 0]), {"fps": 20}, "parents"),
        ((GOOD, "012"), {"fps": 20}, "parents"),
        ((GOOD,), {"chain": "t3m", "fps": 20}, "chain"),
        ((GOOD,), {"chain": "t2m", "fps": 20}, "array"),
        ((GOOD, PARENTS), {"names": ["a", "b"], "fps": 20}, "names"),
        ((GOOD, PARENTS), {"names": ["a", "a", "b"], "fps": 20}, "names"),
        ((GOOD, PARENTS), {"fps": 0}, "fps"),
        ((GOOD, PARENTS), {"fps": "20"}, "fps"),
    ],
)
def test_bad_arrays_and_chains_are_value_errors_naming_them(kinema, args, kwargs, argument):
    with pytest.raises(ValueError) as raised:
        kinema.Clip.from_positions(*args, **kwargs)
    assert str(raised.value).startswith(argument + ":"), str(raised.value)


def test_fps_is_required(kinema):
    with pytest.raises(TypeError):
        kinema.Clip.from_positions(GOOD, PARENTS)


def test_read_takes_joint_positions_with_their_chain(kinema, tmp_path):
    rng = np.random.default_rng(2)
    walk = np.cumsum(rng.normal(0, 0.01, (30, 22, 3)), axis=0) + np.linspace(0, 1.7, 22)[None, :, None]
    np.save(tmp_path / "joints.npy", walk.astype(np.float32))
    clip = kinema.read(str(tmp_path / "joints.npy"), chain="t2m", fps=20)
    assert clip.format == "positions" and clip.fps == 20
    np.testing.assert_allclose(clip.positions(), walk.astype(np.float32), atol=1e-6)
    by_parents = kinema.read(str(tmp_path / "joints.npy"), parents=clip.parents,
                             names=clip.joint_names, fps=20)
    assert by_parents.joint_names == clip.joint_names
    with pytest.raises(kinema.InputError, match="chain"):
        kinema.read(str(tmp_path / "joints.npy"))
    with pytest.raises(ValueError, match="^parents"):
        kinema.read(str(tmp_path / "joints.npy"), parents="0,1")


def test_read_takes_the_bvh_translation_rule(kinema, tmp_path):
    # Rokoko's root: OFFSET 0 94 0 and a Y channel of 87.7, the hips' own height (issue 23).
    rokoko = str(ROOT / "tests" / "data" / "bvh_dialects" / "rokoko.bvh")
    replaced = kinema.read(rokoko).positions(frames=[0])[0, 0, 1]
    added = kinema.read(rokoko, bvh_translation="add").positions(frames=[0])[0, 0, 1]
    assert replaced == pytest.approx(87.7) and added == pytest.approx(181.7)
    with pytest.raises(ValueError, match="^bvh_translation"):
        kinema.read(rokoko, bvh_translation="double")
