"""The wheel works: built from the sources, installed into a directory of its own and run from
outside the repository, it carries its data (the built-in scenes' JSON, the quadrotor profiles'
command files) and keeps no cache inside itself."""

from __future__ import annotations

import importlib.util
import json
import os
import shutil
import subprocess
import sys
import tomllib
import zipfile
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
SCENES = ("ant", "hallway", "room100")
PROFILES = ("profile1", "profile2", "profile3", "profile4")
_NO_BACKEND = ("BackendUnavailable", "No module named 'setuptools'", "No module named 'wheel'")


def _copy_sources(target: Path) -> Path:
    """What the wheel is built from, copied (the build writes ``build/`` and ``*.egg-info`` beside
    the sources, which must not land in the repository): pyproject.toml, README.md, LICENSE and
    ``ladar_core/`` without caches."""
    target.mkdir()
    for name in ("pyproject.toml", "README.md", "LICENSE"):
        shutil.copy2(ROOT / name, target / name)
    shutil.copytree(
        ROOT / "ladar_core",
        target / "ladar_core",
        ignore=shutil.ignore_patterns("__pycache__", "*.pyc", "*.nbi", "*.nbc"),
    )
    return target


@pytest.fixture(scope="module")
def installed(tmp_path_factory):
    """(wheel, site): the wheel built from a copy of the sources and installed with
    ``pip install --no-deps --target site``."""
    missing = [m for m in ("pip", "setuptools", "wheel") if importlib.util.find_spec(m) is None]
    if missing:
        pytest.skip(f"cannot build the wheel offline: {', '.join(missing)} not installed")
    base = tmp_path_factory.mktemp("wheel")
    sources = _copy_sources(base / "src")
    dist = base / "dist"
    pip = [sys.executable, "-m", "pip", "--disable-pip-version-check", "--no-input"]
    build = subprocess.run(
        [*pip, "wheel", str(sources), "--no-deps", "--no-build-isolation", "-w", str(dist)],
        capture_output=True,
        text=True,
        check=False,
    )
    if build.returncode != 0:
        if any(sign in build.stderr + build.stdout for sign in _NO_BACKEND):
            pytest.skip(f"setuptools/wheel cannot build the wheel offline: {build.stderr[-500:]}")
        pytest.fail(f"pip wheel failed:\n{build.stdout[-2000:]}\n{build.stderr[-2000:]}")
    (wheel,) = dist.glob("ladar_core-*.whl")
    site = base / "site"
    install = subprocess.run(
        [*pip, "install", "--no-deps", "--no-index", "--target", str(site), str(wheel)],
        capture_output=True,
        text=True,
        check=False,
    )
    assert install.returncode == 0, install.stderr[-2000:]
    return wheel, site


def _run(site: Path, cwd: Path, *args: str) -> subprocess.CompletedProcess:
    """``python ARGS`` with only the installed copy on the path, from ``cwd``."""
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "LADAR_CACHE_DIR")}
    env["PYTHONPATH"] = str(site)
    env["TQDM_DISABLE"] = "1"
    result = subprocess.run(
        [sys.executable, *args], capture_output=True, text=True, cwd=cwd, env=env, check=False
    )
    assert result.returncode == 0, result.stderr[-3000:]
    return result


@pytest.fixture
def outside(tmp_path):
    """A working directory outside the repository."""
    assert ROOT not in tmp_path.resolve().parents
    return tmp_path


def test_the_wheel_carries_the_package_data(installed):
    wheel, _ = installed
    names = set(zipfile.ZipFile(wheel).namelist())
    expected = {f"ladar_core/sim/scenes/{scene}.json" for scene in SCENES}
    expected |= {f"ladar_core/vehicle/profiles/{profile}.csv" for profile in PROFILES}
    expected |= {"ladar_core/py.typed", "ladar_core/__main__.py"}
    assert expected <= names, sorted(expected - names)
    assert not [n for n in names if "__pycache__" in n or n.endswith((".nbi", ".nbc"))]
    version = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]["version"]
    assert wheel.name.startswith(f"ladar_core-{version}-")


def test_the_installed_copy_is_the_one_imported_and_reads_its_data(installed, outside):
    _, site = installed
    code = """
import json, ladar_core
from ladar_core import builtin_profile, builtin_scene
from ladar_core.evaluation.experiments import default_cache_dir
from ladar_core.io import read_scene
from ladar_core.sim.scene import builtin_scene_file
flight = builtin_profile("profile1")
print(json.dumps({
    "file": ladar_core.__file__,
    "version": ladar_core.__version__,
    "poses": len(flight.trajectory),
    "scenes": {name: str(builtin_scene_file(name)) for name in ("ant", "hallway", "room100")},
    "same": all(
        read_scene(builtin_scene_file(n)).to_dict() == builtin_scene(n).to_dict()
        for n in ("ant", "hallway", "room100")
    ),
    "cache": str(default_cache_dir()),
}))
"""
    report = json.loads(_run(site, outside, "-c", code).stdout.strip().splitlines()[-1])
    site = site.resolve()
    assert site in Path(report["file"]).resolve().parents, report["file"]
    version = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]["version"]
    assert report["version"] == version
    assert report["poses"] > 100
    for name, path in report["scenes"].items():
        assert site in Path(path).resolve().parents, (name, path)
    assert report["same"]
    cache = Path(report["cache"]).resolve()
    assert site != cache and site not in cache.parents, cache
    assert ROOT not in cache.parents, cache


def test_the_installed_command_simulates_a_profile_outside_the_repository(installed, outside):
    _, site = installed
    where = _run(site, outside, "-c", "import ladar_core.cli as c; print(c.__file__)")
    assert site.resolve() in Path(where.stdout.strip()).resolve().parents
    args = ["-m", "ladar_core", "simulate", "--scene", "ant", "--trajectory", "profile1"]
    _run(site, outside, *args, "--rate", "2", "--seed", "1", "-o", "p1.clf", "--truth", "p1.tum")
    log, truth = (outside / "p1.clf").read_text(), (outside / "p1.tum").read_text().splitlines()
    assert log.count("ROBOTLASER1 ") == len(truth) > 10
    helped = _run(site, outside, "-m", "ladar_core", "simulate", "--help").stdout
    assert "examples:" in helped and "--sensor NAME|FILE.json" in helped
