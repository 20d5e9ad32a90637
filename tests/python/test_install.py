"""The installed package works outside the source and build trees:
`cmake --install BUILD --component python --prefix P` and Python started in an empty directory with
only P's site directory on sys.path."""

import os
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest


def test_installed_package_works_outside_the_tree(tmp_path, data_dir):
    cmake = os.environ.get("GRASPQ_CMAKE")
    build = os.environ.get("GRASPQ_BUILD_DIR")
    if not cmake or not build:
        pytest.skip("run through ctest")
    prefix = tmp_path / "prefix"
    subprocess.run([cmake, "--install", build, "--component", "python", "--prefix", str(prefix)],
                   check=True, capture_output=True)
    site = prefix / "lib" / f"python{sys.version_info.major}.{sys.version_info.minor}" / "dist-packages"
    assert (site / "graspq" / "__init__.py").is_file()
    assert (site / "graspq" / "__init__.pyi").is_file() and (site / "graspq" / "py.typed").is_file()
    work = tmp_path / "elsewhere"
    work.mkdir()
    script = textwrap.dedent(f"""
        import sys
        sys.path.insert(0, {str(site)!r})
        import numpy as np, graspq
        assert graspq.__file__.startswith({str(site)!r}), graspq.__file__
        p = np.eye(3)
        r = graspq.quality.epsilon(np.vstack([p, -p]), -np.vstack([p, -p]), friction=0.5)
        g = graspq.Grasp.load({str(data_dir / "grasps" / "fig1_three_contacts.json")!r})
        print(r.status, g.epsilon("U").status)
    """)
    env = {k: v for k, v in os.environ.items() if not k.startswith("PYTHON") and not k.startswith("GRASPQ")}
    proc = subprocess.run([sys.executable, "-c", script], cwd=work, env=env, capture_output=True, text=True)
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.split()[0] == "force_closure"
