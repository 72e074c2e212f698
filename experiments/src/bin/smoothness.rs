//! Fig. `cont_motion_info`: the metric along a pure rotation (5-degree steps about the camera y
//! axis from a horizontal camera, 72 poses) and along a straight diagonal translation (200
//! poses) for the point cloud and several fields (trilinear), each normalised to [0, 1]; and the
//! numbers that quantify the smoothness claim: for a normalised curve `y`, the total variation
//! `sum |y_{i+1} - y_i|`, the roughness (total variation of the first difference)
//! `sum |y_{i+1} - 2 y_i + y_{i-1}|`, and the largest single jump.

use std::time::Instant;

use clap::Parser;
use fif_core::{Metric, Pose, QueryAt, Vector3};
use fif_experiments::{CommonArgs, load_config, paper_lattice, run};
use fif_report::table::Values;
use fif_report::{RunInfo, Series, Table, line_chart};
use serde::{Deserialize, Serialize};

#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
struct Config {
    landmarks: usize,
    landmark_seed: u64,
    rotation_step_deg: f64,
    rotation_poses: usize,
    translation_poses: usize,
    maps: Vec<String>,
    metrics: Vec<String>,
}

impl Default for Config {
    fn default() -> Self {
        Self {
            landmarks: 1000,
            landmark_seed: 0,
            rotation_step_deg: 5.0,
            rotation_poses: 72,
            translation_poses: 200,
            maps: ["PC", "G-I-30", "G-I-70", "Q-I-0.5", "Q-I-0.8", "P-I-8"]
                .map(String::from)
                .to_vec(),
            metrics: ["det", "mineig", "trace"].map(String::from).to_vec(),
        }
    }
}

/// `(total variation, roughness, largest jump)` of `y` normalised to [0, 1].
fn smoothness(y: &[f64]) -> (f64, f64, f64) {
    let (lo, hi) = y
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(*v), b.max(*v))
        });
    let n: Vec<f64> = y
        .iter()
        .map(|v| if hi > lo { (v - lo) / (hi - lo) } else { 0.0 })
        .collect();
    let tv: f64 = n.windows(2).map(|w| (w[1] - w[0]).abs()).sum();
    let rough: f64 = n.windows(3).map(|w| (w[2] - 2.0 * w[1] + w[0]).abs()).sum();
    let jump = n
        .windows(2)
        .map(|w| (w[1] - w[0]).abs())
        .fold(0.0, f64::max);
    (tv, rough, jump)
}

fn normalised(y: &[f64]) -> Vec<f64> {
    let (lo, hi) = y
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(*v), b.max(*v))
        });
    y.iter()
        .map(|v| if hi > lo { (v - lo) / (hi - lo) } else { 0.0 })
        .collect()
}

fn main() -> std::process::ExitCode {
    run(|| {
        let args = CommonArgs::parse();
        let mut cfg: Config = load_config(args.config.as_deref())?;
        if args.quick {
            cfg.maps = ["PC", "G-I-30", "Q-I-0.5"].map(String::from).to_vec();
            cfg.translation_poses = cfg.translation_poses.min(100);
        }
        let t0 = Instant::now();
        let info = RunInfo::start("smoothness", &cfg, cfg.landmark_seed, args.quick);
        let out = args.out_dir("smoothness");
        let fe = |e: fif_report::ReportError| e.to_string();
        let lattice = paper_lattice();
        let landmarks = fif_experiments::paper_box_landmarks(cfg.landmarks, cfg.landmark_seed);
        let rotation = fif_sim::pure_rotation(
            Vector3::new(0.1, 0.2, 0.3),
            cfg.rotation_step_deg,
            cfg.rotation_poses,
        );
        let look = fif_sim::rotation_for_axis(&Vector3::new(1.0, 0.3, 0.0));
        let translation = fif_sim::straight_line(
            Vector3::new(-3.6, -3.6, -1.6),
            Vector3::new(3.6, 3.6, 1.6),
            cfg.translation_poses,
            look,
        );
        let trajectories: [(&str, &str, &Vec<Pose>); 2] = [
            ("rotation", "rotation angle (deg)", &rotation),
            (
                "translation",
                "distance along the diagonal (m)",
                &translation,
            ),
        ];
        let pc = fif_experiments::point_cloud(&landmarks)?;
        let maps = fif_experiments::parse_maps(&cfg.maps)?;
        let metrics: Vec<Metric> = cfg
            .metrics
            .iter()
            .map(|m| m.parse::<Metric>().map_err(|e| e.to_string()))
            .collect::<Result<_, _>>()?;
        let fields: Vec<Option<fif_core::Field>> = maps
            .iter()
            .map(|m| {
                if m.label == "PC" {
                    Ok(None)
                } else {
                    m.build(lattice, &landmarks).map(Some)
                }
            })
            .collect::<Result<_, _>>()?;
        let (mut r_map, mut r_traj, mut r_metric, mut r_i, mut r_x, mut r_v) =
            (vec![], vec![], vec![], vec![], vec![], vec![]);
        let (mut s_map, mut s_traj, mut s_metric, mut s_tv, mut s_rough, mut s_jump) =
            (vec![], vec![], vec![], vec![], vec![], vec![]);
        for (tname, xlabel, poses) in trajectories {
            let xs: Vec<f64> = if tname == "rotation" {
                (0..poses.len())
                    .map(|i| i as f64 * cfg.rotation_step_deg)
                    .collect()
            } else {
                poses
                    .iter()
                    .map(|p| (p.translation - poses[0].translation).norm())
                    .collect()
            };
            for &metric in &metrics {
                let mut series = Vec::new();
                for (m, field) in maps.iter().zip(&fields) {
                    let eval = |p: &Pose| -> f64 {
                        match field {
                            None => metric.eval(&pc, p),
                            Some(f) => metric.eval(&f.at(QueryAt::Trilinear), p),
                        }
                        .unwrap_or(f64::NAN)
                    };
                    let ys: Vec<f64> = poses.iter().map(eval).collect();
                    for (i, (x, y)) in xs.iter().zip(&ys).enumerate() {
                        r_map.push(m.label.clone());
                        r_traj.push(tname.to_string());
                        r_metric.push(metric.name().to_string());
                        r_i.push(i as u64);
                        r_x.push(*x);
                        r_v.push(*y);
                    }
                    let (tv, rough, jump) = smoothness(&ys);
                    s_map.push(m.label.clone());
                    s_traj.push(tname.to_string());
                    s_metric.push(metric.name().to_string());
                    s_tv.push(tv);
                    s_rough.push(rough);
                    s_jump.push(jump);
                    series.push(Series {
                        name: m.label.clone(),
                        points: xs.iter().copied().zip(normalised(&ys)).collect(),
                    });
                }
                line_chart(
                    &args
                        .figures
                        .join(format!("cont_motion_info_{tname}_{}", metric.name())),
                    &format!(
                        "{} along a pure {tname} (normalised to [0, 1])",
                        metric.name()
                    ),
                    xlabel,
                    &format!("normalised {}", metric.name()),
                    &series,
                )
                .map_err(fe)?;
            }
        }
        Table::new(vec![
            ("map", Values::Str(r_map)),
            ("trajectory", Values::Str(r_traj)),
            ("metric", Values::Str(r_metric)),
            ("i", Values::U64(r_i)),
            ("x", Values::F64(r_x)),
            ("value", Values::F64(r_v)),
        ])
        .map_err(fe)?
        .write(&out, "raw")
        .map_err(fe)?;
        let mut summary = Table::new(vec![
            ("map", Values::Str(s_map)),
            ("trajectory", Values::Str(s_traj)),
            ("metric", Values::Str(s_metric)),
            ("total_variation", Values::F64(s_tv)),
            ("roughness", Values::F64(s_rough)),
            ("max_jump", Values::F64(s_jump)),
        ])
        .map_err(fe)?;
        summary.write(&out, "summary").map_err(fe)?;
        println!("{}", summary.to_markdown(3));
        info.finish(&out, t0).map_err(fe)
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn roughness_separates_a_step_from_a_ramp() {
        let ramp: Vec<f64> = (0..50).map(|i| i as f64).collect();
        let step: Vec<f64> = (0..50).map(|i| if i < 25 { 0.0 } else { 1.0 }).collect();
        let (tv_r, rough_r, jump_r) = smoothness(&ramp);
        let (tv_s, rough_s, jump_s) = smoothness(&step);
        assert!((tv_r - 1.0).abs() < 1e-12 && (tv_s - 1.0).abs() < 1e-12);
        assert!(rough_r < 1e-12 && (rough_s - 2.0).abs() < 1e-12);
        assert!(jump_s == 1.0 && jump_r < 0.03);
    }
}
