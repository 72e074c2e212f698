"""Per-pose cost of the Python binding against the Rust side, in one run on this machine.

Queries the paper's G-I-70 field (1000 landmarks, 19 x 19 x 9 lattice) for `det` (trilinear) and
the FIM (nearest): one pose per call through `metric_at` (plain floats, no arrays) and through the
batch API, and batches of 10 to 100,000 poses; compares with the per-pose cost that `fif demo`
measures in Rust (one thread, no binding). Batches run in parallel, so their per-pose cost can
fall below the single-threaded Rust cost. `metric_at`'s overhead is its cost per call over the
100 poses of the batch of 100 minus that batch's cost per pose (the same poses, both serial,
both with the field in cache).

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


def single_us(fn, poses, repeats=5):
    best = float("inf")
    for _ in range(repeats):
        t0 = time.perf_counter()
        for p in poses:
            fn(p)
        best = min(best, (time.perf_counter() - t0) / len(poses))
    return best * 1e6


SIZES = (10, 100, 1000, 10_000, 100_000)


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
    det_at = lambda p: field.metric_at(p, "det")  # noqa: E731
    as_lists = [list(map(float, p)) for p in poses[:2000]]
    rows = []
    for name, fn, at in (("det (trilinear)", det, det_at), ("FIM (nearest)", fim, None)):
        one = single_us(at, as_lists) if at else None
        sizes = [per_pose_us(fn, poses[:n], max(3, 20_000 // n)) for n in SIZES]
        over = single_us(at, as_lists[:100], 30) - per_pose_us(fn, poses[:100], 30) if at else None
        rows.append((name, one, single_us(fn, poses[:2000]), sizes, over))
    rust = {}
    with tempfile.TemporaryDirectory() as d:
        out = subprocess.run([a.cli, "demo", "--out", d], capture_output=True, text=True).stdout
        m = re.search(r"field FIM \(nearest\) ([0-9.]+) us.*det \(trilinear\) ([0-9.]+) us", out)
        if m:
            rust = {"FIM (nearest)": float(m.group(1)), "det (trilinear)": float(m.group(2))}
    batches = " | ".join(f"batch of {n:,}" for n in SIZES)
    print(f"| query (G-I-70) | metric_at (1 pose) | 1 pose, batch API | {batches} | Rust, one thread (fif demo) | metric_at overhead |")
    print("|---|" + "---:|" * (len(SIZES) + 4))
    for name, one, one_batch, sizes, over in rows:
        r = rust.get(name)
        rs = f"{r:.2f} us" if r else "n/a"
        ones = f"{one:.2f} us" if one is not None else "-"
        over = f"{over:.2f} us" if over is not None else "-"
        cells = " | ".join(f"{v:.2f} us" for v in sizes)
        print(f"| {name} | {ones} | {one_batch:.2f} us | {cells} | {rs} | {over} |")


if __name__ == "__main__":
    main()
