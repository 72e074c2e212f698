//! Packed storage of symmetric 6x6 matrices: 21 upper-triangle entries, row-major.

use crate::Matrix6;

/// Number of unique entries of a symmetric 6x6 matrix.
pub const SYM6_LEN: usize = 21;

/// `(row, col)` of each packed entry, row-major upper triangle.
pub const SYM6_ENTRIES: [(usize, usize); SYM6_LEN] = {
    let mut out = [(0usize, 0usize); SYM6_LEN];
    let mut k = 0;
    let mut r = 0;
    while r < 6 {
        let mut c = r;
        while c < 6 {
            out[k] = (r, c);
            k += 1;
            c += 1;
        }
        r += 1;
    }
    out
};

/// Packed index of entry `(r, c)` (either order).
pub const SYM6_INDEX: [[usize; 6]; 6] = {
    let mut out = [[0usize; 6]; 6];
    let mut k = 0;
    while k < SYM6_LEN {
        let (r, c) = SYM6_ENTRIES[k];
        out[r][c] = k;
        out[c][r] = k;
        k += 1;
    }
    out
};

/// A packed symmetric 6x6 matrix.
pub type Sym6 = [f64; SYM6_LEN];

/// Unpacks to a full symmetric matrix.
pub fn unpack(p: &Sym6) -> Matrix6 {
    let mut m = Matrix6::zeros();
    for (k, &(r, c)) in SYM6_ENTRIES.iter().enumerate() {
        m[(r, c)] = p[k];
        m[(c, r)] = p[k];
    }
    m
}

/// Packs the upper triangle of `m` (assumed symmetric).
pub fn pack(m: &Matrix6) -> Sym6 {
    let mut p = [0.0; SYM6_LEN];
    for (k, &(r, c)) in SYM6_ENTRIES.iter().enumerate() {
        p[k] = m[(r, c)];
    }
    p
}

/// Trace of a packed matrix.
pub fn trace(p: &Sym6) -> f64 {
    (0..6).map(|i| p[SYM6_INDEX[i][i]]).sum()
}

/// `acc += s * x`, entry-wise.
#[inline(always)]
pub fn axpy(acc: &mut Sym6, s: f64, x: &[f64]) {
    debug_assert_eq!(x.len(), SYM6_LEN);
    for j in 0..SYM6_LEN {
        acc[j] += s * x[j];
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pack_unpack_round_trip() {
        let mut m = Matrix6::from_fn(|r, c| (r * 7 + c * 3) as f64);
        m = m + m.transpose();
        assert_eq!(unpack(&pack(&m)), m);
        assert_eq!(trace(&pack(&m)), m.trace());
        assert_eq!(SYM6_INDEX[5][5], 20);
        assert_eq!(SYM6_INDEX[1][0], 1);
    }
}
