"""The package's Rust module: its own, or a crate's build of it named by an entry point in the
group `underarm.module` (docs/python.md, "Your own Rust kinds")."""

import os
import subprocess
import sys

from conftest import ROOT


def python(code, path):
    """Runs `code` in a fresh interpreter with `path` first on sys.path."""
    return subprocess.run(
        [sys.executable, "-c", code], env={**os.environ, "PYTHONPATH": str(path)},
        cwd=ROOT, capture_output=True, text=True, timeout=120,
    )


def installed(path, name, module):
    """An installed distribution `name` whose entry point names `module`."""
    info = path / f"{name}-0.dist-info"
    info.mkdir()
    (info / "METADATA").write_text(f"Metadata-Version: 2.1\nName: {name}\nVersion: 0\n")
    (info / "entry_points.txt").write_text(f"[underarm.module]\n{name} = {module}\n")


def test_an_entry_point_names_the_module_the_whole_package_uses(tmp_path):
    # A stand-in for a crate's build: the package's own module, under another name.
    (tmp_path / "my_build.py").write_text(
        "import importlib.util\n"
        "import importlib.metadata as md\n"
        "so = next(f for f in md.distribution('underarm').files if f.name.startswith('_underarm'))\n"
        "spec = importlib.util.spec_from_file_location('underarm._underarm', so.locate())\n"
        "m = importlib.util.module_from_spec(spec)\n"
        "spec.loader.exec_module(m)\n"
        "BUILT_HERE = True\n"
        "globals().update(vars(m))\n"
    )
    installed(tmp_path, "my_build", "my_build")
    done = python(
        "import pickle, sys, underarm, underarm.sweep\n"
        "assert underarm._underarm is sys.modules['underarm._underarm']\n"
        "assert underarm._underarm.BUILT_HERE and sys.modules['underarm.sweep']._underarm.BUILT_HERE\n"
        "s = underarm.Scene.load('scenes/pd_setpoint.toml')\n"
        "assert pickle.loads(pickle.dumps(s)).name == s.name\n"
        "print(underarm.run(s).summary['steps'])\n",
        tmp_path,
    )
    assert done.returncode == 0, done.stderr
    assert done.stdout.split() == ["2000"]


def test_two_builds_of_the_module_are_an_error_naming_both(tmp_path):
    installed(tmp_path, "build_a", "underarm._underarm")
    installed(tmp_path, "build_b", "underarm._underarm")
    done = python("import underarm", tmp_path)
    assert done.returncode != 0
    assert "several builds of underarm's module" in done.stderr
    assert "build_a" in done.stderr and "build_b" in done.stderr
