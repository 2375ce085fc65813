"""The package as a whole: the stub beside it names what the module has, every function has
its help, arrays from a long clip through frames() in flat memory, the README's example runs,
and `cmake --install` gives a package that works from elsewhere."""

import ast
import inspect
import os
import pathlib
import pydoc
import re
import resource
import shutil
import subprocess
import sys

import pytest

from conftest import BUILD, ROOT

STUB = ROOT / "python" / "kinema" / "__init__.pyi"


def stub_tree():
    return ast.parse(STUB.read_text())


def public(names):
    return sorted(n for n in names if not n.startswith("_") or n == "__init__")


def stub_parameters(function):
    a = function.args
    return [x.arg for x in a.posonlyargs + a.args + a.kwonlyargs if x.arg != "self"]


def test_the_stub_names_what_the_module_has(kinema):
    tree = stub_tree()
    top = {n.name: n for n in tree.body if isinstance(n, (ast.ClassDef, ast.FunctionDef))}
    assert sorted(top) == sorted(kinema.__all__)
    for name, node in top.items():
        if isinstance(node, ast.ClassDef):
            members = {m.name for m in node.body if isinstance(m, (ast.FunctionDef, ast.AnnAssign))
                       and hasattr(m, "name")}
            members |= {m.target.id for m in node.body if isinstance(m, ast.AnnAssign)}
            cls = getattr(kinema, name)
            expected = {m for m in vars(cls) if not m.startswith("_")}
            # Dunders the stub declares are the module's (pybind11 gives every class an
            # __init__, which for those made only by kinema refuses to construct).
            for dunder in {m for m in members if m.startswith("__")}:
                assert dunder in vars(cls), f"{name}.{dunder}"
            members = {m for m in members if not m.startswith("__")}
            if issubclass(cls, Exception):
                expected = {"subject"}
            assert sorted(members) == sorted(expected), name
    assert "__init__" in {m.name for m in top["Renderer"].body if isinstance(m, ast.FunctionDef)}


def signature_parameters(function):
    """The parameter names of pybind11's signature line, the first of the docstring."""
    line = function.__doc__.splitlines()[0]
    inside = line[line.index("(") + 1 : line.rindex(") ->")]
    names = [p.split(":")[0].strip() for p in re.split(r",\s*(?![^\[]*\])", inside)]
    return [n for n in names if n and n not in ("*", "self") and not n.startswith("**")]


def test_the_stub_keywords_are_the_tables(kinema):
    top = {n.name: n for n in stub_tree().body if isinstance(n, (ast.ClassDef, ast.FunctionDef))}
    init = next(m for m in top["Renderer"].body if getattr(m, "name", "") == "__init__")
    keywords = kinema._kinema._keywords
    assert stub_parameters(init) == ["gl"] + keywords["view"]
    assert stub_parameters(top["render"]) == ["clip", "output", "threads", "shard", "gl",
                                              "progress"] + keywords["view"] + keywords[
                                                  "render"] + keywords["scene"]
    assert stub_parameters(top["still"]) == ["clip", "output", "gl"] + keywords["still"]
    assert stub_parameters(top["strip"]) == ["clip", "output", "gl", "lenient",
                                          "progress"] + keywords["strip"]
    for name in ("read", "diff", "align"):
        assert stub_parameters(top[name]) == signature_parameters(getattr(kinema, name)), name
    assert stub_parameters(top["render"])[:6] == signature_parameters(kinema.render)
    assert stub_parameters(top["strip"])[:5] == signature_parameters(kinema.strip)
    assert stub_parameters(top["still"])[:3] == signature_parameters(kinema.still)


def test_every_function_has_help(kinema):
    for name in kinema.__all__:
        thing = getattr(kinema, name)
        assert thing.__doc__ and len(thing.__doc__) > 20, name
        if inspect.isclass(thing):
            for member, value in vars(thing).items():
                if not member.startswith("_"):
                    assert value.__doc__, f"{name}.{member}"
    text = pydoc.render_doc(kinema.Renderer, renderer=pydoc.plaintext)
    for keyword in kinema._kinema._keywords["view"]:
        assert keyword + "=" in text
    assert "threads" in pydoc.render_doc(kinema.render, renderer=pydoc.plaintext)


def test_frames_of_a_long_clip_in_flat_memory(kinema, sample):
    long_clip = sample.warp(speed=0.005)  # some 79,000 frames
    assert long_clip.frame_count > 50000
    frames = kinema.Renderer(size=(64, 48)).frames(long_clip)
    peak = []
    for i, frame in enumerate(frames):
        if i in (200, 3000):
            peak.append(resource.getrusage(resource.RUSAGE_SELF).ru_maxrss)
        if i == 3000:
            break
    # 2800 frames of 9 KB each would be 25 MB if any were kept.
    assert peak[1] - peak[0] < 4000, f"peak RSS grew {peak[1] - peak[0]} KB"


def readme_example():
    text = (ROOT / "README.md").read_text()
    section = text[text.index("## From Python"):]
    return re.search(r"```python\n(.*?)```", section, re.S).group(1)


def test_the_readme_example_runs(tmp_path):
    env = dict(os.environ)
    result = subprocess.run([sys.executable, "-c", readme_example()], cwd=ROOT, env=env,
                            capture_output=True, text=True)
    assert result.returncode == 0, result.stderr
    # What the example's last line says it prints, it prints.
    said = readme_example().strip().splitlines()[-1].split("# ", 1)[1]
    assert result.stdout.strip() == said


def test_install_gives_a_working_package(tmp_path):
    if not (BUILD / "cmake_install.cmake").exists():
        pytest.skip("no build tree at " + str(BUILD))
    subprocess.run(["cmake", "--install", str(BUILD), "--prefix", str(tmp_path / "prefix"),
                    "--component", "python"], check=True, capture_output=True)
    packages = list((tmp_path / "prefix").glob("lib/python3*/*-packages/kinema"))
    assert len(packages) == 1, packages
    assert sorted(p.name for p in packages[0].iterdir() if p.suffix == ".so")[1:] == [
        "kinema_oiio.so", "kinema_video.so"]
    script = (
        "import kinema, sys\n"
        "clip = kinema.read(sys.argv[1], sys.argv[2])\n"
        "kinema.render(clip, sys.argv[3] + '/walk.mp4', size=(64, 48))\n"
        "kinema.render(clip, sys.argv[3] + '/f_%05d.jpg', size=(64, 48), frames=[1])\n"
        "print(kinema.__file__)\n")
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    env["PYTHONPATH"] = str(packages[0].parent)
    result = subprocess.run([sys.executable, "-c", script, str(ROOT / "data" / "sample.asf"),
                             str(ROOT / "data" / "sample.amc"), str(tmp_path)],
                            cwd=tmp_path, env=env, capture_output=True, text=True)
    assert result.returncode == 0, result.stderr
    assert result.stdout.startswith(str(packages[0]))
    assert (tmp_path / "walk.mp4").stat().st_size > 0 and (tmp_path / "f_00001.jpg").exists()
