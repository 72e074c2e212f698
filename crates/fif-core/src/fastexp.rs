//! A branch-free `exp` that the compiler vectorises inside loops (the GP's kernel and sigmoid
//! evaluations are the build's and the query's hot spots; libm's scalar `exp` is a call per
//! value). Relative error below 1e-14 of `f64::exp` on `[-708, 709]`.
//!
//! Method: `x = n ln2 + r`, `|r| <= ln2/2`, with `n` rounded by the `1.5 * 2^52` trick (so the
//! integer `n` is read from the mantissa bits without a float-to-int conversion); `exp(r)` by its
//! Taylor series to degree 11 (truncation error below 7e-15 relative); `2^n` assembled in the exponent bits.

const LOG2E: f64 = std::f64::consts::LOG2_E;
const LN2_HI: f64 = 6.931_471_803_691_238e-1;
const LN2_LO: f64 = 1.908_214_929_270_587_7e-10;
const ROUND_MAGIC: f64 = 6_755_399_441_055_744.0; // 1.5 * 2^52

/// `e^x`: 0 below -708 (subnormal results are flushed), `+inf` above 709.78, NaN for NaN.
#[inline(always)]
pub fn exp(x: f64) -> f64 {
    exp_fused(x, false)
}

/// [`exp`] with the polynomial evaluated by fused multiply-adds when `fma` (pass a constant,
/// from [`crate::simd::dispatch_fma`], so that the branch folds away).
#[inline(always)]
pub fn exp_fused(x: f64, fma: bool) -> f64 {
    let step = |p: f64, r: f64, c: f64| if fma { p.mul_add(r, c) } else { p * r + c };
    let xc = x.clamp(-708.0, 709.0);
    let y = xc * LOG2E + ROUND_MAGIC;
    let n = y - ROUND_MAGIC;
    let r = (xc - n * LN2_HI) - n * LN2_LO;
    let mut p = 1.0 / 39_916_800.0; // 1/11!
    p = step(p, r, 1.0 / 3_628_800.0);
    p = step(p, r, 1.0 / 362_880.0);
    p = step(p, r, 1.0 / 40_320.0);
    p = step(p, r, 1.0 / 5_040.0);
    p = step(p, r, 1.0 / 720.0);
    p = step(p, r, 1.0 / 120.0);
    p = step(p, r, 1.0 / 24.0);
    p = step(p, r, 1.0 / 6.0);
    p = step(p, r, 0.5);
    p = step(p, r, 1.0);
    p = step(p, r, 1.0);
    let ni = (y.to_bits() as i64).wrapping_sub(ROUND_MAGIC.to_bits() as i64);
    let scale = f64::from_bits(((ni + 1023) << 52) as u64);
    let v = p * scale;
    let v = if x < -708.0 { 0.0 } else { v };
    if x > 709.78 { f64::INFINITY } else { v }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn matches_std_exp_to_1e_14_relative() {
        let mut worst = 0.0f64;
        let mut x = -707.9;
        while x < 709.0 {
            let (a, b) = (exp(x), x.exp());
            worst = worst.max(((a - b) / b).abs());
            x += 0.0137;
        }
        for x in [
            -1e-300,
            0.0,
            1e-17,
            -0.3465735902799726,
            0.3465735902799726,
            1.0,
            -20.0,
        ] {
            let (a, b) = (exp(x), x.exp());
            worst = worst.max(((a - b) / b).abs());
        }
        assert!(worst < 1e-14, "worst relative error {worst:e}");
        assert_eq!(exp(-800.0), 0.0);
        assert_eq!(exp(800.0), f64::INFINITY);
        assert!(exp(f64::NAN).is_nan());
        let mut x = -50.0;
        while x < 50.0 {
            let (a, b) = (exp_fused(x, true), x.exp());
            assert!(((a - b) / b).abs() < 1e-14, "fused at {x}");
            x += 0.37;
        }
    }
}
