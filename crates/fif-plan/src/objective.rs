//! The information objective both planners use (Sec. V-B, VI-B): a map (the exact point cloud, a
//! field, or none), the metric thresholded, and `eps_FIM`. For `det` the planners query
//! `ln(max(det, 0) + 2 + 5e-13)` ([`planning_log_det`], the original implementation's transform:
//! the log keeps the information potential's scale sane; the raw determinant of a threshold set
//! can be 1e7 times that along a real path), for `trace` the trace itself. Fields are queried
//! trilinearly.

use fif_core::error::Result;
use fif_core::{Field, InformationMap, Metric, MetricValue, Pose, QueryAt, Vector3};

/// The offset of the planners' determinant metric `ln(det + 2 + 5e-13)`.
pub const LOG_DET_OFFSET: f64 = 2.0 + 5e-13;

/// The planners' determinant metric `ln(max(det, 0) + LOG_DET_OFFSET)` and its derivative with
/// respect to `det` (0 where clamped: indefinite quadratic FIMs have `det < 0`).
pub fn planning_log_det(det: f64) -> (f64, f64) {
    if det > 0.0 {
        ((det + LOG_DET_OFFSET).ln(), 1.0 / (det + LOG_DET_OFFSET))
    } else {
        (LOG_DET_OFFSET.ln(), 0.0)
    }
}

/// A raw metric value on the planners' scale: [`planning_log_det`] for `det`, unchanged else.
pub fn planning_scale(metric: Metric, raw: f64) -> f64 {
    if metric == Metric::Det {
        planning_log_det(raw).0
    } else {
        raw
    }
}

/// What the objective queries.
pub enum ObjectiveMap<P> {
    /// No information term (geometry only).
    None,
    /// The exact point cloud (any [`InformationMap`], e.g. with a landmark selector).
    PointCloud(Box<P>),
    /// A field, queried trilinearly.
    Field(Box<Field>),
    /// A field with f32 factors (half the memory), queried trilinearly (accumulated in f64).
    FieldF32(Box<Field<f32>>),
}

/// A map, the metric the planner thresholds, and the threshold `eps_FIM` on the planners' scale.
pub struct InformationObjective<P> {
    map: ObjectiveMap<P>,
    metric: Option<Metric>,
    /// `eps_FIM` (0 without an information term).
    pub epsilon: f64,
}

impl<P: InformationMap> InformationObjective<P> {
    /// The objective of `map` with `metric` and threshold `epsilon` (`metric` None: no term).
    pub fn new(map: ObjectiveMap<P>, metric: Option<Metric>, epsilon: f64) -> Self {
        Self {
            map,
            metric,
            epsilon,
        }
    }

    /// The metric thresholded (None without an information term).
    pub fn metric(&self) -> Option<Metric> {
        match self.map {
            ObjectiveMap::None => None,
            _ => self.metric,
        }
    }

    /// The metric value at the camera pose on the planners' scale; `+inf` without an information
    /// term. A pose outside a field is an error.
    pub fn value(&self, camera: &Pose) -> Result<f64> {
        let Some(metric) = self.metric else {
            return Ok(f64::INFINITY);
        };
        let raw = match &self.map {
            ObjectiveMap::None => return Ok(f64::INFINITY),
            ObjectiveMap::PointCloud(pc) => metric.eval(pc.as_ref(), camera)?,
            ObjectiveMap::Field(f) => metric.eval(&f.at(QueryAt::Trilinear), camera)?,
            ObjectiveMap::FieldF32(f) => metric.eval(&f.at(QueryAt::Trilinear), camera)?,
        };
        Ok(planning_scale(metric, raw))
    }

    /// The value and its analytic gradient (position; left rotation). For the point cloud the
    /// visible set is held fixed (the gradient of eq. `vis_fim` with constant visibility).
    /// Without an information term: value `+inf`, zero gradient.
    pub fn value_with_gradient(&self, camera: &Pose) -> Result<MetricValue> {
        let zero = MetricValue {
            value: f64::INFINITY,
            dt_wc: Vector3::zeros(),
            dtheta: Vector3::zeros(),
        };
        let Some(metric) = self.metric else {
            return Ok(zero);
        };
        let raw = match &self.map {
            ObjectiveMap::None => return Ok(zero),
            ObjectiveMap::PointCloud(pc) => metric.eval_with_gradient(pc.as_ref(), camera)?,
            ObjectiveMap::Field(f) => {
                metric.eval_with_gradient(&f.at(QueryAt::Trilinear), camera)?
            }
            ObjectiveMap::FieldF32(f) => {
                metric.eval_with_gradient(&f.at(QueryAt::Trilinear), camera)?
            }
        };
        if metric != Metric::Det {
            return Ok(raw);
        }
        let (value, d) = planning_log_det(raw.value);
        Ok(MetricValue {
            value,
            dt_wc: raw.dt_wc * d,
            dtheta: raw.dtheta * d,
        })
    }

    /// Whether the camera pose has at least the threshold information (false on any error, e.g.
    /// outside the field). Always true without an information term.
    pub fn admits(&self, camera: &Pose) -> bool {
        match self.value(camera) {
            Ok(v) => v >= self.epsilon,
            Err(_) => false,
        }
    }

    /// `value / epsilon` at the camera pose: `+inf` without a threshold, NaN on an error.
    pub fn ratio(&self, camera: &Pose) -> f64 {
        if self.epsilon <= 0.0 {
            return f64::INFINITY;
        }
        self.value(camera)
            .map(|v| v / self.epsilon)
            .unwrap_or(f64::NAN)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use fif_core::{AllLandmarks, PinholeCamera, Point3, PointCloudMap};

    #[test]
    fn the_log_det_metric_and_its_derivative() {
        let (v, d) = planning_log_det(3.0);
        assert!((v - (5.0f64 + 5e-13).ln()).abs() < 1e-15);
        let h = 1e-6;
        let fd = (planning_log_det(3.0 + h).0 - planning_log_det(3.0 - h).0) / (2.0 * h);
        assert!((fd - d).abs() < 1e-9);
        assert_eq!(planning_log_det(-1.0), (LOG_DET_OFFSET.ln(), 0.0));
        // Monotone: thresholding the log is thresholding the determinant.
        assert!(planning_log_det(1e6).0 > planning_log_det(1e5).0);
    }

    #[test]
    fn no_information_term_admits_everything_and_a_threshold_is_a_ratio() {
        let none: InformationObjective<PointCloudMap> =
            InformationObjective::new(ObjectiveMap::None, Some(Metric::Det), 0.0);
        let pose = Pose::from_translation(Vector3::zeros());
        assert!(none.admits(&pose) && none.value(&pose).unwrap().is_infinite());
        assert_eq!(none.metric(), None);
        let landmarks: Vec<Point3> = (0..40)
            .map(|i| Point3::new(0.1 * (i % 7) as f64 - 0.3, 0.1 * (i % 5) as f64, 3.0))
            .collect();
        let pc =
            PointCloudMap::new(landmarks, PinholeCamera::default(), AllLandmarks, 1.0).unwrap();
        let raw = Metric::Trace.eval(&pc, &pose).unwrap();
        let obj = InformationObjective::new(
            ObjectiveMap::PointCloud(Box::new(pc)),
            Some(Metric::Trace),
            raw / 2.0,
        );
        assert!((obj.ratio(&pose) - 2.0).abs() < 1e-12);
        assert!(obj.admits(&pose));
        let g = obj.value_with_gradient(&pose).unwrap();
        assert!(
            (g.value - raw).abs() <= 1e-9 * raw.abs(),
            "{} vs {raw}",
            g.value
        );
    }
}
