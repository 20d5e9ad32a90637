#!/usr/bin/python3
"""Compares two merged graspq datasets (graspq dataset merge) with h5py: the same jobs, and every dataset
under each job's grasps/ group equal byte for byte (dtype, shape and raw bytes). Exit 0 when equal, 1 with
the differences listed otherwise. Usage: compare_grasps.py A.h5 B.h5"""
import sys

import h5py


def grasp_arrays(f):
    out = {}
    for key in f["jobs"]:
        def visit(name, obj, key=key):
            if isinstance(obj, h5py.Dataset):
                out[(key, name)] = (obj.dtype.str, obj.shape, obj[()].tobytes() if obj.dtype.kind != "O"
                                    else b"\0".join(s.encode() if isinstance(s, str) else s for s in obj[()]))
        f["jobs"][key]["grasps"].visititems(visit)
    return out


def main():
    a, b = (grasp_arrays(h5py.File(p, "r")) for p in sys.argv[1:3])
    diffs = sorted(set(a) ^ set(b)) + sorted(k for k in set(a) & set(b) if a[k] != b[k])
    for key, name in diffs:
        print(f"differs: jobs/{key}/grasps/{name}")
    print(f"{len(a)} grasp arrays compared, {len(diffs)} differ")
    return 1 if diffs or not a else 0


if __name__ == "__main__":
    sys.exit(main())
