//! The FIM of one bearing-vector observation under the global perturbation
//! (eqs. `jac_f`, `jac_pose_global`, `fim_gaussian`, `global_fim_eq`).
//!
//! With `d = p_w - t_wc`, `n = |d|` and `B = [-I, [p_w]x]` (3x6),
//! `J^T J = B^T R_wc (I/n - p_c p_c^T/n^3)^2 R_cw B = B^T (I - d d^T / n^2) B / n^2`,
//! which contains no rotation: that is eq. `global_fim_eq`. So
//! `I_i = w (B^T B) - q g g^T` with `w = 1/(sigma^2 n^2)`, `q = w / n^2`, `g = B^T d`.

use nalgebra::{Matrix3, Matrix3x6};

use crate::sym6::{SYM6_LEN, Sym6};
use crate::{Matrix6, Point3, Vector3};

/// `B^T B` for `B = [-I, [p]x]`, packed. It depends only on the landmark.
#[inline(always)]
fn btb_packed(p: &Vector3) -> Sym6 {
    let (p1, p2, p3) = (p.x, p.y, p.z);
    let n2 = p1 * p1 + p2 * p2 + p3 * p3;
    [
        1.0,
        0.0,
        0.0,
        0.0,
        p3,
        -p2, // row 0
        1.0,
        0.0,
        -p3,
        0.0,
        p1, // row 1
        1.0,
        p2,
        -p1,
        0.0, // row 2
        n2 - p1 * p1,
        -p1 * p2,
        -p1 * p3, // row 3
        n2 - p2 * p2,
        -p2 * p3,     // row 4
        n2 - p3 * p3, // row 5
    ]
}

/// `g g^T` accumulated with weight `s` into `acc`.
#[inline(always)]
fn add_outer(acc: &mut Sym6, s: f64, g: &[f64; 6]) {
    let mut k = 0;
    for r in 0..6 {
        let sr = s * g[r];
        for c in r..6 {
            acc[k] += sr * g[c];
            k += 1;
        }
    }
}

/// `g = B^T d = [-d; -(p x d)]`.
#[inline(always)]
fn bt_times(p: &Vector3, d: &Vector3) -> [f64; 6] {
    let c = p.cross(d);
    [-d.x, -d.y, -d.z, -c.x, -c.y, -c.z]
}

/// The packed FIM `I_i` of landmark `p` seen from camera position `t`, with noise `sigma`
/// (`inv_sigma2 = 1/sigma^2`). Independent of the camera rotation (eq. `global_fim_eq`).
/// A landmark at the camera centre contributes nothing (its bearing is undefined).
#[inline(always)]
pub fn landmark_fim_packed(t: &Vector3, p: &Point3, inv_sigma2: f64) -> Sym6 {
    let d = p.coords - t;
    let n2 = d.norm_squared();
    if !crate::limits::far_enough(n2) {
        return [0.0; SYM6_LEN];
    }
    let w = inv_sigma2 / n2;
    let q = w / n2;
    let mut out = btb_packed(&p.coords);
    for v in out.iter_mut() {
        *v *= w;
    }
    add_outer(&mut out, -q, &bt_times(&p.coords, &d));
    out
}

/// Landmarks per block in the batched kernels.
const BLOCK: usize = 8;

/// The packed FIMs of many landmarks (`px[i], py[i], pz[i]`) seen from `t`, as an `L x 21`
/// column-major matrix with leading dimension `ld`: `out[k * ld + i]` is entry `k` of `I_i`.
/// Same arithmetic as [`landmark_fim_packed`], computed in blocks of landmarks so that the
/// compiler vectorises across landmarks.
pub fn landmark_fims_batch(
    t: &Vector3,
    px: &[f64],
    py: &[f64],
    pz: &[f64],
    inv_sigma2: f64,
    out: &mut [f64],
    ld: usize,
) {
    crate::simd::dispatch(
        #[inline(always)]
        || fims_batch_kernel(t, px, py, pz, inv_sigma2, out, ld),
    )
}

#[inline(always)]
fn fims_batch_kernel(
    t: &Vector3,
    px: &[f64],
    py: &[f64],
    pz: &[f64],
    inv_sigma2: f64,
    out: &mut [f64],
    ld: usize,
) {
    let l = px.len();
    let (py, pz) = (&py[..l], &pz[..l]);
    let mut i0 = 0;
    while i0 < l {
        let nb = BLOCK.min(l - i0);
        let mut blk = [[0.0f64; BLOCK]; SYM6_LEN];
        // Branch-free across the block so that it vectorises across landmarks.
        for b in 0..BLOCK {
            let i = (i0 + b).min(l - 1);
            let (x, y, z) = (px[i], py[i], pz[i]);
            let (dx, dy, dz) = (x - t.x, y - t.y, z - t.z);
            let n2 = dx * dx + dy * dy + dz * dz;
            let w = if n2 > 0.0 { inv_sigma2 / n2 } else { 0.0 };
            let q = if n2 > 0.0 { w / n2 } else { 0.0 };
            let pv = Vector3::new(x, y, z);
            let g = bt_times(&pv, &Vector3::new(dx, dy, dz));
            let btb = btb_packed(&pv);
            for k in 0..SYM6_LEN {
                let (r, c) = crate::sym6::SYM6_ENTRIES[k];
                blk[k][b] = w * btb[k] - q * g[r] * g[c];
            }
        }
        for k in 0..SYM6_LEN {
            out[k * ld + i0..k * ld + i0 + nb].copy_from_slice(&blk[k][..nb]);
        }
        i0 += nb;
    }
}

/// `Tr(I_i)` of many landmarks: `w (3 + 2|p|^2) - q (n^2 + |p x d|^2)` (the traces of
/// `w B^T B` and `q g g^T`).
pub fn landmark_fim_traces_batch(
    t: &Vector3,
    px: &[f64],
    py: &[f64],
    pz: &[f64],
    inv_sigma2: f64,
    out: &mut [f64],
) {
    let l = px.len();
    let (py, pz, out) = (&py[..l], &pz[..l], &mut out[..l]);
    for i in 0..l {
        let (x, y, z) = (px[i], py[i], pz[i]);
        let (dx, dy, dz) = (x - t.x, y - t.y, z - t.z);
        let n2 = dx * dx + dy * dy + dz * dz;
        let w = if n2 > 0.0 { inv_sigma2 / n2 } else { 0.0 };
        let q = if n2 > 0.0 { w / n2 } else { 0.0 };
        let (cx, cy, cz) = (y * dz - z * dy, z * dx - x * dz, x * dy - y * dx);
        out[i] = w * (3.0 + 2.0 * (x * x + y * y + z * z)) - q * (n2 + cx * cx + cy * cy + cz * cz);
    }
}

/// The derivatives `d I_i / d t_j`, `j = 0, 1, 2`, of [`landmark_fim_packed`] with respect to the
/// camera position.
pub fn landmark_fim_position_jacobian(t: &Vector3, p: &Point3, inv_sigma2: f64) -> [Sym6; 3] {
    let d = p.coords - t;
    let n2 = d.norm_squared();
    let mut out = [[0.0; SYM6_LEN]; 3];
    if !crate::limits::far_enough(n2) {
        return out;
    }
    let q = inv_sigma2 / (n2 * n2);
    let btb = btb_packed(&p.coords);
    let g = bt_times(&p.coords, &d);
    for j in 0..3 {
        // dw/dt_j = 2 d_j q ; dq/dt_j = 4 d_j q / n^2 ; dg/dt_j = h = [e_j; p x e_j]
        let dw = 2.0 * d[j] * q;
        let dq = 4.0 * d[j] * q / n2;
        let mut e = Vector3::zeros();
        e[j] = 1.0;
        let pe = p.coords.cross(&e);
        let h = [e.x, e.y, e.z, pe.x, pe.y, pe.z];
        let o = &mut out[j];
        let mut k = 0;
        for r in 0..6 {
            for c in r..6 {
                o[k] = dw * btb[k] - dq * g[r] * g[c] - q * (g[r] * h[c] + h[r] * g[c]);
                k += 1;
            }
        }
    }
    out
}

/// The bearing Jacobian `J = (I/n - p_c p_c^T/n^3) R_cw [-I, [p_w]x]` of eq. `jac_pose_global`,
/// written out literally (for tests and for users who need `J` itself).
pub fn bearing_jacobian(r_wc: &Matrix3<f64>, t: &Vector3, p: &Point3) -> Matrix3x6<f64> {
    let r_cw = r_wc.transpose();
    let pc = r_cw * (p.coords - t);
    let n = pc.norm();
    let dfdp = Matrix3::identity() / n - pc * pc.transpose() / (n * n * n);
    let mut b = Matrix3x6::zeros();
    b.fixed_view_mut::<3, 3>(0, 0)
        .copy_from(&(-Matrix3::identity()));
    b.fixed_view_mut::<3, 3>(0, 3)
        .copy_from(&p.coords.cross_matrix());
    dfdp * r_cw * b
}

/// `J^T J / sigma^2` from [`bearing_jacobian`], as a full matrix.
pub fn landmark_fim_from_jacobian(
    r_wc: &Matrix3<f64>,
    t: &Vector3,
    p: &Point3,
    sigma: f64,
) -> Matrix6 {
    let j = bearing_jacobian(r_wc, t, p);
    j.transpose() * j / (sigma * sigma)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sym6::unpack;
    use nalgebra::Rotation3;

    #[test]
    fn packed_fim_equals_literal_jacobian_product() {
        let r = Rotation3::from_euler_angles(0.3, -1.1, 2.0);
        let t = Vector3::new(0.4, -0.2, 1.0);
        let p = Point3::new(2.0, 1.5, -0.7);
        let lit = landmark_fim_from_jacobian(r.matrix(), &t, &p, 0.5);
        let packed = unpack(&landmark_fim_packed(&t, &p, 4.0));
        assert!(
            (lit - packed).norm() <= 1e-12 * lit.norm(),
            "{lit} vs {packed}"
        );
    }

    #[test]
    fn batched_fims_and_traces_equal_the_single_landmark_kernel() {
        let t = Vector3::new(0.4, -0.2, 1.0);
        let pts: Vec<Point3> = (0..13)
            .map(|i| {
                Point3::new(
                    i as f64 * 0.7 - 3.0,
                    (i * i) as f64 * 0.1 - 2.0,
                    1.5 - i as f64 * 0.3,
                )
            })
            .collect();
        let (px, py, pz): (Vec<f64>, Vec<f64>, Vec<f64>) = (
            pts.iter().map(|p| p.x).collect(),
            pts.iter().map(|p| p.y).collect(),
            pts.iter().map(|p| p.z).collect(),
        );
        let ld = 16;
        let mut out = vec![0.0; ld * SYM6_LEN];
        let mut tr = vec![0.0; 13];
        landmark_fims_batch(&t, &px, &py, &pz, 2.0, &mut out, ld);
        landmark_fim_traces_batch(&t, &px, &py, &pz, 2.0, &mut tr);
        for (i, p) in pts.iter().enumerate() {
            let f = landmark_fim_packed(&t, p, 2.0);
            for k in 0..SYM6_LEN {
                assert!(
                    (out[k * ld + i] - f[k]).abs() <= 1e-15 * (1.0 + f[k].abs()),
                    "{i} {k}"
                );
            }
            assert!((tr[i] - crate::sym6::trace(&f)).abs() < 1e-12 * tr[i].abs());
        }
    }

    #[test]
    fn position_jacobian_matches_central_differences() {
        let t = Vector3::new(0.4, -0.2, 1.0);
        let p = Point3::new(2.0, 1.5, -0.7);
        let jac = landmark_fim_position_jacobian(&t, &p, 1.0);
        let h = 1e-6;
        for j in 0..3 {
            let mut e = Vector3::zeros();
            e[j] = h;
            let fp = landmark_fim_packed(&(t + e), &p, 1.0);
            let fm = landmark_fim_packed(&(t - e), &p, 1.0);
            for k in 0..SYM6_LEN {
                let fd = (fp[k] - fm[k]) / (2.0 * h);
                assert!(
                    (fd - jac[j][k]).abs() < 1e-6 * (1.0 + fd.abs()),
                    "j={j} k={k}: {fd} vs {}",
                    jac[j][k]
                );
            }
        }
    }
}
