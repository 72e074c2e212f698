"""Perception-aware RRT* with OMPL and the Fisher Information Field.

Plans a camera-carrying robot through the procedural warehouse (state: position + yaw, as in the
paper's Sec. VI-B) with OMPL's RRT*, whose state validity checker accepts a state only when it is
clear of the boxes AND the camera there localizes well enough: the information metric (det of
the FIM) is at least the threshold ``eps`` of Sec. V-B. The same problem is solved with the field
(``fif.Field``, constant time per check) and with the exact point cloud (``fif.PointCloud``,
linear in the landmarks). A third run plans with the field the other way Sec. V-B offers: the
information potential as the optimisation objective (path length plus the potential integrated
along the path, OMPL's state-cost integral) and only the geometry as validity. Planning time,
validity checks, the time per check and the share of each path's states that reach the threshold
are printed, and the paths are drawn as an SVG top view.

    pip install ./crates/fif-py ompl
    python crates/fif-py/examples/ompl_rrtstar.py --seconds 5 --out rrt_top.svg

Landmarks are sampled on the faces of the warehouse's boxes (their view direction is the face
normal, admitted within 60 deg, as the paper's view filter), so the example needs no mapping run.
"""

import argparse
import time

import numpy as np
from ompl import base as ob
from ompl import geometric as og
from ompl import util as ou

import fif

# The camera looks along the body x axis (the paper's T_BC): camera z = body x, camera x =
# -body y, camera y = -body z.
R_BC = np.array([[0.0, 0.0, 1.0], [-1.0, 0.0, 0.0], [0.0, -1.0, 0.0]])
Z_BAND = (1.5, 3.5)
RADIUS = 0.8


def face_landmarks(scene, n, rng):
    """`n` points on the visible faces of the scene's boxes, with their outward normals."""
    boxes = scene.boxes()
    faces = []
    for lo, hi in boxes:
        for axis in range(3):
            for side, coord in ((-1.0, lo[axis]), (1.0, hi[axis])):
                other = [a for a in range(3) if a != axis]
                area = np.prod(hi[other] - lo[other])
                faces.append((lo, hi, axis, side, coord, area))
    areas = np.array([f[5] for f in faces])
    pick = rng.choice(len(faces), size=n, p=areas / areas.sum())
    points, normals = np.zeros((n, 3)), np.zeros((n, 3))
    for k, i in enumerate(pick):
        lo, hi, axis, side, coord, _ = faces[i]
        p = rng.uniform(lo, hi)
        p[axis] = coord + side * 1e-3
        points[k] = p
        normals[k, axis] = side
    # Keep points in free space (not inside another box) and inside the building.
    keep = scene.signed_distance(points) > 0
    return points[keep], normals[keep]


def _quat_mul(a, b):
    w1, x1, y1, z1 = a
    w2, x2, y2, z2 = b
    return (w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2, w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2,
            w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2, w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2)


def _quat_of(r):
    """Hamilton quaternion (w, x, y, z) of a rotation matrix with trace > -1 (e.g. R_BC)."""
    w = np.sqrt(1.0 + np.trace(r)) / 2.0
    return (w, (r[2, 1] - r[1, 2]) / (4 * w), (r[0, 2] - r[2, 0]) / (4 * w), (r[1, 0] - r[0, 1]) / (4 * w))


Q_BC = tuple(float(v) for v in _quat_of(R_BC))


def camera_pose7(x, y, z, yaw):
    """The camera pose as 7 floats ``[x, y, z, qw, qx, qy, qz]`` (for ``metric_at``): the yaw
    about z times the camera-in-body rotation, without building a matrix."""
    c, s = np.cos(yaw / 2.0), np.sin(yaw / 2.0)
    return (x, y, z) + _quat_mul((c, 0.0, 0.0, s), Q_BC)


def camera_pose(x, y, z, yaw):
    c, s = np.cos(yaw), np.sin(yaw)
    m = np.eye(4)
    m[:3, :3] = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]]) @ R_BC
    m[:3, 3] = [x, y, z]
    return m


#: Weight of the information potential against path length (m) in the objective; the potential
#: is 0 above the threshold and at most k_q eps^2 = 100 at a metric of 0 (fif-core's default k_q).
POTENTIAL_WEIGHT = 0.05


class InformationPotential(ob.StateCostIntegralObjective):
    """The information potential of Sec. V-B (eq. ``info_pot_cost``) as an OMPL state cost:
    zero where the field's metric clears ``eps``, growing quadratically below it; OMPL integrates
    it along each motion (interpolated)."""

    def __init__(self, si, info_map, eps):
        super().__init__(si, True)
        self._map, self._eps = info_map, eps
        self._worst = float(fif.potential([0.0], eps)[0])

    def stateCost(self, state):
        p = state[0]
        v = self._map.metric_at(camera_pose7(p[0], p[1], p[2], state[1].value), self._eps.metric,
                                outside="nan")
        c = float(fif.potential([v], self._eps)[0]) if np.isfinite(v) else self._worst
        return ob.Cost(c)


def admitted_share(info_map, eps, path, step=0.5):
    """The share of states along ``path`` (every ``step`` m, yaw interpolated) that reach eps."""
    ok = n = 0
    for (a, b) in zip(path[:-1], path[1:]):
        k = max(1, int(np.ceil(np.linalg.norm(np.subtract(b[:3], a[:3])) / step)))
        for t in np.arange(k) / k:
            x, y, z = (1 - t) * np.asarray(a[:3]) + t * np.asarray(b[:3])
            dyaw = (b[3] - a[3] + np.pi) % (2 * np.pi) - np.pi
            pose = camera_pose7(x, y, z, a[3] + t * dyaw)
            ok += bool(eps.admits_at(info_map, pose, outside="nan"))
            n += 1
    return ok / max(n, 1)


def plan(info_map, eps, scene, start, goal, seconds, bounds, objective="threshold"):
    """RRT* from ``start`` to ``goal``: ``objective="threshold"`` keeps only states where the
    metric reaches ``eps`` (validity) and minimises path length; ``"potential"`` keeps every
    collision-free state and minimises length plus the information potential."""
    space = ob.CompoundStateSpace()
    r3 = ob.RealVectorStateSpace(3)
    b = ob.RealVectorBounds(3)
    for i, (lo, hi) in enumerate(bounds):
        b.setLow(i, lo)
        b.setHigh(i, hi)
    r3.setBounds(b)
    space.addSubspace(r3, 1.0)
    space.addSubspace(ob.SO2StateSpace(), 0.5)
    checks = [0, 0.0]

    def valid(state):
        t0 = time.perf_counter()
        p = state[0]
        x, y, z, yaw = p[0], p[1], p[2], state[1].value
        ok = scene.signed_distance(np.array([[x, y, z]]))[0] >= RADIUS
        if ok and objective == "threshold":
            ok = eps.admits_at(info_map, camera_pose7(x, y, z, yaw))
        checks[0] += 1
        checks[1] += time.perf_counter() - t0
        return bool(ok)

    ss = og.SimpleSetup(space)
    ss.setStateValidityChecker(valid)
    s, g = space.allocState(), space.allocState()
    for st, v in ((s, start), (g, goal)):
        st[0][0], st[0][1], st[0][2] = v[:3]
        st[1].value = v[3]
    ss.setStartAndGoalStates(s, g)
    si = ss.getSpaceInformation()
    if objective == "potential":
        obj = ob.MultiOptimizationObjective(si)
        length = ob.PathLengthOptimizationObjective(si)
        potential = InformationPotential(si, info_map, eps)
        obj.addObjective(length, 1.0)
        obj.addObjective(potential, POTENTIAL_WEIGHT)
        ss.setOptimizationObjective(obj)
    planner = og.RRTstar(si)
    planner.setRange(4.0)
    ss.setPlanner(planner)
    t0 = time.perf_counter()
    status = ss.solve(seconds)
    wall = time.perf_counter() - t0
    exact = bool(ss.haveExactSolutionPath())
    path = ss.getSolutionPath()
    states = [path.getState(i) for i in range(path.getStateCount())]
    full = [(s_[0][0], s_[0][1], s_[0][2], s_[1].value) for s_ in states]
    return dict(status=str(status), exact=exact, wall=wall, checks=checks[0],
                check_us=1e6 * checks[1] / max(checks[0], 1), length=path.length(),
                path=[(x, y) for x, y, _, _ in full], states=full)


def localizable(info_map, eps, scene, x, y, z):
    """The first yaw (10 deg steps) at which (x, y, z) is a valid state, or None."""
    if scene.signed_distance(np.array([[x, y, z]]))[0] < RADIUS:
        return None
    for yaw in np.deg2rad(np.arange(-180, 180, 10)):
        if eps.admits_on(info_map, camera_pose(x, y, z, yaw)):
            return float(yaw)
    return None


def svg(scene, results, path):
    boxes = scene.boxes()
    lo, hi = boxes[:, 0, :2].min(axis=0), boxes[:, 1, :2].max(axis=0)
    w, h, k = hi[0] - lo[0], hi[1] - lo[1], 16.0
    out = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{w * k + 180:.0f}" height="{h * k:.0f}">']
    for b0, b1 in boxes:
        if b1[2] - b0[2] < 0.5 or (b1[0] - b0[0]) * (b1[1] - b0[1]) > 0.5 * w * h:
            continue  # floor, ceiling
        out.append(f'<rect x="{(b0[0] - lo[0]) * k:.1f}" y="{(hi[1] - b1[1]) * k:.1f}" width="{(b1[0] - b0[0]) * k:.1f}" '
                   f'height="{(b1[1] - b0[1]) * k:.1f}" fill="#bbb"/>')
    colors = (("field", "#1a9850"), ("point cloud", "#d73027"), ("field (potential)", "#4575b4"))
    for j, (name, color) in enumerate(colors):
        pts = " ".join(f"{(x - lo[0]) * k:.1f},{(hi[1] - y) * k:.1f}" for x, y in results[name]["path"])
        out.append(f'<polyline points="{pts}" fill="none" stroke="{color}" stroke-width="2"/>')
        out.append(f'<text x="{w * k + 10:.0f}" y="{20 + 18 * j}" fill="{color}" font-size="14">{name}</text>')
    out.append("</svg>")
    with open(path, "w") as f:
        f.write("\n".join(out))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--seconds", type=float, default=5.0, help="RRT* budget per map")
    ap.add_argument("--landmarks", type=int, default=4000)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--out", default="ompl_rrtstar_top.svg")
    a = ap.parse_args()
    ou.setLogLevel(ou.LOG_WARN)
    rng = np.random.default_rng(a.seed)
    scene = fif.Scene.warehouse(a.seed)
    lm, normals = face_landmarks(scene, a.landmarks, rng)
    box = ((1.0, 1.0, Z_BAND[0] - 0.5), (49.0, 29.0, Z_BAND[1] + 0.5))
    t0 = time.perf_counter()
    field = fif.Field.build(lm, "gp:70", box[0], box[1], 1.0, view_dirs=normals, range=(0.1, 30.0))
    build_s = time.perf_counter() - t0
    cloud = fif.PointCloud(lm, range=(0.1, 30.0))
    eps = fif.threshold("gp:70", "det", m=10, d_min=1.0, d_max=3.0)
    print(f"{len(lm)} landmarks; field {field.model} over {field.lattice[3]} points built in {build_s:.1f} s "
          f"({field.nbytes / 1e6:.0f} MB); eps({eps.metric}) = {eps.value:.3g}")
    start, goal = None, None
    for x, y in ((3.0, 3.0), (3.0, 15.0), (6.0, 27.0)):
        yaw = localizable(field, eps, scene, x, y, 2.5)
        if yaw is not None:
            start = (x, y, 2.5, yaw)
            break
    for x, y in ((47.0, 27.0), (47.0, 15.0), (44.0, 3.0)):
        yaw = localizable(field, eps, scene, x, y, 2.5)
        if yaw is not None:
            goal = (x, y, 2.5, yaw)
            break
    if start is None or goal is None:
        raise SystemExit("no localizable start or goal: try another --seed or more --landmarks")
    bounds = [(box[0][0], box[1][0]), (box[0][1], box[1][1]), Z_BAND]
    results = {}
    runs = (("field", field, "threshold"), ("point cloud", cloud, "threshold"),
            ("field (potential)", field, "potential"))
    for name, m, objective in runs:
        r = plan(m, eps, scene, start, goal, a.seconds, bounds, objective)
        results[name] = r
        share = admitted_share(field, eps, r["states"])
        print(f"{name:>17}: {r['status']:<16} exact={r['exact']!s:<5} {r['checks']:>7} validity checks in "
              f"{r['wall']:.1f} s, {r['check_us']:.1f} us per check, path {r['length']:.1f} m, "
              f"{100 * share:.0f} % of its states reach eps")
    ratio = results["point cloud"]["check_us"] / results["field"]["check_us"]
    print(f"per validity check the point cloud costs {ratio:.1f}x the field")
    svg(scene, results, a.out)
    print(f"top view -> {a.out}")


if __name__ == "__main__":
    main()
