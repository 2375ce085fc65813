"""kinema.Renderer: the pixels `kinema render` writes, into arrays; every bad option."""

import numpy as np
import pytest

from conftest import SAMPLE_AMC, SAMPLE_ASF, png_pixels, run_kinema

CASES = [
    ({}, []),
    ({"label": True, "camera": "fixed", "view": "front"}, ["--label", "--camera", "fixed", "--view", "front"]),
    (
        {"transparent": True, "azimuth": 40, "elevation": 30, "fov": 50, "background": "navy"},
        ["--transparent", "--azimuth", "40", "--elevation", "30", "--fov", "50", "--background", "navy"],
    ),
    ({"ortho": True, "ground": False, "bone_radius": 0.3, "up": "y"}, ["--ortho", "--no-ground", "--bone-radius", "0.3", "--up", "y"]),
    ({"view": "top", "distance": 60.0}, ["--view", "top", "--distance", "60"]),
    ({"look_at": "head", "distance": 20.0}, ["--look-at", "head", "--distance", "20"]),
    ({"trail": "lhand,root", "trail_seconds": 0.5}, ["--trail", "lhand,root", "--trail-seconds", "0.5"]),
    ({"trail": ["rhand"]}, ["--trail", "rhand"]),
]


@pytest.mark.parametrize("options,flags", CASES)
def test_render_frame_is_the_cli_png(kinema, sample, tmp_path, options, flags):
    run_kinema("render", SAMPLE_ASF, SAMPLE_AMC, "--size", "160x120", "--frames", "1,200",
               "-o", tmp_path / "f_%05d.png", *flags)
    renderer = kinema.Renderer(size=(160, 120), **options)
    for frame in (1, 200):
        expected = png_pixels(tmp_path / f"f_{frame:05d}.png")
        actual = renderer.render_frame(sample, frame)
        assert actual.dtype == np.uint8
        assert actual.shape == expected.shape
        np.testing.assert_array_equal(actual, expected)


def test_render_and_frames_give_the_same_pixels(kinema, sample):
    renderer = kinema.Renderer(size=(64, 48))
    frames = renderer.render(sample, "1:100:33")
    assert frames.shape == (4, 48, 64, 3)
    assert type(frames.base).__name__ == "PyCapsule"
    iterated = list(renderer.frames(sample, [1, 34, 67, 100]))
    assert len(iterated) == 4
    for one, other in zip(frames, iterated):
        np.testing.assert_array_equal(one, other)
    np.testing.assert_array_equal(frames[1], renderer.render_frame(sample, 34))
    assert len(renderer.frames(sample)) == sample.frame_count


def test_a_frame_outlives_its_renderer(kinema, sample):
    frame = kinema.Renderer(size=(32, 24)).render_frame(sample, 1)
    import gc

    gc.collect()
    assert frame.shape == (24, 32, 3) and frame.any()


def test_options_give_the_defaults_of_the_library(kinema):
    o = kinema.Renderer().options
    assert o["size"] == (640, 480)
    assert o["camera"] == "follow" and o["view"] == "side"
    assert o["ground"] is True and o["transparent"] is False
    assert o["trail"] is None and o["trail_seconds"] == 1.0
    help_text = run_kinema("render", "--help").stdout
    assert o["background"] in help_text
    assert f"{o['fov']:g}" in help_text
    assert kinema.Renderer(**o).options == o


BAD_OPTIONS = [
    ("size", (0, 10)),
    ("size", (20000, 10)),
    ("size", "640x480"),
    ("size", (1.5, 2)),
    ("camera", "orbit"),
    ("view", "below"),
    ("view", 3),
    ("azimuth", "north"),
    ("azimuth", float("inf")),
    ("elevation", 91),
    ("distance", -1),
    ("distance", 0),
    ("fov", 0.5),
    ("fov", 151),
    ("ortho", 1),
    ("background", "#12"),
    ("background", None),
    ("bone_radius", -0.1),
    ("up", "w"),
    ("label", "yes"),
    ("transparent", None),
    ("ground", 0),
    ("trail", 3),
    ("trail", [1]),
    ("trail_seconds", 0),
    ("trail_seconds", "1"),
]


@pytest.mark.parametrize("name,value", BAD_OPTIONS)
def test_bad_options_are_value_errors_naming_them(kinema, name, value):
    with pytest.raises(ValueError) as raised:
        kinema.Renderer(**{name: value})
    assert str(raised.value).startswith(name + ":"), str(raised.value)


def test_options_checked_with_the_clip(kinema, sample):
    # The bone radius and the distance are checked against the figure, as the CLI does.
    with pytest.raises(kinema.InputError, match="^bone_radius:"):
        kinema.Renderer(bone_radius=1e6).render_frame(sample, 1)
    with pytest.raises(kinema.InputError, match="^distance:"):
        kinema.Renderer(distance=1e12).render_frame(sample, 1)
    with pytest.raises(kinema.InputError, match="^trail: no joint named 'lhandd'"):
        kinema.Renderer(trail="root,lhandd").render_frame(sample, 1)


def test_bad_call_arguments(kinema, sample):
    renderer = kinema.Renderer(size=(32, 24))
    with pytest.raises(TypeError, match="no_such"):
        kinema.Renderer(no_such=1)
    with pytest.raises(ValueError, match="^frame:"):
        renderer.render_frame(sample, 0)
    with pytest.raises(ValueError, match="^frames:"):
        renderer.render(sample, "5:1")
    with pytest.raises(ValueError, match="^gl:"):
        kinema.Renderer(gl="vulkan")
    with pytest.raises(TypeError):
        renderer.render("not a clip")
