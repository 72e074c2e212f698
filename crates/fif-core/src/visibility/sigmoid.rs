//! The smooth visibility target of the GP and polynomial fits (eq. `sigmoid_vis_func`).

/// `v_sig(theta) = 1 / (1 + exp(-k_s (cos(theta) - cos(alpha))))` (eq. `sigmoid_vis_func`).
#[inline(always)]
pub fn sigmoid_visibility(cos_theta: f64, cos_alpha: f64, k_s: f64) -> f64 {
    1.0 / (1.0 + crate::fastexp::exp(-k_s * (cos_theta - cos_alpha)))
}

/// [`sigmoid_visibility`] with fused multiply-adds when `fma` (see [`crate::simd::dispatch_fma`]):
/// then, when `newton`, the reciprocal is also taken by Newton's iteration (to within an ulp or
/// two), which is cheaper than a division where the divider's throughput is low; see
/// [`crate::simd::division_is_cheap`]. Pass constants so that the branches fold away.
#[inline(always)]
pub fn sigmoid_visibility_fused(
    cos_theta: f64,
    cos_alpha: f64,
    k_s: f64,
    fma: bool,
    newton: bool,
) -> f64 {
    let a = 1.0 + crate::fastexp::exp_fused(-k_s * (cos_theta - cos_alpha), fma);
    if fma && newton {
        reciprocal_newton(a)
    } else {
        1.0 / a
    }
}

/// `1/a` for finite `a >= 1` (as in the sigmoid): a bit-level seed (relative error below 1/8) and
/// five Newton steps `x <- x + x (1 - a x)`, each doubling the correct bits (3 -> 96).
#[inline(always)]
fn reciprocal_newton(a: f64) -> f64 {
    let mut x = f64::from_bits(0x7FDE_6238_22FC_16E6u64.wrapping_sub(a.to_bits()));
    for _ in 0..5 {
        let e = (-a).mul_add(x, 1.0);
        x = x.mul_add(e, x);
    }
    x
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn newton_reciprocal_is_accurate_over_the_sigmoid_range() {
        let mut a = 1.0;
        while a < 1e12 {
            let r = reciprocal_newton(a);
            assert!((r * a - 1.0).abs() < 4e-16, "a = {a}: {r}");
            a *= 1.0137;
        }
        for c in [-1.0, -0.3, 0.2, std::f64::consts::FRAC_1_SQRT_2, 0.9, 1.0] {
            let y = sigmoid_visibility(c, std::f64::consts::FRAC_1_SQRT_2, 15.0);
            // Newton's reciprocal, the division, and both without FMA.
            for (fma, newton) in [(true, true), (true, false), (false, true), (false, false)] {
                let x =
                    sigmoid_visibility_fused(c, std::f64::consts::FRAC_1_SQRT_2, 15.0, fma, newton);
                assert!((x - y).abs() <= 1e-14 * y, "{c} {fma} {newton}: {x} vs {y}");
            }
        }
    }
}
