"""The vehicle package's layout: its public names, the profiles' command files as package data,
and ``python -m ladar_core.vehicle``."""

from __future__ import annotations

import fnmatch
import importlib
import subprocess
import sys
import tomllib
from importlib import resources
from pathlib import Path

import pytest

import ladar_core.vehicle as vehicle
from ladar_core.vehicle import PROFILE_NAMES, builtin_profile, profile_file
from ladar_core.vehicle import __main__ as vehicle_main

ROOT = Path(__file__).resolve().parent.parent
PROFILES = ROOT / "ladar_core" / "vehicle" / "profiles"


def test_every_public_name_is_the_object_of_the_module_its_docstring_names():
    modules = {
        name: importlib.import_module(f"ladar_core.vehicle.{name}")
        for name in (
            "params",
            "control",
            "commands",
            "dynamics",
            "clearance",
            "design",
            "builtin_profiles",
        )
    }
    homes = {}
    for module_name, module in modules.items():
        assert f":mod:`~ladar_core.vehicle.{module_name}`" in vehicle.__doc__, module_name
        for name in module.__all__:
            homes.setdefault(name, module_name)
    for name in vehicle.__all__:
        assert name in homes, name
        assert getattr(vehicle, name) is getattr(modules[homes[name]], name), name
    assert not (ROOT / "ladar_core" / "vehicle" / "quadrotor.py").exists()


def test_the_profiles_are_package_data_declared_in_pyproject():
    """What setuptools puts in a wheel: every file of ladar_core/vehicle/profiles must match a
    glob of ``[tool.setuptools.package-data]`` for ``ladar_core.vehicle``."""
    config = tomllib.loads((ROOT / "pyproject.toml").read_text(encoding="utf-8"))
    globs = config["tool"]["setuptools"]["package-data"]["ladar_core.vehicle"]
    files = {p.relative_to(PROFILES.parent).as_posix() for p in PROFILES.iterdir()}
    assert files == {f"profiles/{n}.csv" for n in PROFILE_NAMES} | {"profiles/README.md"}
    for file in files:
        assert any(fnmatch.fnmatch(file, g) for g in globs), file


def test_the_profiles_are_read_through_importlib_resources():
    package = resources.files("ladar_core.vehicle") / "profiles"
    for name in PROFILE_NAMES:
        assert profile_file(name).read_bytes() == (package / f"{name}.csv").read_bytes()
        assert Path(str(profile_file(name))).resolve() == (PROFILES / f"{name}.csv").resolve()


def test_writing_the_builtin_profiles_reproduces_the_package_files_byte_for_byte(
    monkeypatch, tmp_path, capsys
):
    """``python -m ladar_core.vehicle --write-profiles DIR`` writes what the package holds: here
    with the design replaced by the replayed flights (the design itself takes minutes; a replay
    of a designed file reproduces the design's flight, see test_quadrotor.py)."""
    flights = {name: builtin_profile(name) for name in PROFILE_NAMES}
    monkeypatch.setattr(vehicle_main, "design_profiles", lambda: flights)
    assert vehicle_main.main(["--write-profiles", str(tmp_path / "out")]) == 0
    for name in PROFILE_NAMES:
        written = (tmp_path / "out" / f"{name}.csv").read_bytes()
        assert written == profile_file(name).read_bytes(), name
    lines = capsys.readouterr().out.splitlines()
    assert len(lines) == 4 and "duration_s 44.00" in lines[0] and "min_clearance_m" in lines[0]


def test_the_module_runs_with_python_dash_m():
    result = subprocess.run(
        [sys.executable, "-m", "ladar_core.vehicle", "--help"],
        capture_output=True,
        text=True,
        cwd=ROOT,
        check=False,
    )
    assert result.returncode == 0, result.stderr
    assert "usage: python -m ladar_core.vehicle" in result.stdout
    assert "--write-profiles DIR" in result.stdout


def test_the_write_profiles_argument_is_required(capsys):
    with pytest.raises(SystemExit) as info:
        vehicle_main.main([])
    assert info.value.code == 2
    assert "--write-profiles" in capsys.readouterr().err
