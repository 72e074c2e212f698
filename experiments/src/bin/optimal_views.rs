//! Fig. `sim_orient_boxplot`: at random positions, the optical axis maximising det, smallest
//! eigenvalue and trace for each field, against the one the point cloud picks; and Fig. `sim_viz`:
//! top views of the optimal views over structured landmark layouts for PC, G-70 and.
//!
//! Sampling (finer than the paper's 10-degree latitude/longitude grid, whose step floors the
//! error): `coarse_axes` golden-spiral axes (2000: about 4.5 deg apart), then `refine_rounds`
//! rounds of a 5 x 5 grid in the tangent plane around the best axis, the step starting at half the
//! spiral spacing and halving each round (4 rounds: about 0.15 deg). The camera has no roll (x axis
//! horizontal). Positions are snapped to the nearest lattice point and every map is evaluated
//! there, so the comparison isolates the visibility models from the discretisation.

use std::time::Instant;

use clap::Parser;
use fif_core::map::SampledAt;
use fif_core::{InformationMap, Metric, Pose, QueryAt, Vector3};
use fif_experiments::{
    CommonArgs, MapName, load_config, median_iqr, paper_lattice, paper_pose_box, progress, run,
};
use fif_report::table::Values;
use fif_report::{Arrow, RunInfo, Table, box_plot, quiver_plot};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
struct Config {
    landmarks: usize,
    landmark_seed: u64,
    positions: usize,
    position_seed: u64,
    coarse_axes: usize,
    refine_rounds: usize,
    maps: Vec<String>,
    layouts: Vec<String>,
    layout_landmarks: usize,
    layout_maps: Vec<String>,
}

impl Default for Config {
    fn default() -> Self {
        Self {
            landmarks: 1000,
            landmark_seed: 0,
            positions: 200,
            position_seed: 2,
            coarse_axes: 2000,
            refine_rounds: 4,
            maps: [
                "G-I-30", "G-I-50", "G-I-70", "G-I-100", "G-I-150", "Q-I-0.5", "Q-I-0.8", "P-I-8",
            ]
            .map(String::from)
            .to_vec(),
            layouts: ["two_walls", "four_walls", "square"]
                .map(String::from)
                .to_vec(),
            layout_landmarks: 400,
            layout_maps: ["PC", "G-I-70", "Q-I-0.5"].map(String::from).to_vec(),
        }
    }
}

const METRICS: [(Metric, &str); 3] = [
    (Metric::Det, "det"),
    (Metric::MinEig, "mineig"),
    (Metric::Trace, "trace"),
];

fn pose_for(t: Vector3, z: &Vector3) -> Pose {
    Pose::new(fif_sim::rotation_for_axis(z), t)
}

/// The axis maximising `metric` of `map` at `t` (coarse spiral, then local refinement).
fn best_axis(
    map: &dyn InformationMap,
    t: Vector3,
    metric: Metric,
    coarse: &[Vector3],
    rounds: usize,
) -> (Vector3, f64) {
    let value = |z: &Vector3| {
        metric
            .eval(map, &pose_for(t, z))
            .unwrap_or(f64::NEG_INFINITY)
    };
    let mut best = (coarse[0], f64::NEG_INFINITY);
    for z in coarse {
        let v = value(z);
        if v > best.1 {
            best = (*z, v);
        }
    }
    let mut step = (4.0 * std::f64::consts::PI / coarse.len() as f64).sqrt() / 2.0;
    for _ in 0..rounds {
        let c = best.0;
        let e1 = {
            let a = if c.x.abs() < 0.9 {
                Vector3::x()
            } else {
                Vector3::y()
            };
            c.cross(&a).normalize()
        };
        let e2 = c.cross(&e1);
        for i in -2..=2 {
            for j in -2..=2 {
                if i == 0 && j == 0 {
                    continue;
                }
                let z = (c + e1 * (i as f64 * step) + e2 * (j as f64 * step)).normalize();
                let v = value(&z);
                if v > best.1 {
                    best = (z, v);
                }
            }
        }
        step /= 2.0;
    }
    best
}

fn angle_deg(a: &Vector3, b: &Vector3) -> f64 {
    a.dot(b).clamp(-1.0, 1.0).acos().to_degrees()
}

fn main() -> std::process::ExitCode {
    run(|| {
        let args = CommonArgs::parse();
        let mut cfg: Config = load_config(args.config.as_deref())?;
        if args.quick {
            cfg.positions = cfg.positions.min(16);
            cfg.coarse_axes = cfg.coarse_axes.min(400);
            cfg.refine_rounds = cfg.refine_rounds.min(2);
            cfg.maps = ["G-I-30", "Q-I-0.5"].map(String::from).to_vec();
            cfg.layouts = ["two_walls"].map(String::from).to_vec();
            cfg.layout_maps = ["PC", "G-I-30", "Q-I-0.5"].map(String::from).to_vec();
        }
        let t0 = Instant::now();
        let info = RunInfo::start("optimal_views", &cfg, cfg.landmark_seed, args.quick);
        let out = args.out_dir("optimal_views");
        let coarse = fif_sim::sphere_axes(cfg.coarse_axes.max(8));
        let lattice = paper_lattice();
        let maps = fif_experiments::parse_maps(&cfg.maps)?;
        let landmarks = fif_experiments::paper_box_landmarks(cfg.landmarks, cfg.landmark_seed);
        let (lo, hi) = paper_pose_box();
        let positions: Vec<Vector3> =
            fif_sim::random_poses(cfg.positions, lo, hi, cfg.position_seed)
                .iter()
                .map(|p| lattice.nearest(&p.translation).map(|i| lattice.point(i)))
                .collect::<Result<_, _>>()
                .map_err(|e| e.to_string())?;
        let pc = fif_experiments::point_cloud(&landmarks)?;
        let pb = progress(maps.len() + 1, "optimal views");
        // PC reference axes per position and metric.
        let pc_best: Vec<[Vector3; 3]> = positions
            .par_iter()
            .map(|t| METRICS.map(|(m, _)| best_axis(&pc, *t, m, &coarse, cfg.refine_rounds).0))
            .collect();
        pb.inc(1);
        let (mut r_map, mut r_metric, mut r_pos, mut r_angle) = (vec![], vec![], vec![], vec![]);
        let (mut s_map, mut s_metric, mut s_med, mut s_p25, mut s_p75, mut s_n) =
            (vec![], vec![], vec![], vec![], vec![], vec![]);
        let mut groups: Vec<Vec<(String, Vec<f64>)>> = vec![Vec::new(); 3];
        for m in &maps {
            let field = m.build(lattice, &landmarks)?;
            let q = field.at(QueryAt::Nearest);
            for (k, (metric, mname)) in METRICS.iter().enumerate() {
                let angles: Vec<f64> = positions
                    .par_iter()
                    .zip(&pc_best)
                    .map(|(t, best)| {
                        angle_deg(
                            &best_axis(&q, *t, *metric, &coarse, cfg.refine_rounds).0,
                            &best[k],
                        )
                    })
                    .collect();
                for (i, a) in angles.iter().enumerate() {
                    r_map.push(m.label.clone());
                    r_metric.push(mname.to_string());
                    r_pos.push(i as u64);
                    r_angle.push(*a);
                }
                let (med, p25, p75) = median_iqr(&angles);
                s_map.push(m.label.clone());
                s_metric.push(mname.to_string());
                s_med.push(med);
                s_p25.push(p25);
                s_p75.push(p75);
                s_n.push(angles.len() as u64);
                groups[k].push((m.label.clone(), angles));
            }
            pb.inc(1);
        }
        pb.finish_and_clear();
        let fe = |e: fif_report::ReportError| e.to_string();
        for (k, (_, mname)) in METRICS.iter().enumerate() {
            box_plot(
                &args.figures.join(format!("sim_orient_boxplot_{mname}")),
                &format!("Optimal-view difference to the point cloud ({mname})"),
                "angle to the PC optimum (deg)",
                &groups[k],
            )
            .map_err(fe)?;
        }
        Table::new(vec![
            ("map", Values::Str(r_map)),
            ("metric", Values::Str(r_metric)),
            ("position", Values::U64(r_pos)),
            ("angle_deg", Values::F64(r_angle)),
        ])
        .map_err(fe)?
        .write(&out, "raw")
        .map_err(fe)?;
        let mut summary = Table::new(vec![
            ("map", Values::Str(s_map)),
            ("metric", Values::Str(s_metric)),
            ("median_deg", Values::F64(s_med)),
            ("p25_deg", Values::F64(s_p25)),
            ("p75_deg", Values::F64(s_p75)),
            ("n", Values::U64(s_n)),
        ])
        .map_err(fe)?;
        summary.write(&out, "summary").map_err(fe)?;
        println!("{}", summary.to_markdown(2));

        // Fig. sim_viz: top views over structured layouts, positions on a 1 m grid at z = 0.
        let grid: Vec<Vector3> = (-4..=4)
            .flat_map(|x| (-4..=4).map(move |y| Vector3::new(x as f64, y as f64, 0.0)))
            .collect();
        for layout in &cfg.layouts {
            let lm = fif_sim::named_layout(layout, cfg.layout_landmarks, cfg.landmark_seed)
                .ok_or_else(|| format!("unknown layout {layout}"))?;
            let top: Vec<(f64, f64)> = lm.iter().map(|p| (p.x, p.y)).collect();
            let pc_l = fif_experiments::point_cloud(&lm)?;
            for name in &cfg.layout_maps {
                let m: MapName = name.parse()?;
                let field = if m.label == "PC" {
                    None
                } else {
                    Some(m.build(lattice, &lm)?)
                };
                for (metric, mname) in [(Metric::Trace, "trace"), (Metric::Det, "det")] {
                    let best: Vec<(Vector3, f64)> = grid
                        .par_iter()
                        .map(|t| match &field {
                            None => best_axis(
                                &SampledAt {
                                    map: &pc_l,
                                    lattice,
                                    at: QueryAt::Nearest,
                                },
                                *t,
                                metric,
                                &coarse,
                                cfg.refine_rounds.min(2),
                            ),
                            Some(f) => best_axis(
                                &f.at(QueryAt::Nearest),
                                *t,
                                metric,
                                &coarse,
                                cfg.refine_rounds.min(2),
                            ),
                        })
                        .collect();
                    let vmax = best.iter().map(|b| b.1).fold(f64::NEG_INFINITY, f64::max);
                    let vmin = best.iter().map(|b| b.1).fold(f64::INFINITY, f64::min);
                    let arrows: Vec<Arrow> = grid
                        .iter()
                        .zip(&best)
                        .map(|(t, (z, v))| Arrow {
                            x: t.x,
                            y: t.y,
                            dx: 0.7 * z.x,
                            dy: 0.7 * z.y,
                            value: if vmax > vmin {
                                (v - vmin) / (vmax - vmin)
                            } else {
                                1.0
                            },
                        })
                        .collect();
                    quiver_plot(
                        &args.figures.join(format!("sim_viz_{layout}_{mname}_{}", m.label)),
                        &format!("{}: optimal views ({mname}), layout {layout} (top view; brighter = larger)", m.label),
                        &top,
                        &arrows,
                        [-5.5, 5.5, -5.5, 5.5],
                    )
                    .map_err(fe)?;
                }
            }
        }
        info.finish(&out, t0).map_err(fe)
    })
}
