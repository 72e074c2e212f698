//! The machine's limits, measured here on one core (not read from a datasheet): the f64 FMA
//! peak of a register-blocked GEMM micro-kernel, the rate of the crate's vectorised `exp`
//! (`fif_core::fastexp`, the one the GP build uses), and the memory bandwidth of a STREAM-like
//! triad `a = b + s c` over arrays far larger than the caches. Each is the best of a few passes
//! (the limit is what the machine can do, not what it did on average).

use std::hint::black_box;
use std::time::Instant;

use fif_core::fastexp::exp_fused;
use fif_core::simd::dispatch_fma;

/// Rows of the micro-kernel's accumulator block.
const MR: usize = 12;
/// Columns (one AVX-512 register of f64).
const NR: usize = 8;
/// Depth of one kernel call (the panels stay in L1: `K (MR + NR) * 8` bytes = 20 KB).
const K: usize = 128;

/// One measured limit: its value and the seconds of the best pass.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Limit {
    /// GFLOP/s, exp/s or GB/s.
    pub value: f64,
    /// Seconds of the best pass.
    pub seconds: f64,
}

/// The best (shortest) of `passes` timed runs of `f`, with the work `f` does per run.
fn best(passes: usize, work: f64, mut f: impl FnMut() -> f64) -> Limit {
    let mut t = f64::INFINITY;
    for _ in 0..passes.max(1) {
        let start = Instant::now();
        black_box(f());
        t = t.min(start.elapsed().as_secs_f64());
    }
    Limit {
        value: work / t,
        seconds: t,
    }
}

/// `C (MR x NR) = sum_k a_k b_k^T` over packed panels `a` (`K x MR`) and `b` (`K x NR`): the
/// inner kernel of a GEMM, the accumulators in registers (a flat block indexed `i NR + j`, so
/// that the `j` loop becomes one vector FMA per row).
#[inline(always)]
fn micro_kernel(a: &[f64], b: &[f64], fma: bool) -> f64 {
    let mut c = [0.0f64; MR * NR];
    let (a, b) = (&a[..K * MR], &b[..K * NR]);
    for k in 0..K {
        for i in 0..MR {
            let x = a[k * MR + i];
            for j in 0..NR {
                let (y, acc) = (b[k * NR + j], c[i * NR + j]);
                c[i * NR + j] = if fma { x.mul_add(y, acc) } else { x * y + acc };
            }
        }
    }
    c.iter().sum()
}

/// The single-core f64 peak (GFLOP/s) of the GEMM micro-kernel: `calls` calls per pass, 2 FLOPs
/// per multiply-add.
pub fn fma_peak_gflops(calls: usize, passes: usize) -> Limit {
    let a: Vec<f64> = (0..K * MR).map(|i| 1.0 + (i % 7) as f64 * 1e-3).collect();
    let b: Vec<f64> = (0..K * NR).map(|i| 1.0 - (i % 5) as f64 * 1e-3).collect();
    let flops = (2 * MR * NR * K * calls) as f64;
    best(passes, flops / 1e9, || {
        dispatch_fma(
            #[inline(always)]
            |fma| {
                let mut s = 0.0;
                for _ in 0..calls {
                    s += micro_kernel(black_box(&a), black_box(&b), fma);
                }
                s
            },
        )
    })
}

/// The single-core rate (exp/s) of `fif_core::fastexp::exp_fused` over a vector of `n` values,
/// `rounds` times per pass.
pub fn exp_rate(n: usize, rounds: usize, passes: usize) -> Limit {
    let x: Vec<f64> = (0..n).map(|i| -8.0 * i as f64 / n.max(1) as f64).collect();
    let mut out = vec![0.0; n];
    best(passes, (n * rounds) as f64, || {
        dispatch_fma(
            #[inline(always)]
            |fma| {
                for _ in 0..rounds {
                    for (o, v) in out.iter_mut().zip(black_box(&x)) {
                        *o = exp_fused(*v, fma);
                    }
                    black_box(&mut out);
                }
                out[n / 2]
            },
        )
    })
}

/// The single-core memory bandwidth (GB/s) of the triad `a = b + s c` over arrays of `n` f64
/// (24 bytes moved per element, the STREAM convention: no write-allocate traffic counted).
pub fn triad_gbs(n: usize, passes: usize) -> Limit {
    let b = vec![1.0f64; n];
    let c = vec![2.0f64; n];
    let mut a = vec![0.0f64; n];
    let s = black_box(0.5);
    best(passes, (24 * n) as f64 / 1e9, || {
        fif_core::simd::dispatch(
            #[inline(always)]
            || {
                for ((o, x), y) in a.iter_mut().zip(&b).zip(&c) {
                    *o = x + s * y;
                }
                black_box(&mut a);
                a[n / 2]
            },
        )
    })
}

/// A level of the memory hierarchy whose read bandwidth is measured.
#[derive(Debug, Clone, PartialEq)]
pub struct ReadLevel {
    /// `read_l1`, `read_l2`, `read_l3`, `read_mem`.
    pub name: String,
    /// What it holds (bytes; memory: the array).
    pub capacity: usize,
    /// The array read (bytes): half the capacity of a cache, 768 MB for memory.
    pub array: usize,
}

/// The caches assumed where the machine does not say (bytes): L1 32 KB, L2 512 KB, L3 16 MB.
const DEFAULT_CACHES: [usize; 3] = [32 << 10, 512 << 10, 16 << 20];

/// The levels whose read bandwidth is measured: each data cache of CPU 0 as Linux reports it
/// (`/sys/devices/system/cpu/cpu0/cache/index*/`; L1 32 KB, L2 512 KB, L3 16 MB where it
/// cannot be read), read over half its size, then memory over 768 MB.
pub fn read_levels() -> Vec<ReadLevel> {
    let dir = std::path::Path::new("/sys/devices/system/cpu/cpu0/cache");
    let mut caches: Vec<(u32, usize)> = (0..8)
        .filter_map(|i| {
            let f = |name: &str| std::fs::read_to_string(dir.join(format!("index{i}/{name}"))).ok();
            if f("type")?.trim() == "Instruction" {
                return None;
            }
            let level: u32 = f("level")?.trim().parse().ok()?;
            let kb: usize = f("size")?.trim().strip_suffix('K')?.parse().ok()?;
            Some((level, kb << 10))
        })
        .collect();
    caches.sort();
    caches.dedup_by_key(|l| l.0);
    let sizes: Vec<usize> = if caches.len() >= 2 {
        caches.iter().map(|l| l.1).collect()
    } else {
        DEFAULT_CACHES.to_vec()
    };
    let mut out: Vec<ReadLevel> = sizes
        .iter()
        .enumerate()
        .map(|(i, &c)| ReadLevel {
            name: format!("read_l{}", i + 1),
            capacity: c,
            array: c / 2,
        })
        .collect();
    out.push(ReadLevel {
        name: "read_mem".into(),
        capacity: 768 << 20,
        array: 768 << 20,
    });
    out
}

/// Independent partial sums of [`read_gbs`] (four AVX-512 registers: enough that the adds'
/// latency never limits the loads).
const READ_LANES: usize = 32;

/// The sum of `v` in [`READ_LANES`] independent partial sums (a whole number of lanes read).
#[inline(always)]
fn sum_wide(v: &[f64]) -> f64 {
    let mut acc = [0.0f64; READ_LANES];
    for chunk in v.chunks_exact(READ_LANES) {
        for l in 0..READ_LANES {
            acc[l] += chunk[l];
        }
    }
    acc.iter().sum()
}

/// The single-core read bandwidth (GB/s) of summing an array of `bytes` bytes (32 partial sums,
/// vectorised), repeated until about `total` bytes are read per pass: the bandwidth of the cache
/// level (or memory) that holds it, what a query reading its lattice points can reach.
pub fn read_gbs(bytes: usize, total: usize, passes: usize) -> Limit {
    let n = (bytes / 8 / READ_LANES).max(1) * READ_LANES;
    let v: Vec<f64> = (0..n).map(|i| 1.0 + (i % 3) as f64).collect();
    let rounds = (total / (n * 8)).max(1);
    best(passes, (rounds * n * 8) as f64 / 1e9, || {
        fif_core::simd::dispatch(
            #[inline(always)]
            || {
                let mut acc = 0.0;
                for _ in 0..rounds {
                    acc += sum_wide(black_box(&v[..]));
                }
                acc
            },
        )
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn read_levels_ascend_to_memory_and_read_half_of_each_cache() {
        let levels = read_levels();
        assert!(levels.len() >= 3, "{levels:?}");
        assert!(
            levels.windows(2).all(|w| w[0].capacity < w[1].capacity),
            "{levels:?}"
        );
        let last = levels.last().expect("memory");
        assert_eq!((last.name.as_str(), last.array), ("read_mem", 768 << 20));
        for l in &levels[..levels.len() - 1] {
            assert_eq!(l.array * 2, l.capacity);
        }
        assert_eq!(levels[0].name, "read_l1");
        // The wide sum adds every element: 1 + 2 + ... + 64.
        let v: Vec<f64> = (1..=64).map(f64::from).collect();
        assert_eq!(sum_wide(&v), 2080.0);
    }

    #[test]
    fn the_kernels_compute_what_they_count() {
        // The micro-kernel is a product of panels: with ones it sums K per accumulator.
        let (a, b) = (vec![1.0; K * MR], vec![1.0; K * NR]);
        assert_eq!(micro_kernel(&a, &b, false), (K * MR * NR) as f64);
        assert_eq!(micro_kernel(&a, &b, true), (K * MR * NR) as f64);
        for l in [
            fma_peak_gflops(10, 2),
            exp_rate(256, 2, 2),
            triad_gbs(1024, 2),
            read_gbs(16 << 10, 1 << 20, 2),
        ] {
            assert!(
                l.value.is_finite() && l.value > 0.0 && l.seconds > 0.0,
                "{l:?}"
            );
        }
    }
}
