//! Perception-aware trajectory optimisation (Sec. VI-B-2 of the paper, after Burri et al. IROS
//! 2015 / `mav_trajectory_generation` with the information potential of Sec. V-B added).
//!
//! ## Parametrisation
//! A 4-DoF flat output `(x, y, z, psi)` as [`crate::polynomial`] piecewise polynomials over
//! `N` equal segments (paper: 5 segments, 10 s): position of order 10 (degree 9, minimum snap),
//! yaw of order 6 (degree 5, minimum yaw acceleration). **Fixed**: at the start and the goal
//! vertex, the position (resp. yaw) and all its higher end derivatives, which are zero
//! (velocity, acceleration, jerk, snap; yaw rate and yaw acceleration): rest to rest.
//! **Free** (the optimisation variables `x`): every end derivative of every intermediate vertex,
//! the joint positions included (position orders 0..4, yaw orders 0..2), i.e.
//! `(N - 1) (3 * 5 + 3)` = 72 variables for 5 segments, stacked `[d_p(x); d_p(y); d_p(z);
//! d_p(psi)]`. The initial guess is the closed-form unconstrained optimum of Richter et al.
//! (optionally through given joint positions, which are then freed).
//!
//! ## Cost
//! `J = w_p J_snap + w_psi J_yaw + w_c sum_k c_col(p_k) |v_k| h + w_i sum_k c_FIM(s(T_wc,k)) |v_k| h`
//! with `J_snap`, `J_yaw` the closed-form quadratic costs `d^T R d`, `c_col` the collision
//! potential ([`crate::collision`]), `c_FIM` the information potential (eq. `info_pot_cost`,
//! [`fif_core::potential::InfoPotential`]), `s` the information metric of the camera pose
//! `T_wc,k = T_wb,k T_bc` at the samples `t_k = k h`, `k = 0..n`, `h ~ 0.1 s`. The body
//! attitude comes from differential flatness ([`crate::flatness`]), the camera from the fixed
//! [`CameraMount`].
//!
//! ## Gradient
//! Analytic: `x` -> coefficients is linear (`c = c_0 + L_p d_p`), so each sample's position,
//! velocity, acceleration and yaw are linear in `x` with precomputed rows; the collision
//! gradient is the signed-distance gradient; the information gradient pulls the metric's
//! camera-pose gradient back to the body ([`CameraMount::body_gradient`]) and then through the
//! flatness map to `(a, psi)` ([`crate::flatness::Attitude::dtheta_dflat`]); `|v|` contributes
//! `c v / |v| h`.

use std::time::Instant;

use fif_core::potential::InfoPotential;
use fif_core::{MetricValue, Pose};
use fif_scene::Scene;
use nalgebra::{DVector, Rotation3, Vector3};

use crate::collision::CollisionPotential;
use crate::error::{PlanError, Result};
use crate::flatness::{GRAVITY, attitude};
use crate::lbfgs::{IterationRecord, LbfgsOptions, Termination, minimize};
use crate::mount::CameraMount;
use crate::polynomial::{PiecewisePolynomial, PolynomialSpec, UnconstrainedQp, basis};

/// A flat state at rest: position (m) and yaw (rad).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct FlatState {
    /// Body position (m, world).
    pub position: [f64; 3],
    /// Yaw (rad, about world z).
    pub yaw: f64,
}

/// A start-to-goal problem.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct TrajProblem {
    /// The start (at rest).
    pub start: FlatState,
    /// The goal (at rest). Its yaw is unwrapped to within `pi` of the start's.
    pub goal: FlatState,
    /// Joint positions for the initial guess only (empty: the unconstrained minimum-snap
    /// trajectory; else exactly `N - 1` positions, fixed in the initial QP, free afterwards).
    #[serde(default)]
    pub via: Vec<[f64; 3]>,
}

/// Optimisation parameters (defaults: the original set-up, see the module docs).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct TrajOptParams {
    /// Number of segments `N`.
    pub n_segments: usize,
    /// Total duration (s), split equally.
    pub duration: f64,
    /// Position polynomial (order 10, minimum snap).
    pub position: PolynomialSpec,
    /// Yaw polynomial (order 6, minimum acceleration).
    pub yaw: PolynomialSpec,
    /// Weight of the position dynamics (snap) cost.
    pub w_position: f64,
    /// Weight of the yaw dynamics (acceleration) cost.
    pub w_yaw: f64,
    /// Weight of the collision potential integral.
    pub w_collision: f64,
    /// Weight of the information potential integral.
    pub w_information: f64,
    /// Sampling interval of the integral costs (s).
    pub sample_dt: f64,
    /// The collision potential.
    pub collision: CollisionPotential,
    /// Gravity (m/s^2) for the attitude.
    pub gravity: f64,
    /// The solver.
    pub lbfgs: LbfgsOptions,
}

impl Default for TrajOptParams {
    fn default() -> Self {
        Self {
            n_segments: 5,
            duration: 10.0,
            position: PolynomialSpec::POSITION,
            yaw: PolynomialSpec::YAW,
            w_position: 0.01,
            w_yaw: 2.0,
            w_collision: 2e4,
            w_information: 2.0,
            sample_dt: 0.1,
            collision: CollisionPotential::default(),
            gravity: GRAVITY,
            lbfgs: LbfgsOptions::default(),
        }
    }
}

fn invalid(what: &str, value: impl ToString, why: &str) -> PlanError {
    PlanError::InvalidParameter {
        what: what.into(),
        value: value.to_string(),
        why: why.into(),
    }
}

impl TrajOptParams {
    /// Checks the parameters.
    pub fn validate(&self) -> Result<()> {
        if self.n_segments == 0 {
            return Err(invalid("segments", 0, "need >= 1"));
        }
        if !(self.duration.is_finite() && self.duration > 0.0) {
            return Err(invalid("duration", self.duration, "must be finite and > 0"));
        }
        if !(self.sample_dt.is_finite() && self.sample_dt > 0.0 && self.sample_dt <= self.duration)
        {
            return Err(invalid(
                "sample interval",
                self.sample_dt,
                "must be in (0, duration]",
            ));
        }
        for (w, v) in [
            ("w_position", self.w_position),
            ("w_yaw", self.w_yaw),
            ("w_collision", self.w_collision),
            ("w_information", self.w_information),
        ] {
            if !(v.is_finite() && v >= 0.0) {
                return Err(invalid(w, v, "must be finite and >= 0"));
            }
        }
        if !(self.gravity.is_finite() && self.gravity > 0.0) {
            return Err(invalid("gravity", self.gravity, "must be finite and > 0"));
        }
        self.collision.validate()
    }
}

/// The information metric of a camera pose with its gradient (position and left rotation, the
/// `fif_core` conventions).
pub type MetricFn<'a> = dyn Fn(&Pose) -> fif_core::error::Result<MetricValue> + Sync + 'a;

/// The information term: a metric on camera poses and its potential (threshold `eps`).
#[derive(Clone, Copy)]
pub struct InfoTerm<'a> {
    /// `c_FIM` with its threshold.
    pub potential: InfoPotential,
    /// `s(T_wc)` with its gradient. A non-finite value (e.g. the "No Info" map's `+inf`) costs 0.
    pub metric: &'a MetricFn<'a>,
}

impl<'a> InfoTerm<'a> {
    /// The term for threshold `epsilon` (`k_q = 100 / eps^2`) and `metric`.
    pub fn new(epsilon: f64, metric: &'a MetricFn<'a>) -> Result<Self> {
        Ok(Self {
            potential: InfoPotential::new(epsilon)?,
            metric,
        })
    }
}

/// The cost terms (unweighted) and the weighted total.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize, serde::Deserialize)]
pub struct CostTerms {
    /// `J_snap = sum_dims d^T R d` (position).
    pub position_dynamics: f64,
    /// `J_yaw` (yaw acceleration).
    pub yaw_dynamics: f64,
    /// `sum_k c_col(p_k) |v_k| h`.
    pub collision: f64,
    /// `sum_k c_FIM(s_k) |v_k| h`.
    pub information: f64,
    /// The weighted sum.
    pub total: f64,
}

/// A row `r` and offset `o` with `q(t_k) = r . d_p + o` for one dimension and derivative.
#[derive(Debug, Clone)]
struct LinearRow {
    row: DVector<f64>,
    offset: f64,
}

impl LinearRow {
    fn eval(&self, d: &nalgebra::DVectorView<'_, f64>) -> f64 {
        self.row.dot(d) + self.offset
    }
}

#[derive(Debug, Clone)]
struct SampleRows {
    /// `[dim][derivative 0..2]`.
    pos: [[LinearRow; 3]; 3],
    yaw: LinearRow,
}

/// The objective of the trajectory optimisation over the free derivatives (module docs).
pub struct TrajectoryCost<'a> {
    params: TrajOptParams,
    mount: CameraMount,
    scene: &'a Scene,
    info: Option<InfoTerm<'a>>,
    qp: [UnconstrainedQp; 4],
    offsets: [usize; 5],
    samples: Vec<SampleRows>,
    h: f64,
    problem: TrajProblem,
}

fn rest_vertex(value: f64, k: usize) -> Vec<Option<f64>> {
    (0..k)
        .map(|j| Some(if j == 0 { value } else { 0.0 }))
        .collect()
}

impl<'a> TrajectoryCost<'a> {
    /// Sets the problem up (QPs, sample rows); `info = None` leaves the information term out.
    pub fn new(
        problem: &TrajProblem,
        params: &TrajOptParams,
        mount: CameraMount,
        scene: &'a Scene,
        info: Option<InfoTerm<'a>>,
    ) -> Result<Self> {
        params.validate()?;
        let yaws = [problem.start.yaw, problem.goal.yaw];
        let mut all = problem
            .start
            .position
            .iter()
            .chain(&problem.goal.position)
            .chain(&yaws);
        if all.any(|v| !v.is_finite()) {
            return Err(invalid("start/goal", "non-finite", "must be finite"));
        }
        let n = params.n_segments;
        if !problem.via.is_empty() && problem.via.len() != n - 1 {
            return Err(invalid(
                "via positions",
                problem.via.len(),
                "need none or one per intermediate vertex (segments - 1)",
            ));
        }
        if problem.via.iter().flatten().any(|v| !v.is_finite()) {
            return Err(invalid("via position", "non-finite", "must be finite"));
        }
        let times = vec![params.duration / n as f64; n];
        let goal_yaw = unwrap_near(problem.goal.yaw, problem.start.yaw);
        let make = |spec: PolynomialSpec, a: f64, b: f64| {
            let k = spec.n_end_derivatives();
            let mut v = vec![rest_vertex(a, k)];
            v.extend((1..n).map(|_| vec![None; k]));
            v.push(rest_vertex(b, k));
            UnconstrainedQp::new(spec, &times, &v)
        };
        let (s, g) = (problem.start.position, problem.goal.position);
        let qp = [
            make(params.position, s[0], g[0])?,
            make(params.position, s[1], g[1])?,
            make(params.position, s[2], g[2])?,
            make(params.yaw, problem.start.yaw, goal_yaw)?,
        ];
        let mut offsets = [0; 5];
        for i in 0..4 {
            offsets[i + 1] = offsets[i] + qp[i].n_free();
        }
        let n_samples = (params.duration / params.sample_dt).round().max(1.0) as usize;
        let h = params.duration / n_samples as f64;
        let seg_t = params.duration / n as f64;
        let row = |q: &UnconstrainedQp, t: f64, j: usize| -> LinearRow {
            let nc = q.spec().n_coeffs;
            let s = ((t / seg_t).floor() as usize).min(n - 1);
            let tau = ((t - s as f64 * seg_t) / seg_t).clamp(0.0, 1.0);
            let b = basis(nc, tau, j) * seg_t.powi(-(j as i32));
            let (c0, lp) = q.coefficient_map();
            LinearRow {
                row: lp.rows(s * nc, nc).transpose() * &b,
                offset: b.dot(&c0.rows(s * nc, nc)),
            }
        };
        let samples = (0..=n_samples)
            .map(|k| {
                let t = k as f64 * h;
                SampleRows {
                    pos: std::array::from_fn(|d| std::array::from_fn(|j| row(&qp[d], t, j))),
                    yaw: row(&qp[3], t, 0),
                }
            })
            .collect();
        Ok(Self {
            params: *params,
            mount,
            scene,
            info,
            qp,
            offsets,
            samples,
            h,
            problem: problem.clone(),
        })
    }

    /// Number of optimisation variables.
    pub fn n_variables(&self) -> usize {
        self.offsets[4]
    }

    /// The sample times `t_k = k h` of the integral costs.
    pub fn sample_times(&self) -> Vec<f64> {
        (0..self.samples.len()).map(|k| k as f64 * self.h).collect()
    }

    /// The per-dimension QPs `(x, y, z, yaw)`.
    pub fn qps(&self) -> &[UnconstrainedQp; 4] {
        &self.qp
    }

    fn part(&self, x: &DVector<f64>, i: usize) -> DVector<f64> {
        x.rows(self.offsets[i], self.offsets[i + 1] - self.offsets[i])
            .into_owned()
    }

    /// The initial guess: per dimension the closed-form optimum `d_p* = -R_pp^-1 R_fp^T d_f`,
    /// through the problem's `via` joint positions when given.
    pub fn initial_guess(&self) -> Result<DVector<f64>> {
        let mut x = DVector::zeros(self.n_variables());
        for i in 0..4 {
            let d = if i < 3 && !self.problem.via.is_empty() {
                let q = &self.qp[i];
                let k = q.spec().n_end_derivatives();
                let (s, g) = (
                    self.problem.start.position[i],
                    self.problem.goal.position[i],
                );
                let mut v = vec![rest_vertex(s, k)];
                for via in &self.problem.via {
                    let mut vv = vec![None; k];
                    vv[0] = Some(via[i]);
                    v.push(vv);
                }
                v.push(rest_vertex(g, k));
                let through = UnconstrainedQp::new(q.spec(), q.segment_times(), &v)?;
                let vals = through.vertex_values(&through.optimum_free()?)?;
                q.free_from_vertices(&vals)?
            } else {
                self.qp[i].optimum_free()?
            };
            x.rows_mut(self.offsets[i], d.len()).copy_from(&d);
        }
        Ok(x)
    }

    /// The trajectory of the variables `x`.
    pub fn trajectory(&self, x: &DVector<f64>) -> Result<FlatTrajectory> {
        self.check(x)?;
        Ok(FlatTrajectory {
            position: [
                self.qp[0].polynomial(&self.part(x, 0))?,
                self.qp[1].polynomial(&self.part(x, 1))?,
                self.qp[2].polynomial(&self.part(x, 2))?,
            ],
            yaw: self.qp[3].polynomial(&self.part(x, 3))?,
        })
    }

    fn check(&self, x: &DVector<f64>) -> Result<()> {
        if x.len() != self.n_variables() {
            return Err(invalid(
                "variables",
                x.len(),
                &format!("expected {}", self.n_variables()),
            ));
        }
        if x.iter().any(|v| !v.is_finite()) {
            return Err(invalid("variables", "non-finite", "must be finite"));
        }
        Ok(())
    }

    /// The cost terms at `x`.
    pub fn cost(&self, x: &DVector<f64>) -> Result<CostTerms> {
        Ok(self.cost_and_gradient(x)?.0)
    }

    /// The cost terms and the analytic gradient of the weighted total at `x`.
    pub fn cost_and_gradient(&self, x: &DVector<f64>) -> Result<(CostTerms, DVector<f64>)> {
        self.check(x)?;
        let p = &self.params;
        let mut grad = DVector::zeros(self.n_variables());
        let mut terms = CostTerms::default();
        for i in 0..4 {
            let d = self.part(x, i);
            let c = self.qp[i].cost(&d)?;
            let w = if i < 3 { p.w_position } else { p.w_yaw };
            if i < 3 {
                terms.position_dynamics += c;
            } else {
                terms.yaw_dynamics += c;
            }
            let g = self.qp[i].cost_gradient(&d)? * w;
            grad.rows_mut(self.offsets[i], d.len()).copy_from(&g);
        }
        let views: Vec<_> = (0..4)
            .map(|i| x.rows(self.offsets[i], self.offsets[i + 1] - self.offsets[i]))
            .collect();
        let h = self.h;
        for s in &self.samples {
            let q = |d: usize, j: usize| s.pos[d][j].eval(&views[d]);
            let pos = Vector3::new(q(0, 0), q(1, 0), q(2, 0));
            let vel = Vector3::new(q(0, 1), q(1, 1), q(2, 1));
            let speed = vel.norm();
            if speed <= 1e-12 {
                // Zero weight and a non-differentiable |v|: the sample adds nothing (only the
                // rest states at the ends reach it).
                continue;
            }
            let dspeed = vel / speed;
            // dJ/dp, dJ/dv, dJ/da (weighted), dJ/dpsi.
            let mut gp = Vector3::zeros();
            let mut gv = Vector3::zeros();
            let mut ga = Vector3::zeros();
            let mut gyaw = 0.0;
            if p.w_collision > 0.0 {
                let (c, dc) = p.collision.at(self.scene, &pos);
                terms.collision += c * speed * h;
                gp += p.w_collision * speed * h * dc;
                gv += p.w_collision * c * h * dspeed;
            }
            if let Some(info) = self.info.as_ref().filter(|_| p.w_information > 0.0) {
                let acc = Vector3::new(q(0, 2), q(1, 2), q(2, 2));
                let yaw = s.yaw.eval(&views[3]);
                let att = attitude(&acc, yaw, p.gravity)?;
                let camera = self.mount.camera_pose(&att.r_wb, &pos);
                let mv = (info.metric)(&camera)?;
                if mv.value.is_finite() {
                    let c = info.potential.cost(mv.value);
                    let dc = info.potential.derivative(mv.value);
                    terms.information += c * speed * h;
                    gv += p.w_information * c * h * dspeed;
                    if dc != 0.0 {
                        let (d_pos, d_rot) = self.mount.body_gradient(&att.r_wb, &mv);
                        let k = p.w_information * speed * h * dc;
                        gp += k * d_pos;
                        for j in 0..3 {
                            ga[j] += k * d_rot.dot(&att.dtheta_dflat[j]);
                        }
                        gyaw += k * d_rot.dot(&att.dtheta_dflat[3]);
                    }
                } else if mv.value.is_nan() {
                    return Err(invalid("information metric", "NaN", "must not be NaN"));
                }
            }
            for d in 0..3 {
                let off = self.offsets[d];
                let len = self.offsets[d + 1] - off;
                let mut g = grad.rows_mut(off, len);
                g.axpy(gp[d], &s.pos[d][0].row, 1.0);
                g.axpy(gv[d], &s.pos[d][1].row, 1.0);
                g.axpy(ga[d], &s.pos[d][2].row, 1.0);
            }
            if gyaw != 0.0 {
                let off = self.offsets[3];
                let len = self.offsets[4] - off;
                grad.rows_mut(off, len).axpy(gyaw, &s.yaw.row, 1.0);
            }
        }
        terms.total = p.w_position * terms.position_dynamics
            + p.w_yaw * terms.yaw_dynamics
            + p.w_collision * terms.collision
            + p.w_information * terms.information;
        Ok((terms, grad))
    }

    /// Runs L-BFGS from `x0`.
    pub fn optimize_from(&self, x0: DVector<f64>) -> Result<TrajOptResult> {
        let initial_cost = self.cost(&x0)?;
        let initial = self.trajectory(&x0)?;
        let t0 = Instant::now();
        let res = minimize(
            |x: &DVector<f64>| {
                self.cost_and_gradient(x)
                    .map(|(t, g)| (t.total, g))
                    .map_err(|e| e.to_string())
            },
            x0,
            &self.params.lbfgs,
        )
        .map_err(|e: String| invalid("trajectory optimisation", e, "the solver failed"))?;
        let time_s = t0.elapsed().as_secs_f64();
        Ok(TrajOptResult {
            trajectory: self.trajectory(&res.x)?,
            initial,
            final_cost: self.cost(&res.x)?,
            initial_cost,
            iterations: res.iterations,
            evaluations: res.evaluations,
            termination: res.termination,
            time_s,
            log: res.log,
            x: res.x,
        })
    }
}

/// `a + 2 pi k` nearest to `reference`.
fn unwrap_near(a: f64, reference: f64) -> f64 {
    let tau = std::f64::consts::TAU;
    a - tau * ((a - reference) / tau).round()
}

/// The optimiser's result.
#[derive(Debug, Clone)]
pub struct TrajOptResult {
    /// The optimised trajectory.
    pub trajectory: FlatTrajectory,
    /// The initial guess.
    pub initial: FlatTrajectory,
    /// The optimised free derivatives.
    pub x: DVector<f64>,
    /// Cost terms of the initial guess.
    pub initial_cost: CostTerms,
    /// Cost terms of the result.
    pub final_cost: CostTerms,
    /// L-BFGS iterations.
    pub iterations: usize,
    /// Objective evaluations.
    pub evaluations: usize,
    /// Why the solver stopped.
    pub termination: Termination,
    /// Optimisation wall time (s), set-up and initial guess excluded.
    pub time_s: f64,
    /// Per-iteration log.
    pub log: Vec<IterationRecord>,
}

/// Optimises `problem` from the closed-form initial guess (module docs).
pub fn optimize_trajectory(
    problem: &TrajProblem,
    params: &TrajOptParams,
    mount: CameraMount,
    scene: &Scene,
    info: Option<InfoTerm<'_>>,
) -> Result<TrajOptResult> {
    let cost = TrajectoryCost::new(problem, params, mount, scene, info)?;
    cost.optimize_from(cost.initial_guess()?)
}

/// A 4-DoF flat trajectory `(x, y, z, psi)(t)`.
#[derive(Debug, Clone, PartialEq)]
pub struct FlatTrajectory {
    /// `x(t), y(t), z(t)`.
    pub position: [PiecewisePolynomial; 3],
    /// `psi(t)`.
    pub yaw: PiecewisePolynomial,
}

/// One sample of a trajectory.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrajectorySample {
    /// Time (s).
    pub t: f64,
    /// Body position.
    pub position: Vector3<f64>,
    /// Yaw (rad).
    pub yaw: f64,
    /// Body attitude from differential flatness.
    pub r_wb: Rotation3<f64>,
    /// Camera pose `T_wc`.
    pub camera: Pose,
}

impl FlatTrajectory {
    /// Duration (s).
    pub fn duration(&self) -> f64 {
        self.position[0].duration()
    }

    /// The `j`-th derivative of the position at `t`.
    pub fn derivative(&self, t: f64, j: usize) -> Vector3<f64> {
        Vector3::from_fn(|d, _| self.position[d].eval(t, j))
    }

    /// The position at `t`.
    pub fn position_at(&self, t: f64) -> Vector3<f64> {
        self.derivative(t, 0)
    }

    /// The yaw at `t`.
    pub fn yaw_at(&self, t: f64) -> f64 {
        self.yaw.eval(t, 0)
    }

    /// The sample at `t` (attitude from flatness, camera through `mount`).
    pub fn sample(&self, t: f64, mount: &CameraMount, gravity: f64) -> Result<TrajectorySample> {
        let position = self.position_at(t);
        let yaw = self.yaw_at(t);
        let att = attitude(&self.derivative(t, 2), yaw, gravity)?;
        Ok(TrajectorySample {
            t,
            position,
            yaw,
            r_wb: att.r_wb,
            camera: mount.camera_pose(&att.r_wb, &position),
        })
    }

    /// Samples at `t = k dt`, `k = 0..=round(duration / dt)` (the last at the duration).
    pub fn samples(
        &self,
        dt: f64,
        mount: &CameraMount,
        gravity: f64,
    ) -> Result<Vec<TrajectorySample>> {
        if !(dt.is_finite() && dt > 0.0) {
            return Err(invalid("sample interval", dt, "must be finite and > 0"));
        }
        let n = (self.duration() / dt).round().max(1.0) as usize;
        let h = self.duration() / n as f64;
        (0..=n)
            .map(|k| self.sample(k as f64 * h, mount, gravity))
            .collect()
    }

    /// Path length, summed over `n` straight pieces.
    pub fn length(&self, n: usize) -> f64 {
        let n = n.max(1);
        let d = self.duration();
        (0..n)
            .map(|k| {
                (self.position_at((k + 1) as f64 * d / n as f64)
                    - self.position_at(k as f64 * d / n as f64))
                .norm()
            })
            .sum()
    }

    /// The smallest signed distance of the body centre to `scene` over the samples every `dt`.
    pub fn min_clearance(&self, scene: &Scene, dt: f64) -> f64 {
        let n = (self.duration() / dt.max(1e-6)).round().max(1.0) as usize;
        (0..=n)
            .map(|k| {
                scene.signed_distance(&self.position_at(k as f64 * self.duration() / n as f64))
            })
            .fold(f64::INFINITY, f64::min)
    }
}
