"""The Python half of the fif-colmap bridge: thin calls into pycolmap 4.x.

Rust (crates/fif-colmap) loads this module into an embedded interpreter and passes plain
lists, strings and numbers; every function returns a JSON string. Poses cross the boundary as
row-major 3x4 ``cam_from_world`` matrices (x_cam = R x_world + t), COLMAP's convention.

Registration (``register_views``) has three matchers: ``tracks`` (every observation's
descriptor of every point, ratio test against the nearest descriptor of a different point),
``colmap`` (COLMAP's matching and two-view verification against the mapping images, then the
2D-3D correspondences of their triangulated keypoints) and ``medoid`` (one descriptor per
point, the former bank). The pose is COLMAP's LO-RANSAC absolute pose with refinement and fixed
intrinsics; the acceptance rule is applied by the Rust caller.

The acceptance floor 30 inliers / inlier ratio 0.25 is COLMAP's incremental mapper's
(``IncrementalMapper::Options`` in colmap's ``src/colmap/sfm/incremental_mapper.h``:
``abs_pose_min_num_inliers = 30``, ``abs_pose_min_inlier_ratio = 0.25``), and there it comes
with ``abs_pose_max_error = 12.0`` px; ``RegisterNextImage`` passes that 12 px to RANSAC as
``max_error`` and the 0.25 as RANSAC's ``min_inlier_ratio``. In pycolmap 4.2.1
``IncrementalPipelineOptions().mapper.abs_pose_max_error`` is 12.0 and
``AbsolutePoseEstimationOptions().ransac.max_error`` is 12.0. The authors' evaluation (and ours)
runs RANSAC at 4 px with the mapper's 30 / 0.25: a stricter combination than COLMAP's own,
since fewer correspondences are inliers at 4 px.
"""

import json
import os

import numpy as np
import pycolmap


def version():
    return pycolmap.__version__


# The seed given to `configure`; every mapping and every registered view reseeds with it (COLMAP's
# PRNG is thread-local and its state would otherwise carry from call to call and from thread to
# thread, so a result would depend on what ran before it).
_SEED = 0


def _reseed():
    pycolmap.set_random_seed(int(_SEED))


def configure(seed, quiet):
    """Seeds COLMAP's PRNG and silences its log below warnings."""
    global _SEED
    _SEED = int(seed)
    _reseed()
    if quiet:
        try:
            pycolmap.logging.minloglevel = 2
        except AttributeError:
            pass


def _camera_params(cam):
    fx, fy, cx, cy, w, h = cam
    return "%r,%r,%r,%r" % (fx, fy, cx, cy), int(w), int(h)


def _pycolmap_camera(cam, camera_id=1):
    fx, fy, cx, cy, w, h = cam
    return pycolmap.Camera(
        model="PINHOLE",
        width=int(w),
        height=int(h),
        params=[fx, fy, cx, cy],
        camera_id=camera_id,
    )


def _extraction_options(threads, max_features):
    opts = pycolmap.FeatureExtractionOptions()
    opts.use_gpu = False
    opts.num_threads = int(threads)
    opts.sift.max_num_features = int(max_features)
    return opts


def map_known_poses(work_dir, image_dir, names, cams_from_world, cam, pairs, threads, max_features):
    """Extracts SIFT, matches the given image pairs, and triangulates with the KNOWN poses.

    Returns the landmarks: position, reprojection error, track (image indices), triangulation
    angle, average view direction. Saves ``work_dir/model.npz`` (positions and one medoid
    descriptor per point, for the `medoid` matcher) and ``work_dir/tracks.npz`` (every
    observation of every point with its descriptor, and the mapping images' poses, for the
    `tracks` and `colmap` matchers).

    Deterministic: COLMAP is reseeded first, and every stage (extraction, matching with its
    geometric verification, triangulation and its bundle adjustment) runs with ``threads``
    threads; with one thread a rerun gives the same model bit for bit.
    """
    _reseed()
    os.makedirs(work_dir, exist_ok=True)
    db_path = os.path.join(work_dir, "database.db")
    if os.path.exists(db_path):
        os.remove(db_path)
    params, w, h = _camera_params(cam)
    reader = pycolmap.ImageReaderOptions()
    reader.camera_model = "PINHOLE"
    reader.camera_params = params
    pycolmap.extract_features(
        db_path,
        image_dir,
        image_names=list(names),
        camera_mode=pycolmap.CameraMode.SINGLE,
        reader_options=reader,
        extraction_options=_extraction_options(threads, max_features),
        device=pycolmap.Device.cpu,
    )
    pairs_path = os.path.join(work_dir, "pairs.txt")
    with open(pairs_path, "w") as f:
        for i, j in pairs:
            f.write("%s %s\n" % (names[i], names[j]))
    pairing = pycolmap.ImportedPairingOptions()
    pairing.match_list_path = pairs_path
    pycolmap.match_image_pairs(
        db_path,
        matching_options=_matching_options(threads),
        pairing_options=pairing,
        verification_options=_verification_options(),
        device=pycolmap.Device.cpu,
    )

    db = pycolmap.Database.open(db_path)
    cameras = db.read_all_cameras()
    images = db.read_all_images()
    by_name = {im.name: im for im in images}
    rec = pycolmap.Reconstruction()
    cam_ids = sorted({im.camera_id for im in images})
    for c in cameras:
        if c.camera_id in cam_ids:
            rec.add_camera_with_trivial_rig(c)
    for k, name in enumerate(names):
        im = by_name.get(name)
        if im is None:
            raise RuntimeError("image %s is not in the database" % name)
        m = np.asarray(cams_from_world[k], dtype=np.float64).reshape(3, 4)
        img = pycolmap.Image(name=name, camera_id=im.camera_id, image_id=im.image_id)
        rec.add_image_with_trivial_frame(img, pycolmap.Rigid3d(m))
    num_verified = db.num_verified_image_pairs()
    db.close()

    out_dir = os.path.join(work_dir, "sparse")
    os.makedirs(out_dir, exist_ok=True)
    tri = pycolmap.IncrementalPipelineOptions()
    tri.num_threads = int(threads)
    tri.random_seed = int(_SEED)
    rec = pycolmap.triangulate_points(rec, db_path, image_dir, out_dir, options=tri)
    points = _export_points(rec, db_path, list(names))
    n = len(points["xyz"])
    np.savez(
        os.path.join(work_dir, "model.npz"),
        xyz=points["xyz"],
        descriptors=points["medoid"],
        error=np.asarray(points["error"], dtype=np.float64),
        max_angle=np.asarray(points["max_angle"], dtype=np.float64),
    )
    _save_tracks(work_dir, points)
    return json.dumps(
        {
            "num_images": len(names),
            "num_pairs": len(pairs),
            "num_verified_pairs": int(num_verified),
            "landmarks": [
                {
                    "xyz": [float(v) for v in points["xyz"][i]],
                    "reprojection_error_px": float(points["error"][i]),
                    "track_length": int(points["track_length"][i]),
                    "max_angle_deg": float(points["max_angle"][i]),
                    "view_dir": [float(v) for v in points["view_dir"][i]],
                    "images": points["images"][i],
                }
                for i in range(n)
            ],
        }
    )


def _matching_options(threads):
    """COLMAP's SIFT matching as the authors used it (its defaults: ratio 0.8, max distance
    0.7, cross check)."""
    matching = pycolmap.FeatureMatchingOptions()
    matching.use_gpu = False
    matching.num_threads = int(threads)
    matching.sift.max_ratio = 0.8
    matching.sift.max_distance = 0.7
    matching.sift.cross_check = True
    return matching


def _verification_options():
    """COLMAP's two-view geometric verification (its defaults: 4 px, 15 inliers), seeded."""
    opts = pycolmap.TwoViewGeometryOptions()
    opts.ransac.random_seed = int(_SEED)
    return opts


def _export_points(rec, db_path, names):
    """Every point with a track of at least 2 views, in the reconstruction's order: position,
    error, track, angle, view direction, the medoid descriptor, and every observation (image
    index into ``names``, keypoint index, descriptor)."""
    db = pycolmap.Database.open(db_path)
    name_index = {name: k for k, name in enumerate(names)}
    index_of = {}
    descriptors = {}
    for im in db.read_all_images():
        if im.name in name_index:
            index_of[im.image_id] = name_index[im.name]
            descriptors[im.image_id] = np.asarray(db.read_descriptors(im.image_id).data)
    db.close()
    centres = {}
    for image_id, im in rec.images.items():
        centres[image_id] = np.asarray(im.projection_center())
    xyz, err, track_len, angle, view, medoid, tracks = [], [], [], [], [], [], []
    obs_point, obs_image, obs_kp, obs_desc = [], [], [], []
    for _pid, pt in rec.points3D.items():
        elems = pt.track.elements
        if len(elems) < 2:
            continue
        p = np.asarray(pt.xyz)
        rays = np.array([centres[e.image_id] - p for e in elems])
        norms = np.linalg.norm(rays, axis=1, keepdims=True)
        rays = rays / np.maximum(norms, 1e-12)
        cosines = np.clip(rays @ rays.T, -1.0, 1.0)
        max_angle = float(np.degrees(np.arccos(cosines.min())))
        mean_dir = rays.mean(axis=0)
        mean_dir /= max(np.linalg.norm(mean_dir), 1e-12)
        ds = np.array([descriptors[e.image_id][e.point2D_idx] for e in elems], dtype=np.float32)
        if len(ds) > 2:
            d2 = ((ds[:, None, :] - ds[None, :, :]) ** 2).sum(-1)
            rep = ds[int(d2.sum(1).argmin())]
        else:
            rep = ds[0]
        k = len(xyz)
        xyz.append(p)
        err.append(float(pt.error))
        track_len.append(len(elems))
        angle.append(max_angle)
        view.append(mean_dir)
        medoid.append(rep)
        tracks.append(sorted({index_of[e.image_id] for e in elems}))
        for e, d in zip(elems, ds):
            obs_point.append(k)
            obs_image.append(index_of[e.image_id])
            obs_kp.append(int(e.point2D_idx))
            obs_desc.append(d)
    n = len(xyz)
    poses = np.zeros((len(names), 12))
    for image_id, im in rec.images.items():
        if image_id in index_of:
            poses[index_of[image_id]] = np.asarray(im.cam_from_world().matrix()).reshape(-1)
    return {
        "xyz": np.array(xyz, dtype=np.float64).reshape(n, 3),
        "error": err,
        "track_length": track_len,
        "max_angle": angle,
        "view_dir": np.array(view, dtype=np.float64).reshape(n, 3),
        "medoid": np.array(medoid, dtype=np.uint8).reshape(n, 128),
        "images": tracks,
        "obs_point": np.array(obs_point, dtype=np.int64),
        "obs_image": np.array(obs_image, dtype=np.int64),
        "obs_kp": np.array(obs_kp, dtype=np.int64),
        "obs_desc": np.array(obs_desc, dtype=np.uint8).reshape(len(obs_point), 128),
        "image_names": np.array(names),
        "image_cam_from_world": poses,
    }


_TRACK_KEYS = ("xyz", "error", "max_angle", "obs_point", "obs_image", "obs_kp", "obs_desc",
               "image_names", "image_cam_from_world")


def _save_tracks(work_dir, points):
    path = os.path.join(work_dir, "tracks.npz")
    tmp = path + ".tmp.npz"
    np.savez(tmp, **{k: np.asarray(points[k]) for k in _TRACK_KEYS})
    os.replace(tmp, path)


_BANKS = {}


def _load_tracks(model_dir):
    """The model's observation bank (``tracks.npz``); a model mapped before it existed gets it
    derived once from its ``sparse/`` model and ``database.db``. Cached per folder."""
    path = os.path.join(model_dir, "tracks.npz")
    key = (os.path.abspath(model_dir), os.path.getmtime(path) if os.path.exists(path) else 0)
    if key in _BANKS:
        return _BANKS[key]
    if not os.path.exists(path):
        rec = pycolmap.Reconstruction(os.path.join(model_dir, "sparse"))
        names = sorted(im.name for im in rec.images.values())
        points = _export_points(rec, os.path.join(model_dir, "database.db"), names)
        _save_tracks(model_dir, points)
        key = (os.path.abspath(model_dir), os.path.getmtime(path))
    t = np.load(path)
    missing = [k for k in _TRACK_KEYS if k not in t.files]
    if missing:
        raise RuntimeError("%s lacks %s: the model was mapped by an older bridge; map it again"
                           % (path, ", ".join(missing)))
    bank = {k: t[k] for k in _TRACK_KEYS}
    obs_point = bank["obs_point"]
    if len(obs_point) and np.any(np.diff(obs_point) < 0):
        raise RuntimeError("%s: observations are not grouped by point" % path)
    n = len(bank["xyz"])
    counts = np.bincount(obs_point, minlength=n)
    bank["starts"] = np.concatenate([[0], np.cumsum(counts)[:-1]]).astype(np.int64)
    bank["counts"] = counts.astype(np.int64)
    d = bank["obs_desc"].astype(np.float32)
    bank["obs_unit"] = d / np.maximum(np.linalg.norm(d, axis=1, keepdims=True), 1e-12)
    # Per mapping image: keypoint index -> point index (-1: not triangulated).
    lookup = []
    for i in range(len(bank["image_names"])):
        sel = bank["obs_image"] == i
        table = np.full(int(bank["obs_kp"][sel].max()) + 1 if sel.any() else 0, -1, np.int64)
        table[bank["obs_kp"][sel]] = bank["obs_point"][sel]
        lookup.append(table)
    bank["kp_to_point"] = lookup
    _BANKS.clear()
    _BANKS[key] = bank
    return bank


def _match_to_model(q, model_unit, ratio, max_distance):
    """One-to-one matches from query descriptors to model descriptors: nearest neighbour by
    angle between L2-normalised descriptors, ratio test on the angles, maximum angle, and a
    mutual check (the query is also the model point's nearest)."""
    if len(q) == 0 or len(model_unit) < 2:
        return np.zeros(0, dtype=np.int64), np.zeros(0, dtype=np.int64)
    qn = q / np.maximum(np.linalg.norm(q, axis=1, keepdims=True), 1e-12)
    sim = qn @ model_unit.T
    qi = np.arange(len(q))
    nn = sim.argmax(axis=1)
    s1 = sim[qi, nn]
    # The mutual check needs only the columns that are some query's nearest; it is taken
    # before those best entries are masked out for the second-nearest search. (Row-wise
    # argmax/max instead of argpartition and a full column argmax: 3x faster, same matches.)
    cols, inv = np.unique(nn, return_inverse=True)
    back = sim[:, cols].argmax(axis=0)[inv]
    sim[qi, nn] = -np.inf
    s2 = sim.max(axis=1)
    a1 = np.arccos(np.clip(s1, -1.0, 1.0))
    a2 = np.arccos(np.clip(s2, -1.0, 1.0))
    ok = (a1 <= max_distance) & (a1 < ratio * np.maximum(a2, 1e-12)) & (back == qi)
    return qi[ok], nn[ok]


def _match_to_tracks(q, obs_unit, obs_point, num_points, ratio, max_distance):
    """Matches query descriptors to 3D points through EVERY observation's descriptor.

    For each query descriptor: the nearest observation (by angle) names the point; the ratio
    test compares it with the nearest observation of a DIFFERENT point (two views of the same
    point are not a confuser); maximum angle; and a mutual check at the point level (the query
    is the nearest query to some observation of that point, over all of the point's
    observations), so that every point gets at most one query keypoint. ``obs_point`` must be
    grouped by point (contiguous runs). Returns (query indices, point indices)."""
    empty = (np.zeros(0, dtype=np.int64), np.zeros(0, dtype=np.int64))
    if len(q) == 0 or len(obs_unit) == 0 or num_points < 2:
        return empty
    qn = q / np.maximum(np.linalg.norm(q, axis=1, keepdims=True), 1e-12)
    nq, m = len(qn), len(obs_unit)
    counts = np.bincount(obs_point, minlength=num_points)
    starts = np.concatenate([[0], np.cumsum(counts)[:-1]])

    def runs(points):
        """The observation indices of ``points`` (concatenated runs) and their owners."""
        lens = counts[points]
        owner = np.repeat(np.arange(len(points)), lens)
        offs = np.arange(lens.sum()) - np.repeat(np.cumsum(lens) - lens, lens)
        return np.repeat(starts[points], lens) + offs, owner

    s1 = np.empty(nq, dtype=np.float32)
    s2 = np.empty(nq, dtype=np.float32)
    p1 = np.empty(nq, dtype=np.int64)
    chunk = max(1, (1 << 24) // max(m, 1))  # ~64 MB of similarities at a time
    for a in range(0, nq, chunk):
        b = min(nq, a + chunk)
        sim = qn[a:b] @ obs_unit.T
        rows = np.arange(b - a)
        j = sim.argmax(axis=1)
        s1[a:b] = sim[rows, j]
        p1[a:b] = obs_point[j]
        # Mask every observation of each row's nearest point; the row maximum is then the
        # nearest observation of another point.
        cc, owner = runs(p1[a:b])
        sim[rows[owner], cc] = -np.inf
        s2[a:b] = sim.max(axis=1)
    a1 = np.arccos(np.clip(s1, -1.0, 1.0))
    a2 = np.arccos(np.clip(s2, -1.0, 1.0))
    passing = (a1 <= max_distance) & (a1 < ratio * np.maximum(a2, 1e-12))
    if not passing.any():
        return empty
    # Mutual check, needed only for the points that some passing query names: each point's
    # best query is the query nearest to any of its observations (rows of obs x queries, so
    # that the arg-max runs along contiguous memory).
    points = np.unique(p1[passing])
    cc, owner = runs(points)
    sub = obs_unit[cc] @ qn.T
    best_q = sub.argmax(axis=1)
    best_v = sub[np.arange(len(cc)), best_q]
    top = np.full(len(points), -np.inf, dtype=np.float32)
    np.maximum.at(top, owner, best_v)
    # The first observation of each point that attains its maximum decides.
    first = np.full(len(points), len(cc), dtype=np.int64)
    hit = np.where(best_v == top[owner])[0]
    np.minimum.at(first, owner[hit], hit)
    point_query = np.full(num_points, -1, dtype=np.int64)
    point_query[points] = best_q[first]
    qi = np.arange(nq)
    ok = passing & (point_query[p1] == qi)
    return qi[ok], p1[ok]


def _admitted(error, max_angle, o):
    """Which points the options' landmark filter admits (all without one): reprojection error
    below ``max_reprojection_px`` and triangulation angle at least ``min_angle_deg``, the
    paper's r2-a20 / r1-a30 SfM models (``fif_colmap::LandmarkFilter``)."""
    f = o.get("landmark_filter")
    if f is None:
        return np.ones(len(error), dtype=bool)
    return (np.asarray(error) < float(f["max_reprojection_px"])) & (
        np.asarray(max_angle) >= float(f["min_angle_deg"]))


def _in_frustum(xyz, cam_from_world, cam, margin):
    """Which points project into the view ``cam_from_world`` (row-major 3x4) in front of it,
    with ``margin`` (a fraction of the image size) around the image."""
    fx, fy, cx, cy, w, h = cam
    m = np.asarray(cam_from_world, dtype=np.float64).reshape(3, 4)
    pc = xyz @ m[:, :3].T + m[:, 3]
    z = pc[:, 2]
    with np.errstate(divide="ignore", invalid="ignore"):
        u = fx * pc[:, 0] / z + cx
        v = fy * pc[:, 1] / z + cy
    mu, mv = margin * w, margin * h
    return (z > 0.05) & (u >= -mu) & (u <= w + mu) & (v >= -mv) & (v <= h + mv)


def _estimate(pts2, pts3, camera, max_error_px):
    """COLMAP's LO-RANSAC absolute pose with refinement, fixed intrinsics; None or
    (cam_from_world rows, inliers)."""
    if len(pts2) < 4:
        return None
    est = pycolmap.AbsolutePoseEstimationOptions()
    est.estimate_focal_length = False
    est.ransac.max_error = float(max_error_px)
    est.ransac.random_seed = int(_SEED)
    ref = pycolmap.AbsolutePoseRefinementOptions()
    ref.refine_focal_length = False
    ref.refine_extra_params = False
    res = pycolmap.estimate_and_refine_absolute_pose(
        np.ascontiguousarray(pts2, dtype=np.float64),
        np.ascontiguousarray(pts3, dtype=np.float64),
        camera,
        est,
        ref,
    )
    if res is None:
        return None
    m = np.asarray(res["cam_from_world"].matrix())
    mask = np.asarray(res["inlier_mask"], dtype=bool).reshape(-1)
    return [float(v) for v in m.reshape(-1)], int(res["num_inliers"]), mask


def _entry(num_features, num_matches, estimate, num_model_images=0, points=None):
    """One view's result. ``points``: the 3D point of each correspondence, to count the
    distinct points among the inliers (several keypoints, e.g. SIFT's second orientation at
    the same spot, can match one point in the `colmap` route)."""
    entry = {
        "num_features": int(num_features),
        "num_matches": int(num_matches),
        "num_inliers": 0,
        "inlier_ratio": 0.0,
        "cam_from_world": None,
        "num_model_images": int(num_model_images),
    }
    entry["num_inlier_points"] = 0
    if estimate is not None:
        rows, n_in, mask = estimate
        entry["num_inliers"] = n_in
        entry["inlier_ratio"] = n_in / float(max(num_matches, 1))
        entry["cam_from_world"] = rows
        if points is not None and len(mask) == len(points):
            entry["num_inlier_points"] = int(len(np.unique(np.asarray(points)[mask])))
        else:
            entry["num_inlier_points"] = n_in
    return entry


def register_views(model_dir, image_paths, cam, options_json, priors):
    """Localizes each query image against the cached model; returns per view the features,
    2D-3D matches, RANSAC inliers, inlier ratio, the estimate (or None) and, for `colmap`, the
    mapping images it was matched against. The acceptance rule is applied by the caller.

    ``options_json``: ``matcher`` (`medoid`: one medoid descriptor per point; `tracks`: every
    observation's descriptor, point-aware ratio test; `colmap`: COLMAP's matching and two-view
    verification against the mapping images, then the 2D-3D correspondences of their
    triangulated keypoints), ``ratio``, ``max_distance``, ``max_error_px``, ``threads``,
    ``max_features``, ``frustum_prior``, ``max_model_images`` and ``landmark_filter`` (None, or
    ``max_reprojection_px`` and ``min_angle_deg``: only the points it admits are matched, the
    paper's filtered SfM models). ``priors``: per image a
    ``cam_from_world`` (12 numbers) or None; with ``frustum_prior`` the candidates are the
    points (or mapping images) in that view's frustum, else all of them.
    """
    o = json.loads(options_json)
    matcher = o.get("matcher", "medoid")
    if priors is None:
        priors = [None] * len(image_paths)
    if len(priors) != len(image_paths):
        raise RuntimeError("%d priors for %d images" % (len(priors), len(image_paths)))
    if not o.get("frustum_prior", False):
        priors = [None] * len(image_paths)
    if matcher == "colmap":
        return json.dumps(_register_colmap(model_dir, image_paths, cam, o, priors))
    if matcher not in ("medoid", "tracks"):
        raise RuntimeError("unknown matcher %r (medoid, tracks, colmap)" % matcher)
    ratio, max_distance = float(o["ratio"]), float(o["max_distance"])
    if matcher == "medoid":
        model = np.load(os.path.join(model_dir, "model.npz"))
        xyz = model["xyz"]
        md = model["descriptors"].astype(np.float32)
        md /= np.maximum(np.linalg.norm(md, axis=1, keepdims=True), 1e-12)
        if o.get("landmark_filter") is not None and "error" not in model.files:
            raise RuntimeError("%s/model.npz has no per-point errors (mapped by an older "
                               "bridge): map it again to use a landmark filter" % model_dir)
        admitted = (_admitted(model["error"], model["max_angle"], o)
                    if "error" in model.files else np.ones(len(xyz), dtype=bool))
    else:
        bank = _load_tracks(model_dir)
        xyz = bank["xyz"]
        admitted = _admitted(bank["error"], bank["max_angle"], o)
    extractor = pycolmap.FeatureExtractor.create(
        _extraction_options(o["threads"], o["max_features"]), pycolmap.Device.cpu
    )
    camera = _pycolmap_camera(cam)
    out = []
    for path, prior in zip(image_paths, priors):
        _reseed()
        bitmap = pycolmap.Bitmap.read(path, False)
        if bitmap is None:
            raise RuntimeError("%s: cannot be read as an image" % path)
        kp, desc = extractor.extract(bitmap)
        kp = np.asarray(pycolmap.keypoints_to_matrix(kp), dtype=np.float64)
        desc = np.asarray(desc.data, dtype=np.float32)
        cand = np.where(admitted if prior is None else
                        admitted & _in_frustum(xyz, prior, cam, 0.1))[0]
        if matcher == "medoid":
            qi, ci = _match_to_model(desc, md[cand], ratio, max_distance)
            pi = cand[ci]
        else:
            keep = np.zeros(len(xyz), dtype=bool)
            keep[cand] = True
            obs = np.where(keep[bank["obs_point"]])[0]
            # Renumber the candidate points 0..k-1 (their observations stay grouped).
            local = np.full(len(xyz), -1, dtype=np.int64)
            local[cand] = np.arange(len(cand))
            qi, ci = _match_to_tracks(desc, bank["obs_unit"][obs], local[bank["obs_point"][obs]],
                                      len(cand), ratio, max_distance)
            pi = cand[ci]
        est = _estimate(kp[qi, :2], xyz[pi], camera, o["max_error_px"])
        out.append(_entry(len(desc), len(qi), est, 0, pi))
    return json.dumps(out)


def _overlapping_images(bank, prior, cam, max_images, max_angle_deg=60.0, max_scale=2.0):
    """Mapping images whose frustum overlaps the view ``prior``: for each, the observations of
    points inside the view's frustum that it saw in a way SIFT can match, from a similar
    direction (the rays from the point to the two camera centres at most ``max_angle_deg``
    apart, so that a point seen from the far side of a shelf does not count) and at a similar
    distance (ratio at most ``max_scale``; a richly textured image 25 m away would otherwise
    outrank the weak one next to the view); those with at least 10, at most ``max_images``,
    most first."""
    xyz = bank["xyz"]
    vis = _in_frustum(xyz, prior, cam, 0.0)
    m = np.asarray(prior, dtype=np.float64).reshape(3, 4)
    qc = -m[:, :3].T @ m[:, 3]
    if "centres" not in bank:
        ms = bank["image_cam_from_world"].reshape(-1, 3, 4)
        bank["centres"] = -np.einsum("kji,kj->ki", ms[:, :, :3], ms[:, :, 3])
    sel = np.where(vis[bank["obs_point"]])[0]
    p = xyz[bank["obs_point"][sel]]
    img = bank["obs_image"][sel]
    r1 = qc - p
    r2 = bank["centres"][img] - p
    cos = (r1 * r2).sum(1) / np.maximum(
        np.linalg.norm(r1, axis=1) * np.linalg.norm(r2, axis=1), 1e-12)
    n1, n2 = np.linalg.norm(r1, axis=1), np.linalg.norm(r2, axis=1)
    scale = np.maximum(n1, 1e-12) / np.maximum(n2, 1e-12)
    ok = ((cos >= np.cos(np.radians(max_angle_deg))) & (scale <= max_scale)
          & (scale >= 1.0 / max_scale))
    shared = np.bincount(img[ok], minlength=len(bank["image_names"]))
    order = np.argsort(-shared, kind="stable")
    order = order[shared[order] >= 10]
    return [int(i) for i in order[: int(max_images)]]


def _register_colmap(model_dir, image_paths, cam, o, priors):
    """COLMAP's own route, as in the authors' evaluation: the queries' SIFT is extracted into a
    scratch copy of the mapping database (sharing the model's fixed camera), COLMAP matches each
    query against the mapping images (those overlapping its frustum with a prior, else all) and
    verifies each pair's two-view geometry; the verified matches to triangulated keypoints give
    the 2D-3D correspondences (deduplicated per keypoint and point), and COLMAP's absolute pose
    estimates the pose with fixed intrinsics."""
    import shutil
    import tempfile

    bank = _load_tracks(model_dir)
    names = [str(n) for n in bank["image_names"]]
    xyz = bank["xyz"]
    admitted = _admitted(bank["error"], bank["max_angle"], o)
    scratch = tempfile.mkdtemp(prefix="fif-colmap-query-")
    try:
        db_path = os.path.join(scratch, "database.db")
        shutil.copyfile(os.path.join(model_dir, "database.db"), db_path)
        img_dir = os.path.join(scratch, "images")
        os.makedirs(img_dir)
        qnames = []
        for k, p in enumerate(image_paths):
            qn = "query_%05d%s" % (k, os.path.splitext(p)[1])
            os.symlink(os.path.abspath(p), os.path.join(img_dir, qn))
            qnames.append(qn)
        db = pycolmap.Database.open(db_path)
        model_ids = {}
        camera_id = None
        for im in db.read_all_images():
            model_ids[im.name] = im.image_id
            camera_id = im.camera_id
        db.close()
        params, w, h = _camera_params(cam)
        reader = pycolmap.ImageReaderOptions()
        reader.camera_model = "PINHOLE"
        reader.camera_params = params
        if camera_id is not None:
            reader.existing_camera_id = int(camera_id)
        _reseed()
        pycolmap.extract_features(
            db_path,
            img_dir,
            image_names=qnames,
            camera_mode=pycolmap.CameraMode.SINGLE,
            reader_options=reader,
            extraction_options=_extraction_options(o["threads"], o["max_features"]),
            device=pycolmap.Device.cpu,
        )
        candidates = []
        for prior in priors:
            if prior is None:
                candidates.append(list(range(len(names))))
            else:
                candidates.append(_overlapping_images(bank, prior, cam,
                                                      o.get("max_model_images", 60)))
        pairs_path = os.path.join(scratch, "pairs.txt")
        with open(pairs_path, "w") as f:
            for qn, cands in zip(qnames, candidates):
                for i in cands:
                    f.write("%s %s\n" % (qn, names[i]))
        pairing = pycolmap.ImportedPairingOptions()
        pairing.match_list_path = pairs_path
        _reseed()
        pycolmap.match_image_pairs(
            db_path,
            matching_options=_matching_options(o["threads"]),
            pairing_options=pairing,
            verification_options=_verification_options(),
            device=pycolmap.Device.cpu,
        )
        db = pycolmap.Database.open(db_path)
        camera = _pycolmap_camera(cam)
        out = []
        for qn, cands in zip(qnames, candidates):
            q = db.read_image_with_name(qn)
            kp = np.asarray(db.read_keypoints(q.image_id), dtype=np.float64)
            pairs2d3d = set()
            verified = []
            for i in cands:
                mid = model_ids.get(names[i])
                if mid is None or not db.exists_two_view_geometry(q.image_id, mid):
                    continue
                tvg = db.read_two_view_geometry(q.image_id, mid)
                m = np.asarray(tvg.inlier_matches, dtype=np.int64).reshape(-1, 2)
                if len(m) == 0:
                    continue
                verified.append((i, len(m)))
                table = bank["kp_to_point"][i]
                ok = m[:, 1] < len(table)
                m = m[ok]
                pts = table[m[:, 1]]
                use = pts >= 0
                use[use] = admitted[pts[use]]
                for a, b in zip(m[use, 0], pts[use]):
                    pairs2d3d.add((int(a), int(b)))
            corr = np.array(sorted(pairs2d3d), dtype=np.int64).reshape(-1, 2)
            _reseed()
            est = _estimate(kp[corr[:, 0], :2], xyz[corr[:, 1]], camera, o["max_error_px"])
            e = _entry(len(kp), len(corr), est, len(cands), corr[:, 1])
            e["verified_images"] = verified
            out.append(e)
        db.close()
        return out
    finally:
        shutil.rmtree(scratch, ignore_errors=True)
