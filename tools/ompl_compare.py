"""Our RRT* (fif_plan::rrt_star, through the `rrt` experiment binary) against OMPL's RRT* on the
No Info problem (geometry only) of the paper-like warehouse (issue 16, item 6).

Both planners get the same problem:

- state space R^3 x SO(2) (body position, yaw) over the `[condition.paper-like]` bounds of
  experiments/config/rrt.toml; OMPL's compound space weighs R^3 by 1 and SO(2) by `yaw_weight`
  (0.5), so its distance |dp| + 0.5 |dyaw| is our edge cost and OMPL's path length is our cost;
- validity: the trilinear value of the same 0.2 m ESDF (`fif_plan::esdf::Esdf::from_scene` over
  the bounds inflated by radius + resolution, truncated at radius + 1 m, stored as f32) above the
  robot radius (2 m). The ESDF is rebuilt here in numpy from the scene's boxes
  (`cargo run --release -p fif-scene --example boxes`), after checking the numpy signed distance
  against `Scene::signed_distance` at random points (to 1e-9);
- edges checked every 0.2 m in position and 0.2 rad in yaw (OMPL: each subspace's longest valid
  segment set to these, and OMPL's compound space takes the larger count, as ours);
- steering range 4, goal bias 0.05, the same start and goal, the same wall-time budget.

What differs (the planners' own choices, left at OMPL's defaults): OMPL's range bounds the
compound distance (ours the positional step); OMPL's goal is the exact goal state (ours: any
vertex within 1 m that connects to it; both paths end at the goal state); OMPL rewires over its
`ceil(1.1 e (1 + 1/4) ln(n + 1))` nearest (ours: `ceil(3.4 ln n)` nearest within the
Karaman-Frazzoli radius); OMPL's validity checker is a Python callback (a few microseconds per
state), ours Rust (tens of nanoseconds), so at equal time OMPL draws fewer samples: both counts
are in the table.

Runs alternate (ours, OMPL, ours, ...) so the machine's load hits both alike. Each OMPL run is a
fresh Python process (`ompl.util.RNG.setSeed` only takes effect before the first sample).

    python tools/ompl_compare.py --budget 5 15 --seeds 0 1 2 3 4 --setting top bottom

writes `<out>/summary.csv` (one row per run) and `<out>/summary.md` (per budget and setting: found
counts, median and mean cost, the ratio of mean costs ours / OMPL with a bootstrap 95 % interval
over seeds, and the verdict of the rule below).

Rule (fixed in advance): at equal time our mean cost is at most 10 % above OMPL's
(ratio <= 1.10; cheaper is fine); "inconclusive" where the interval contains 1.10.
"""

import argparse
import csv
import json
import math
import os
import platform
import shutil
import subprocess
import sys
import tempfile
import time
import tomllib
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
CONDITION = "paper-like"
LANDMARKS = "r2-a20"
SDF_TOL = 1e-9
RULE = 1.10


# --- the scene and the clearance ------------------------------------------------------------


def target_dir():
    return Path(os.environ.get("CARGO_TARGET_DIR", ROOT / "target"))


def read_boxes(samples, scene_seed):
    """The scene's boxes (n x 6) and `samples` points with Rust's signed distance (n x 4)."""
    exe = target_dir() / "release" / "examples" / "boxes"
    if not exe.exists():
        subprocess.run(["cargo", "build", "--release", "-p", "fif-scene", "--example", "boxes"],
                       cwd=ROOT, check=True)
    text = subprocess.run([str(exe), CONDITION, str(scene_seed), str(samples)], check=True,
                          capture_output=True, text=True).stdout
    blocks = text.strip().split("\n\n")
    parse = lambda b: np.array([[float(v) for v in line.split(",")] for line in b.splitlines()[1:]])
    return parse(blocks[0]), parse(blocks[1]) if len(blocks) > 1 else np.zeros((0, 4))


def box_sdf(boxes, p):
    """Per-box signed distance (`Aabb::signed_distance`), boxes x points."""
    lo, hi = boxes[:, None, :3], boxes[:, None, 3:]
    c, h = (lo + hi) * 0.5, (hi - lo) * 0.5
    q = np.abs(p[None, :, :] - c) - h
    o = np.maximum(q, 0.0)
    n = np.sqrt(o[..., 0] * o[..., 0] + o[..., 1] * o[..., 1] + o[..., 2] * o[..., 2])
    return np.where(n > 0.0, n, q.max(axis=-1))


def scene_sdf(boxes, p):
    """`Scene::signed_distance`: the minimum over the boxes (the walls are boxes too)."""
    return box_sdf(boxes, p).min(axis=0)


def build_esdf(boxes, lo, hi, res, trunc):
    """`Esdf::from_scene(scene, lo, hi, res, trunc)`: every voxel holds min(trunc, the f32 signed
    distance of each box whose index range (within `trunc` of it) holds the voxel centre), as
    Rust computes it; x fastest. Returns (flat f32 data, dims)."""
    dims = [max(math.ceil((hi[k] - lo[k]) / res - 1e-9), 1) for k in range(3)]
    data = np.full((dims[2], dims[1], dims[0]), trunc, dtype=np.float32)

    def index_range(k, a, b):
        i0 = max(math.ceil((a - lo[k]) / res - 0.5), 0)
        i1 = math.floor((b - lo[k]) / res - 0.5)
        if i1 < 0 or i0 > i1 or i0 >= dims[k]:
            return None
        return i0, min(i1, dims[k] - 1)

    for bx in boxes:
        rs = [index_range(k, bx[k] - trunc, bx[3 + k] + trunc) for k in range(3)]
        if any(r is None for r in rs):
            continue
        ax = [lo[k] + (np.arange(rs[k][0], rs[k][1] + 1) + 0.5) * res for k in range(3)]
        gz, gy, gx = np.meshgrid(ax[2], ax[1], ax[0], indexing="ij")
        pts = np.stack([gx.ravel(), gy.ravel(), gz.ravel()], axis=1)
        d = box_sdf(bx[None, :], pts)[0].astype(np.float32).reshape(gz.shape)
        blk = data[rs[2][0]:rs[2][1] + 1, rs[1][0]:rs[1][1] + 1, rs[0][0]:rs[0][1] + 1]
        np.minimum(blk, d, out=blk)
    return data.ravel(), dims


def cell_flags(data, dims, radius):
    """Per interpolation cell (base voxel i, j, k with its 7 neighbours +1): 2 when every corner
    is > radius (the trilinear value, a convex combination, is too), 0 when every corner is <
    radius, 1 otherwise (interpolate). A shortcut only: the answers are the interpolant's."""
    nx, ny, nz = dims
    v = data.reshape(nz, ny, nx)
    corners = [v[a:nz - 1 + a, b:ny - 1 + b, c:nx - 1 + c] for a in (0, 1) for b in (0, 1) for c in (0, 1)]
    lo_, hi_ = np.minimum.reduce(corners), np.maximum.reduce(corners)
    flags = np.ones(lo_.shape, dtype=np.uint8)
    flags[lo_ > radius] = 2
    flags[hi_ < radius] = 0
    return bytes(flags.ravel())


def make_distance(data, dims, lo, res):
    """`Esdf::distance`: trilinear interpolation of the voxel values (same operations, same
    order), `None` outside the grid's box. `data` a flat list of floats."""
    nx, ny, nz = dims
    sz = nx * ny
    x0, y0, z0 = lo
    x1, y1, z1 = x0 + nx * res, y0 + ny * res, z0 + nz * res
    hx, hy, hz = nx - 1, ny - 1, nz - 1

    def axis(u, h, n):
        u = 0.0 if u < 0.0 else (h if u > h else u)
        b = min(int(math.floor(u)), n - 2)
        return b, u - b

    def distance(x, y, z, flags=None, radius=None):
        if not (x0 <= x <= x1 and y0 <= y <= y1 and z0 <= z <= z1):
            return None
        bx, fx = axis((x - x0) / res - 0.5, hx, nx)
        by, fy = axis((y - y0) / res - 0.5, hy, ny)
        bz, fz = axis((z - z0) / res - 0.5, hz, nz)
        if flags is not None:
            f = flags[(bz * (ny - 1) + by) * (nx - 1) + bx]
            if f != 1:
                return radius + 1.0 if f == 2 else radius - 1.0
        i = (bz * ny + by) * nx + bx
        c000, c100, c010, c110 = data[i], data[i + 1], data[i + nx], data[i + nx + 1]
        j = i + sz
        c001, c101, c011, c111 = data[j], data[j + 1], data[j + nx], data[j + nx + 1]
        c00 = c000 + (c100 - c000) * fx
        c01 = c001 + (c101 - c001) * fx
        c10 = c010 + (c110 - c010) * fx
        c11 = c011 + (c111 - c011) * fx
        c0 = c00 + (c10 - c00) * fy
        c1 = c01 + (c11 - c01) * fy
        return c0 + (c1 - c0) * fz

    return distance


def wrap(a):
    r = math.fmod(a, 2 * math.pi)
    r = r + 2 * math.pi if r < 0 else r
    return r - 2 * math.pi if r > math.pi else r


def edge_ok(valid, a, b, pos_res, yaw_res):
    """Our edge check (`edge_interior_valid` plus both ends)."""
    dyaw = wrap(b[3] - a[3])
    n = max(math.ceil(math.dist(a[:3], b[:3]) / pos_res), math.ceil(abs(dyaw) / yaw_res), 1)
    for i in range(n + 1):
        t = i / n
        p = [a[k] + (b[k] - a[k]) * t for k in range(3)]
        if not valid(p[0], p[1], p[2], a[3] + dyaw * t):
            return False
    return True


def path_cost(states, w):
    return sum(math.dist(a[:3], b[:3]) + w * abs(wrap(b[3] - a[3])) for a, b in zip(states, states[1:]))


# --- the problem ----------------------------------------------------------------------------


def problem(setting):
    cfg = tomllib.loads((ROOT / "experiments/config/rrt.toml").read_text())
    cond = cfg["condition"][CONDITION]
    sg = next(c for c in cond["configurations"] if c["name"] == setting)
    r = cfg["rrt"]
    rad = lambda v: [v[0], v[1], v[2], math.radians(v[3])]
    res = cfg["esdf_resolution"]
    radius = cond["robot_radius"]
    inflate = radius + res
    lo, hi = cond["bounds_min"], cond["bounds_max"]
    return dict(
        setting=setting, scene_seed=cfg["worlds"]["scene_seed"], bounds_min=lo, bounds_max=hi,
        radius=radius, esdf_res=res, esdf_trunc=radius + 1.0,
        esdf_min=[lo[k] - inflate for k in range(3)], esdf_max=[hi[k] + inflate for k in range(3)],
        start=rad(sg["start"]), goal=rad(sg["goal"]), range=r["steering_range"],
        yaw_weight=r["yaw_weight"], goal_bias=r["goal_bias"], edge_res=r["edge_resolution"],
        yaw_res=r["yaw_resolution"], config_toml=sg)


def validity_from(prob, grid_file, shortcut=True):
    data = np.load(grid_file)
    dims = json.loads(Path(str(grid_file) + ".json").read_text())
    dist = make_distance(data.astype(np.float64).tolist(), dims, prob["esdf_min"], prob["esdf_res"])
    radius = prob["radius"]
    flags = cell_flags(data, dims, radius) if shortcut else None

    def valid(x, y, z, _yaw):
        d = dist(x, y, z, flags, radius)
        return d is not None and d > radius

    return valid


# --- OMPL (one run per process) -------------------------------------------------------------


def ompl_run(prob, grid_file, seed, budget):
    from ompl import base as ob
    from ompl import geometric as og
    from ompl import util as ou

    ou.setLogLevel(ou.LOG_WARN)
    ou.RNG.setSeed(seed + 1)  # OMPL ignores seed 0
    valid = validity_from(prob, grid_file)
    space = ob.CompoundStateSpace()
    r3 = ob.RealVectorStateSpace(3)
    b = ob.RealVectorBounds(3)
    for k in range(3):
        b.setLow(k, prob["bounds_min"][k])
        b.setHigh(k, prob["bounds_max"][k])
    r3.setBounds(b)
    so2 = ob.SO2StateSpace()
    space.addSubspace(r3, 1.0)
    space.addSubspace(so2, prob["yaw_weight"])
    si = ob.SpaceInformation(space)
    calls = [0]

    def checker(s):
        calls[0] += 1
        p = s[0]
        return valid(p[0], p[1], p[2], s[1].value)

    si.setStateValidityChecker(checker)
    # Each subspace's longest valid segment: 0.2 m and 0.2 rad (the compound count is the max).
    r3.setLongestValidSegmentFraction(prob["edge_res"] / r3.getMaximumExtent())
    so2.setLongestValidSegmentFraction(prob["yaw_res"] / so2.getMaximumExtent())
    si.setup()
    start, goal = space.allocState(), space.allocState()
    for st, v in ((start, prob["start"]), (goal, prob["goal"])):
        st[0][0], st[0][1], st[0][2] = v[:3]
        st[1].value = wrap(v[3]) if wrap(v[3]) < math.pi else -math.pi
    pdef = ob.ProblemDefinition(si)
    pdef.setStartAndGoalStates(start, goal)
    pdef.setOptimizationObjective(ob.PathLengthOptimizationObjective(si))
    planner = og.RRTstar(si)
    planner.setRange(prob["range"])
    planner.setGoalBias(prob["goal_bias"])
    planner.setProblemDefinition(pdef)
    planner.setup()
    t0 = time.perf_counter()
    planner.solve(float(budget))
    wall = time.perf_counter() - t0
    found = bool(pdef.hasExactSolution())
    states = []
    if found:
        path = pdef.getSolutionPath()
        for i in range(path.getStateCount()):
            s = path.getState(i)
            states.append([s[0][0], s[0][1], s[0][2], s[1].value])
    pd = ob.PlannerData(si)
    planner.getPlannerData(pd)
    cost = path_cost(states, prob["yaw_weight"]) if found else math.inf
    return dict(found=found, cost=cost, ompl_length=pdef.getSolutionPath().length() if found else math.inf,
                iterations=planner.numIterations(), vertices=pd.numVertices(), validity_calls=calls[0],
                time_s=wall, path=states)


# --- ours -----------------------------------------------------------------------------------


def ours_run(prob, seed, budget, rrt_bin, landmarks_dir, work, sets=()):
    out = Path(work) / f"ours-{prob['setting']}-{budget}-{seed}-{len(sets)}"
    shutil.rmtree(out, ignore_errors=True)
    # No Info ignores the landmarks, but the harness loads them: the mapped ones where present
    # (`just map-warehouse`), else its stand-in set.
    stand_in = not Path(landmarks_dir).is_dir()
    if not stand_in:
        shutil.copytree(landmarks_dir, out / "results" / "warehouse" / CONDITION)
    sg = prob["config_toml"]
    only = (f'[{{name = "{sg["name"]}", start = {[float(v) for v in sg["start"]]}, '
            f'goal = {[float(v) for v in sg["goal"]]}}}]')
    cmd = [str(rrt_bin), "--out", str(out),
           "--set", 'maps=["No Info"]', "--set", f'worlds.conditions=["{CONDITION}"]',
           "--set", f'worlds.landmark_sets=["{LANDMARKS}"]', "--set", f"seeds=[{seed}]",
           "--set", f"condition.{CONDITION}.configurations={only}",
           "--set", f"rrt.time_budget_s={float(budget)}"]
    if stand_in:
        cmd += ["--set", "worlds.allow_stand_in=true"]
    for kv in sets:
        cmd += ["--set", f"rrt.{kv}"]
    res = subprocess.run(cmd, capture_output=True, text=True, cwd=ROOT)
    if res.returncode != 0:
        raise SystemExit(f"{' '.join(cmd)} failed:\n{res.stdout}\n{res.stderr}")
    with open(out / "results" / "planning" / "rrt" / "summary.csv") as f:
        rows = [r for r in csv.DictReader(f) if r["config"] == prob["setting"] and int(r["seed"]) == seed]
    if len(rows) != 1:
        raise SystemExit(f"{out}: expected one row for {prob['setting']} seed {seed}, got {len(rows)}")
    r = rows[0]
    run_dir = next((out / "results" / "planning" / "rrt").rglob("body_path.csv"), None)
    states = []
    if run_dir is not None:
        with open(run_dir) as f:
            states = [[float(d[k]) for k in ("x", "y", "z", "yaw")] for d in csv.DictReader(f)]
    found = r["found"].lower() == "true"
    shutil.rmtree(out, ignore_errors=True)
    return dict(found=found, cost=float(r["cost"]), iterations=int(r["iterations"]),
                vertices=int(r["vertices"]), time_s=float(r["time_s"]), path=states)


# --- statistics and output ------------------------------------------------------------------


def bootstrap_ratio(a, b, n=10000, seed=0):
    """Mean(a) / mean(b) with a percentile bootstrap 95 % interval (a and b resampled
    independently over their seeds)."""
    a, b = np.asarray(a), np.asarray(b)
    if len(a) == 0 or len(b) == 0:
        return math.nan, math.nan, math.nan
    rng = np.random.default_rng(seed)
    ra = a[rng.integers(0, len(a), (n, len(a)))].mean(axis=1)
    rb = b[rng.integers(0, len(b), (n, len(b)))].mean(axis=1)
    lo, hi = np.percentile(ra / rb, [2.5, 97.5])
    return a.mean() / b.mean(), lo, hi


def verdict(ratio, lo, hi):
    if math.isnan(ratio):
        return "not run"
    if hi <= RULE:
        return "within 10 %"
    if lo > RULE:
        return "more than 10 % above OMPL"
    return "inconclusive"


FIELDS = ["planner", "setting", "seed", "budget_s", "found", "cost", "iterations", "vertices",
          "validity_calls", "time_s", "path_valid", "load1"]


def fmt(v):
    if isinstance(v, bool):
        return "true" if v else "false"
    return f"{v:.6g}" if isinstance(v, float) else v


def read_rows(path):
    conv = dict(seed=int, budget_s=float, found=lambda v: v == "true", cost=float, iterations=int,
                vertices=int, time_s=float, load1=float)
    with open(path) as f:
        return [{k: conv.get(k, str)(v) for k, v in r.items()} for r in csv.DictReader(f)]


def write_outputs(out, rows, meta):
    out.mkdir(parents=True, exist_ok=True)
    (out / "runs.json").write_text(json.dumps(meta["runs"], indent=1) + "\n")
    with open(out / "summary.csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=FIELDS, extrasaction="ignore")
        w.writeheader()
        for r in rows:
            w.writerow({k: fmt(r[k]) for k in FIELDS})
    agg = []
    md = ["# Our RRT* against OMPL's RRT* (No Info, paper-like warehouse; issue 16 item 6)", "",
          "Generated by `tools/ompl_compare.py`; planners ran alternately (ours, OMPL, ours, ...) so "
          "the machine's load (other builds were running: timings are noisy) hits both alike. Runs:", ""]
    for run in meta["runs"]:
        md.append(f"- {run['date']}, {run['machine']}, load average (1, 5, 15 min) {run['load_start']} at the "
                  f"start, {run.get('load_end', '?')} at the end; ours: `{run['rrt_bin']}`; "
                  f"arguments `{' '.join(run['args'])}`" + (f"; {run['note']}." if run.get("note") else "."))
    md += ["",
          "Same problem for both: R^3 x SO(2), cost |dp| + 0.5 |dyaw| (OMPL: compound space with "
          "weights 1 and 0.5, path length), validity = trilinear 0.2 m ESDF > 2 m robot radius "
          "(ours in Rust, OMPL's a Python callback on the same voxel values), edges checked every "
          "0.2 m / 0.2 rad, range 4, goal bias 0.05, equal wall-time budget. OMPL "
          f"{meta['ompl']} RRT* with its defaults otherwise (k-nearest rewiring, rewire factor "
          "1.1, exact goal state). Cost = path cost to the exact goal state.", "",
          f"Rule: ours / OMPL mean cost <= {RULE:.2f} (95 % bootstrap interval over seeds below "
          f"{RULE:.2f}: within 10 %; above it: more than 10 % above; else inconclusive).", "",
          "| setting | budget (s) | planner | found | median cost | mean cost | median samples | "
          "median vertices | ours / OMPL (95 % CI) | verdict |",
          "|---|---|---|---|---|---|---|---|---|---|"]
    for setting in meta["settings"]:
        for budget in meta["budgets"]:
            sel = [r for r in rows if r["setting"] == setting and r["budget_s"] == budget]
            planners = ["ours"] + sorted({r["planner"] for r in sel} - {"ours", "ompl"}) + ["ompl"]
            costs = {p: [r["cost"] for r in sel if r["planner"] == p and r["found"]] for p in planners}
            for p in planners:
                pr = [r for r in sel if r["planner"] == p]
                if not pr:
                    continue
                c = costs[p]
                ratio, lo, hi = bootstrap_ratio(c, costs["ompl"]) if p != "ompl" else (math.nan,) * 3
                med = lambda k: float(np.median([r[k] for r in pr])) if pr else math.nan
                agg.append(dict(setting=setting, budget_s=budget, planner=p, runs=len(pr), found=len(c),
                                median_cost=float(np.median(c)) if c else math.nan,
                                mean_cost=float(np.mean(c)) if c else math.nan,
                                median_samples=med("iterations"), median_vertices=med("vertices"),
                                ratio=ratio, ratio_lo=lo, ratio_hi=hi,
                                verdict=verdict(ratio, lo, hi) if p != "ompl" else ""))
                cell = f"{ratio:.3f} [{lo:.3f}, {hi:.3f}]" if p != "ompl" else ""
                v = (verdict(ratio, lo, hi) if p == "ours" else "(diagnostic)") if p != "ompl" else ""
                md.append(f"| {setting} | {budget:g} | {p} | {len(c)}/{len(pr)} | "
                          f"{np.median(c) if c else math.inf:.2f} | {np.mean(c) if c else math.inf:.2f} | "
                          f"{med('iterations'):.0f} | {med('vertices'):.0f} | {cell} | {v} |")
    with open(out / "comparison.csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(agg[0]) if agg else ["setting"])
        w.writeheader()
        for r in agg:
            w.writerow({k: (f"{v:.6g}" if isinstance(v, float) and math.isfinite(v) else ("" if isinstance(v, float) else v))
                        for k, v in r.items()})
    md += ["", "Samples: iterations (ours) / `numIterations` (OMPL). `path_valid` in summary.csv: "
           "every returned path re-checked here with the Python validity at 0.2 m / 0.2 rad.", ""]
    md += meta.get("notes", [])
    if (out / "notes.md").exists():  # the findings, written by hand after the run
        md += ["", (out / "notes.md").read_text().rstrip()]
    (out / "summary.md").write_text("\n".join(md) + "\n")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--budget", type=float, nargs="+", default=[5.0, 15.0], help="wall-time budgets (s)")
    ap.add_argument("--seeds", type=int, nargs="+", default=[0, 1, 2, 3, 4])
    ap.add_argument("--setting", nargs="+", default=["top"], help="start/goal configurations of rrt.toml")
    ap.add_argument("--out", type=Path, default=ROOT / "results" / "ompl_comparison")
    ap.add_argument("--rrt-bin", type=Path, default=None, help="default: $CARGO_TARGET_DIR/release/rrt")
    ap.add_argument("--landmarks", type=Path, default=ROOT / "results" / "warehouse" / CONDITION)
    ap.add_argument("--sdf-samples", type=int, default=500)
    ap.add_argument("--ours-variant", action="append", default=[], metavar="KEY=VALUE",
                    help="also run ours with `--set rrt.KEY=VALUE` (e.g. k_rrt=0.0), as planner 'ours[KEY=VALUE]'")
    ap.add_argument("--variants-only", action="store_true", help="run only the variants, not ours and OMPL")
    ap.add_argument("--append", action="store_true", help="add to the rows of an existing <out>/summary.csv")
    ap.add_argument("--worker", help=argparse.SUPPRESS)
    a = ap.parse_args()
    if a.worker:  # one OMPL run: JSON in, one JSON line out
        job = json.loads(a.worker)
        res = ompl_run(job["prob"], job["grid"], job["seed"], job["budget"])
        print(json.dumps(res), flush=True)
        os._exit(0)  # skip nanobind's leak report at interpreter exit
    rrt_bin = a.rrt_bin or target_dir() / "release" / "rrt"
    import ompl

    probs = {s: problem(s) for s in a.setting}
    p0 = probs[a.setting[0]]
    boxes, samples = read_boxes(a.sdf_samples, p0["scene_seed"])
    err = np.abs(scene_sdf(boxes, samples[:, :3]) - samples[:, 3]).max()
    print(f"{len(boxes)} boxes; numpy signed distance vs Rust at {len(samples)} points: max |diff| {err:.2e}")
    if not err <= SDF_TOL:
        raise SystemExit("the numpy signed distance does not match Scene::signed_distance")
    work = Path(tempfile.mkdtemp(prefix="ompl_compare_"))
    grid, dims = build_esdf(boxes, p0["esdf_min"], p0["esdf_max"], p0["esdf_res"], p0["esdf_trunc"])
    grid_file = work / "esdf.npy"
    np.save(grid_file, grid)
    Path(str(grid_file) + ".json").write_text(json.dumps(dims))
    valid = validity_from(p0, grid_file)
    meta = dict(date=time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime()),
                machine=f"{platform.node()}, {os.cpu_count()} cores, {platform.processor() or platform.machine()}",
                load_start=" ".join(f"{v:.1f}" for v in os.getloadavg()), ompl=getattr(ompl, "__version__", "2.0.1"),
                settings=a.setting, budgets=a.budget, notes=[],
                rrt_bin=f"{rrt_bin} (built {time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime(rrt_bin.stat().st_mtime))})")
    print(f"ESDF {dims} voxels; load {meta['load_start']}")
    rows, runs = [], []
    if a.append and (a.out / "summary.csv").exists():
        rows = read_rows(a.out / "summary.csv")
        runs = json.loads((a.out / "runs.json").read_text()) if (a.out / "runs.json").exists() else []
    meta["settings"] = sorted({r["setting"] for r in rows} | set(a.setting), key=lambda x: (x not in a.setting, x))
    meta["budgets"] = sorted({r["budget_s"] for r in rows} | set(a.budget))
    this_run = dict(date=meta["date"], machine=meta["machine"], load_start=meta["load_start"], rrt_bin=meta["rrt_bin"],
                    args=sys.argv[1:])
    runs.append(this_run)
    meta["runs"] = runs
    arms = [] if a.variants_only else ["ours", "ompl"]
    arms += [f"ours[{kv}]" for kv in a.ours_variant]
    for setting in a.setting:
        prob = probs[setting]
        for budget in a.budget:
            for seed in a.seeds:
                for planner in arms:
                    load1 = os.getloadavg()[0]
                    if planner.startswith("ours"):
                        sets = [planner[5:-1]] if planner != "ours" else []
                        r = ours_run(prob, seed, budget, rrt_bin, a.landmarks, work, sets)
                    else:
                        job = json.dumps(dict(prob=prob, grid=str(grid_file), seed=seed, budget=budget))
                        outp = subprocess.run([sys.executable, __file__, "--worker", job], check=True,
                                              capture_output=True, text=True).stdout
                        r = json.loads(outp.strip().splitlines()[-1])
                        if r["found"] and abs(r["cost"] - r["ompl_length"]) > 1e-6:
                            meta["notes"].append(f"OMPL path length {r['ompl_length']} != our cost {r['cost']}")
                    ok = bool(r["path"]) and all(
                        edge_ok(valid, x, y, prob["edge_res"], prob["yaw_res"]) for x, y in zip(r["path"], r["path"][1:]))
                    if r["found"] and planner.startswith("ours") and abs(path_cost(r["path"], prob["yaw_weight"]) - r["cost"]) > 1e-6:
                        meta["notes"].append(f"ours {setting}/{seed}: body_path cost != summary cost")
                    row = dict(planner=planner, setting=setting, seed=seed, budget_s=budget, found=r["found"],
                               cost=r["cost"], iterations=r["iterations"], vertices=r["vertices"],
                               validity_calls=r.get("validity_calls", ""), time_s=r["time_s"],
                               path_valid=ok if r["found"] else "", load1=load1)
                    rows.append(row)
                    print(f"{setting} {budget:g}s seed {seed} {planner}: found {r['found']} cost {r['cost']:.2f} "
                          f"samples {r['iterations']} vertices {r['vertices']} path valid {row['path_valid']} "
                          f"(load {load1:.1f})", flush=True)
                    this_run["load_end"] = " ".join(f"{v:.1f}" for v in os.getloadavg())
                    write_outputs(a.out, rows, meta)
    this_run["load_end"] = " ".join(f"{v:.1f}" for v in os.getloadavg())
    write_outputs(a.out, rows, meta)
    shutil.rmtree(work, ignore_errors=True)
    print(f"wrote {a.out / 'summary.csv'} and {a.out / 'summary.md'}")


if __name__ == "__main__":
    main()
