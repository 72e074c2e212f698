//! Runtime dispatch of hot loops to an AVX-512 or AVX2 build of the same code.
//!
//! The crate is compiled for baseline x86-64 (SSE2, two f64 lanes). [`dispatch`] runs a closure
//! inside a function compiled with AVX-512F (else AVX2) enabled when the CPU has it, so its inlined
//! loops are vectorised eight (four) lanes wide. The closure performs the same IEEE operations in the same order
//! either way (no FMA contraction), so results are bit-identical with and without AVX2.
#![allow(unsafe_code)]

/// Whether the running CPU has AVX2 (cached by `std`).
#[inline(always)]
pub fn has_avx2() -> bool {
    #[cfg(target_arch = "x86_64")]
    {
        std::arch::is_x86_feature_detected!("avx2")
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        false
    }
}

/// Whether the running CPU has AVX-512F.
#[inline(always)]
pub fn has_avx512() -> bool {
    #[cfg(target_arch = "x86_64")]
    {
        std::arch::is_x86_feature_detected!("avx512f")
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        false
    }
}

/// Whether a vector division costs less than Newton's reciprocal iteration (ten FMAs) on the
/// running CPU: true on AMD (Zen's divider runs beside its FMA pipes: a sigmoid with a division
/// took 0.67 ns against 1.02 ns with Newton's steps on the 2-core EPYC VM), false elsewhere
/// (Intel's 512-bit division has a quarter of the FMAs' throughput). Read from `cpuid` (its
/// vendor string), no state kept.
pub fn division_is_cheap() -> bool {
    #[cfg(target_arch = "x86_64")]
    {
        #[allow(unused_unsafe)]
        // SAFETY: `cpuid` leaf 0 (the vendor string) exists on every x86-64 CPU.
        let r = unsafe { std::arch::x86_64::__cpuid(0) };
        let word = |s: &[u8; 4]| u32::from_le_bytes(*s);
        r.ebx == word(b"Auth") && r.edx == word(b"enti") && r.ecx == word(b"cAMD")
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        false
    }
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f")]
fn run_avx512<R>(f: impl FnOnce() -> R) -> R {
    f()
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn run_avx2<R>(f: impl FnOnce() -> R) -> R {
    f()
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
fn run_avx2_fma<R>(f: impl FnOnce(bool) -> R) -> R {
    f(true)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f")]
fn run_avx512_fma<R>(f: impl FnOnce(bool) -> R) -> R {
    f(true)
}

/// Like [`dispatch`], for kernels that can use fused multiply-adds: `f(true)` runs compiled for
/// AVX-512F or AVX2+FMA (where `f64::mul_add` is one instruction), `f(false)` is the plain
/// fallback (where `mul_add` would be a slow library call). Results of the two differ by
/// round-off only.
#[inline(always)]
pub fn dispatch_fma<R>(f: impl FnOnce(bool) -> R) -> R {
    #[cfg(target_arch = "x86_64")]
    if has_avx512() {
        // SAFETY: the CPU supports AVX-512F (checked just above).
        return unsafe { run_avx512_fma(f) };
    }
    #[cfg(target_arch = "x86_64")]
    if has_avx2() && std::arch::is_x86_feature_detected!("fma") {
        // SAFETY: the CPU supports AVX2 and FMA (checked just above).
        return unsafe { run_avx2_fma(f) };
    }
    f(false)
}

/// Runs `f`, compiled for AVX2 when available.
#[inline(always)]
pub fn dispatch<R>(f: impl FnOnce() -> R) -> R {
    #[cfg(target_arch = "x86_64")]
    if has_avx512() {
        // SAFETY: the CPU supports AVX-512F (checked just above).
        return unsafe { run_avx512(f) };
    }
    #[cfg(target_arch = "x86_64")]
    if has_avx2() {
        // SAFETY: the CPU supports AVX2 (checked just above), the only requirement of
        // `run_avx2`'s target feature.
        return unsafe { run_avx2(f) };
    }
    f()
}
