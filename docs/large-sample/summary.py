#!/usr/bin/env python3
"""Summarises a large run of the dynamic study (montecarlo's trials.csv) for one algorithm:
contacts with an exact (Clopper-Pearson) 95 % bound on the chance of a contact per trip, goals
reached, the mean driven length with its 95 % confidence interval, and how the mean of a block
of 50 consecutive trials (the size of the reported study) spreads.

    docs/large-sample/summary.py TRIALS_CSV [ALGORITHM [TARGET_M]]

ALGORITHM defaults to refined, TARGET_M (a mean driven length to compare the blocks with) to
9.65, the issue's target. Standard library only.
"""
import csv
import math
import statistics
import sys


def binom_cdf(k, n, p):
    """P(X <= k) for X ~ Binomial(n, p)."""
    if p <= 0.0:
        return 1.0
    if p >= 1.0:
        return 1.0 if k >= n else 0.0
    total, lp, lq = 0.0, math.log(p), math.log1p(-p)
    for i in range(k + 1):
        total += math.exp(math.lgamma(n + 1) - math.lgamma(i + 1) - math.lgamma(n - i + 1)
                          + i * lp + (n - i) * lq)
    return min(total, 1.0)


def clopper_pearson(k, n, alpha=0.05):
    """The exact two-sided (1 - alpha) interval of a binomial proportion, k events in n."""
    def solve(f):  # the p in (0, 1) where f(p) changes sign (f increasing), by bisection
        lo, hi = 0.0, 1.0
        for _ in range(100):
            mid = 0.5 * (lo + hi)
            if f(mid) > 0.0:
                hi = mid
            else:
                lo = mid
        return 0.5 * (lo + hi)
    lower = 0.0 if k == 0 else solve(lambda p: (1.0 - binom_cdf(k - 1, n, p)) - alpha / 2)
    upper = 1.0 if k == n else solve(lambda p: alpha / 2 - binom_cdf(k, n, p))
    return lower, upper


def main():
    path = sys.argv[1]
    algorithm = sys.argv[2] if len(sys.argv) > 2 else "refined"
    target = float(sys.argv[3]) if len(sys.argv) > 3 else 9.65
    rows = [r for r in csv.DictReader(open(path))
            if r["mode"] == "dynamic" and r["algorithm"] == algorithm]
    if not rows:
        sys.exit(f"{path}: no dynamic rows of {algorithm}")
    rows.sort(key=lambda r: int(r["trial"]))
    n = len(rows)
    trials = [int(r["trial"]) for r in rows]
    hit = [r for r in rows if int(r["collisions"]) > 0]
    reached = sum(r["reached"] == "true" for r in rows)
    unreached = [r for r in rows if r["reached"] != "true"]
    driven = [float(r["length"]) for r in rows]
    mean = statistics.fmean(driven)
    sd = statistics.stdev(driven)
    half = 1.96 * sd / math.sqrt(n)
    lo, hi = clopper_pearson(len(hit), n)
    rlo, rhi = clopper_pearson(reached, n)
    print(f"{algorithm}, trials {trials[0]}-{trials[-1]} ({n})")
    print(f"contact-free: {n - len(hit)} / {n}; chance of a contact per trip, 95 % "
          f"(Clopper-Pearson): {100 * lo:.2f} %-{100 * hi:.2f} %")
    for r in hit:
        print(f"  trial {r['trial']}: {r['collisions']} contact(s), deepest "
              f"{-100 * float(r['min_clearance']):.1f} cm; {r['contacts']}")
    print(f"reached: {reached} / {n} ({100 * reached / n:.1f} %, 95 %: "
          f"{100 * rlo:.1f}-{100 * rhi:.1f} %)")
    if unreached:
        covered = [float(r["goal_covered_s"]) for r in unreached]
        blocked = [float(r["goal_blocked_s"]) for r in unreached]
        print(f"  the {len(unreached)} unreached: goal covered (within the clearance of an obstacle) "
              f"{min(covered):.1f}-{max(covered):.1f} s of the trip, blocked (within the robot's "
              f"radius) {min(blocked):.1f}-{max(blocked):.1f} s; trials "
              + " ".join(r["trial"] for r in unreached))
    print(f"driven: mean {mean:.3f} m, 95 % interval of the mean {mean - half:.3f}-"
          f"{mean + half:.3f} m; median {statistics.median(driven):.3f} m; sd {sd:.3f} m")
    split = {k: statistics.fmean(float(r[k]) for r in rows)
             for k in ("driven_ok", "driven_evade", "driven_standoff")}
    print("driven along OK / evading / to standoffs: "
          + " / ".join(f"{v:.3f}" for v in split.values()) + " m")
    exact = statistics.fmean(float(r["exact_length"]) for r in rows if r["exact_length"])
    print(f"exact path of the first snapshot: mean {exact:.3f} m; driven {100 * (mean / exact - 1):+.1f} %")
    blocks = [driven[i:i + 50] for i in range(0, n - n % 50, 50)]
    if blocks:
        means = [statistics.fmean(b) for b in blocks]
        below = sum(m <= target for m in means)
        print(f"blocks of 50 consecutive trials ({len(blocks)}): mean driven "
              f"{min(means):.3f}-{max(means):.3f} m, sd {statistics.pstdev(means):.3f} m; "
              f"{below} of {len(blocks)} at or below {target} m")
        print("  " + " ".join(f"{m:.2f}" for m in means))


if __name__ == "__main__":
    main()
