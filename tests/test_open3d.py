"""Open3D loads in a fresh process without a system libusb, and the core never imports it."""

from __future__ import annotations

import os
import subprocess
import sys

CAST_A_BOX = """
from ladar_core.sim.open3d_support import import_open3d
import numpy as np
o3d = import_open3d()
scene = o3d.t.geometry.RaycastingScene()
scene.add_triangles(o3d.t.geometry.TriangleMesh.from_legacy(o3d.geometry.TriangleMesh.create_box()))
rays = o3d.core.Tensor(np.array([[0.5, 0.5, -2.0, 0.0, 0.0, 1.0]], dtype=np.float32))
print(float(scene.cast_rays(rays)["t_hit"].numpy()[0]))
"""


def _clean_env():
    env = {k: v for k, v in os.environ.items() if k not in ("LD_LIBRARY_PATH", "LD_PRELOAD")}
    return env


def test_open3d_raycasts_in_a_fresh_process():
    result = subprocess.run(
        [sys.executable, "-c", CAST_A_BOX],
        capture_output=True,
        text=True,
        env=_clean_env(),
        check=False,
    )
    assert result.returncode == 0, result.stderr
    assert abs(float(result.stdout) - 2.0) < 1e-6


def test_core_modules_do_not_import_open3d_or_matplotlib():
    code = (
        "import sys, ladar_core.sim.simulate, ladar_core.io, ladar_core.sim.raycast;"
        "import ladar_core.cli;"
        "print('open3d' in sys.modules, 'matplotlib' in sys.modules)"
    )
    result = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, check=False
    )
    assert result.returncode == 0, result.stderr
    assert result.stdout.split() == ["False", "False"]
