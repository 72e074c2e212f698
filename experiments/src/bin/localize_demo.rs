//! `just localize-demo`: the COLMAP bridge on the small room. Maps the room from a survey with
//! known poses, renders new views (and one facing the plain wall), registers them and prints
//! the registration, inliers and pose errors per view.

use std::path::PathBuf;
use std::time::Instant;

use clap::Parser;
use fif_colmap::mapping::heading_pose;
use fif_colmap::{
    LandmarkFilter, MappingConfig, RegistrationOptions, exploration_poses, localize_views,
    map_from_known_poses,
};
use fif_core::{PinholeCamera, Vector3};
use fif_experiments::{CommonArgs, load_config, run, write_summary};
use fif_report::table::Values;
use fif_report::{RunInfo, Table};
use fif_scene::Scene;
use serde::{Deserialize, Serialize};

#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
struct Config {
    scene_seed: u64,
    colmap_seed: u64,
    cache_dir: PathBuf,
    mapping: MappingConfig,
    registration: RegistrationOptions,
}

impl Default for Config {
    fn default() -> Self {
        Self {
            scene_seed: 5,
            colmap_seed: 0,
            cache_dir: PathBuf::from("out/cache/room-map"),
            mapping: MappingConfig::room(),
            registration: RegistrationOptions::default(),
        }
    }
}

fn main() -> std::process::ExitCode {
    run(|| {
        let args = CommonArgs::parse();
        let cfg: Config = load_config(args.config.as_deref())?;
        let t0 = Instant::now();
        let info = RunInfo::start("localize_demo", &cfg, cfg.colmap_seed, args.quick);
        let out = args.out_dir("localize_demo");
        let fe = |e: fif_report::ReportError| e.to_string();
        let bridge = fif_colmap::open(cfg.colmap_seed).map_err(|e| e.to_string())?;
        let scene = Scene::room(cfg.scene_seed);
        let camera = PinholeCamera::default();
        let poses = exploration_poses(&scene, &cfg.mapping).map_err(|e| e.to_string())?;
        println!(
            "room (seed {}): mapping {} views with pycolmap {}",
            cfg.scene_seed,
            poses.len(),
            bridge.pycolmap_version()
        );
        let model = map_from_known_poses(
            &bridge,
            &scene,
            &format!("room-{}", cfg.scene_seed),
            &poses,
            &camera,
            &cfg.mapping,
            &cfg.cache_dir,
            &|s| println!("  {s}"),
        )
        .map_err(|e| e.to_string())?;
        let mut dist: Vec<f64> = model
            .landmarks
            .iter()
            .map(|l| scene.signed_distance(&l.position.coords).abs())
            .collect();
        dist.sort_by(f64::total_cmp);
        println!(
            "  {} landmarks ({} r2-a20), median distance to the true surfaces {:.2} mm; {} of {} pairs verified",
            model.landmarks.len(),
            LandmarkFilter::R2_A20.apply(&model.landmarks).len(),
            1e3 * fif_experiments::quantile(&dist, 0.5),
            model.num_verified_pairs,
            model.num_pairs
        );
        let names = ["centre", "corner", "across", "low", "plain wall"];
        let queries = vec![
            heading_pose(Vector3::new(2.0, 2.0, 1.5), 0.4, -0.1),
            heading_pose(Vector3::new(3.9, 3.1, 1.2), 2.5, -0.2),
            heading_pose(Vector3::new(2.6, 1.8, 1.6), 4.2, 0.0),
            heading_pose(Vector3::new(3.2, 2.9, 0.9), 5.5, -0.3),
            heading_pose(Vector3::new(5.5, 2.5, 1.5), 0.0, 0.0),
        ];
        let regs = localize_views(
            &bridge,
            &model,
            &scene,
            &queries,
            &camera,
            &cfg.registration,
            &out.join("views"),
            &|_, _| {},
        )
        .map_err(|e| e.to_string())?;
        let mut table = Table::new(vec![
            ("view", Values::Str(names.map(String::from).to_vec())),
            (
                "registered",
                Values::Str(
                    regs.iter()
                        .map(|r| if r.registered { "yes" } else { "no" }.to_string())
                        .collect(),
                ),
            ),
            (
                "features",
                Values::U64(regs.iter().map(|r| r.num_features as u64).collect()),
            ),
            (
                "matches",
                Values::U64(regs.iter().map(|r| r.num_matches as u64).collect()),
            ),
            (
                "inliers",
                Values::U64(regs.iter().map(|r| r.num_inliers as u64).collect()),
            ),
            (
                "position_error_mm",
                Values::F64(regs.iter().map(|r| 1e3 * r.position_error_m).collect()),
            ),
            (
                "rotation_error_deg",
                Values::F64(regs.iter().map(|r| r.rotation_error_deg).collect()),
            ),
        ])
        .map_err(fe)?;
        write_summary(&mut table, &out, 3)?;
        info.finish(&out, t0).map_err(fe)
    })
}
