#!/usr/bin/env python3
"""Recomputes Section VI-B's committed numbers from committed files, independently of the Rust
harness (numpy and the standard library only), and says where they disagree.

    python3 tools/recompute_planning.py [--resamples 4000] [--seed 1]

It checks:
1. The landmark counts of `results/warehouse/table.md` against the committed landmark sets
   (`results/warehouse/[<condition>/]<set>.csv`): rows per set, and that r1-a30 is exactly the
   r2-a20 landmarks with a reprojection error of at most 1 px and a largest viewing angle of at
   least 30 deg (r2-a20: at most 2 px, at least 20 deg).
2. Every claim of the analysis plan (`results/planning/analysis/summary.csv`, analysis `plan`)
   from the per-run rows (`results/planning/localization.csv`, and the RRT* runs without a path
   in `results/planning/rrt/summary.csv`): the point estimate exactly (to 1e-9), the interval by
   its own paired, stratified bootstrap (numpy's generator, not the harness's, so the bounds agree
   within Monte-Carlo error: the committed range over the plan's seeds widened by a tolerance).
3. Every cell of `results/planning/failure_rates.csv` (views pooled over a cell's runs): the rate
   exactly.
4. The views the registration cache saves: the planned views (each run's pose file at
   plan_eval's strides) that repeat an earlier one of the same condition and landmark set to the
   bit, against the README's sentence.
5. The README's sentences on the registration agreement (issue 24 item 4): each condition's
   range of per-map agreement, the one-sided disagreements, the rechecks and the cost per view,
   against `results/registration/agreement.csv` and the per-condition samples.

The rules are the plan's (`experiments/config/planning_analysis.toml`): a problem is (setting,
landmark set, seed), resampled within its stratum (setting and set; the random trajectory pairs of
a set form one stratum) jointly for every map; a run's failure rate is its failed views over its
localized views at the plan's inlier floor (30, the second of `failures_at`); a run without a path
fails its task (rate 1); the statistic is the mean over strata of the mean over the stratum's
problems of `rate(a) - rate(b)`, a side's rate being the mean over its maps. Exit status 1 on any
disagreement.
"""

import argparse
import csv
import math
import sys
from collections import defaultdict
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
RESULTS = ROOT / "results"
FLOOR = 1  # index of the plan's 30-inlier floor in failures_at (25;30;35)
NO_INFO = "No Info"
INFO = "information maps"


def rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def check_landmarks():
    bad = []
    table = [l for l in (RESULTS / "warehouse" / "table.md").read_text().splitlines()
             if l.startswith("| ") and not l.startswith("| condition")]
    for line in table:
        cond, lset, count = [c.strip() for c in line.strip("|").split("|")[:3]]
        if lset == "all":
            continue
        folder = RESULTS / "warehouse" / ("" if cond == "dense" else cond)
        got = len(rows(folder / f"{lset}.csv"))
        ok = got == int(count)
        print(f"landmarks {cond:>10} {lset}: table {count}, file {got}: {'ok' if ok else 'DIFFERS'}")
        if not ok:
            bad.append(f"landmarks {cond} {lset}")
    for cond in ("paper-like", "dense"):
        folder = RESULTS / "warehouse" / ("" if cond == "dense" else cond)
        r2 = rows(folder / "r2-a20.csv")
        r1 = rows(folder / "r1-a30.csv")
        keep = lambda r, e, a: float(r["reprojection_error_px"]) <= e and float(r["max_angle_deg"]) >= a  # noqa: E731
        n2 = sum(keep(r, 2.0, 20.0) for r in r2)
        n1 = sum(keep(r, 1.0, 30.0) for r in r2)
        ok = n2 == len(r2) and n1 == len(r1)
        print(f"filters   {cond:>10}: r2-a20 {n2}/{len(r2)} pass, r1-a30 = {n1} of r2-a20 (file {len(r1)}): "
              f"{'ok' if ok else 'DIFFERS'}")
        if not ok:
            bad.append(f"filters {cond}")
    return bad


def runs_of(condition):
    """(planner, setting, set, seed, map) -> (path found, views, failures at the plan's floor)."""
    out = {}
    for r in rows(RESULTS / "planning" / "localization.csv"):
        if r["condition"] != condition:
            continue
        key = (r["planner"], r["config"], r["landmarks"], int(r["seed"]), r["map"])
        out[key] = (True, int(r["views"]), int(r["failures_at"].split(";")[FLOOR]))
    for r in rows(RESULTS / "planning" / "rrt" / "summary.csv"):
        if r["condition"] == condition and r["found"] == "false":
            out[("rrt", r["config"], r["landmarks"], int(r["seed"]), r["map"])] = (False, 0, 0)
    return out


def rate(run):
    found, views, failures = run
    if not found:
        return 1.0
    return failures / views if views > 0 else None


def stratum(setting, lset, over_sets):
    s = "random" if setting.startswith("random") else setting
    return s if over_sets else f"{s}/{lset}"


def units(runs, planner, a, b, over_sets):
    """Per problem: (stratum, rate(a) - rate(b)), each side the mean over its maps."""
    problems = defaultdict(list)
    for (p, setting, lset, seed, m), run in runs.items():
        if p == planner:
            problems[(setting, "" if over_sets else lset, seed)].append((lset, m, run))
    out = []
    for (setting, lset, _), members in sorted(problems.items()):
        sa, sb = [], []
        if over_sets:
            by = {(ls, m): rate(run) for ls, m, run in members}
            for m in sorted({m for _, m, _ in members}):
                x, y = by.get((a, m)), by.get((b, m))
                if x is not None and y is not None:
                    sa.append(x)
                    sb.append(y)
        else:
            for _, m, run in members:
                v = rate(run)
                if v is None:
                    continue
                if m == a or (a == INFO and m != NO_INFO):
                    sa.append(v)
                elif m == b or (b == INFO and m != NO_INFO):
                    sb.append(v)
        if sa and sb:
            out.append((stratum(setting, lset or members[0][0], over_sets), np.mean(sa) - np.mean(sb)))
    return out


def statistic(us):
    by = defaultdict(list)
    for s, d in us:
        by[s].append(d)
    return float(np.mean([np.mean(v) for v in by.values()]))


def bootstrap(us, resamples, rng):
    by = defaultdict(list)
    for s, d in us:
        by[s].append(d)
    means = []
    for v in by.values():
        v = np.asarray(v)
        idx = rng.integers(0, len(v), size=(resamples, len(v)))
        means.append(v[idx].mean(axis=1))
    draws = np.mean(means, axis=0)
    return np.quantile(draws, 0.025), np.quantile(draws, 0.975)


def check_claims(resamples, seed):
    bad = []
    rng = np.random.default_rng(seed)
    claims = [r for r in rows(RESULTS / "planning" / "analysis" / "summary.csv")
              if r["kind"] == "claim" and r["analysis"] == "plan"]
    cache = {}
    for c in claims:
        runs = cache.setdefault(c["condition"], runs_of(c["condition"]))
        planner = c["claim"].split("-")[0]
        over_sets = c["claim"] == "rrt-fewer-landmarks"
        us = units(runs, planner, c["a"], c["b"], over_sets)
        est = 100 * statistic(us)
        lo, hi = (100 * x for x in bootstrap(us, resamples, rng))
        want = [float(c[k]) for k in ("estimate", "lo", "hi", "lo_mc_min", "lo_mc_max", "hi_mc_min", "hi_mc_max")]
        # Monte-Carlo tolerance: the committed spread over seeds, plus what this run's own
        # resample count adds (a quarter point at 4000 resamples).
        tol = 0.25 * math.sqrt(4000 / resamples)
        ok_est = abs(est - want[0]) <= 1e-9
        ok_lo = min(want[1], want[3]) - tol <= lo <= max(want[1], want[4]) + tol
        ok_hi = min(want[2], want[5]) - tol <= hi <= max(want[2], want[6]) + tol
        verdict = "ok" if (ok_est and ok_lo and ok_hi) else "DIFFERS"
        print(f"claim {c['condition']:>10} {c['claim']:<24} {c['a']} - {c['b']}: {est:.3f} [{lo:.2f}, {hi:.2f}] "
              f"(committed {want[0]:.3f} [{want[1]:.2f}, {want[2]:.2f}], {len(us)} problems): {verdict}")
        if verdict != "ok":
            bad.append(f"claim {c['condition']} {c['claim']} {c['a']} - {c['b']}")
    return bad


def check_cells():
    bad = []
    loc = rows(RESULTS / "planning" / "localization.csv")
    pooled = defaultdict(lambda: [0, 0])
    for r in loc:
        k = (r["planner"], r["condition"], r["landmarks"], r["config"], r["map"])
        pooled[k][0] += int(r["failures"])
        pooled[k][1] += int(r["views"])
    cells = rows(RESULTS / "planning" / "failure_rates.csv")
    n_ok = 0
    for c in cells:
        k = (c["planner"], c["condition"], c["landmarks"], c["config"], c["map"])
        f, v = pooled[k]
        got = 100 * f / v if v else float("nan")
        if abs(got - float(c["failure_rate_pct"])) <= 1e-9:
            n_ok += 1
        else:
            bad.append(f"cell {k}: {got} against {c['failure_rate_pct']}")
    print(f"failure_rates.csv: {n_ok} of {len(cells)} cells equal the views pooled from localization.csv")
    return bad


def plan_eval_strides():
    """plan_eval's strides: (RRT* runs, trajectories, random pairs) from its config."""
    text = (ROOT / "experiments/config/plan_eval.toml").read_text()
    get = lambda k: int(next(l.split("=")[1] for l in text.splitlines() if l.startswith(k + " ")))
    if "trajopt_stride_of = {}" not in text:
        raise SystemExit("plan_eval.toml sets a per-condition stride: extend check_repeats")
    return get("rrt_stride"), get("trajopt_stride"), get("random_stride")


def check_repeats():
    rrt_s, traj_s, random_s = plan_eval_strides()
    total, distinct = defaultdict(int), defaultdict(set)
    for exp, name in (("rrt", "path_poses.csv"), ("trajopt", "traj_poses.csv")):
        for f in sorted((RESULTS / "planning" / exp).rglob(name)):
            rel = f.parent.relative_to(RESULTS / "planning" / exp).parts
            cond, parts = ("paper-like", rel[1:]) if rel[0] == "paper-like" else ("dense", rel)
            config, lset = parts[0], parts[1]
            stride = rrt_s if exp == "rrt" else (random_s if config.startswith("random") else traj_s)
            with open(f, newline="") as fh:
                poses = list(csv.reader(fh))[1:]
            for i, p in enumerate(poses):
                if i % stride == 0:
                    total[(cond, lset)] += 1
                    distinct[(cond, lset)].add(tuple(p))
    n, u = sum(total.values()), sum(len(v) for v in distinct.values())
    print(f"planned views: {n}, distinct per condition and set: {u}, repeats: {n - u}")
    readme = (ROOT / "README.md").read_text().replace("\n", " ")
    sentence = f"Of the {n:,} planned views of the committed protocol, {n - u:,}"
    return [] if sentence in readme else [f"README lacks '{sentence}'"]


def check_agreement():
    """The README's sentences on the registration agreement (issue 24 item 4) against its
    committed report (`results/registration/agreement.csv`, per cell) and samples (the mean
    seconds per view of each condition's `agreement/<condition>.json`)."""
    import json

    folder = RESULTS / "registration"
    with open(folder / "agreement.csv", newline="") as fh:
        cells = list(csv.DictReader(fh))
    by = {c: [r for r in cells if r["condition"] == c] for c in ("paper-like", "dense")}
    rng = {c: (min(float(r["agreement_pct"]) for r in v), max(float(r["agreement_pct"]) for r in v))
           for c, v in by.items()}
    tot = lambda c, k: sum(int(r[k]) for r in by[c])  # noqa: E731
    cost = {}
    for c in by:
        views = json.loads((folder / "agreement" / f"{c}.json").read_text())["views"]
        rechecked = [v["recheck_seconds"] for v in views if v["recheck_seconds"] is not None]
        cost[c] = (sum(rechecked) / len(rechecked), sum(v["colmap_seconds"] for v in views) / len(views))
    rule_held = all(float(r["agreement_pct"]) >= 90.0 for r in cells)
    sentences = [
        f"the failure outcome agrees on {rng['paper-like'][0]:.1f}-{rng['paper-like'][1]:.1f} % of a "
        f"map's views paper-like and {rng['dense'][0]:.1f}-{rng['dense'][1]:.1f} % dense, every map "
        "above the rule's 90 %, so `tracks` stays the protocol's matcher" if rule_held else
        "(the rule failed: the README must say so)",
        f"it alone fails {tot('paper-like', 'only_colmap_fails')} sampled views paper-like and "
        f"{tot('dense', 'only_colmap_fails')} dense; `tracks` alone "
        f"{tot('paper-like', 'only_committed_fails')} and {tot('dense', 'only_committed_fails')}",
        f"{tot('paper-like', 'committed_reproduced') + tot('dense', 'committed_reproduced')} of "
        f"{tot('paper-like', 'rechecked') + tot('dense', 'rechecked')} rechecked views reproduce",
        f"a view costs {cost['paper-like'][0]:.2f} / {cost['dense'][0]:.2f} s with `tracks` and "
        f"{cost['paper-like'][1]:.2f} / {cost['dense'][1]:.2f} s with COLMAP's pipeline",
    ]
    readme = " ".join((ROOT / "README.md").read_text().split())
    print(f"registration agreement: {len(cells)} cells, paper-like {rng['paper-like'][0]:.1f}-"
          f"{rng['paper-like'][1]:.1f} %, dense {rng['dense'][0]:.1f}-{rng['dense'][1]:.1f} %")
    return [f"README lacks '{t}'" for t in sentences if t not in readme]


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--resamples", type=int, default=4000)
    ap.add_argument("--seed", type=int, default=1)
    a = ap.parse_args()
    bad = (check_landmarks() + check_claims(a.resamples, a.seed) + check_cells() + check_repeats()
           + check_agreement())
    if bad:
        print(f"{len(bad)} disagreements:\n  " + "\n  ".join(bad))
        sys.exit(1)
    print("every recomputed number agrees with the committed one")


if __name__ == "__main__":
    main()
