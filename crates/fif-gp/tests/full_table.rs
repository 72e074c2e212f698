//! The full protocol for every shipped `N_s` (1000 landmarks, seed 0), next to the authors'
//! published GPy fits. Slow: run with
//! `cargo test --release -p fif-gp --test full_table -- --ignored --nocapture`.
//! With `FIF_GP_WRITE_DIR` set, also writes `gp_N.json` (the core's parameter-file format) there.
//! `FIF_GP_LANDMARKS` overrides the landmark count.

#![allow(clippy::unwrap_used)]

use std::time::Instant;

use fif_gp::{FitConfig, fit, write_params};

/// (N_s, length scale, variance) of the authors' fits (fov 45, k_s 15, median over 1000
/// landmarks).
const AUTHORS: [(usize, f64, f64); 6] = [
    (30, 0.646, 0.1031),
    (50, 0.481, 0.0776),
    (70, 0.452, 0.0740),
    (100, 0.389, 0.0587),
    (120, 0.365, 0.0538),
    (150, 0.348, 0.0508),
];

#[test]
#[ignore = "slow: the full 1000-landmark fit for six N_s"]
fn full_fit_table_against_the_authors() {
    let n_landmarks = std::env::var("FIF_GP_LANDMARKS")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(1000);
    let out = std::env::var_os("FIF_GP_WRITE_DIR").map(std::path::PathBuf::from);
    println!(
        "| N_s | median l | l p25-p75 | authors l | median s2 | s2 p25-p75 | authors s2 | jittered | at bound | max |grad| | time (s) |"
    );
    println!("|---|---|---|---|---|---|---|---|---|---|---|");
    for (n, al, av) in AUTHORS {
        let cfg = FitConfig {
            n_samples: n,
            n_landmarks,
            seed: 0,
            ..FitConfig::default()
        };
        let t = Instant::now();
        let r = fit(&cfg, None).unwrap();
        let secs = t.elapsed().as_secs_f64();
        println!(
            "| {n} | {:.4} | {:.4}-{:.4} | {al:.3} | {:.4} | {:.4}-{:.4} | {av:.4} | {} | {} | {:.1e} | {secs:.1} |",
            r.params.length_scale,
            r.length_scale_p25,
            r.length_scale_p75,
            r.params.variance,
            r.variance_p25,
            r.variance_p75,
            r.n_jittered,
            r.n_at_bound,
            r.max_grad_norm,
        );
        assert!((r.params.length_scale / al - 1.0).abs() < 0.1, "N_s={n}");
        assert!((r.params.variance / av - 1.0).abs() < 0.15, "N_s={n}");
        assert!(r.max_grad_norm < 1e-4, "N_s={n}");
        if let Some(dir) = &out {
            write_params(&dir.join(format!("gp_{n}.json")), &r.params).unwrap();
        }
    }
}
