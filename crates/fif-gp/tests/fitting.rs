//! Tests of the GP hyperparameter fit (Sec. IV "GP Regression").

#![allow(clippy::unwrap_used)]

use fif_core::Vector3;
use fif_core::visibility::{GpParams, golden_spiral_axes};
use fif_gp::*;
use nalgebra::{DMatrix, DVector};
use rand::rngs::StdRng;
use rand::{RngExt, SeedableRng};

fn targets(n: usize, u: Vector3) -> (Vec<Vector3>, Vec<f64>) {
    let axes = golden_spiral_axes(n);
    let y = sigmoid_targets(&axes, &u.normalize(), 15.0, 45.0);
    (axes, y)
}

/// `y = L z`, `z` standard normal (Box-Muller), `L L^T = K(l, s2) + noise I`.
fn gp_draw(axes: &[Vector3], l: f64, s2: f64, noise: f64, rng: &mut StdRng) -> Vec<f64> {
    let n = axes.len();
    let k = DMatrix::from_fn(n, n, |i, j| {
        s2 * (-(axes[i] - axes[j]).norm_squared() / (2.0 * l * l)).exp()
            + if i == j { noise } else { 0.0 }
    });
    let chol = k.cholesky().unwrap();
    let z = DVector::from_fn(n, |_, _| {
        let (u1, u2): (f64, f64) = (1.0 - rng.random::<f64>(), rng.random::<f64>());
        (-2.0 * u1.ln()).sqrt() * (2.0 * std::f64::consts::PI * u2).cos()
    });
    (chol.l() * z).iter().copied().collect()
}

#[test]
fn analytic_gradient_matches_central_finite_differences() {
    let mut rng = StdRng::seed_from_u64(7);
    let (axes, y_sig) = targets(30, Vector3::new(0.3, -0.2, 0.9));
    let y_gp = gp_draw(&axes, 0.5, 0.1, 1e-10, &mut rng);
    let h = 1e-5;
    for y in [&y_sig, &y_gp] {
        for (l, s2) in [
            (0.25, 0.05),
            (0.4, 0.1),
            (0.65, 0.1),
            (1.0, 0.5),
            (0.5, 3.0),
        ] {
            let (_, g) = log_marginal_likelihood(&axes, y, l, s2, 1e-10).unwrap();
            let f = |ll: f64, ls: f64| {
                log_marginal_likelihood(&axes, y, ll.exp(), ls.exp(), 1e-10)
                    .unwrap()
                    .0
            };
            let (a, b) = (l.ln(), s2.ln());
            let fd = [
                (f(a + h, b) - f(a - h, b)) / (2.0 * h),
                (f(a, b + h) - f(a, b - h)) / (2.0 * h),
            ];
            for i in 0..2 {
                let tol = 1e-5 * (1.0 + g[i].abs());
                assert!(
                    (fd[i] - g[i]).abs() < tol,
                    "l={l} s2={s2} component {i}: analytic {} vs fd {}",
                    g[i],
                    fd[i]
                );
            }
        }
    }
}

#[test]
fn log_marginal_likelihood_matches_the_dense_formula() {
    let (axes, y) = targets(20, Vector3::new(1.0, 0.5, -0.2));
    let (l, s2, noise) = (0.6, 0.2, 1e-6);
    let n = axes.len();
    let k = DMatrix::from_fn(n, n, |i, j| {
        s2 * (-(axes[i] - axes[j]).norm_squared() / (2.0 * l * l)).exp()
            + if i == j { noise } else { 0.0 }
    });
    let yv = DVector::from_column_slice(&y);
    let lu = k.clone().lu();
    let expect = -0.5 * yv.dot(&lu.solve(&yv).unwrap())
        - 0.5 * lu.determinant().ln()
        - 0.5 * n as f64 * (2.0 * std::f64::consts::PI).ln();
    let (v, _) = log_marginal_likelihood(&axes, &y, l, s2, noise).unwrap();
    assert!(
        (v - expect).abs() < 1e-8 * expect.abs().max(1.0),
        "{v} vs {expect}"
    );
}

#[test]
fn fit_recovers_the_length_scale_of_gp_samples() {
    let axes = golden_spiral_axes(70);
    let mut rng = StdRng::seed_from_u64(42);
    let mut ls = Vec::new();
    let mut vs = Vec::new();
    for _ in 0..20 {
        let y = gp_draw(&axes, 0.5, 0.1, 1e-10, &mut rng);
        let f = fit_one(&axes, &y, 1e-10).unwrap();
        ls.push(f.length_scale);
        vs.push(f.variance);
    }
    let mean_l = ls.iter().sum::<f64>() / ls.len() as f64;
    let med_s2 = quantile(&vs, 0.5);
    println!("GP draws l=0.5 s2=0.1: mean fitted l {mean_l:.4}, median fitted s2 {med_s2:.4}");
    assert!((mean_l - 0.5).abs() < 0.1, "mean fitted l {mean_l}: {ls:?}");
    assert!(
        med_s2 > 0.03 && med_s2 < 0.3,
        "median fitted s2 {med_s2}: {vs:?}"
    );
}

#[test]
fn fit_is_a_stationary_point_and_beats_the_starting_points() {
    for (n, u) in [
        (30, Vector3::new(0.3, -0.2, 0.9)),
        (70, Vector3::new(-1.0, 0.4, 0.1)),
        (150, Vector3::new(0.0, 0.0, 1.0)),
    ] {
        let (axes, y) = targets(n, u);
        let f = fit_one(&axes, &y, 1e-10).unwrap();
        let (v, g) = log_marginal_likelihood(&axes, &y, f.length_scale, f.variance, 1e-10).unwrap();
        let gn = g[0].hypot(g[1]);
        println!(
            "N_s={n}: l={:.5} s2={:.5} lml={v:.6} |grad|={gn:.2e} iters={} evals={}",
            f.length_scale, f.variance, f.iterations, f.evaluations
        );
        assert_eq!(v, f.lml);
        assert!(gn < 1e-5, "N_s={n}: gradient norm {gn} at the fit");
        assert!((gn - f.grad_norm).abs() <= 1e-12 + 1e-9 * gn);
        assert!(!f.at_bound);
        let mean = y.iter().sum::<f64>() / n as f64;
        let var_y = y.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / n as f64;
        for l0 in [0.2, 0.5, 1.0] {
            for s0 in [var_y, 0.1] {
                if let Ok((v0, _)) = log_marginal_likelihood(&axes, &y, l0, s0, 1e-10) {
                    assert!(v >= v0, "N_s={n}: start ({l0}, {s0}) has {v0} > fit {v}");
                }
            }
        }
        // independently of the analytic gradient: central differences of the value vanish too
        let h = 1e-4;
        let val = |dl: f64, ds: f64| {
            log_marginal_likelihood(
                &axes,
                &y,
                f.length_scale * dl.exp(),
                f.variance * ds.exp(),
                1e-10,
            )
            .unwrap()
            .0
        };
        let fd = [
            (val(h, 0.0) - val(-h, 0.0)) / (2.0 * h),
            (val(0.0, h) - val(0.0, -h)) / (2.0 * h),
        ];
        println!("   finite-difference gradient at the fit {fd:?}");
        assert!(fd[0].hypot(fd[1]) < 1e-3, "N_s={n}: fd gradient {fd:?}");
        // and it is a local maximum: any nearby point is worse
        for (dl, ds) in [(1.01, 1.0), (0.99, 1.0), (1.0, 1.01), (1.0, 0.99)] {
            let (vn, _) =
                log_marginal_likelihood(&axes, &y, f.length_scale * dl, f.variance * ds, 1e-10)
                    .unwrap();
            assert!(vn < v, "N_s={n}: neighbour ({dl}, {ds}) beats the fit");
        }
    }
}

#[test]
fn fitted_variance_is_the_closed_form_profile_optimum() {
    // with negligible noise, s2* = y^T K0^-1 y / N at the fitted l
    let (axes, y) = targets(50, Vector3::new(0.2, 0.9, -0.3));
    let f = fit_one(&axes, &y, 1e-10).unwrap();
    let n = axes.len();
    let l = f.length_scale;
    let k0 = DMatrix::from_fn(n, n, |i, j| {
        (-(axes[i] - axes[j]).norm_squared() / (2.0 * l * l)).exp()
    });
    let yv = DVector::from_column_slice(&y);
    let s2 = yv.dot(&k0.cholesky().unwrap().solve(&yv)) / n as f64;
    assert!(
        (s2 - f.variance).abs() < 1e-5 * s2,
        "{s2} vs {}",
        f.variance
    );
}

fn small_config(seed: u64) -> FitConfig {
    FitConfig {
        n_samples: 30,
        n_landmarks: 24,
        seed,
        ..FitConfig::default()
    }
}

#[test]
fn same_config_gives_identical_results_whatever_the_thread_count() {
    let a = fit(&small_config(3), None).unwrap();
    let one = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap();
    let b = one.install(|| fit(&small_config(3), None)).unwrap();
    assert_eq!(
        a.params.length_scale.to_bits(),
        b.params.length_scale.to_bits()
    );
    assert_eq!(a.params.variance.to_bits(), b.params.variance.to_bits());
    assert_eq!(a.per_landmark, b.per_landmark);
    assert_eq!(a, b);
}

#[test]
fn different_seed_changes_the_landmark_data() {
    assert_eq!(landmark_bearings(10, 1), landmark_bearings(10, 1));
    let (b1, b2) = (landmark_bearings(10, 1), landmark_bearings(10, 2));
    assert!(b1.iter().zip(&b2).all(|(a, b)| (a - b).norm() > 1e-9));
    assert!(b1.iter().all(|u| (u.norm() - 1.0).abs() < 1e-12));
    let (r1, r2) = (
        fit(&small_config(1), None).unwrap(),
        fit(&small_config(2), None).unwrap(),
    );
    assert!(
        r1.per_landmark
            .iter()
            .zip(&r2.per_landmark)
            .all(|(a, b)| a.length_scale != b.length_scale)
    );
}

#[test]
fn landmark_bearings_are_uniform_on_the_sphere() {
    let b = landmark_bearings(4000, 0);
    let mean: Vector3 = b.iter().sum::<Vector3>() / b.len() as f64;
    assert!(mean.norm() < 0.05, "{mean}");
    // E[z^2] = 1/3 for a uniform direction
    let ez2 = b.iter().map(|u| u.z * u.z).sum::<f64>() / b.len() as f64;
    assert!((ez2 - 1.0 / 3.0).abs() < 0.02, "{ez2}");
}

#[test]
fn quick_fit_length_scale_is_near_the_authors_value() {
    let cfg = FitConfig {
        n_samples: 30,
        n_landmarks: 40,
        ..FitConfig::default()
    };
    let calls = std::sync::atomic::AtomicUsize::new(0);
    let progress = |_d: usize, t: usize| {
        assert_eq!(t, 40);
        calls.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    };
    let r = fit(&cfg, Some(&progress)).unwrap();
    println!(
        "N_s=30, 40 landmarks: median l {:.4} (p25 {:.4}, p75 {:.4}), median s2 {:.4}; authors 0.646 / 0.1031; jittered {}",
        r.params.length_scale,
        r.length_scale_p25,
        r.length_scale_p75,
        r.params.variance,
        r.n_jittered
    );
    assert_eq!(calls.load(std::sync::atomic::Ordering::Relaxed), 40);
    assert!(
        r.params.length_scale > 0.4 && r.params.length_scale < 0.9,
        "{}",
        r.params.length_scale
    );
    assert!(r.params.variance > 0.02 && r.params.variance < 0.5);
    assert!(
        r.length_scale_p25 <= r.params.length_scale && r.params.length_scale <= r.length_scale_p75
    );
    assert_eq!(r.n_landmarks, 40);
    assert_eq!(r.per_landmark.len(), 40);
    assert!(r.max_grad_norm < 1e-5, "{}", r.max_grad_norm);
    assert_eq!(
        r.params.source.as_deref(),
        Some("fif-gp: median over 40 landmarks, seed 0")
    );
    // the median parameters build a working GP visibility model
    fif_core::GpVisibility::new(r.params.clone()).unwrap();
    serde_json::to_string(&r).unwrap();
}

#[test]
fn tiny_length_scales_do_not_break_the_fit() {
    let (axes, y) = targets(30, Vector3::new(0.3, -0.2, 0.9));
    let opts = FitOptions {
        min_length_scale: 1e-4,
        max_length_scale: 1e-2,
        ..FitOptions::default()
    };
    let f = fit_one_with(&axes, &y, 1e-10, &opts).unwrap();
    assert!(
        f.length_scale.is_finite() && f.variance.is_finite() && f.lml.is_finite(),
        "{f:?}"
    );
    assert!(f.length_scale >= 1e-4 * (1.0 - 1e-12) && f.length_scale <= 1e-2 * (1.0 + 1e-12));
    // K ~ s2 I there: the optimum variance is mean(y^2)
    let ms = y.iter().map(|v| v * v).sum::<f64>() / 30.0;
    assert!(
        (f.variance - ms).abs() < 1e-6 * ms,
        "{} vs {ms}",
        f.variance
    );
}

#[test]
fn huge_length_scales_need_and_report_jitter_without_failing() {
    let (axes, y) = targets(70, Vector3::new(0.3, -0.2, 0.9));
    let opts = FitOptions {
        min_length_scale: 5.0,
        max_length_scale: 50.0,
        ..FitOptions::default()
    };
    let f = fit_one_with(&axes, &y, 1e-10, &opts).unwrap();
    assert!(
        f.length_scale.is_finite() && f.variance.is_finite() && f.lml.is_finite(),
        "{f:?}"
    );
    assert!(f.jittered_evaluations > 0, "{f:?}");
    assert!(
        f.jitter > 0.0 && f.jitter <= MAX_RELATIVE_JITTER * (f.variance + 1e-10) * 1.0001,
        "{f:?}"
    );
    // the log marginal likelihood at such a length scale is still answered (jittered)
    let (v, g) = log_marginal_likelihood(&axes, &y, 40.0, 0.1, 1e-10).unwrap();
    assert!(v.is_finite() && g.iter().all(|x| x.is_finite()));
}

#[test]
fn nearly_duplicate_axes_do_not_panic_and_give_finite_fits() {
    let (mut axes, _) = targets(30, Vector3::z());
    let dup = (axes[3] + Vector3::new(1e-9, 0.0, 0.0)).normalize();
    axes.push(dup);
    axes.push(axes[10]);
    let y = sigmoid_targets(&axes, &Vector3::new(0.3, -0.2, 0.9).normalize(), 15.0, 45.0);
    for noise in [1e-10, 0.0] {
        let f = fit_one(&axes, &y, noise).unwrap();
        assert!(
            f.length_scale.is_finite() && f.variance.is_finite() && f.lml.is_finite(),
            "noise {noise}: {f:?}"
        );
        assert!(f.length_scale > 0.0 && f.variance > 0.0);
        if noise == 0.0 {
            assert!(
                f.jitter > 0.0,
                "an exact duplicate with no noise needs jitter: {f:?}"
            );
        }
    }
}

#[test]
fn bad_input_gives_errors() {
    let bad = |c: FitConfig| fit(&c, None).unwrap_err();
    let d = FitConfig {
        n_landmarks: 2,
        ..FitConfig::default()
    };
    for c in [
        FitConfig {
            n_samples: 0,
            ..d.clone()
        },
        FitConfig {
            n_samples: 1,
            ..d.clone()
        },
        FitConfig {
            n_landmarks: 0,
            ..d.clone()
        },
        FitConfig {
            k_s: f64::NAN,
            ..d.clone()
        },
        FitConfig {
            k_s: f64::INFINITY,
            ..d.clone()
        },
        FitConfig {
            k_s: -15.0,
            ..d.clone()
        },
        FitConfig {
            k_s: 0.0,
            ..d.clone()
        },
        FitConfig {
            hfov_deg: 0.0,
            ..d.clone()
        },
        FitConfig {
            hfov_deg: 180.0,
            ..d.clone()
        },
        FitConfig {
            hfov_deg: f64::NAN,
            ..d.clone()
        },
        FitConfig {
            noise: -1.0,
            ..d.clone()
        },
        FitConfig {
            noise: f64::NAN,
            ..d.clone()
        },
    ] {
        let e = bad(c.clone());
        assert!(matches!(e, GpFitError::InvalidInput { .. }), "{c:?}: {e}");
    }
    let (axes, y) = targets(10, Vector3::z());
    assert!(fit_one(&[], &[], 1e-10).is_err());
    assert!(fit_one(&axes, &y[..9], 1e-10).is_err());
    let mut ynan = y.clone();
    ynan[2] = f64::NAN;
    assert!(fit_one(&axes, &ynan, 1e-10).is_err());
    assert!(fit_one(&axes, &[0.0; 10], 1e-10).is_err());
    assert!(fit_one(&axes, &y, -1.0).is_err());
    let mut anan = axes.clone();
    anan[0].x = f64::NAN;
    assert!(fit_one(&anan, &y, 1e-10).is_err());
    for (l, s2) in [
        (0.0, 0.1),
        (-1.0, 0.1),
        (f64::NAN, 0.1),
        (0.5, 0.0),
        (0.5, f64::INFINITY),
    ] {
        assert!(
            log_marginal_likelihood(&axes, &y, l, s2, 1e-10).is_err(),
            "{l} {s2}"
        );
    }
    let opts = FitOptions {
        min_length_scale: 2.0,
        max_length_scale: 1.0,
        ..FitOptions::default()
    };
    assert!(fit_one_with(&axes, &y, 1e-10, &opts).is_err());
}

#[test]
fn write_params_round_trips_through_the_core_parser() {
    let dir = std::env::temp_dir().join(format!("fif-gp-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("gp_30.json");
    let p = GpParams {
        n_samples: 30,
        length_scale: 0.6,
        variance: 0.1,
        noise: 1e-10,
        k_s: 15.0,
        hfov_deg: 45.0,
        source: Some("fif-gp: test".into()),
    };
    write_params(&path, &p).unwrap();
    let text = std::fs::read_to_string(&path).unwrap();
    assert_eq!(GpParams::from_json(&text, "test").unwrap(), p);
    let bad = GpParams {
        length_scale: -1.0,
        ..p
    };
    assert!(write_params(&path, &bad).is_err());
    std::fs::remove_dir_all(&dir).unwrap();
}
