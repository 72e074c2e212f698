//! Table `tb:sim_complexity`: build time and memory of each field, and the time per query of the
//! full FIM (nearest lattice point) and of det, smallest eigenvalue and trace (trilinear), for the
//! point cloud and every map, over 200 random poses. A query time is one pass over the poses
//! divided by their number; we report the median and the 10th/90th percentiles over repetitions.

use std::hint::black_box;
use std::time::Instant;

use clap::Parser;
use fif_core::{FactorKind, InformationMap, Metric, Pose, QueryAt};
use fif_experiments::{CommonArgs, load_config, progress, quantile, run, sorted};
use fif_report::table::{Values, format_number};
use fif_report::{RunInfo, Table};
use serde::{Deserialize, Serialize};

#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
struct Config {
    landmarks: usize,
    landmark_seed: u64,
    poses: usize,
    pose_seed: u64,
    repetitions: usize,
    maps: Vec<String>,
}

impl Default for Config {
    fn default() -> Self {
        Self {
            landmarks: 1000,
            landmark_seed: 0,
            poses: 200,
            pose_seed: 1,
            repetitions: 30,
            maps: [
                "Q-I-0.5", "Q-T-0.5", "G-I-30", "G-I-70", "G-I-150", "G-T-30", "G-T-70", "G-T-150",
                "P-I-8", "P-T-8",
            ]
            .map(String::from)
            .to_vec(),
        }
    }
}

/// The paper's Table `tb:sim_complexity`: (map, build s, memory MB, FIM us, det us, mineig us, trace us).
const PAPER: [(&str, f64, f64, f64, f64, f64, f64); 9] = [
    ("PC", f64::NAN, 0.02, 97.3, 98.2, 102.9, 97.7),
    ("Q-I-0.5", 7.34, 58.50, 0.4, 3.0, 6.3, 1.6),
    ("Q-T-0.5", 2.96, 1.62, f64::NAN, f64::NAN, f64::NAN, 0.6),
    ("G-I-30", 17.84, 135.0, 0.9, 5.7, 8.6, 3.9),
    ("G-I-70", 41.10, 315.0, 2.7, 12.1, 14.7, 10.0),
    ("G-I-150", 124.74, 675.0, 4.7, 24.9, 27.6, 23.3),
    ("G-T-30", 10.93, 3.75, f64::NAN, f64::NAN, f64::NAN, 1.1),
    ("G-T-70", 26.48, 8.75, f64::NAN, f64::NAN, f64::NAN, 1.9),
    ("G-T-150", 82.72, 18.75, f64::NAN, f64::NAN, f64::NAN, 3.4),
];

/// Median, p10, p90 (us per query) of `reps` passes of `f` over `poses`.
fn time_queries(poses: &[Pose], reps: usize, f: impl Fn(&Pose) -> f64) -> (f64, f64, f64) {
    let mut t = Vec::with_capacity(reps);
    for _ in 0..reps {
        let start = Instant::now();
        let mut acc = 0.0;
        for p in poses {
            acc += f(black_box(p));
        }
        black_box(acc);
        t.push(start.elapsed().as_secs_f64() * 1e6 / poses.len() as f64);
    }
    let s = sorted(&t);
    (quantile(&s, 0.5), quantile(&s, 0.1), quantile(&s, 0.9))
}

#[derive(Default)]
struct Rows {
    map: Vec<String>,
    stage: Vec<String>,
    metric: Vec<String>,
    median: Vec<f64>,
    p10: Vec<f64>,
    p90: Vec<f64>,
    n: Vec<u64>,
    build_s: Vec<f64>,
    bytes: Vec<f64>,
}

impl Rows {
    fn push(
        &mut self,
        map: &str,
        stage: &str,
        metric: &str,
        t: (f64, f64, f64),
        n: usize,
        build_s: f64,
        bytes: f64,
    ) {
        self.map.push(map.into());
        self.stage.push(stage.into());
        self.metric.push(metric.into());
        self.median.push(t.0);
        self.p10.push(t.1);
        self.p90.push(t.2);
        self.n.push(n as u64);
        self.build_s.push(build_s);
        self.bytes.push(bytes);
    }
    fn find(&self, map: &str, metric: &str) -> f64 {
        (0..self.map.len())
            .find(|&i| self.map[i] == map && self.metric[i] == metric)
            .map(|i| self.median[i])
            .unwrap_or(f64::NAN)
    }
    fn find_build(&self, map: &str) -> (f64, f64) {
        (0..self.map.len())
            .find(|&i| self.map[i] == map && self.stage[i] == "build")
            .map(|i| (self.build_s[i], self.bytes[i]))
            .unwrap_or((f64::NAN, f64::NAN))
    }
}

fn main() -> std::process::ExitCode {
    run(|| {
        let args = CommonArgs::parse();
        let mut cfg: Config = load_config(args.config.as_deref())?;
        if args.quick {
            cfg.repetitions = cfg.repetitions.min(5);
            cfg.maps = ["Q-I-0.5", "Q-T-0.5", "G-I-30", "G-T-30"]
                .map(String::from)
                .to_vec();
        }
        let t0 = Instant::now();
        let info = RunInfo::start("timing", &cfg, cfg.landmark_seed, args.quick);
        let out = args.out_dir("timing");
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
        let reps = cfg.repetitions.max(1);
        let mut rows = Rows::default();
        let pc = fif_experiments::point_cloud(&landmarks)?;
        let pc_bytes = (landmarks.len() * 3 * 8) as f64;
        rows.push(
            "PC",
            "build",
            "build",
            (f64::NAN, f64::NAN, f64::NAN),
            0,
            0.0,
            pc_bytes,
        );
        let ev = |m: Metric, map: &dyn InformationMap, p: &Pose| m.eval(map, p).unwrap_or(f64::NAN);
        rows.push(
            "PC",
            "query",
            "fim",
            time_queries(&poses, reps, |p| {
                pc.fim(p).map(|f| f[(0, 0)]).unwrap_or(0.0)
            }),
            reps,
            f64::NAN,
            f64::NAN,
        );
        for (m, name) in [
            (Metric::Det, "det"),
            (Metric::MinEig, "mineig"),
            (Metric::Trace, "trace"),
        ] {
            rows.push(
                "PC",
                "query",
                name,
                time_queries(&poses, reps, |p| ev(m, &pc, p)),
                reps,
                f64::NAN,
                f64::NAN,
            );
        }
        let pb = progress(maps.len(), "timing");
        for m in &maps {
            let start = Instant::now();
            let field = m.build(lattice, &landmarks)?;
            let secs = start.elapsed().as_secs_f64();
            rows.push(
                &m.label,
                "build",
                "build",
                (secs * 1e6, secs * 1e6, secs * 1e6),
                1,
                secs,
                field.factor_bytes() as f64,
            );
            let near = field.at(QueryAt::Nearest);
            let tri = field.at(QueryAt::Trilinear);
            if m.kind() == Some(FactorKind::Information) {
                rows.push(
                    &m.label,
                    "query",
                    "fim",
                    time_queries(&poses, reps, |p| {
                        near.fim(p).map(|f| f[(0, 0)]).unwrap_or(0.0)
                    }),
                    reps,
                    f64::NAN,
                    f64::NAN,
                );
                for (mt, name) in [(Metric::Det, "det"), (Metric::MinEig, "mineig")] {
                    rows.push(
                        &m.label,
                        "query",
                        name,
                        time_queries(&poses, reps, |p| ev(mt, &tri, p)),
                        reps,
                        f64::NAN,
                        f64::NAN,
                    );
                }
            }
            rows.push(
                &m.label,
                "query",
                "trace",
                time_queries(&poses, reps, |p| ev(Metric::Trace, &tri, p)),
                reps,
                f64::NAN,
                f64::NAN,
            );
            pb.inc(1);
        }
        pb.finish_and_clear();
        // The Markdown table in the paper's layout, from the data.
        let mut cols: Vec<&str> = vec!["PC"];
        cols.extend(maps.iter().map(|m| m.label.as_str()));
        let mut md = String::from("| | ");
        md.push_str(&cols.join(" | "));
        md.push_str(" |\n|---|");
        md.push_str(&"---|".repeat(cols.len()));
        md.push('\n');
        let f = |v: f64| format_number(v, 2);
        md.push_str("| build (s) |");
        for c in &cols {
            md.push_str(&format!(
                " {} |",
                if *c == "PC" {
                    "-".into()
                } else {
                    f(rows.find_build(c).0)
                }
            ));
        }
        md.push_str("\n| memory (MB) |");
        for c in &cols {
            md.push_str(&format!(" {} |", f(rows.find_build(c).1 / 1e6)));
        }
        md.push('\n');
        for metric in ["fim", "det", "mineig", "trace"] {
            md.push_str(&format!("| {metric} (us) |"));
            for c in &cols {
                md.push_str(&format!(" {} |", f(rows.find(c, metric))));
            }
            md.push('\n');
        }
        md.push_str(&format!(
            "\n{} lattice points (the paper's C++ built 16384 voxels); {} landmarks; {} poses; {} repetitions; machine: {}.\n",
            lattice.len(),
            landmarks.len(),
            poses.len(),
            reps,
            fif_report::provenance::machine()
        ));
        md.push_str("\nThe paper's Table `tb:sim_complexity` (C++, 16384 voxels):\n\n| | build (s) | memory (MB) | fim (us) | det (us) | mineig (us) | trace (us) |\n|---|---|---|---|---|---|---|\n");
        for p in PAPER {
            md.push_str(&format!(
                "| {} | {} | {} | {} | {} | {} | {} |\n",
                p.0,
                f(p.1),
                f(p.2),
                f(p.3),
                f(p.4),
                f(p.5),
                f(p.6)
            ));
        }
        let mut summary = Table::new(vec![
            ("map", Values::Str(rows.map.clone())),
            ("stage", Values::Str(rows.stage.clone())),
            ("metric", Values::Str(rows.metric.clone())),
            ("median_us", Values::F64(rows.median.clone())),
            ("p10_us", Values::F64(rows.p10.clone())),
            ("p90_us", Values::F64(rows.p90.clone())),
            ("n", Values::U64(rows.n.clone())),
            ("build_s", Values::F64(rows.build_s.clone())),
            ("bytes", Values::F64(rows.bytes.clone())),
            (
                "bytes_per_voxel",
                Values::F64(
                    rows.bytes
                        .iter()
                        .zip(&rows.map)
                        .map(|(b, m)| {
                            if m == "PC" {
                                f64::NAN
                            } else {
                                b / lattice.len() as f64
                            }
                        })
                        .collect(),
                ),
            ),
        ])
        .map_err(|e| e.to_string())?;
        summary.write(&out, "summary").map_err(|e| e.to_string())?;
        fif_report::table::write_atomic(&out.join("table.md"), md.as_bytes())
            .map_err(|e| e.to_string())?;
        println!("{md}");
        info.finish(&out, t0).map_err(|e| e.to_string())
    })
}
