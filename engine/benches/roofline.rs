//! The two roofs of this CPU, measured rather than read off a datasheet (docs/performance.md,
//! "Where the limit is"): the peak f64 arithmetic rate of one core, and the memory bandwidth
//! of one and of every core.
//!
//! `cargo bench -p sph-engine --bench roofline` measures what the portable x86-64 build (the one
//! `sph` is) can reach; `RUSTFLAGS="-C target-cpu=native" cargo bench -p sph-engine --bench
//! roofline --target-dir target/native` measures what the CPU offers (AVX2 and FMA here).
//! Each figure is the best of several repeats: a peak is what the hardware can do, and a repeat
//! can only be slowed by others, never sped up.

use std::hint::black_box;
use std::time::Instant;

use rayon::prelude::*;
use wide::f64x4;

/// Independent accumulators: enough chains to cover the latency of a multiply and an add (or
/// of a fused multiply-add, 4–5 cycles) on every lane of every port, few enough to stay in
/// the 16 vector registers with the two constants: 12 vectors of 4 lanes with AVX (one
/// register each), 6 without (two SSE2 registers each).
const VECTORS: usize = if cfg!(target_feature = "avx") { 12 } else { 6 };
const CHAINS: usize = 4 * VECTORS;
/// Iterations of the arithmetic kernels: about 0.1 s each.
const ITERATIONS: usize = 4_000_000;
const REPEATS: usize = 5;

/// `CHAINS` independent accumulators in vectors of 4 f64 (`wide`: one AVX register, or two
/// SSE2 registers in the portable build), each advanced `iterations` times by `step`.
#[inline(always)]
fn packed(iterations: usize, m: f64, c: f64, step: impl Fn(f64x4, f64x4, f64x4) -> f64x4) -> f64 {
    let (m, c) = (f64x4::splat(m), f64x4::splat(c));
    let mut acc = [f64x4::ZERO; VECTORS];
    for (k, a) in acc.iter_mut().enumerate() {
        *a = f64x4::splat(k as f64 * 1e-3);
    }
    for _ in 0..iterations {
        for a in acc.iter_mut() {
            *a = step(*a, m, c);
        }
    }
    acc.iter().map(|a| a.reduce_add()).sum()
}

/// A multiply, then an add: 2 flops per lane.
#[inline(never)]
fn multiply_add(iterations: usize, m: f64, c: f64) -> f64 {
    packed(iterations, m, c, |a, m, c| a * m + c)
}

/// The fused multiply-add instruction: only measured in a build that has it (elsewhere `wide`
/// falls back to the multiply and add above).
#[inline(never)]
fn fused_multiply_add(iterations: usize, m: f64, c: f64) -> f64 {
    packed(iterations, m, c, |a, m, c| a.mul_add(m, c))
}

/// Eight scalar chains, each reading its neighbour's last value so that the vectoriser
/// cannot pack them (a pack would need a shuffle per step; `objdump` shows `mulsd` and `addsd`
/// only): the shape of most of the pair loop's arithmetic, one pair at a time. Eight chains
/// are about what the latency allows in 16 registers without packing. The values overflow to
/// infinity early, which costs nothing on x86 (subnormals would).
#[inline(never)]
fn scalar_multiply_add(iterations: usize, m: f64, c: f64) -> f64 {
    let mut a = [0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, c];
    for _ in 0..iterations * (CHAINS / 8) {
        let last = a;
        a[0] = last[0] * m + last[7];
        a[1] = last[1] * m + last[0];
        a[2] = last[2] * m + last[1];
        a[3] = last[3] * m + last[2];
        a[4] = last[4] * m + last[3];
        a[5] = last[5] * m + last[4];
        a[6] = last[6] * m + last[5];
        a[7] = last[7] * m + last[6];
    }
    a.iter().sum()
}

/// Best GFLOP/s of `kernel` over the repeats, `flops` per call.
fn gflops(kernel: fn(usize, f64, f64) -> f64, flops: f64) -> f64 {
    let mut best = f64::INFINITY;
    for _ in 0..REPEATS {
        let t = Instant::now();
        black_box(kernel(
            black_box(ITERATIONS),
            black_box(0.999_999),
            black_box(1e-7),
        ));
        best = best.min(t.elapsed().as_secs_f64());
    }
    flops / best / 1e9
}

/// STREAM's triad `a = b + s c` over arrays far larger than the last-level cache, on the
/// threads of `pool`: best GB/s, counting 24 bytes per element (two reads, one write; the
/// write-allocate read is not counted, as in STREAM).
fn triad(pool: &rayon::ThreadPool, len: usize) -> f64 {
    let mut a = vec![0.0f64; len];
    let b = vec![1.0f64; len];
    let c = vec![2.0f64; len];
    let s = black_box(3.0);
    let mut best = f64::INFINITY;
    for _ in 0..REPEATS {
        let t = Instant::now();
        pool.install(|| {
            a.par_chunks_mut(1 << 16)
                .zip(b.par_chunks(1 << 16))
                .zip(c.par_chunks(1 << 16))
                .for_each(|((a, b), c)| {
                    for i in 0..a.len() {
                        a[i] = b[i] + s * c[i];
                    }
                });
        });
        best = best.min(t.elapsed().as_secs_f64());
        black_box(&a);
    }
    24.0 * len as f64 / best / 1e9
}

fn main() {
    let features: Vec<&str> = [
        ("sse2", cfg!(target_feature = "sse2")),
        ("avx", cfg!(target_feature = "avx")),
        ("avx2", cfg!(target_feature = "avx2")),
        ("fma", cfg!(target_feature = "fma")),
        ("avx512f", cfg!(target_feature = "avx512f")),
    ]
    .into_iter()
    .filter_map(|(name, on)| on.then_some(name))
    .collect();
    println!("build: target features {}", features.join(" "));
    let flops = 2.0 * (CHAINS * ITERATIONS) as f64;
    let one = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .expect("a thread pool");
    let all = rayon::ThreadPoolBuilder::new()
        .build()
        .expect("a thread pool");
    one.install(|| {
        println!(
            "one core, f64 scalar multiply + add:  {:6.2} GFLOP/s",
            gflops(scalar_multiply_add, flops)
        );
        println!(
            "one core, f64 packed multiply + add:  {:6.2} GFLOP/s",
            gflops(multiply_add, flops)
        );
        if cfg!(target_feature = "fma") {
            println!(
                "one core, f64 packed fused mul-add:   {:6.2} GFLOP/s",
                gflops(fused_multiply_add, flops)
            );
        }
    });
    // 3 × 128 MiB: eight times a 48 MiB L3.
    let len = 16 << 20;
    println!(
        "memory, triad on 1 thread:            {:6.2} GB/s",
        triad(&one, len)
    );
    println!(
        "memory, triad on {} threads:           {:6.2} GB/s",
        all.current_num_threads(),
        triad(&all, len)
    );
}
