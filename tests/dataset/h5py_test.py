#!/usr/bin/python3
"""h5py opens graspq's dataset files: plans the bundled manifest, checks a job file's layout and values
against what must hold independently of graspq (rotations orthonormal, ragged offsets consistent, bounds
ordered, statuses known), and runs the h5py snippet of docs/formats/dataset.md on the files.
Usage: h5py_test.py GRASPQ MANIFEST. Exit 77 (skipped) without h5py/numpy."""
import json
import os
import pathlib
import re
import subprocess
import sys
import tempfile

try:
    import h5py
    import numpy as np
except ImportError as e:
    print(f"SKIPPED: {e}")
    sys.exit(77)

graspq, manifest = sys.argv[1:3]
doc = pathlib.Path(__file__).resolve().parents[2] / "docs" / "formats" / "dataset.md"


def check(cond, what):
    if not cond:
        print(f"FAIL: {what}")
        sys.exit(1)


with tempfile.TemporaryDirectory() as tmp:
    ds = os.path.join(tmp, "ds")
    subprocess.run([graspq, "dataset", "plan", manifest, "--out", ds], check=True, capture_output=True)
    merged = os.path.join(tmp, "merged.h5")
    subprocess.run([graspq, "dataset", "merge", ds, "--out", merged], check=True, capture_output=True)

    total = 0
    for path in sorted(pathlib.Path(ds, "jobs").glob("*.h5")):
        with h5py.File(path, "r") as f:
            check(f.attrs["format"] == "graspq-dataset-job" and f.attrs["format_version"] == 1, f"{path}: format")
            check(f.attrs["status"] == "done", f"{path}: status")
            check(f.attrs["job_key"] + ".h5" == path.name, f"{path}: key")
            X = f["grasps/transforms"][:]
            n = X.shape[0]
            total += n
            check(X.shape == (n, 4, 4) and X.dtype == np.float64, f"{path}: transforms shape")
            for T in X:
                R = T[:3, :3]
                check(np.allclose(R.T @ R, np.eye(3), atol=1e-9) and abs(np.linalg.det(R) - 1) < 1e-9, f"{path}: rotation")
                check(np.array_equal(T[3], [0, 0, 0, 1]), f"{path}: homogeneous row")
            nq = len(f["hand/joint_names"])
            check(f["grasps/joint_values"].shape == (n, nq), f"{path}: joint_values")
            check(f["grasps/activation"].shape[0] == n, f"{path}: activation")
            off = f["grasps/contacts/offsets"][:]
            check(off[0] == 0 and np.all(np.diff(off) >= 0) and len(off) == n + 1, f"{path}: offsets")
            m = off[-1]
            check(f["grasps/contacts/points"].shape == (m, 3), f"{path}: points")
            normals = f["grasps/contacts/normals"][:]
            check(m == 0 or np.allclose(np.linalg.norm(normals, axis=1), 1, atol=1e-9), f"{path}: unit normals")
            check(len(f["grasps/contacts/links"].asstr()[:]) == m, f"{path}: links")
            for q in ("Q_S", "Q_F", "Q_U"):
                g = f[f"grasps/qualities/{q}"]
                v, lo, up = g["value"][:], g["lower"][:], g["upper"][:]
                status = list(g["status"].asstr()[:])
                check(len(v) == n and np.all(lo <= up + 1e-12) and np.array_equal(v, lo), f"{path}: {q} bounds")
                check(set(status) <= {"force_closure", "not_force_closure", "degenerate", "undecided",
                                      "unbounded_force"}, f"{path}: {q} status {status}")
                conventions = json.loads(g.attrs["conventions"])
                check(len(conventions) == n and all("cone" in c for c in conventions), f"{path}: {q} conventions")
            fc = f["grasps/force_closure"][:]
            qu_status = list(f["grasps/qualities/Q_U/status"].asstr()[:])
            check(all((s == "force_closure") == bool(b) for s, b in zip(qu_status, fc)), f"{path}: force_closure")
            summary = json.loads(f["run"].attrs["summary"])
            check(summary["summary"]["stop_reason"] == "sample_budget", f"{path}: stop_reason")
            check(f["object/pose"].shape == (4, 4), f"{path}: object pose")
    check(total > 0, "some grasps")
    with h5py.File(merged, "r") as m:
        check(m.attrs["format"] == "graspq-dataset", "merged format")
        check(int(m["index/grasps"][:].sum()) == total, "merged grasp count")

    # The documentation's snippet, on these files.
    snippet = re.search(r"## Reading with h5py\n\n```python\n(.*?)```", doc.read_text(), re.S).group(1)
    snippet = snippet.replace('"ds/jobs/', f'"{ds}/jobs/').replace('"merged.h5"', f'"{merged}"')
    out = subprocess.run([sys.executable, "-c", snippet], capture_output=True, text=True)
    check(out.returncode == 0, f"doc snippet failed:\n{out.stderr}")
    check("sample_budget" in out.stdout and "sphere_r40mm__parallel_jaw" in out.stdout, f"doc snippet output:\n{out.stdout}")
print(f"PASS: h5py read {total} grasps")
