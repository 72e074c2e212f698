//! The point-cloud (PC) map with the exact pinhole visibility: the ground truth and the baseline
//! (eqs. `vis_fim`, `exact_vis_func`). One tight pass over a contiguous landmark array, no
//! allocation per query.

use crate::camera::PinholeCamera;
use crate::error::Result;
use crate::fim::landmark_fim_position_jacobian;
use crate::information_map::{FimWithGradient, InformationMap};
use crate::pose::Pose;
use crate::predicate::{AllLandmarks, LandmarkSelector};
use crate::sym6::{SYM6_LEN, Sym6, axpy, unpack};
use crate::{Matrix6, Point3, Vector3};

/// The exact FIM `sum_i v(T, p_i) I_i` with the binary pinhole visibility `v`, over the landmarks
/// a position-only `selector` admits (e.g. [`crate::DistanceRange`] for min/max distance).
#[derive(Debug, Clone)]
pub struct PointCloudMap<P: LandmarkSelector = AllLandmarks> {
    landmarks: Vec<Point3>,
    camera: PinholeCamera,
    selector: P,
    sigma: f64,
}

/// Running sums from which the packed FIM is assembled (see [`PointCloudMap::fim`]).
#[derive(Default)]
struct Sums {
    s0: f64,
    s1: [f64; 3],
    s2: [f64; 6],
    g: Sym6,
}

impl<P: LandmarkSelector> PointCloudMap<P> {
    /// A point-cloud map. Errors on an empty landmark set or an invalid camera.
    pub fn new(
        landmarks: Vec<Point3>,
        camera: PinholeCamera,
        selector: P,
        sigma: f64,
    ) -> Result<Self> {
        crate::limits::check_landmarks(&landmarks)?;
        crate::limits::check_sigma(sigma)?;
        camera.validate()?;
        Ok(Self {
            landmarks,
            camera,
            selector,
            sigma,
        })
    }

    /// The landmarks.
    pub fn landmarks(&self) -> &[Point3] {
        &self.landmarks
    }

    /// The camera.
    pub fn camera(&self) -> &PinholeCamera {
        &self.camera
    }

    /// Calls `f(i, landmark, d = p - t)` for every landmark visible from `pose`.
    #[inline(always)]
    fn for_each_visible(&self, pose: &Pose, mut f: impl FnMut(usize, &Point3, &Vector3)) {
        let m = pose.rotation.matrix();
        let (c0, c1, c2) = (m.column(0), m.column(1), m.column(2));
        let t = pose.translation;
        for (i, p) in self.landmarks.iter().enumerate() {
            let d = p.coords - t;
            let z = c2.dot(&d);
            if z <= 0.0 || !crate::limits::far_enough(d.norm_squared()) {
                continue;
            }
            if !self.camera.sees(c0.dot(&d), c1.dot(&d), z) || !self.selector.admits(&t, i, p) {
                continue;
            }
            f(i, p, &d);
        }
    }

    fn sums(&self, pose: &Pose) -> Sums {
        crate::simd::dispatch(
            #[inline(always)]
            || self.sums_kernel(pose),
        )
    }

    #[inline(always)]
    fn sums_kernel(&self, pose: &Pose) -> Sums {
        let inv_s2 = 1.0 / (self.sigma * self.sigma);
        let mut s = Sums::default();
        self.for_each_visible(pose, |_, p, d| {
            let n2 = d.norm_squared();
            if !crate::limits::far_enough(n2) {
                return;
            }
            let w = inv_s2 / n2;
            let q = w / n2;
            let (x, y, z) = (p.x, p.y, p.z);
            s.s0 += w;
            s.s1[0] += w * x;
            s.s1[1] += w * y;
            s.s1[2] += w * z;
            s.s2[0] += w * x * x;
            s.s2[1] += w * x * y;
            s.s2[2] += w * x * z;
            s.s2[3] += w * y * y;
            s.s2[4] += w * y * z;
            s.s2[5] += w * z * z;
            let c = p.coords.cross(d);
            let g = [-d.x, -d.y, -d.z, -c.x, -c.y, -c.z];
            let mut k = 0;
            for r in 0..6 {
                let qr = q * g[r];
                for cc in r..6 {
                    s.g[k] += qr * g[cc];
                    k += 1;
                }
            }
        });
        s
    }

    /// The packed exact FIM: `sum w_i B_i^T B_i - sum q_i g_i g_i^T` (see [`crate::fim`]), with
    /// the `B^T B` part assembled from the moments `sum w`, `sum w p`, `sum w p p^T`.
    fn packed(&self, pose: &Pose) -> Sym6 {
        let s = self.sums(pose);
        let [sx, sy, sz] = s.s1;
        let [xx, xy, xz, yy, yz, zz] = s.s2;
        let btb: Sym6 = [
            s.s0,
            0.0,
            0.0,
            0.0,
            sz,
            -sy, //
            s.s0,
            0.0,
            -sz,
            0.0,
            sx, //
            s.s0,
            sy,
            -sx,
            0.0, //
            yy + zz,
            -xy,
            -xz, //
            xx + zz,
            -yz, //
            xx + yy,
        ];
        let mut out = [0.0; SYM6_LEN];
        for k in 0..SYM6_LEN {
            out[k] = btb[k] - s.g[k];
        }
        out
    }

    /// Number of landmarks visible from `pose`.
    pub fn visible_count(&self, pose: &Pose) -> usize {
        let mut n = 0;
        self.for_each_visible(pose, |_, _, _| n += 1);
        n
    }
}

impl<P: LandmarkSelector> InformationMap for PointCloudMap<P> {
    fn fim(&self, pose: &Pose) -> Result<Matrix6> {
        Ok(unpack(&self.packed(pose)))
    }

    /// The position derivative holds the visible set fixed (the exact visibility is a step
    /// function: the PC metric jumps where a landmark crosses the image border, which is what the
    /// paper's differentiable approximations avoid). The rotation derivative is therefore zero
    /// almost everywhere (eq. `global_fim_eq`).
    fn fim_with_gradient(&self, pose: &Pose) -> Result<FimWithGradient> {
        let inv_s2 = 1.0 / (self.sigma * self.sigma);
        let t = pose.translation;
        let mut dp = [[0.0; SYM6_LEN]; 3];
        self.for_each_visible(pose, |_, p, _| {
            let j = landmark_fim_position_jacobian(&t, p, inv_s2);
            for a in 0..3 {
                axpy(&mut dp[a], 1.0, &j[a]);
            }
        });
        Ok(FimWithGradient {
            fim: unpack(&self.packed(pose)),
            dt_wc: dp.map(|m| unpack(&m)),
            dtheta: [Matrix6::zeros(); 3],
        })
    }

    fn trace(&self, pose: &Pose) -> Result<f64> {
        // Tr(B^T B) = 3 + 2|p|^2 and Tr(g g^T) = |d|^2 + |p x d|^2.
        let inv_s2 = 1.0 / (self.sigma * self.sigma);
        let mut tr = 0.0;
        self.for_each_visible(pose, |_, p, d| {
            let n2 = d.norm_squared();
            if n2 > 0.0 {
                let w = inv_s2 / n2;
                tr += w * (3.0 + 2.0 * p.coords.norm_squared())
                    - w / n2 * (n2 + p.coords.cross(d).norm_squared());
            }
        });
        Ok(tr)
    }
}
