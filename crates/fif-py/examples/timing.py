"""Per-pose cost of the Python binding against the Rust side, in one run on this machine.

Queries the paper's G-I-70 field (1000 landmarks, 19 x 19 x 9 lattice) for `det` (trilinear) and
the FIM (nearest) in batches of 1, 100 and 100,000 poses, and compares with the per-pose cost that
`fif demo` measures in Rust (one thread, no binding). Batches run in parallel, so their per-pose
cost can fall below the single-threaded Rust cost; a single-pose call shows the binding's
overhead.

    python crates/fif-py/examples/timing.py [--cli target/release/fif]
"""

import argparse
import re
import subprocess
import tempfile
import time

import numpy as np

import fif


def per_pose_us(fn, poses, repeats):
    best = float("inf")
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn(poses)
        best = min(best, (time.perf_counter() - t0) / len(poses))
    return best * 1e6


def single_us(fn, poses):
    t0 = time.perf_counter()
    for p in poses:
        fn(p)
    return (time.perf_counter() - t0) / len(poses) * 1e6


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--cli", default="target/release/fif", help="the fif binary (for the Rust-side numbers)")
    a = ap.parse_args()
    rng = np.random.default_rng(0)
    lm = rng.uniform([-5, -5, -2.5], [5, 5, 2.5], size=(1000, 3))
    field = fif.Field.build(lm, "gp:70", (-4.5, -4.5, -2), (4.5, 4.5, 2), 0.5)
    q = rng.normal(size=(100_000, 4))
    q /= np.linalg.norm(q, axis=1, keepdims=True)
    poses = np.hstack([rng.uniform([-3.6, -3.6, -1.6], [3.6, 3.6, 1.6], (100_000, 3)), q])
    det = lambda p: field.metric(p, "det", at="trilinear")  # noqa: E731
    fim = lambda p: field.fim(p, at="nearest")  # noqa: E731
    rows = []
    for name, fn in (("det (trilinear)", det), ("FIM (nearest)", fim)):
        rows.append((name, single_us(fn, poses[:2000]), per_pose_us(fn, poses[:100], 50),
                     per_pose_us(fn, poses, 3)))
    rust = {}
    with tempfile.TemporaryDirectory() as d:
        out = subprocess.run([a.cli, "demo", "--out", d], capture_output=True, text=True).stdout
        m = re.search(r"field FIM \(nearest\) ([0-9.]+) us.*det \(trilinear\) ([0-9.]+) us", out)
        if m:
            rust = {"FIM (nearest)": float(m.group(1)), "det (trilinear)": float(m.group(2))}
    print("| query (G-I-70) | 1 pose per call | batch of 100 | batch of 100,000 | Rust, one thread (fif demo) |")
    print("|---|---:|---:|---:|---:|")
    for name, one, hundred, big in rows:
        r = rust.get(name)
        rs = f"{r:.2f} us" if r else "n/a"
        print(f"| {name} | {one:.2f} us | {hundred:.2f} us | {big:.2f} us | {rs} |")


if __name__ == "__main__":
    main()
