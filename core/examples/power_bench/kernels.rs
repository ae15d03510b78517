//! The timed loops of `power_bench`, without timing or I/O, so that the same
//! code can be compiled for wasm32 and timed from JavaScript. The workspace
//! forbids `unsafe` (and so `#[no_mangle]`), hence a scratch crate outside
//! it: a `cdylib` with a path dependency on `core`, this file as a module
//! (`#[path = ".../kernels.rs"] mod kernels;`), the same release profile
//! (opt-level 3, fat LTO, one codegen unit) and exported
//! `extern "C" fn bench(case: u32, which: u32, reps: u32) -> f64` calling
//! one of the five loops on `inputs(...)` of `CASES[case]`; built with
//! `cargo build --release --target wasm32-unknown-unknown` and timed in
//! node by `performance.now()` around `bench` (after a warm-up call, min and
//! median over interleaved rounds, as `main.rs` does).

use forcetrack_core::power::Power;
use std::hint::black_box;

/// The input sets: `(name, exponent, lowest base, highest base)`, bases
/// log-uniform in between. `δⁿ` for the default `n = 1.8`, for 1.05 and for
/// the Hertzian 1.5 (a shortcut), `(F_d/k̂_e)^(1/n)`, and bases over most of
/// the range (not overflowing, which would break the latency chain).
pub const CASES: [(&str, f64, f64, f64); 5] = [
    ("depth^1.8", 1.8, 1e-6, 10.0),
    ("ratio^(1/1.8)", 1.0 / 1.8, 1e-4, 1e2),
    ("depth^1.05", 1.05, 1e-6, 10.0),
    ("depth^1.5 (x*sqrt x)", 1.5, 1e-6, 10.0),
    ("any^1.8 (1e-170..1e170)", 1.8, 1e-170, 1e170),
];

/// `count` bases log-uniform in `[lo, hi]` (SplitMix64 from `seed`).
pub fn inputs(lo: f64, hi: f64, count: usize, seed: u64) -> Vec<f64> {
    let mut state = seed;
    (0..count)
        .map(|_| {
            state = state.wrapping_add(0x9e37_79b9_7f4a_7c15);
            let mut z = state;
            z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
            let u = ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64;
            (lo.ln() + (hi.ln() - lo.ln()) * u).exp()
        })
        .collect()
}

/// Latency: a dependent chain, each base nudged by the previous result
/// (`x + y·0`, which the compiler cannot drop: it would change NaN and ∞),
/// so each call waits for the one before.
#[inline(never)]
pub fn chain_power(power: &Power, xs: &[f64], reps: usize) -> f64 {
    let power = black_box(*power);
    let mut y = 0.0;
    for _ in 0..reps {
        for &x in xs {
            y = power.pow(x + y * 0.0);
        }
    }
    y
}

/// [`chain_power`] with `f64::powf`.
#[inline(never)]
pub fn chain_powf(exponent: f64, xs: &[f64], reps: usize) -> f64 {
    let exponent = black_box(exponent);
    let mut y = 0.0;
    for _ in 0..reps {
        for &x in xs {
            y = (x + y * 0.0).powf(exponent);
        }
    }
    y
}

/// [`chain_power`] with no power at all: the cost of the nudge and the loop,
/// to subtract from the chains.
#[inline(never)]
pub fn chain_none(xs: &[f64], reps: usize) -> f64 {
    let mut y = 0.0;
    for _ in 0..reps {
        for &x in xs {
            y = x + y * 0.0;
        }
    }
    y
}

/// Throughput: independent calls, summed.
#[inline(never)]
pub fn sum_power(power: &Power, xs: &[f64], reps: usize) -> f64 {
    let power = black_box(*power);
    let mut sum = 0.0;
    for _ in 0..reps {
        for &x in xs {
            sum += power.pow(x);
        }
    }
    sum
}

/// [`sum_power`] with `f64::powf`.
#[inline(never)]
pub fn sum_powf(exponent: f64, xs: &[f64], reps: usize) -> f64 {
    let exponent = black_box(exponent);
    let mut sum = 0.0;
    for _ in 0..reps {
        for &x in xs {
            sum += x.powf(exponent);
        }
    }
    sum
}
