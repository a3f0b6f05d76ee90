"""The package's public face: ``import ladar_core as lc`` and the names in ``lc.__all__``, imported
on first use."""

from __future__ import annotations

import ast
import importlib
import inspect
import json
import subprocess
import sys
from pathlib import Path

import pytest

import ladar_core

ROOT = Path(__file__).resolve().parent.parent


def test_every_public_name_resolves_to_the_object_of_its_module():
    assert ladar_core.__all__, "the public face names nothing"
    assert set(ladar_core.__all__) == set(ladar_core._PUBLIC)
    for name in ladar_core.__all__:
        value = getattr(ladar_core, name)
        module = importlib.import_module(ladar_core._PUBLIC[name])
        assert value is getattr(module, name), name
        assert name in dir(ladar_core)


def test_the_type_checking_block_imports_the_same_names_from_the_same_modules():
    """What type checkers see (the ``if TYPE_CHECKING:`` imports) is what ``__getattr__`` gives."""
    tree = ast.parse((ROOT / "ladar_core" / "__init__.py").read_text(encoding="utf-8"))
    (block,) = [
        node
        for node in tree.body
        if isinstance(node, ast.If) and getattr(node.test, "id", None) == "TYPE_CHECKING"
    ]
    seen = {
        alias.name: f"ladar_core.{node.module}"
        for node in block.body
        if isinstance(node, ast.ImportFrom)
        for alias in node.names
    }
    assert seen == ladar_core._PUBLIC


def test_an_unknown_name_is_an_attribute_error():
    with pytest.raises(AttributeError, match="no attribute 'no_such_name'"):
        ladar_core.no_such_name  # noqa: B018
    assert not hasattr(ladar_core, "no_such_name")


def test_the_version_is_kept():
    assert isinstance(ladar_core.__version__, str) and ladar_core.__version__


def _modules_after(code: str) -> dict:
    """``sys.modules`` (top-level names) after ``code`` in a fresh interpreter."""
    names = "sorted({m.split('.')[0] for m in sys.modules})"
    script = f"{code}\nimport json, sys\nprint(json.dumps({names}))"
    result = subprocess.run(
        [sys.executable, "-c", script],
        capture_output=True,
        text=True,
        cwd=ROOT,
        check=True,
    )
    return set(json.loads(result.stdout.strip().splitlines()[-1]))


def test_importing_the_package_imports_neither_numba_nor_matplotlib():
    loaded = _modules_after("import ladar_core")
    assert "ladar_core" in loaded
    assert not loaded & {"numba", "matplotlib", "scipy", "pandas", "open3d"}, loaded


def test_a_public_name_imports_what_it_needs_on_first_use():
    """The check above is not vacuous: making a matcher does import numba (the registry names
    its classes and imports them when one is made)."""
    loaded = _modules_after("import ladar_core\nladar_core.make_matcher('histogram')")
    assert "numba" in loaded


def test_the_public_functions_carry_type_annotations():
    """The package ships py.typed: every parameter and the return of a public function is
    annotated."""
    for name in ladar_core.__all__:
        value = getattr(ladar_core, name)
        if inspect.isclass(value):
            continue
        signature = inspect.signature(value)
        missing = [p for p, v in signature.parameters.items() if v.annotation is v.empty]
        assert not missing, f"{name}: parameters {missing} carry no annotation"
        assert signature.return_annotation is not signature.empty, f"{name}: no return type"


def test_the_readme_python_examples_run_with_the_public_names(tmp_path, monkeypatch):
    """Every Python example of the README runs (in an empty directory: they write files), and
    the first one uses ``ladar_core``'s public face."""
    text = (ROOT / "README.md").read_text(encoding="utf-8")
    blocks = [block.split("```", 1)[0] for block in text.split("```python\n")[1:]]
    assert blocks, "README.md has no Python example"
    assert "import ladar_core as lc" in blocks[0] or "from ladar_core import" in blocks[0]
    monkeypatch.chdir(tmp_path)
    for number, block in enumerate(blocks, start=1):
        namespace: dict = {"__name__": f"readme_example_{number}"}
        exec(compile(block, f"README.md, Python example {number}", "exec"), namespace)
