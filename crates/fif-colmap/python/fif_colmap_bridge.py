"""The Python half of the fif-colmap bridge: thin calls into pycolmap 4.x.

Rust (crates/fif-colmap) loads this module into an embedded interpreter and passes plain
lists, strings and numbers; every function returns a JSON string. Poses cross the boundary as
row-major 3x4 ``cam_from_world`` matrices (x_cam = R x_world + t), COLMAP's convention.
"""

import json
import os

import numpy as np
import pycolmap


def version():
    return pycolmap.__version__


def configure(seed, quiet):
    """Seeds COLMAP's PRNG and silences its log below warnings."""
    pycolmap.set_random_seed(int(seed))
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
    angle, average view direction, and one representative descriptor per point (the medoid of
    its track's descriptors), saved to ``work_dir/model.npz``.
    """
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
    matching = pycolmap.FeatureMatchingOptions()
    matching.use_gpu = False
    matching.num_threads = int(threads)
    pairing = pycolmap.ImportedPairingOptions()
    pairing.match_list_path = pairs_path
    pycolmap.match_image_pairs(
        db_path, matching_options=matching, pairing_options=pairing, device=pycolmap.Device.cpu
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
    index_of = {}
    for k, name in enumerate(names):
        im = by_name.get(name)
        if im is None:
            raise RuntimeError("image %s is not in the database" % name)
        index_of[im.image_id] = k
        m = np.asarray(cams_from_world[k], dtype=np.float64).reshape(3, 4)
        img = pycolmap.Image(name=name, camera_id=im.camera_id, image_id=im.image_id)
        rec.add_image_with_trivial_frame(img, pycolmap.Rigid3d(m))
    num_verified = db.num_verified_image_pairs()
    descriptors = {
        im.image_id: np.asarray(db.read_descriptors(im.image_id).data) for im in images
    }
    db.close()

    out_dir = os.path.join(work_dir, "sparse")
    os.makedirs(out_dir, exist_ok=True)
    rec = pycolmap.triangulate_points(rec, db_path, image_dir, out_dir)

    centres = {}
    for image_id, im in rec.images.items():
        centres[image_id] = np.asarray(im.projection_center())
    xyz, err, track_len, angle, view, desc, tracks = [], [], [], [], [], [], []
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
        ds = np.array(
            [descriptors[e.image_id][e.point2D_idx] for e in elems], dtype=np.float32
        )
        if len(ds) > 2:
            d2 = ((ds[:, None, :] - ds[None, :, :]) ** 2).sum(-1)
            rep = ds[int(d2.sum(1).argmin())]
        else:
            rep = ds[0]
        xyz.append(p)
        err.append(float(pt.error))
        track_len.append(len(elems))
        angle.append(max_angle)
        view.append(mean_dir)
        desc.append(rep)
        tracks.append(sorted({index_of[e.image_id] for e in elems}))
    n = len(xyz)
    np.savez(
        os.path.join(work_dir, "model.npz"),
        xyz=np.array(xyz, dtype=np.float64).reshape(n, 3),
        descriptors=np.array(desc, dtype=np.uint8).reshape(n, 128),
    )
    return json.dumps(
        {
            "num_images": len(names),
            "num_pairs": len(pairs),
            "num_verified_pairs": int(num_verified),
            "landmarks": [
                {
                    "xyz": [float(v) for v in xyz[i]],
                    "reprojection_error_px": err[i],
                    "track_length": track_len[i],
                    "max_angle_deg": angle[i],
                    "view_dir": [float(v) for v in view[i]],
                    "images": tracks[i],
                }
                for i in range(n)
            ],
        }
    )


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


def register(model_dir, image_paths, cam, threads, max_features, ratio, max_distance,
             max_error_px, min_inliers, min_inlier_ratio):
    """Registers each query image against the cached model: SIFT, matching against one
    descriptor per 3D point, LO-RANSAC absolute pose with refinement. A pose counts only with
    at least ``min_inliers`` inliers and an inlier ratio of at least ``min_inlier_ratio``."""
    model = np.load(os.path.join(model_dir, "model.npz"))
    xyz = model["xyz"]
    md = model["descriptors"].astype(np.float32)
    md /= np.maximum(np.linalg.norm(md, axis=1, keepdims=True), 1e-12)
    extractor = pycolmap.FeatureExtractor.create(
        _extraction_options(threads, max_features), pycolmap.Device.cpu
    )
    camera = _pycolmap_camera(cam)
    est = pycolmap.AbsolutePoseEstimationOptions()
    est.ransac.max_error = float(max_error_px)
    out = []
    for path in image_paths:
        bitmap = pycolmap.Bitmap.read(path, False)
        if bitmap is None:
            raise RuntimeError("%s: cannot be read as an image" % path)
        kp, desc = extractor.extract(bitmap)
        kp = np.asarray(pycolmap.keypoints_to_matrix(kp), dtype=np.float64)
        desc = np.asarray(desc.data, dtype=np.float32)
        qi, mi = _match_to_model(desc, md, ratio, max_distance)
        entry = {
            "num_features": int(len(desc)),
            "num_matches": int(len(qi)),
            "num_inliers": 0,
            "inlier_ratio": 0.0,
            "registered": False,
            "cam_from_world": None,
        }
        if len(qi) >= 4:
            pts2 = kp[qi, :2].astype(np.float64)
            pts3 = xyz[mi].astype(np.float64)
            res = pycolmap.estimate_and_refine_absolute_pose(pts2, pts3, camera, est)
            if res is not None:
                n_in = int(res["num_inliers"])
                ratio_in = n_in / float(len(qi))
                entry["num_inliers"] = n_in
                entry["inlier_ratio"] = ratio_in
                entry["registered"] = n_in >= min_inliers and ratio_in >= min_inlier_ratio
                m = np.asarray(res["cam_from_world"].matrix())
                entry["cam_from_world"] = [float(v) for v in m.reshape(-1)]
        out.append(entry)
    return json.dumps(out)
