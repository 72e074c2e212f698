#!/usr/bin/env python3
"""The Python half of `cargo run -p fif-colmap --example registration_breakdown`: registers the
views of a manifest with the bridge's own `register_views` (the file the Rust crate embeds), in
the protocol's batches, with each step timed, and prints per view the seconds of each step and
the outcome (features, matches, inliers) as JSON.

The steps are timed by wrapping the bridge's functions and the pycolmap calls it makes (the
bridge itself is not changed): reading the PNG (`Bitmap.read`), SIFT extraction
(`FeatureExtractor.extract` and the keypoint conversion), the candidate points (`_in_frustum`),
matching (`_match_to_tracks` / `_match_to_model`), pose estimation (`_estimate`), loading the
descriptor bank and the landmark filter (`_load_tracks`, `_admitted`, once per batch); `other`
is the rest of the call. A batch's loading is shared among its views.

    python tools/registration_profile.py MANIFEST.json > profile.json
"""

import importlib.util
import json
import sys
import time
import types


def load_bridge(path):
    spec = importlib.util.spec_from_file_location("fif_colmap_bridge_profiled", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def main():
    manifest = json.load(open(sys.argv[1]))
    b = load_bridge(manifest["bridge"])
    b.configure(manifest["seed"], True)
    spent = {}

    def timed(step, f):
        def wrapper(*args, **kwargs):
            t = time.perf_counter()
            try:
                return f(*args, **kwargs)
            finally:
                spent[step] = spent.get(step, 0.0) + time.perf_counter() - t

        return wrapper

    for name, step in [
        ("_in_frustum", "candidates"),
        ("_match_to_tracks", "match"),
        ("_match_to_model", "match"),
        ("_estimate", "estimate"),
        ("_load_tracks", "load"),
        ("_admitted", "load"),
    ]:
        setattr(b, name, timed(step, getattr(b, name)))

    real = b.pycolmap

    class Extractor:
        def __init__(self, inner):
            self.inner = inner

        def extract(self, bitmap):
            return timed("extract", self.inner.extract)(bitmap)

    # The pycolmap the bridge sees: the real one, with the calls above timed.
    proxy = types.SimpleNamespace(
        **{k: getattr(real, k) for k in dir(real) if not k.startswith("__")}
    )
    proxy.FeatureExtractor = types.SimpleNamespace(
        create=lambda *a, **k: Extractor(real.FeatureExtractor.create(*a, **k))
    )
    proxy.Bitmap = types.SimpleNamespace(read=timed("read", real.Bitmap.read))
    proxy.keypoints_to_matrix = timed("extract", real.keypoints_to_matrix)
    b.pycolmap = proxy

    images, priors = manifest["images"], manifest["priors"]
    options = json.dumps(manifest["options"])
    batch = max(1, int(manifest["batch"]))
    steps = ["read", "extract", "candidates", "match", "estimate", "load"]
    out = []
    for start in range(0, len(images), batch):
        chunk = slice(start, start + batch)
        n = len(images[chunk])
        spent.clear()
        t = time.perf_counter()
        entries = json.loads(
            b.register_views(manifest["model_dir"], images[chunk], manifest["cam"], options, priors[chunk])
        )
        total = time.perf_counter() - t
        if len(entries) != n:
            raise RuntimeError("%d results for %d images" % (len(entries), n))
        per_view = {s: spent.get(s, 0.0) / n for s in steps}
        per_view["other"] = total / n - sum(per_view.values())
        per_view["total"] = total / n
        for e in entries:
            row = dict(per_view)
            row.update(num_features=e["num_features"], num_matches=e["num_matches"], num_inliers=e["num_inliers"])
            out.append(row)
    json.dump(out, sys.stdout)


if __name__ == "__main__":
    main()
