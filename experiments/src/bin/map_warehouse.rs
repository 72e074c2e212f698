//! The warehouse map of Sec. VI-B: a survey of rendered views with known poses, mapped by COLMAP
//! (SIFT, spatial pair matching, triangulation from the known poses), then the landmark sets
//! `r2-a20` and `r1-a30` (paper: 3470 and 1445 landmarks in its Unreal warehouse) written as
//! `results/warehouse/<set>.csv` for the planners, with a summary table and a top view.
//!
//! The model is cached under `cache_dir` by a key of its inputs: a rerun reuses it.

use std::path::PathBuf;
use std::time::Instant;

use clap::Parser;
use fif_colmap::{LandmarkFilter, MappingConfig, exploration_poses, map_from_known_poses};
use fif_core::PinholeCamera;
use fif_experiments::{CommonArgs, load_config, run, write_summary};
use fif_report::table::Values;
use fif_report::{RunInfo, Table};
use fif_scene::Scene;
use serde::{Deserialize, Serialize};

#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
struct Config {
    scene_seed: u64,
    filters: Vec<String>,
    cache_dir: PathBuf,
    colmap_seed: u64,
    mapping: MappingConfig,
}

impl Default for Config {
    fn default() -> Self {
        Self {
            scene_seed: 0,
            filters: vec!["r2-a20".into(), "r1-a30".into()],
            cache_dir: PathBuf::from("out/cache/warehouse-map"),
            colmap_seed: 0,
            mapping: MappingConfig::default(),
        }
    }
}

/// The paper's landmark count for a set, when it reports one.
fn paper_count(name: &str) -> Option<f64> {
    match name {
        "r2-a20" => Some(3470.0),
        "r1-a30" => Some(1445.0),
        _ => None,
    }
}

fn main() -> std::process::ExitCode {
    run(|| {
        let args = CommonArgs::parse();
        let mut cfg: Config = load_config(args.config.as_deref())?;
        if args.quick {
            // A CI-sized survey: a coarse grid at one height.
            cfg.mapping.spacing = cfg.mapping.spacing.max(10.0);
            cfg.mapping.rows = vec![2.0, 10.5, 19.0, 27.0];
            cfg.mapping.heights = vec![2.0];
            cfg.mapping.headings = cfg.mapping.headings.min(4);
            cfg.mapping.pair_max_distance = cfg.mapping.pair_max_distance.max(10.0);
            cfg.mapping.pair_max_angle_deg = cfg.mapping.pair_max_angle_deg.max(90.0);
            cfg.cache_dir = cfg.cache_dir.join("quick");
        }
        let filters = cfg
            .filters
            .iter()
            .map(|s| {
                LandmarkFilter::parse(s)
                    .ok_or_else(|| format!("filters: '{s}' is not r<px>-a<deg> (e.g. r2-a20)"))
            })
            .collect::<Result<Vec<_>, _>>()?;
        let t0 = Instant::now();
        let info = RunInfo::start("map_warehouse", &cfg, cfg.colmap_seed, args.quick);
        let out = args.out_dir("warehouse");
        let fe = |e: fif_report::ReportError| e.to_string();
        let bridge = fif_colmap::open(cfg.colmap_seed).map_err(|e| e.to_string())?;
        let scene = Scene::warehouse(cfg.scene_seed);
        let poses = exploration_poses(&scene, &cfg.mapping).map_err(|e| e.to_string())?;
        println!(
            "warehouse (seed {}): {} survey views, pycolmap {}",
            cfg.scene_seed,
            poses.len(),
            bridge.pycolmap_version()
        );
        let model = map_from_known_poses(
            &bridge,
            &scene,
            &format!("warehouse-{}", cfg.scene_seed),
            &poses,
            &PinholeCamera::default(),
            &cfg.mapping,
            &cfg.cache_dir,
            &|s| println!("  {s}"),
        )
        .map_err(|e| e.to_string())?;
        std::fs::create_dir_all(&out).map_err(|e| format!("{}: {e}", out.display()))?;
        let (mut names, mut counts, mut paper) = (Vec::new(), Vec::new(), Vec::new());
        for (f, name) in filters.iter().zip(&cfg.filters) {
            let set = f.apply(&model.landmarks);
            let path = out.join(format!("{name}.csv"));
            fif_colmap::write_landmarks_csv(&path, &set).map_err(|e| e.to_string())?;
            println!("  {name}: {} landmarks -> {}", set.len(), path.display());
            names.push(name.clone());
            counts.push(set.len() as u64);
            paper.push(paper_count(name).unwrap_or(f64::NAN));
        }
        names.push("all".into());
        counts.push(model.landmarks.len() as u64);
        paper.push(f64::NAN);
        let n = names.len();
        let mut summary = Table::new(vec![
            ("set", Values::Str(names)),
            ("landmarks", Values::U64(counts)),
            ("paper_landmarks", Values::F64(paper)),
            ("views", Values::U64(vec![model.num_images as u64; n])),
            ("pairs", Values::U64(vec![model.num_pairs as u64; n])),
            (
                "verified_pairs",
                Values::U64(vec![model.num_verified_pairs as u64; n]),
            ),
            ("render_s", Values::F64(vec![model.render_seconds; n])),
            ("colmap_s", Values::F64(vec![model.colmap_seconds; n])),
        ])
        .map_err(fe)?;
        write_summary(&mut summary, &out, 1)?;
        // Where the model lives, for the localization of planned motions (plan_eval).
        let pointer = serde_json::json!({ "dir": model.dir, "key": model.key });
        fif_core::io::write_atomic(&out.join("model.json"), pointer.to_string().as_bytes())
            .map_err(|e| e.to_string())?;
        info.finish(&out, t0).map_err(fe)
    })
}
