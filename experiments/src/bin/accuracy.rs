//! Table `tb:sim_fim_acc`: the relative Frobenius difference (eq. `fim_rel_diff`) of the FIM from
//! each field against the exact point-cloud FIM, at 200 random poses.
//! - `nearest`: the field's FIM at the nearest lattice point vs the PC FIM at that lattice point
//!   (the paper's protocol: isolates the visibility model from the discretisation);
//! - `trilinear`: the interpolated FIM vs the PC FIM at the pose itself (the practical use).

use std::time::Instant;

use clap::Parser;
use fif_core::map::SampledAt;
use fif_core::{InformationMap, QueryAt};
use fif_experiments::{CommonArgs, load_config, median_iqr, progress, run};
use fif_report::table::Values;
use fif_report::{RunInfo, Table};
use serde::{Deserialize, Serialize};

#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
struct Config {
    landmarks: usize,
    landmark_seed: u64,
    poses: usize,
    pose_seed: u64,
    maps: Vec<String>,
}

impl Default for Config {
    fn default() -> Self {
        Self {
            landmarks: 1000,
            landmark_seed: 0,
            poses: 200,
            pose_seed: 1,
            maps: [
                "Q-I-0.5", "Q-I-0.8", "G-I-30", "G-I-50", "G-I-70", "G-I-100", "G-I-120",
                "G-I-150", "P-I-4", "P-I-8",
            ]
            .map(String::from)
            .to_vec(),
        }
    }
}

/// The paper's Table `tb:sim_fim_acc` (percent).
const PAPER: [(&str, f64); 7] = [
    ("Q-I-0.5", 64.26),
    ("Q-I-0.8", 164.92),
    ("G-I-30", 11.15),
    ("G-I-50", 9.88),
    ("G-I-70", 9.49),
    ("G-I-120", 9.28),
    ("G-I-150", 9.45),
];

fn main() -> std::process::ExitCode {
    run(|| {
        let args = CommonArgs::parse();
        let mut cfg: Config = load_config(args.config.as_deref())?;
        if args.quick {
            cfg.poses = cfg.poses.min(50);
            cfg.maps = ["Q-I-0.5", "G-I-30", "G-I-70"].map(String::from).to_vec();
        }
        let t0 = Instant::now();
        let info = RunInfo::start("accuracy", &cfg, cfg.landmark_seed, args.quick);
        let out = args.out_dir("accuracy");
        let maps = fif_experiments::parse_maps(&cfg.maps)?;
        let fif_experiments::Setting {
            landmarks,
            lattice,
            poses,
        } = fif_experiments::Setting::paper(
            cfg.landmarks,
            cfg.landmark_seed,
            cfg.poses,
            cfg.pose_seed,
        );
        let pc = fif_experiments::point_cloud(&landmarks)?;
        let pc_near = SampledAt {
            map: &pc,
            lattice,
            at: QueryAt::Nearest,
        };
        let (mut r_map, mut r_at, mut r_pose, mut r_diff) = (vec![], vec![], vec![], vec![]);
        let (mut s_map, mut s_at, mut s_med, mut s_p25, mut s_p75, mut s_n) =
            (vec![], vec![], vec![], vec![], vec![], vec![]);
        let pb = progress(maps.len(), "accuracy");
        for m in &maps {
            if m.kind() != Some(fif_core::FactorKind::Information) {
                return Err(format!(
                    "{}: accuracy needs an information field (V-I-x)",
                    m.label
                ));
            }
            let field = m.build(lattice, &landmarks)?;
            for (at, name) in [
                (QueryAt::Nearest, "nearest"),
                (QueryAt::Trilinear, "trilinear"),
            ] {
                let q = field.at(at);
                let mut diffs = Vec::with_capacity(poses.len());
                for (i, p) in poses.iter().enumerate() {
                    let exact = match at {
                        QueryAt::Nearest => pc_near.fim(p),
                        QueryAt::Trilinear => pc.fim(p),
                    }
                    .map_err(|e| e.to_string())?;
                    let approx = q.fim(p).map_err(|e| e.to_string())?;
                    let d = 100.0 * (approx - exact).norm() / exact.norm();
                    diffs.push(d);
                    r_map.push(m.label.clone());
                    r_at.push(name.to_string());
                    r_pose.push(i as u64);
                    r_diff.push(d);
                }
                let (med, p25, p75) = median_iqr(&diffs);
                s_map.push(m.label.clone());
                s_at.push(name.to_string());
                s_med.push(med);
                s_p25.push(p25);
                s_p75.push(p75);
                s_n.push(diffs.len() as u64);
            }
            pb.inc(1);
        }
        pb.finish_and_clear();
        let mut raw = Table::new(vec![
            ("map", Values::Str(r_map)),
            ("at", Values::Str(r_at)),
            ("pose", Values::U64(r_pose)),
            ("rel_diff_pct", Values::F64(r_diff)),
        ])
        .map_err(|e| e.to_string())?;
        raw.write(&out, "raw").map_err(|e| e.to_string())?;
        let paper: Vec<f64> = s_map
            .iter()
            .zip(&s_at)
            .map(|(m, a)| {
                if a == "nearest" {
                    PAPER
                        .iter()
                        .find(|p| p.0 == m)
                        .map(|p| p.1)
                        .unwrap_or(f64::NAN)
                } else {
                    f64::NAN
                }
            })
            .collect();
        let mut summary = Table::new(vec![
            ("map", Values::Str(s_map)),
            ("at", Values::Str(s_at)),
            ("median_pct", Values::F64(s_med)),
            ("p25_pct", Values::F64(s_p25)),
            ("p75_pct", Values::F64(s_p75)),
            ("n", Values::U64(s_n)),
            ("paper_median_pct", Values::F64(paper)),
        ])
        .map_err(|e| e.to_string())?;
        summary.write(&out, "summary").map_err(|e| e.to_string())?;
        fif_report::table::write_atomic(&out.join("table.md"), summary.to_markdown(2).as_bytes())
            .map_err(|e| e.to_string())?;
        println!("{}", summary.to_markdown(2));
        info.finish(&out, t0).map_err(|e| e.to_string())
    })
}
