//! The visibility-model figures: `sigmoid_vis` (eq. `sigmoid_vis_func` for several k_s),
//! `quad_approx_eg` (eq. `quad_vis_approx` for several v_alpha and alpha), `sim_quad_vis` (the two
//! quadratics of the simulation), `1st_order_poly` (p = 1 of eq. `poly_vis_approx`), and the GP
//! (eq. `gp_vis_approx`) and monotone-polynomial fits against the sigmoid. The fit errors are
//! written as data (`results/visibility_models/summary.csv`).

use std::time::Instant;

use clap::Parser;
use fif_core::visibility::{QuadraticVisibility, fit_monotone_polynomial, sigmoid_visibility};
use fif_core::{GpVisibility, Vector3, VisibilityApprox};
use fif_experiments::{CommonArgs, load_config, run};
use fif_report::table::Values;
use fif_report::{RunInfo, Series, Table, line_chart};
use nalgebra::{Rotation3, Unit};
use serde::{Deserialize, Serialize};

#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
struct Config {
    k_s: Vec<f64>,
    v_alpha: Vec<f64>,
    alpha_deg: Vec<f64>,
    gp_samples: Vec<usize>,
    poly_orders: Vec<usize>,
    points: usize,
}

impl Default for Config {
    fn default() -> Self {
        Self {
            k_s: vec![5.0, 10.0, 15.0, 30.0, 60.0],
            v_alpha: vec![0.3, 0.5, 0.8],
            alpha_deg: vec![30.0, 45.0, 60.0],
            gp_samples: vec![30, 70, 150],
            poly_orders: vec![2, 4, 8],
            points: 361,
        }
    }
}

fn binary(theta_deg: f64, alpha_deg: f64) -> f64 {
    if theta_deg <= alpha_deg { 1.0 } else { 0.0 }
}

fn main() -> std::process::ExitCode {
    run(|| {
        let args = CommonArgs::parse();
        let cfg: Config = load_config(args.config.as_deref())?;
        let t0 = Instant::now();
        let info = RunInfo::start("visibility_models", &cfg, 0, args.quick);
        let out = args.out_dir("visibility_models");
        let fig = &args.figures;
        let n = cfg.points.max(2);
        let thetas: Vec<f64> = (0..n).map(|i| 180.0 * i as f64 / (n - 1) as f64).collect();
        let fe = |e: fif_report::ReportError| e.to_string();
        let ca = 45f64.to_radians().cos();

        // sigmoid_vis
        let mut s: Vec<Series> = cfg
            .k_s
            .iter()
            .map(|&k| Series {
                name: format!("k_s = {k}"),
                points: thetas
                    .iter()
                    .map(|&t| (t, sigmoid_visibility(t.to_radians().cos(), ca, k)))
                    .collect(),
            })
            .collect();
        s.push(Series {
            name: "binary (alpha = 45 deg)".into(),
            points: thetas.iter().map(|&t| (t, binary(t, 45.0))).collect(),
        });
        line_chart(
            &fig.join("sigmoid_vis"),
            "Sigmoid visibility (eq. sigmoid_vis_func), alpha = 45 deg",
            "theta (deg)",
            "visibility",
            &s,
        )
        .map_err(fe)?;

        // quad_approx_eg: left, several v_alpha at 45 deg; right, several alpha at v_alpha 0.5.
        let quad = |alpha: f64, va: f64| -> Result<Vec<(f64, f64)>, String> {
            let q = QuadraticVisibility::new(alpha.to_radians(), va).map_err(|e| e.to_string())?;
            Ok(thetas
                .iter()
                .map(|&t| (t, q.eval_cos(t.to_radians().cos())))
                .collect())
        };
        let mut left = Vec::new();
        for &va in &cfg.v_alpha {
            left.push(Series {
                name: format!("v_alpha = {va}"),
                points: quad(45.0, va)?,
            });
        }
        left.push(Series {
            name: "binary".into(),
            points: thetas.iter().map(|&t| (t, binary(t, 45.0))).collect(),
        });
        line_chart(
            &fig.join("quad_approx_eg_valpha"),
            "Quadratic visibility, alpha = 45 deg, varying v_alpha",
            "theta (deg)",
            "visibility",
            &left,
        )
        .map_err(fe)?;
        let mut right = Vec::new();
        for &a in &cfg.alpha_deg {
            right.push(Series {
                name: format!("alpha = {a} deg"),
                points: quad(a, 0.5)?,
            });
        }
        line_chart(
            &fig.join("quad_approx_eg_alpha"),
            "Quadratic visibility, v_alpha = 0.5, varying alpha",
            "theta (deg)",
            "visibility",
            &right,
        )
        .map_err(fe)?;
        // sim_quad_vis: the two used in the simulation, 90 deg FoV.
        let sim = vec![
            Series {
                name: "v_alpha = 0.5".into(),
                points: quad(45.0, 0.5)?,
            },
            Series {
                name: "v_alpha = 0.8".into(),
                points: quad(45.0, 0.8)?,
            },
            Series {
                name: "binary".into(),
                points: thetas.iter().map(|&t| (t, binary(t, 45.0))).collect(),
            },
        ];
        line_chart(
            &fig.join("sim_quad_vis"),
            "Quadratic visibility in the simulation (90 deg FoV)",
            "theta (deg)",
            "visibility",
            &sim,
        )
        .map_err(fe)?;
        // 1st_order_poly: v = 0.5 cos + 0.5 against binary visibilities of several FoVs.
        let mut lin = vec![Series {
            name: "0.5 cos(theta) + 0.5".into(),
            points: thetas
                .iter()
                .map(|&t| (t, 0.5 * t.to_radians().cos() + 0.5))
                .collect(),
        }];
        for &a in &cfg.alpha_deg {
            lin.push(Series {
                name: format!("binary, alpha = {a} deg"),
                points: thetas.iter().map(|&t| (t, binary(t, a))).collect(),
            });
        }
        line_chart(
            &fig.join("1st_order_poly"),
            "First-order polynomial visibility (p = 1)",
            "theta (deg)",
            "visibility",
            &lin,
        )
        .map_err(fe)?;

        // GP and polynomial fits against the sigmoid (k_s = 15, alpha = 45 deg). The GP is a
        // function of the optical axis: evaluate it along a great circle away from the bearing.
        let u = Vector3::new(0.3, -0.2, 0.93).normalize();
        let perp = Unit::new_normalize(u.cross(&Vector3::x()));
        let (mut f_name, mut f_rms, mut f_max) = (vec![], vec![], vec![]);
        let target: Vec<(f64, f64)> = thetas
            .iter()
            .map(|&t| (t, sigmoid_visibility(t.to_radians().cos(), ca, 15.0)))
            .collect();
        let mut fits = vec![Series {
            name: "sigmoid k_s = 15".into(),
            points: target.clone(),
        }];
        for &ns in &cfg.gp_samples {
            let gp = GpVisibility::shipped(ns).map_err(|e| e.to_string())?;
            let pts: Vec<(f64, f64)> = thetas
                .iter()
                .map(|&t| {
                    (
                        t,
                        gp.visibility(&(Rotation3::from_axis_angle(&perp, t.to_radians()) * u), &u),
                    )
                })
                .collect();
            let err: Vec<f64> = pts.iter().zip(&target).map(|(a, b)| a.1 - b.1).collect();
            f_name.push(format!("gp:{ns}"));
            f_rms.push((err.iter().map(|e| e * e).sum::<f64>() / err.len() as f64).sqrt());
            f_max.push(err.iter().fold(0.0f64, |m, e| m.max(e.abs())));
            fits.push(Series {
                name: format!("GP, N_s = {ns}"),
                points: pts,
            });
        }
        for &p in &cfg.poly_orders {
            let fit =
                fit_monotone_polynomial(p, 45f64.to_radians(), 15.0).map_err(|e| e.to_string())?;
            let pts: Vec<(f64, f64)> = thetas
                .iter()
                .map(|&t| (t, fit.polynomial.eval_cos(t.to_radians().cos())))
                .collect();
            f_name.push(format!("poly:{p} ({:?})", fit.method));
            f_rms.push(fit.rms_error);
            f_max.push(fit.max_error);
            fits.push(Series {
                name: format!("monotone poly, p = {p}"),
                points: pts,
            });
        }
        line_chart(
            &fig.join("visibility_fits"),
            "GP and polynomial fits of the sigmoid (k_s = 15, alpha = 45 deg)",
            "theta (deg)",
            "visibility",
            &fits,
        )
        .map_err(fe)?;
        let mut t = Table::new(vec![
            ("model", Values::Str(f_name)),
            ("rms_error", Values::F64(f_rms)),
            ("max_error", Values::F64(f_max)),
        ])
        .map_err(fe)?;
        t.write(&out, "summary").map_err(fe)?;
        println!("{}", t.to_markdown(4));
        info.finish(&out, t0).map_err(fe)
    })
}
