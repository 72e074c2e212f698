//! The registration cache against fresh registrations on 500 planned views (issue 25, item 1):
//! a cached outcome must be the fresh one, whatever the order and batches the views come in.
//!
//! Reads the paper-like model `map_warehouse` made (`results/warehouse/paper-like/model.json`
//! names it), the first 500 camera poses of the committed paper-like RRT* runs on r2-a20 (in
//! sorted folder order), and plan_eval's registration options (`experiments/config/
//! plan_eval.toml`, the set's filter added). Pass A registers them in order without the cache;
//! pass B in reverse order, in batches of 7, through an empty cache; pass C again through it (all
//! read back). Every outcome field of B and C is compared with A's, floats by their bits. Writes
//! `results/registration/cache_check.md`.
//!
//! ```text
//! FIF_VENV=.venv cargo run --release -p fif-colmap --example registration_cache_check
//! ```
#![allow(clippy::unwrap_used)]

mod common;

use std::path::PathBuf;
use std::time::Instant;

use fif_colmap::{
    LandmarkFilter, Registration, RegistrationCache, RegistrationOptions, SfmModel, localize_views,
    localize_views_cached,
};
use fif_core::{PinholeCamera, Pose};
use fif_scene::{Condition, Scene};

const VIEWS: usize = 500;

/// Every outcome field, floats as bits (the time is the call's own and is left out).
fn outcome(r: &Registration) -> String {
    let b = |x: f64| x.to_bits();
    format!(
        "{} {:?} {} {} {} {} {} {} {:?} {} {}",
        r.registered,
        r.rejected_by,
        r.num_features,
        r.num_matches,
        r.num_inliers,
        b(r.inlier_ratio),
        r.num_inlier_points,
        r.num_model_images,
        r.estimate.map(|p| {
            let m = p.rotation.matrix();
            m.iter()
                .chain(p.translation.iter())
                .map(|v| v.to_bits())
                .collect::<Vec<_>>()
        }),
        b(r.position_error_m),
        b(r.rotation_error_deg)
    )
}

fn main() {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..");
    let pointer: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(root.join("results/warehouse/paper-like/model.json")).unwrap(),
    )
    .unwrap();
    let dir = root.join(pointer["dir"].as_str().unwrap());
    let model = SfmModel::load_cached(&dir, pointer["key"].as_str().unwrap())
        .expect("the paper-like model (run `just map-warehouse`)");
    let scene = Scene::warehouse_with(0, Condition::PaperLike);
    let cfg: toml::Value = toml::from_str(
        &std::fs::read_to_string(root.join("experiments/config/plan_eval.toml")).unwrap(),
    )
    .unwrap();
    let mut opts: RegistrationOptions = cfg["registration"].clone().try_into().unwrap();
    opts.landmark_filter = Some(LandmarkFilter::R2_A20);
    let views: Vec<Pose> = common::planned_poses(&root.join("results/planning/rrt/paper-like"), "")
        .into_iter()
        .take(VIEWS)
        .collect();
    assert_eq!(views.len(), VIEWS, "the committed runs hold fewer poses");
    let camera = PinholeCamera::default();
    let bridge = fif_colmap::open(0).unwrap();
    let scratch = std::env::temp_dir().join(format!("fif-cache-check-{}", std::process::id()));

    let t = Instant::now();
    let a = localize_views(
        &bridge,
        &model,
        &scene,
        &views,
        &camera,
        &opts,
        &scratch,
        &|_, _| {},
    )
    .unwrap();
    let secs_a = t.elapsed().as_secs_f64();

    let cache = RegistrationCache::new(scratch.join("cache"));
    let label = "warehouse-paper-like-0";
    let reversed: Vec<Pose> = views.iter().rev().copied().collect();
    let t = Instant::now();
    let mut b = Vec::new();
    let mut reused_b = 0;
    for chunk in reversed.chunks(7) {
        let (r, n) = localize_views_cached(
            &bridge, &model, &scene, label, chunk, &camera, &opts, &scratch, &cache,
        )
        .unwrap();
        b.extend(r);
        reused_b += n;
    }
    b.reverse();
    let secs_b = t.elapsed().as_secs_f64();
    let t = Instant::now();
    let (c, reused_c) = localize_views_cached(
        &bridge, &model, &scene, label, &views, &camera, &opts, &scratch, &cache,
    )
    .unwrap();
    let secs_c = t.elapsed().as_secs_f64();
    let _ = std::fs::remove_dir_all(&scratch);

    let same = |x: &[Registration]| {
        a.iter()
            .zip(x)
            .filter(|(p, q)| outcome(p) == outcome(q))
            .count()
    };
    let distinct = {
        let mut k: Vec<String> = views.iter().map(|p| format!("{p:?}")).collect();
        k.sort();
        k.dedup();
        k.len()
    };
    let registered = a.iter().filter(|r| r.registered).count();
    // Where B differs from A, and whether A itself gave one pose two outcomes.
    let mut notes = String::new();
    for (i, (p, q)) in a.iter().zip(&b).enumerate() {
        if outcome(p) != outcome(q) {
            notes.push_str(&format!(
                "- view {i}: A {} inliers of {} matches, {} features, {:?}; B {} of {}, {} features, {:?}\n",
                p.num_inliers, p.num_matches, p.num_features, p.rejected_by,
                q.num_inliers, q.num_matches, q.num_features, q.rejected_by
            ));
        }
    }
    let mut inconsistent = 0;
    for i in 0..views.len() {
        for j in 0..i {
            if format!("{:?}", views[i]) == format!("{:?}", views[j])
                && outcome(&a[i]) != outcome(&a[j])
            {
                inconsistent += 1;
                notes.push_str(&format!(
                    "- A registered views {j} and {i} (the same pose) differently: {} / {} inliers, {} / {} features\n",
                    a[j].num_inliers, a[i].num_inliers, a[j].num_features, a[i].num_features
                ));
                break;
            }
        }
    }
    let md = format!(
        "# The registration cache against fresh registrations\n\n\
         `cargo run --release -p fif-colmap --example registration_cache_check` (commit {}, {}):\n\
         the first {VIEWS} camera poses of the committed paper-like RRT* runs on r2-a20 ({distinct} \
         distinct; {registered} registered), plan_eval's options with the set's filter.\n\n\
         | pass | how | views from the cache | outcome identical to A | seconds |\n|---|---|---|---|---|\n\
         | A | in order, batches of {}, no cache | - | - | {secs_a:.1} |\n\
         | B | reversed, batches of 7, through an empty cache | {reused_b} (repeats) | {} of {VIEWS} | {secs_b:.1} |\n\
         | C | in order, one call, through the filled cache | {reused_c} | {} of {VIEWS} | {secs_c:.2} |\n",
        fif_report::provenance::git_revision(),
        bridge.pycolmap_version(),
        opts.batch,
        same(&b),
        same(&c),
    ) + &format!(
        "\nViews whose outcome differs ({inconsistent} repeated poses that pass A itself registered differently):\n\n{}",
        if notes.is_empty() {
            "- none\n".to_string()
        } else {
            notes
        }
    );
    let out = root.join("results/registration/cache_check.md");
    std::fs::write(&out, &md).unwrap();
    print!("{md}");
}
