#!/usr/bin/env python3
"""Uncertainty of `graspq study validation`'s statistics (docs/validation.md), from its grasps.csv.

For each measure: Spearman's rho (ties averaged) with held_fraction over all usable grasps, a 95 % bootstrap
interval (grasps resampled with replacement, 2000 resamples), a two-sided permutation p-value (held_fraction
shuffled, 2000 permutations), the mean of the per-object rho, and the paired 95 % bootstrap interval of rho(measure) - rho(q_u) (the
planner's objective; the same resamples). Seeded: the same CSV gives the same output.
Standard library only.

    python3 scripts/validation_stats.py DIR [DIR ...]     (each DIR holds a grasps.csv)
"""
import csv
import math
import random
import sys

MEASURES = ["q_s", "q_f", "q_u", "q_f_statics", "q_u_statics", "pcr", "pgr", "q_unit"]


def ranks(v):
    order = sorted(range(len(v)), key=lambda i: v[i])
    r = [0.0] * len(v)
    i = 0
    while i < len(order):
        j = i
        while j + 1 < len(order) and v[order[j + 1]] == v[order[i]]:
            j += 1
        for k in range(i, j + 1):
            r[order[k]] = 0.5 * (i + j) + 1.0
        i = j + 1
    return r


def pearson(a, b):
    n = len(a)
    if n < 2:
        return float("nan")
    ma, mb = sum(a) / n, sum(b) / n
    sab = sum((x - ma) * (y - mb) for x, y in zip(a, b))
    saa = sum((x - ma) ** 2 for x in a)
    sbb = sum((y - mb) ** 2 for y in b)
    return sab / math.sqrt(saa * sbb) if saa > 0 and sbb > 0 else float("nan")


def spearman(a, b):
    return pearson(ranks(a), ranks(b))


def load(dirs):
    rows = []
    for d in dirs:
        with open(d + "/grasps.csv") as f:
            for r in csv.DictReader(f):
                if r["simulated"] == "1" and not r["error"] and all(math.isfinite(float(r[m])) for m in MEASURES):
                    rows.append(r)
    return rows


def main(dirs):
    rows = load(dirs)
    held = [float(r["held_fraction"]) for r in rows]
    objects = sorted({r["object"] for r in rows})
    rng = random.Random(1)
    n = len(rows)
    boot = [[rng.randrange(n) for _ in range(n)] for _ in range(2000)]
    perms = []
    for _ in range(2000):
        p = held[:]
        rng.shuffle(p)
        perms.append(p)
    print(f"grasps {n}, objects {len(objects)}, success rate "
          f"{sum(r['success'] == '1' for r in rows) / n:.3f}, mean held fraction {sum(held) / n:.3f}")
    print(f"{'measure':12s} {'rho':>7s} {'95% bootstrap':>16s} {'p (perm.)':>9s} {'mean rho/object':>15s} "
          f"{'rho - rho(q_u), 95%':>20s}")
    q_u = [float(r["q_u"]) for r in rows]
    base = [spearman([q_u[i] for i in b], [held[i] for i in b]) for b in boot]
    for m in MEASURES:
        q = [float(r[m]) for r in rows]
        rho = spearman(q, held)
        boot_rho = [spearman([q[i] for i in b], [held[i] for i in b]) for b in boot]
        bs = sorted(x for x in boot_rho if not math.isnan(x))
        diff = sorted(x - y for x, y in zip(boot_rho, base) if not math.isnan(x) and not math.isnan(y))
        dlo, dhi = (diff[int(0.025 * len(diff))], diff[int(0.975 * len(diff)) - 1]) if diff else (float("nan"),) * 2
        lo, hi = (bs[int(0.025 * len(bs))], bs[int(0.975 * len(bs)) - 1]) if bs else (float("nan"), float("nan"))
        rq = ranks(q)
        extreme = sum(1 for p in perms if abs(pearson(rq, ranks(p))) >= abs(rho) - 1e-12) if not math.isnan(rho) else 0
        per = [spearman([float(r[m]) for r in rows if r["object"] == o],
                        [float(r["held_fraction"]) for r in rows if r["object"] == o]) for o in objects]
        per = [x for x in per if not math.isnan(x)]
        mean_per = sum(per) / len(per) if per else float("nan")
        p_value = (extreme + 1) / (len(perms) + 1) if not math.isnan(rho) else float("nan")
        print(f"{m:12s} {rho:7.3f} [{lo:6.3f}, {hi:6.3f}] {p_value:9.4f} "
              f"{mean_per:8.3f} ({len(per)})   [{dlo:6.3f}, {dhi:6.3f}]")


if __name__ == "__main__":
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    main(sys.argv[1:])
