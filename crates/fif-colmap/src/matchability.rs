//! Matchability learned from the SfM tracks (beyond the paper, whose Sec. VII names the limit:
//! whether a landmark can be matched from a viewpoint depends on more than its position).
//!
//! A landmark's track names the mapping views in which it was actually matched. [`TrackCones`]
//! admits a camera position when the direction from the landmark to it lies within `width` of a
//! direction from which the landmark was matched, and its distance within a factor `scale` of the
//! range of matched distances. The selection depends on the camera position only, so a field
//! built with it keeps the separable form of eq. `fim_sep` (Sec. IV: `V_t` is chosen before the
//! rotation-dependent visibility).
//!
//! [`learn`] chooses `width` and `scale` on the mapping views themselves: every pair of a view
//! and a landmark it could see (inside its image, with line of sight) is positive when the
//! view is in the landmark's track and negative otherwise; each pair's features are computed
//! leaving its own view out of the track (so a view never predicts itself), and the grid point
//! with the largest Youden's J (true-positive rate minus false-positive rate) wins.

use fif_core::predicate::LandmarkSelector;
use fif_core::{PinholeCamera, Point3, Pose, Vector3};
use serde::{Deserialize, Serialize};

use crate::error::{ColmapError, Result};

/// One observation of a landmark's track: the mapping view, the unit direction from the
/// landmark to its camera centre, and the distance (m).
#[derive(Debug, Clone, Copy, PartialEq)]
struct Observation {
    view: u32,
    direction: Vector3,
    distance: f64,
}

/// The landmark selection of matched directions: a camera at `x` may match landmark `l` when
/// the angle between `x - l` and the nearest direction of `l`'s track is at most `width` and
/// `|x - l|` lies in `[d_min / scale, d_max * scale]` of the track's distances.
#[derive(Debug, Clone, PartialEq)]
pub struct TrackCones {
    observations: Vec<Vec<Observation>>,
    /// Cone half-angle about each matched direction (radians).
    pub width: f64,
    /// Distance factor (>= 1; infinite: no distance bound).
    pub scale: f64,
}

/// The features of one camera position for one landmark: the angle to the nearest matched
/// direction (radians; pi when the track is empty) and the distance factor outside the matched
/// range (1 inside it).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrackFeatures {
    /// Angle to the nearest matched direction (radians).
    pub angle: f64,
    /// `max(d / d_max, d_min / d, 1)`.
    pub factor: f64,
}

fn invalid(what: &str, value: impl std::fmt::Display, why: &str) -> ColmapError {
    ColmapError::InvalidParameter {
        what: what.into(),
        value: value.to_string(),
        why: why.into(),
    }
}

/// A width in (0, pi] radians and a factor of at least 1.
fn check_width_scale(width: f64, scale: f64) -> Result<()> {
    if !(width > 0.0 && width <= std::f64::consts::PI) {
        return Err(invalid("width", width, "must be in (0, pi] radians"));
    }
    if scale.is_nan() || scale < 1.0 {
        return Err(invalid("scale", scale, "must be at least 1"));
    }
    Ok(())
}

impl TrackCones {
    /// The cones of `landmarks` whose tracks are `tracks[l]` (indices into `views`, the mapping
    /// views' `T_wc` poses). Errors name the landmark or view that does not fit.
    pub fn new(
        landmarks: &[Point3],
        tracks: &[Vec<u32>],
        views: &[Pose],
        width: f64,
        scale: f64,
    ) -> Result<Self> {
        if tracks.len() != landmarks.len() {
            return Err(invalid(
                "tracks",
                tracks.len(),
                &format!("need one track per landmark ({})", landmarks.len()),
            ));
        }
        check_width_scale(width, scale)?;
        let mut observations = Vec::with_capacity(landmarks.len());
        for (l, (p, track)) in landmarks.iter().zip(tracks).enumerate() {
            let mut obs = Vec::with_capacity(track.len());
            for &v in track {
                let pose = views.get(v as usize).ok_or_else(|| {
                    invalid(
                        &format!("tracks[{l}]"),
                        v,
                        &format!("view index beyond the {} mapping views", views.len()),
                    )
                })?;
                let d = pose.translation - p.coords;
                let distance = d.norm();
                if !(distance > 0.0 && distance.is_finite()) {
                    return Err(invalid(
                        &format!("tracks[{l}]"),
                        v,
                        "the view's camera centre is at the landmark",
                    ));
                }
                obs.push(Observation {
                    view: v,
                    direction: d / distance,
                    distance,
                });
            }
            observations.push(obs);
        }
        Ok(Self {
            observations,
            width,
            scale,
        })
    }

    /// The same tracks with another width and scale.
    pub fn with(&self, width: f64, scale: f64) -> Result<Self> {
        check_width_scale(width, scale)?;
        Ok(Self {
            observations: self.observations.clone(),
            width,
            scale,
        })
    }

    /// Landmarks covered.
    pub fn len(&self) -> usize {
        self.observations.len()
    }

    /// Whether no landmark is covered.
    pub fn is_empty(&self) -> bool {
        self.observations.is_empty()
    }

    /// The features of a camera at `position` for landmark `index` (at `landmark`), leaving the
    /// observation of view `leave_out` out of the track (None: the whole track).
    pub fn features(
        &self,
        position: &Vector3,
        index: usize,
        landmark: &Point3,
        leave_out: Option<u32>,
    ) -> TrackFeatures {
        let none = TrackFeatures {
            angle: std::f64::consts::PI,
            factor: f64::INFINITY,
        };
        let Some(obs) = self.observations.get(index) else {
            return none;
        };
        let d = position - landmark.coords;
        let n = d.norm();
        if n.is_nan() || n <= 0.0 {
            return none;
        }
        let u = d / n;
        let (mut best_cos, mut lo, mut hi) = (f64::NEG_INFINITY, f64::INFINITY, 0.0f64);
        for o in obs.iter().filter(|o| Some(o.view) != leave_out) {
            best_cos = best_cos.max(u.dot(&o.direction));
            lo = lo.min(o.distance);
            hi = hi.max(o.distance);
        }
        if best_cos == f64::NEG_INFINITY {
            return none;
        }
        TrackFeatures {
            angle: best_cos.clamp(-1.0, 1.0).acos(),
            factor: (n / hi).max(lo / n).max(1.0),
        }
    }

    /// A content key of the tracks, width and scale (for caches of fields built with them).
    pub fn key(&self) -> String {
        let mut bytes = Vec::new();
        for obs in &self.observations {
            bytes.extend_from_slice(&(obs.len() as u64).to_le_bytes());
            for o in obs {
                bytes.extend_from_slice(&o.view.to_le_bytes());
                for x in [o.direction.x, o.direction.y, o.direction.z, o.distance] {
                    bytes.extend_from_slice(&x.to_le_bytes());
                }
            }
        }
        crate::content_key(&[&bytes, &self.width.to_le_bytes(), &self.scale.to_le_bytes()])
    }
}

impl LandmarkSelector for TrackCones {
    fn admits(&self, position: &Vector3, index: usize, landmark: &Point3) -> bool {
        let f = self.features(position, index, landmark, None);
        f.angle <= self.width && f.factor <= self.scale
    }
    fn describe(&self) -> String {
        format!("tracks[{} deg, x{}]", self.width.to_degrees(), self.scale)
    }
}

/// The grid [`learn`] searches: cone widths (deg, ascending) and distance factors (ascending,
/// infinity allowed).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FitGrid {
    /// Cone half-angles (deg).
    pub widths_deg: Vec<f64>,
    /// Distance factors (>= 1).
    pub scales: Vec<f64>,
}

impl Default for FitGrid {
    /// Widths 1-90 deg in 1 deg steps; factors 1, 1.25, 1.5, 2, 3 and unbounded.
    fn default() -> Self {
        Self {
            widths_deg: (1..=90).map(f64::from).collect(),
            scales: vec![1.0, 1.25, 1.5, 2.0, 3.0, f64::INFINITY],
        }
    }
}

impl FitGrid {
    fn check(&self) -> Result<()> {
        let ascending = |v: &[f64]| v.windows(2).all(|w| w[0] < w[1]);
        if self.widths_deg.is_empty()
            || !ascending(&self.widths_deg)
            || self.widths_deg.iter().any(|w| !(*w > 0.0 && *w <= 180.0))
        {
            return Err(invalid(
                "widths_deg",
                format!("{:?}", self.widths_deg),
                "must be ascending, in (0, 180]",
            ));
        }
        if self.scales.is_empty()
            || !ascending(&self.scales)
            || self.scales.iter().any(|s| s.is_nan() || *s < 1.0)
        {
            return Err(invalid(
                "scales",
                format!("{:?}", self.scales),
                "must be ascending, at least 1",
            ));
        }
        Ok(())
    }
}

/// What [`learn`] chose and how well it separates matched from unmatched mapping pairs.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct MatchabilityFit {
    /// Chosen cone half-angle (deg).
    pub width_deg: f64,
    /// Chosen distance factor.
    pub scale: f64,
    /// Youden's J at the choice (TPR - FPR).
    pub youden_j: f64,
    /// True-positive rate: matched pairs admitted.
    pub tpr: f64,
    /// False-positive rate: visible, unmatched pairs admitted.
    pub fpr: f64,
    /// Matched pairs (a view in the landmark's track that sees it).
    pub positives: u64,
    /// Visible, unmatched pairs.
    pub negatives: u64,
}

/// Track cones with the width and scale learned from the mapping views.
#[derive(Debug, Clone, PartialEq)]
pub struct Matchability {
    /// The selection.
    pub cones: TrackCones,
    /// How it was chosen.
    pub fit: MatchabilityFit,
}

impl LandmarkSelector for Matchability {
    fn admits(&self, position: &Vector3, index: usize, landmark: &Point3) -> bool {
        self.cones.admits(position, index, landmark)
    }
    fn describe(&self) -> String {
        self.cones.describe()
    }
}

/// Learns the track cones of `landmarks` from the mapping `views` (`T_wc`) seen through
/// `camera`: every pair of a view and a landmark inside its image that `sees(centre, landmark)`
/// (line of sight) is labelled matched when the view is in `tracks[l]`; the features leave the
/// pair's view out of the track; the grid point with the largest Youden's J is chosen (ties: the
/// narrower width, then the smaller factor). Errors name the input that does not fit, or say
/// that no pair of one label exists.
pub fn learn(
    landmarks: &[Point3],
    tracks: &[Vec<u32>],
    views: &[Pose],
    camera: &PinholeCamera,
    sees: impl Fn(&Vector3, &Point3) -> bool,
    grid: &FitGrid,
) -> Result<Matchability> {
    grid.check()?;
    let max_width = grid.widths_deg[grid.widths_deg.len() - 1].to_radians();
    let all = TrackCones::new(landmarks, tracks, views, max_width, f64::INFINITY)?;
    let (nw, ns) = (grid.widths_deg.len(), grid.scales.len());
    // counts[label][scale][width]: pairs first admitted at that width (cumulated below).
    let mut counts = [vec![vec![0u64; nw]; ns], vec![vec![0u64; nw]; ns]];
    let mut totals = [0u64; 2];
    let mut in_track = vec![false; landmarks.len()];
    for (k, pose) in views.iter().enumerate() {
        let k = k as u32;
        for (l, t) in tracks.iter().enumerate() {
            in_track[l] = t.contains(&k);
        }
        let r_cw = pose.rotation.inverse();
        for (l, p) in landmarks.iter().enumerate() {
            let c = r_cw * (p.coords - pose.translation);
            if !camera.sees(c.x, c.y, c.z) || !sees(&pose.translation, p) {
                continue;
            }
            let label = in_track[l] as usize;
            totals[label] += 1;
            let f = all.features(&pose.translation, l, p, Some(k));
            let deg = f.angle.to_degrees();
            let Some(w) = grid.widths_deg.iter().position(|&w| deg <= w) else {
                continue;
            };
            for (s, &scale) in grid.scales.iter().enumerate() {
                if f.factor <= scale {
                    counts[label][s][w] += 1;
                }
            }
        }
    }
    if totals[0] == 0 || totals[1] == 0 {
        return Err(invalid(
            "mapping views",
            format!("{} matched / {} unmatched pairs", totals[1], totals[0]),
            "need both matched and unmatched visible pairs to learn a width",
        ));
    }
    let mut best: Option<MatchabilityFit> = None;
    for (s, &scale) in grid.scales.iter().enumerate() {
        let (mut tp, mut fp) = (0u64, 0u64);
        for (w, &width_deg) in grid.widths_deg.iter().enumerate() {
            tp += counts[1][s][w];
            fp += counts[0][s][w];
            let tpr = tp as f64 / totals[1] as f64;
            let fpr = fp as f64 / totals[0] as f64;
            let j = tpr - fpr;
            let better = match &best {
                None => true,
                Some(b) => {
                    j > b.youden_j
                        || (j == b.youden_j && (width_deg, scale) < (b.width_deg, b.scale))
                }
            };
            if better {
                best = Some(MatchabilityFit {
                    width_deg,
                    scale,
                    youden_j: j,
                    tpr,
                    fpr,
                    positives: totals[1],
                    negatives: totals[0],
                });
            }
        }
    }
    let fit = best.expect("the grid is not empty");
    Ok(Matchability {
        cones: all.with(fit.width_deg.to_radians(), fit.scale)?,
        fit,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A camera at `centre` looking at `target` (level, optical axis towards it).
    fn looking(centre: Vector3, target: Vector3) -> Pose {
        let z = (target - centre).normalize();
        let x = z.cross(&Vector3::z()).normalize();
        let y = z.cross(&x);
        let r =
            nalgebra::Rotation3::from_matrix_unchecked(nalgebra::Matrix3::from_columns(&[x, y, z]));
        Pose::new(r, centre)
    }

    #[test]
    fn a_landmark_matched_from_one_side_is_matchable_from_that_side_only() {
        // Observed from cameras at x > 0 (within 20 deg of +x), 3-5 m away.
        let l = Point3::new(0.0, 0.0, 1.0);
        let views: Vec<Pose> = [-20.0f64, -10.0, 0.0, 10.0, 20.0]
            .iter()
            .map(|a| {
                let a = a.to_radians();
                let c = Vector3::new(4.0 * a.cos(), 4.0 * a.sin(), 1.0);
                looking(c, l.coords)
            })
            .collect();
        let cones = TrackCones::new(
            &[l],
            &[vec![0, 1, 2, 3, 4]],
            &views,
            15f64.to_radians(),
            2.0,
        )
        .expect("valid");
        let at = |a: f64, r: f64| {
            let a = a.to_radians();
            Vector3::new(r * a.cos(), r * a.sin(), 1.0)
        };
        // The observed side, between and beside the observed directions.
        assert!(cones.admits(&at(5.0, 4.0), 0, &l));
        assert!(cones.admits(&at(-33.0, 3.0), 0, &l));
        // The far side and the flanks, at the same distance.
        for a in [180.0, 90.0, -90.0, 140.0, 40.0] {
            assert!(!cones.admits(&at(a, 4.0), 0, &l), "{a} deg");
        }
        // Too far or too close for the distance factor 2 about the matched 4 m.
        assert!(!cones.admits(&at(0.0, 8.5), 0, &l));
        assert!(!cones.admits(&at(0.0, 1.9), 0, &l));
        assert!(cones.admits(&at(0.0, 7.9), 0, &l));
        // The features: 0 deg on an observed ray, factor 1 inside the range.
        let f = cones.features(&at(10.0, 4.0), 0, &l, None);
        assert!(f.angle < 1e-12 && f.factor == 1.0);
        // Leaving the view at 10 deg out, the nearest direction is 10 deg away.
        let f = cones.features(&at(10.0, 4.0), 0, &l, Some(3));
        assert!((f.angle.to_degrees() - 10.0).abs() < 1e-9);
    }

    #[test]
    fn learning_separates_a_one_sided_landmark_field() {
        // Landmarks on a wall at x = 0 matched only by the cameras within 30 deg of their
        // normal, by construction; a ring of cameras sees them from every side of the wall's
        // front. The learned width must admit the matched side and refuse most of the rest.
        let landmarks: Vec<Point3> = (0..12)
            .map(|i| Point3::new(0.0, -3.0 + 0.5 * i as f64, 1.0))
            .collect();
        let mut views = Vec::new();
        for a in (-80..=80).step_by(5) {
            let a = (a as f64).to_radians();
            let c = Vector3::new(6.0 * a.cos(), 6.0 * a.sin(), 1.0);
            views.push(looking(c, Vector3::new(0.0, 0.0, 1.0)));
        }
        let camera = PinholeCamera::default();
        let tracks: Vec<Vec<u32>> = landmarks
            .iter()
            .map(|p| {
                (0..views.len() as u32)
                    .filter(|&k| {
                        let d = (views[k as usize].translation - p.coords).normalize();
                        d.x >= 30f64.to_radians().cos()
                    })
                    .collect()
            })
            .collect();
        let m = learn(
            &landmarks,
            &tracks,
            &views,
            &camera,
            |_, _| true,
            &FitGrid::default(),
        )
        .expect("learns");
        assert!(m.fit.positives > 0 && m.fit.negatives > 0);
        assert!(m.fit.youden_j > 0.8, "{:?}", m.fit);
        // Neighbouring views are 5 deg apart: the chosen width lies between the spacing and the
        // gap to the unmatched side.
        assert!(
            m.fit.width_deg >= 5.0 && m.fit.width_deg <= 30.0,
            "{:?}",
            m.fit
        );
        // Deterministic, and the chosen cones are the fit's.
        let again = learn(
            &landmarks,
            &tracks,
            &views,
            &camera,
            |_, _| true,
            &FitGrid::default(),
        )
        .expect("learns");
        assert_eq!(m, again);
        assert_eq!(m.cones.width, m.fit.width_deg.to_radians());
    }

    #[test]
    fn bad_tracks_and_grids_are_refused_with_the_culprit_named() {
        let l = [Point3::new(0.0, 0.0, 0.0)];
        let v = [Pose::from_translation(Vector3::zeros())];
        let e = TrackCones::new(
            &l,
            &[vec![3]],
            &[looking(Vector3::x(), Vector3::zeros())],
            0.5,
            1.0,
        )
        .unwrap_err()
        .to_string();
        assert!(e.contains("tracks[0]") && e.contains('3'), "{e}");
        let e = TrackCones::new(&l, &[vec![0]], &v, 0.5, 1.0)
            .unwrap_err()
            .to_string();
        assert!(e.contains("at the landmark"), "{e}");
        let e = TrackCones::new(&l, &[], &v, 0.5, 1.0)
            .unwrap_err()
            .to_string();
        assert!(e.contains("one track per landmark"), "{e}");
        assert!(TrackCones::new(&l, &[vec![]], &v, f64::NAN, 1.0).is_err());
        assert!(TrackCones::new(&l, &[vec![]], &v, 0.5, 0.5).is_err());
        let grid = FitGrid {
            widths_deg: vec![10.0, 5.0],
            scales: vec![1.0],
        };
        let e = learn(
            &l,
            &[vec![]],
            &v,
            &PinholeCamera::default(),
            |_, _| true,
            &grid,
        )
        .unwrap_err()
        .to_string();
        assert!(e.contains("widths_deg"), "{e}");
        // No visible pair at all: named, not a NaN fit.
        let e = learn(
            &l,
            &[vec![]],
            &v,
            &PinholeCamera::default(),
            |_, _| true,
            &FitGrid::default(),
        )
        .unwrap_err()
        .to_string();
        assert!(e.contains("matched"), "{e}");
    }
}
