"""No silent wrong answers (issue 26, items 1, 2 and 4): a GP field refuses a camera it was not
fitted for, a batch answers every pose even where the log det is undefined, and a threshold
knows its metric."""

import numpy as np
import pytest

import fif

BOX = dict(box_min=(-2, -2, -2), box_max=(2, 2, 2), res=1.0)
# A 900 px wide camera with fx 320: half FoV atan(450 / 320) = 54.58 deg, not the paper's 45.
WIDE = fif.Camera(cx=450.0, width=900.0)


def test_a_gp_field_refuses_a_camera_of_another_fov_and_builds_with_parameters_fitted_for_it(landmarks):
    with pytest.raises(ValueError, match=r"54\.58.*hfov_deg 45.*fit_gp"):
        fif.Field.build(landmarks, "gp:30", camera=WIDE, **BOX)
    # The paper's camera, given or not, is the one the shipped parameters are fitted for.
    fif.Field.build(landmarks, "gp:30", camera=fif.Camera(), **BOX)
    # fif.fit_gp is the `fif fit-gp` twin: parameters for the wide camera are accepted.
    text = fif.fit_gp(10, hfov_deg=np.degrees(WIDE.half_hfov), landmarks=40, seed=1)
    field = fif.Field.build(landmarks, "gp:10", camera=WIDE, gp_params=text, **BOX)
    assert field.model == "gp:10"
    # ... and refused for another N_s, and outside the fitter's limits (the CLI's limits).
    with pytest.raises(ValueError, match="n_samples"):
        fif.Field.build(landmarks, "gp:30", camera=WIDE, gp_params=text, **BOX)
    with pytest.raises(ValueError, match="n_samples"):
        fif.fit_gp(501)
    # The quadratic follows the camera: no refusal.
    fif.Field.build(landmarks, "quad:0.5", camera=WIDE, **BOX)


def test_the_threshold_refuses_a_camera_of_another_fov_for_a_gp_model():
    with pytest.raises(ValueError, match="hfov_deg 45"):
        fif.threshold("gp:30", camera=WIDE)


@pytest.mark.parametrize("grad", [False, True])
def test_a_degenerate_pose_gets_minus_infinity_and_the_rest_of_the_batch_its_values(landmarks, poses, grad):
    cloud = fif.PointCloud(landmarks)
    # Looking away from every landmark: no landmark in view, det = 0.
    blind = np.array([[0.0, 0.0, 100.0, 1.0, 0.0, 0.0, 0.0]])
    batch = np.vstack([poses[:5], blind, poses[5:10]])
    out = cloud.metric(batch, "logdet", grad=grad)
    value = out[0] if grad else out
    assert value[5] == -np.inf
    alone = cloud.metric(np.delete(batch, 5, axis=0), "logdet", grad=grad)
    alone = alone[0] if grad else alone
    np.testing.assert_array_equal(np.delete(value, 5), alone)
    if grad:
        assert np.isnan(out[1][5]).all() and np.isnan(out[2][5]).all()
        assert np.isfinite(out[1][np.isfinite(value)]).all()
    # Raised only where asked, naming the pose.
    with pytest.raises(ValueError, match="row 5.*det"):
        cloud.metric(batch, "logdet", grad=grad, degenerate="raise")
    with pytest.raises(ValueError, match="degenerate"):
        cloud.metric(batch, "logdet", degenerate="nan")
    # det itself is defined everywhere: 0 there.
    assert cloud.metric(batch, "det")[5] == 0.0


def test_the_threshold_defaults_to_the_metric_default_and_cannot_be_compared_bare(landmarks, poses):
    thr = fif.threshold("gp:30", seed=2)
    assert thr.metric == "logdet"
    assert float(thr) == float(fif.threshold("gp:30", "logdet", seed=2))
    det = fif.threshold("gp:30", "det", seed=2)
    assert det.metric == "det" and float(det) != float(thr)
    field = fif.Field.build(landmarks, "gp:30", box_min=(-2, -2, -2), box_max=(2, 2, 2), res=0.5)
    values = field.metric(poses, thr.metric)
    np.testing.assert_array_equal(thr.admits(values), values >= float(thr))
    np.testing.assert_array_equal(thr.admits_on(field, poses), values >= float(thr))
    for bare in (lambda: values >= thr, lambda: thr <= values, lambda: 1.0 < thr):
        with pytest.raises(TypeError, match="admits"):
            bare()
    # The potential (Sec. V-B, for a positive threshold: det, trace) takes the threshold as its
    # epsilon; a log det threshold below 0 is refused, not used.
    dets = field.metric(poses, det.metric)
    np.testing.assert_array_equal(fif.potential(dets, det), fif.potential(dets, float(det)))
    assert float(thr) < 0
    with pytest.raises(ValueError, match="epsilon"):
        fif.potential(values, thr)
