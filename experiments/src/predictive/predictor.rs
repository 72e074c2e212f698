//! What may predict a view's registration: each map's metric at the camera pose on the
//! planners' scale ([`fif_plan::InformationObjective::value`], the value RRT* thresholds against
//! `eps_FIM`, Sec. V-B) and two landmark counts, and the row that holds them for one view.

use fif_core::Metric;
use serde::{Deserialize, Serialize};

use crate::planning::MapVariant;

/// A predictor of registration success.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Predictor {
    /// A map's metric (Table `tb:rrt_fail_rate`'s variants).
    Map(MapVariant),
    /// Landmarks in the camera's FoV within the config's range (the threshold sets' 1-3 m).
    FovCount,
    /// Landmarks in the FoV that the maps' selection admits (view cone, distance, sight line).
    SelectedCount,
    /// Landmarks in the FoV that the tracks' matchability admits (with the distance range and
    /// the sight line).
    TracksCount,
}

/// The two baselines, in the order tables list them (after the maps).
pub const BASELINES: [Predictor; 2] = [Predictor::FovCount, Predictor::SelectedCount];

impl Predictor {
    /// The label: the map's (`GP-det`), `FoV count 1-3 m`, `selected count`.
    pub fn label(&self) -> String {
        match self {
            Predictor::Map(v) => v.label(),
            Predictor::FovCount => "FoV count 1-3 m".into(),
            Predictor::SelectedCount => "selected count".into(),
            Predictor::TracksCount => "tracks count".into(),
        }
    }

    /// The row column holding it (None for a variant outside the paper's eight).
    pub fn column(&self) -> Option<Column> {
        use Column::*;
        Some(match *self {
            Predictor::FovCount => FovCount,
            Predictor::SelectedCount => SelectedCount,
            Predictor::TracksCount => TracksCount,
            Predictor::Map(MapVariant::GpTracks(Metric::Det)) => GpDetTracks,
            Predictor::Map(MapVariant::PointCloud(Metric::Det)) => PcDet,
            Predictor::Map(MapVariant::PointCloud(Metric::Trace)) => PcTrace,
            Predictor::Map(MapVariant::Gp(Metric::Det)) => GpDet,
            Predictor::Map(MapVariant::Gp(Metric::Trace)) => GpTrace,
            Predictor::Map(MapVariant::Quad { v_alpha, metric }) => {
                match (
                    v_alpha.to_bits() == 0.5f64.to_bits(),
                    v_alpha.to_bits() == 0.8f64.to_bits(),
                    metric,
                ) {
                    (true, _, Metric::Det) => QuadDet05,
                    (true, _, Metric::Trace) => QuadTrace05,
                    (_, true, Metric::Det) => QuadDet08,
                    (_, true, Metric::Trace) => QuadTrace08,
                    _ => return None,
                }
            }
            Predictor::Map(_) => return None,
        })
    }

    /// Whether it is a field's metric (GP or quadratic: the FIF proper).
    pub fn is_field(&self) -> bool {
        matches!(
            self,
            Predictor::Map(MapVariant::Gp(_) | MapVariant::Quad { .. })
        )
    }
}

/// The predictor columns of a [`Row`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Column {
    /// `pc_det`.
    PcDet,
    /// `pc_trace`.
    PcTrace,
    /// `gp_det`.
    GpDet,
    /// `gp_trace`.
    GpTrace,
    /// `quad_det_05`.
    QuadDet05,
    /// `quad_trace_05`.
    QuadTrace05,
    /// `quad_det_08`.
    QuadDet08,
    /// `quad_trace_08`.
    QuadTrace08,
    /// `fov_count`.
    FovCount,
    /// `selected_count`.
    SelectedCount,
    /// `gp_det_tracks`.
    GpDetTracks,
    /// `tracks_count`.
    TracksCount,
}

/// Which views a row belongs to.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Population {
    /// A view a planner wrote (`views.*` of plan_eval).
    Planned,
    /// A pose of the free-space sample.
    Free,
}

impl Population {
    /// Both, in the order tables list them.
    pub const ALL: [Population; 2] = [Population::Planned, Population::Free];

    /// `planned`, `free`.
    pub fn name(&self) -> &'static str {
        match self {
            Population::Planned => "planned",
            Population::Free => "free",
        }
    }
}

/// One view: where it comes from, its registration outcome, and every predictor at its camera
/// pose (NaN for a map the config does not evaluate, or outside the fields' region).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Row {
    /// Scene condition.
    pub condition: String,
    /// Landmark set (the model it was registered against, the maps' landmarks).
    pub landmarks: String,
    /// Planned or free.
    pub population: Population,
    /// The bootstrap cluster: the planned run (`rrt/bottom/r2-a20/pc-det/seed-0`) or the free
    /// pose (`pose-17`, shared by the landmark sets).
    pub unit: String,
    /// The view's index in its run's poses file, or the free pose's index.
    pub view: u64,
    /// Camera centre x (m).
    pub x: f64,
    /// Camera centre y (m).
    pub y: f64,
    /// Camera centre z (m).
    pub z: f64,
    /// Camera yaw (deg, the optical axis's heading).
    pub yaw_deg: f64,
    /// Whether the camera lies inside the fields' region (else the field values are NaN).
    pub inside: bool,
    /// Registered: accepted, and within plan_eval's position / rotation error.
    pub success: bool,
    /// RANSAC inliers.
    pub inliers: u64,
    /// Which acceptance rule rejected it (`none` if accepted).
    pub rejected_by: String,
    /// PC-det.
    pub pc_det: f64,
    /// PC-trace.
    pub pc_trace: f64,
    /// GP-det.
    pub gp_det: f64,
    /// GP-trace.
    pub gp_trace: f64,
    /// Quad-det-0.5.
    pub quad_det_05: f64,
    /// Quad-trace-0.5.
    pub quad_trace_05: f64,
    /// Quad-det-0.8.
    pub quad_det_08: f64,
    /// Quad-trace-0.8.
    pub quad_trace_08: f64,
    /// Landmarks in the FoV within `fov_range_m`.
    pub fov_count: u64,
    /// Landmarks in the FoV admitted by the selection.
    pub selected_count: u64,
    /// GP-det-tracks (NaN without tracks).
    pub gp_det_tracks: f64,
    /// Landmarks in the FoV admitted by the tracks' matchability (0 without tracks).
    pub tracks_count: u64,
}

impl Row {
    /// The value of `c` (counts as numbers).
    pub fn get(&self, c: Column) -> f64 {
        match c {
            Column::PcDet => self.pc_det,
            Column::PcTrace => self.pc_trace,
            Column::GpDet => self.gp_det,
            Column::GpTrace => self.gp_trace,
            Column::QuadDet05 => self.quad_det_05,
            Column::QuadTrace05 => self.quad_trace_05,
            Column::QuadDet08 => self.quad_det_08,
            Column::QuadTrace08 => self.quad_trace_08,
            Column::FovCount => self.fov_count as f64,
            Column::SelectedCount => self.selected_count as f64,
            Column::GpDetTracks => self.gp_det_tracks,
            Column::TracksCount => self.tracks_count as f64,
        }
    }

    /// Sets the map column `c` (counts are set as fields).
    pub fn set(&mut self, c: Column, v: f64) {
        match c {
            Column::PcDet => self.pc_det = v,
            Column::PcTrace => self.pc_trace = v,
            Column::GpDet => self.gp_det = v,
            Column::GpTrace => self.gp_trace = v,
            Column::QuadDet05 => self.quad_det_05 = v,
            Column::QuadTrace05 => self.quad_trace_05 = v,
            Column::QuadDet08 => self.quad_det_08 = v,
            Column::QuadTrace08 => self.quad_trace_08 = v,
            Column::FovCount => self.fov_count = v as u64,
            Column::SelectedCount => self.selected_count = v as u64,
            Column::GpDetTracks => self.gp_det_tracks = v,
            Column::TracksCount => self.tracks_count = v as u64,
        }
    }
}
