#!/usr/bin/env python3
"""Compares the large runs of docs/large-sample/ trial by trial (the same seeds): for each
setting, contacts, goals reached and the mean driven length, and against the first setting the
paired difference of the driven length (95 % interval) and a two-sided Fisher exact test of the
contact counts.

    docs/large-sample/compare.py DIR NAME ...     (DIR/NAME/trials.csv; the first is the base)

Standard library only.
"""
import csv
import math
import statistics
import sys


def load(path):
    return {r["trial"]: r for r in csv.DictReader(open(path))
            if r["mode"] == "dynamic" and r["algorithm"] == "refined"}


def fisher(a, n1, b, n2):
    """Two-sided Fisher exact p of a events in n1 against b in n2."""
    k, n = a + b, n1 + n2

    def pmf(x):
        return math.exp(math.lgamma(k + 1) - math.lgamma(x + 1) - math.lgamma(k - x + 1)
                        + math.lgamma(n - k + 1) - math.lgamma(n1 - x + 1)
                        - math.lgamma(n - k - n1 + x + 1)
                        - (math.lgamma(n + 1) - math.lgamma(n1 + 1) - math.lgamma(n - n1 + 1)))
    lo, hi = max(0, k - n2), min(k, n1)
    p0 = pmf(a)
    return min(1.0, sum(pmf(x) for x in range(lo, hi + 1) if pmf(x) <= p0 * (1 + 1e-9)))


def main():
    base_dir, names = sys.argv[1], sys.argv[2:]
    runs = [(name, load(f"{base_dir}/{name}/trials.csv")) for name in names]
    base_name, base = runs[0]
    print(f"{'setting':<17} {'trials':>6} {'with a contact':>14} {'reached':>8} "
          f"{'mean driven':>11}  vs {base_name}: driven (paired, 95 %), contacts (Fisher p)")
    for name, rows in runs:
        if rows.keys() != base.keys():
            sys.exit(f"{name}: not the same trials as {base_name}")
        n = len(rows)
        hit = sum(int(r["collisions"]) > 0 for r in rows.values())
        reached = sum(r["reached"] == "true" for r in rows.values())
        mean = statistics.fmean(float(r["length"]) for r in rows.values())
        line = f"{name:<17} {n:>6} {hit:>14} {reached:>8} {mean:>9.3f} m"
        if name != base_name:
            d = [float(rows[t]["length"]) - float(base[t]["length"]) for t in base]
            m, h = statistics.fmean(d), 1.96 * statistics.stdev(d) / math.sqrt(len(d))
            base_hit = sum(int(r["collisions"]) > 0 for r in base.values())
            line += (f"  {m:+.3f} m ({m - h:+.3f} to {m + h:+.3f}), "
                     f"p = {fisher(hit, n, base_hit, len(base)):.3g}")
        print(line)


if __name__ == "__main__":
    main()
