//! `x^y` for a fixed exponent `y`: [`Power`], a replacement for `f64::powf`
//! where the exponent is known before the bases are (the tissue's `δⁿ`, the
//! controller's `(F_d/k̂_e)^(1/n)`), faster than `f64::powf` natively and in
//! wasm32 and within about half an ulp of the exact value.
//!
//! ```
//! use forcetrack_core::power::Power;
//! let depth_pow = Power::new(1.8);
//! let y = depth_pow.pow(0.003);
//! assert!((y - 0.003_f64.powf(1.8)).abs() <= 1e-15 * y);
//! assert_eq!(Power::new(0.7).pow(1.0), 1.0);
//! ```
//!
//! # Algorithm
//! Write `x = 2^k z` with `z` in `[0.7055, 1.411)` (the exponent/mantissa
//! split of Arm's `pow`, normalising subnormals), pick the table point `c`
//! of the subinterval (one of 128) that holds `z`, and let `r = z/c − 1`,
//! `|r| < 2^-7.58` (`z − c` is exact by Sterbenz's lemma). Then
//!
//! `x^y = 2^(y·(k + log₂ c)) · (1 + r)^y`.
//!
//! * `E = y·(k + log₂ c)` is formed in double-double: the table holds
//!   `log₂ c` as a multiple of 2^-16 plus a tail below 2^-17, so
//!   `k + log₂c_hi` is exact (27 bits); `y` is split once, at
//!   [`Power::new`], into a 26-bit head and a tail, so `y_hi·(k + log₂c_hi)`
//!   is an exact product, and the rest (`y_lo·(k + log₂c_hi) + y·log₂c_lo`,
//!   below 2^-13) is rounded at about 2^-66. So the amplification that makes
//!   `exp(y·ln x)` hard (an error in the exponent becomes a relative error
//!   of the result, and `|y ln x|` reaches ~3,000) costs under 0.001 ulp.
//! * `2^E` is Arm's `exp2` (a 128-entry table of `2^(j/128)` as a double and
//!   a tail, a degree-5 polynomial on the reduced argument, here
//!   `|r'| ≤ 1/256 + 2^-13`, into which the low part of `E` goes), leaving
//!   `2^E ≈ scale·(1 + tmp)`.
//! * `(1 + r)^y − 1 = q` is the binomial series `Σ_{j=1..6} C(y, j) rʲ`,
//!   whose coefficients [`Power::new`] computes; the first neglected term is
//!   below 2^-61 relative for exponents in `(0, 4]`.
//! * The result is `scale·(1 + q)·(1 + tmp)`, with `scale·(1 + q)` kept as a
//!   double-double (formed while the `exp2` polynomial is evaluated), so
//!   that the only error of size is the final rounding.
//!
//! Against Arm's (and glibc's, which is the same code) `pow`, the logarithm
//! and its degree-8 polynomial leave the critical path: the exponent's part
//! needs only a table load, an add and a multiply before `exp2`, while the
//! series for `(1 + r)^y` runs beside it. There is no check of the exponent
//! per call, no call through the PLT (it inlines), and no `fma` (`mul_add`
//! is a library call on x86-64 without `-C target-cpu` and on wasm32): only
//! IEEE add, multiply, square root and integer operations on the bits, so
//! it gives the same bits on every target.
//!
//! Exponents 1, 2 and ½ take a correctly rounded shortcut (`x`, `x·x`,
//! `√x`), and 3/2 (Hertz's) takes `x·√x`: two roundings, within 1.5 ulp
//! (1.29 measured), four to six times faster than the general path (bases
//! above 2^600, where the product could overflow early, take the general
//! path).
//!
//! # Accuracy
//! Measured by `tests/power.rs` against a double-double reference (relative
//! error about 2^-96, i.e. below 2^-43 ulp; itself checked against 300-bit
//! `mpmath` values): at most 0.52 ulp, mean 0.20 ulp, over 4 million pairs
//! with `y` uniform in `[0.5, 2]` and bases log-uniform over all positive
//! doubles (subnormal bases and results, `x` near 1, exact powers of two
//! included), and the same for `y` log-uniform in `[2^-10, 4]`
//! (`cargo test --release -p forcetrack-tests --test power -- --ignored
//! --nocapture`; glibc's `pow` measures 0.51 ulp there). The bound the tests
//! assert is 1 ulp (1.5 for `y = 3/2`); the issue's budget was 4.
//!
//! # Speed
//! `cargo run --release -p forcetrack-core --example power_bench` (x86-64,
//! glibc): a dependent chain 21 ns a call against `f64::powf`'s 31 (1.5×),
//! independent calls 8.1 ns against 12.5 (1.5×); `y = 3/2` 7.7 and 2.0 ns.
//! In wasm32 (the same loops in a cdylib, V8 in node 20), where `f64::powf`
//! is the `libm` crate's port of FreeBSD's `pow`: 21 ns against 97 (4.6×)
//! and 9 ns against 56 (6×).
//!
//! # Domain and special values
//! The exponent is finite and in [`MIN_EXPONENT`]`..=`[`MAX_EXPONENT`]
//! ([`Power::new`] panics otherwise, [`Power::try_new`] returns `None`).
//! For such `y`, `pow` agrees with `f64::powf` on every special base: it
//! returns `+0` at `+0`, `+∞` at `+∞`, NaN at NaN, overflows to `+∞` and
//! underflows to (correctly rounded subnormals and) `+0` where the exact
//! value does; for negative bases it gives NaN unless `y` is an integer
//! (then `±|x|^y`, `-0` at `-0` for odd `y`). The simulation reaches only
//! `x ≥ 0` finite. It does not raise floating-point exception flags
//! (Rust has no way to observe them).
//!
//! # Why hand-written
//! No crate found does this faster than `f64::powf` at this accuracy:
//! `libm` (FreeBSD's `e_pow.c` ported) is what wasm32's `f64::powf` already
//! runs, the slow case measured above; `fast-math` (`log2`/`exp2`
//! approximations, its own example accepting an error of 0.01) and
//! `micromath` (`f32`, its tests accepting 0.002) trade accuracy for speed;
//! CORE-MATH (`core-math`, correctly rounded) is C, which needs a C compiler
//! for wasm32 that the workspace does not have, and a general two-argument
//! `pow`. None precomputes for a fixed exponent.
//!
//! # Licence of the ported parts
//! The exponent/mantissa split (`OFF`), the `exp2` table (`EXP2_TABLE`), its
//! polynomial and the handling of results near overflow and in the
//! subnormal range are ported from Arm's optimized-routines
//! (`math/pow.c`, `math/exp2.c`, `math/exp.c`, `math/exp_data.c`),
//! Copyright (c) 2018-2026, Arm Limited, SPDX-License-Identifier:
//! `MIT OR Apache-2.0 WITH LLVM-exception` (compatible with this
//! workspace's `MIT OR Apache-2.0`). The `log₂ c` table and the
//! fixed-exponent series are this module's own.

/// Smallest exponent [`Power::new`] accepts (2^-10).
pub const MIN_EXPONENT: f64 = 1.0 / 1024.0;
/// Largest exponent [`Power::new`] accepts.
pub const MAX_EXPONENT: f64 = 4.0;

/// `x ↦ x^y` for one exponent `y`, with what can be computed once (the
/// split of `y`, the binomial coefficients of `(1 + r)^y`) done by
/// [`Power::new`]. See the [module docs](self) for the method, its accuracy
/// and its domain.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Power {
    exponent: f64,
    path: Path,
    /// `path == Path::General`, kept apart: `pow` tests it with one
    /// comparison, where a `match` on `path` (LLVM merges a test of `path`
    /// into it) is a jump table, an indirect jump and five instructions a
    /// call.
    is_general: bool,
    /// `exponent = y_hi + y_lo`, each with at most 26 significant bits.
    y_hi: f64,
    y_lo: f64,
    /// `C(y, j)` for `j = 1..=6`.
    binomial: [f64; 6],
    /// `y` is an odd (even) integer: the sign of `pow(x < 0)`.
    odd_integer: bool,
    integer: bool,
}

/// Which computation `pow` runs for this exponent.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Path {
    General,
    Identity,
    Square,
    Sqrt,
    SqrtCube,
}

impl Power {
    /// Precomputes `x ↦ x^exponent` (six divisions: make it once per run,
    /// not per call).
    ///
    /// # Panics
    /// If `exponent` is not in [`MIN_EXPONENT`]`..=`[`MAX_EXPONENT`] (NaN
    /// included).
    pub fn new(exponent: f64) -> Power {
        match Power::try_new(exponent) {
            Some(power) => power,
            None => {
                panic!("Power::new: exponent {exponent} outside [{MIN_EXPONENT}, {MAX_EXPONENT}]")
            }
        }
    }

    /// Precomputes `x ↦ x^exponent`, or `None` if `exponent` is not in
    /// [`MIN_EXPONENT`]`..=`[`MAX_EXPONENT`].
    pub fn try_new(exponent: f64) -> Option<Power> {
        if !(MIN_EXPONENT..=MAX_EXPONENT).contains(&exponent) {
            return None;
        }
        let y = exponent;
        // Veltkamp's split: y_hi has 26 significant bits, y_lo the rest (26
        // bits with its sign), so products with 26-bit numbers are exact.
        let t = 134_217_729.0 * y; // 2^27 + 1
        let y_hi = t - (t - y);
        let y_lo = y - y_hi;
        let mut binomial = [0.0; 6];
        let mut c = 1.0;
        for (j, b) in binomial.iter_mut().enumerate() {
            c *= (y - j as f64) / (j + 1) as f64;
            *b = c;
        }
        let path = if y == 1.0 {
            Path::Identity
        } else if y == 2.0 {
            Path::Square
        } else if y == 0.5 {
            Path::Sqrt
        } else if y == 1.5 {
            Path::SqrtCube
        } else {
            Path::General
        };
        let integer = y == y.trunc();
        Some(Power {
            exponent,
            path,
            is_general: path == Path::General,
            y_hi,
            y_lo,
            binomial,
            odd_integer: integer && (y * 0.5) != (y * 0.5).trunc(),
            integer,
        })
    }

    /// The exponent `y`.
    #[inline]
    pub fn exponent(&self) -> f64 {
        self.exponent
    }

    /// `x^y`: within 0.52 ulp of the exact value as measured (1.29 for
    /// `y = 3/2`, whose shortcut has two roundings); see the module docs for
    /// the domain and the special values.
    #[inline(always)]
    pub fn pow(&self, x: f64) -> f64 {
        if !self.is_general {
            if let Some(y) = self.shortcut(x) {
                return y;
            }
        }
        // One copy of the general path where `pow` is inlined (the page's
        // wasm inlines it into every evaluation: a second copy cost 5 KB).
        self.general(x)
    }

    /// `x^y` by the shortcut of exponents 1, 2, ½ and 3/2, `None` where the
    /// general path is to be taken.
    #[inline(always)]
    fn shortcut(&self, x: f64) -> Option<f64> {
        match self.path {
            Path::General => None,
            Path::Identity => Some(x),
            Path::Square => Some(x * x),
            // `+ 0.0` turns -0 into +0, as pow(-0, 0.5) = +0.
            Path::Sqrt if x != f64::NEG_INFINITY => Some((x + 0.0).sqrt()),
            Path::Sqrt => Some(f64::INFINITY),
            // NaN and -∞ fail the comparison and take the general path.
            Path::SqrtCube if x.abs() < TWO_POW_600 => Some(x * x.sqrt()),
            Path::SqrtCube => None,
        }
    }

    /// The general path, for any exponent in the domain.
    #[inline(always)]
    fn general(&self, x: f64) -> f64 {
        let mut ix = x.to_bits();
        // Not a positive normal number: zero, subnormal, ∞, NaN or negative.
        if ix.wrapping_sub(0x0010_0000_0000_0000) >= 0x7fe0_0000_0000_0000 {
            if ix.wrapping_sub(1) < 0x000f_ffff_ffff_ffff {
                // Positive subnormal: normalise, letting the exponent go
                // negative (it wraps into the sign bit, as in Arm's pow).
                ix = (x * TWO_POW_52).to_bits().wrapping_sub(52 << 52);
            } else {
                return self.special_base(x);
            }
        }
        self.positive(ix)
    }

    /// `x^y` for `x = from_bits(ix)` positive and finite, `ix` normalised
    /// (see `general`).
    #[inline(always)]
    fn positive(&self, ix: u64) -> f64 {
        // x = 2^k z, z in [OFF, 2 OFF), from the bits; i indexes the
        // subinterval of z.
        let tmp = ix.wrapping_sub(OFF);
        let i = ((tmp >> (52 - LOG_TABLE_BITS)) % LOG_N) as usize;
        let k = ((tmp as i64) >> 52) as f64;
        let z = f64::from_bits(ix.wrapping_sub(tmp & (0xfff << 52)));
        let entry = &LOG2_TABLE[i];

        // (1 + r)^y − 1 with r = z/c − 1; z − c is exact.
        let r = (z - entry.c) * entry.inv_c;
        let b = &self.binomial;
        let r2 = r * r;
        let q = r * ((b[0] + r * b[1]) + r2 * ((b[2] + r * b[3]) + r2 * (b[4] + r * b[5])));

        // E = y (k + log2 c) = s + lo in double-double. k + log2c_hi is
        // exact (log2c_hi is a multiple of 2^-16 and |k| ≤ 1075: 27 bits), so
        // is its product with the 26-bit y_hi; the rest is below 2^-13.
        let k_log2c = k + entry.log2_c_hi;
        let s = self.y_hi * k_log2c;
        let lo = self.y_lo * k_log2c + self.exponent * entry.log2_c_lo;

        // 2^E = 2^(j/128) 2^K 2^r', |r'| ≤ 1/256 + 2^-13: Arm's exp2.
        let kd = s + EXP2_SHIFT;
        let ki = kd.to_bits();
        let kd = kd - EXP2_SHIFT;
        let r = (s - kd) + lo; // s − kd is exact
        let entry = &EXP2_TABLE[(ki % EXP_N) as usize];
        let tail = f64::from_bits(entry[0]);
        let sbits = entry[1].wrapping_add(ki << (52 - EXP_TABLE_BITS));
        let r2 = r * r;
        // 2^r' (1 + tail) − 1.
        let tmp = tail
            + r * EXP2_C[0]
            + r2 * (EXP2_C[1] + r * EXP2_C[2])
            + r2 * r2 * (EXP2_C[3] + r * EXP2_C[4]);
        // Beyond ±1000, scale's exponent may have wrapped, and near ±1024
        // the result overflows or is subnormal.
        if s.abs() >= 1000.0 {
            return extreme(s, sbits, (tmp + q) + tmp * q);
        }
        // scale (1 + q) (1 + tmp), with scale (1 + q) = sq + sq_lo formed
        // while the exp2 polynomial is evaluated (its error would be half
        // an ulp), so that only a multiply and two adds follow tmp.
        let scale = f64::from_bits(sbits);
        let scale_q = scale * q;
        let sq = scale + scale_q;
        let sq_lo = scale_q - (sq - scale);
        sq + (sq * tmp + sq_lo)
    }

    /// `pow` at zero, ∞, NaN and negative bases, as `f64::powf` does for an
    /// exponent in the domain (`y > 0`).
    #[cold]
    #[inline(never)]
    fn special_base(&self, x: f64) -> f64 {
        if x.is_nan() {
            return x + x;
        }
        if x == 0.0 {
            // +0, or -0 at -0 for odd integer y.
            return if self.odd_integer { x } else { 0.0 };
        }
        if x == f64::INFINITY {
            return f64::INFINITY;
        }
        if x == f64::NEG_INFINITY {
            return if self.odd_integer { x } else { f64::INFINITY };
        }
        // x < 0 finite.
        if !self.integer {
            return f64::NAN;
        }
        let magnitude = self.general(-x);
        if self.odd_integer {
            -magnitude
        } else {
            magnitude
        }
    }
}

/// `x ↦ x^y` for one fixed `y`, as an evaluation of the closed loop takes
/// its powers: a [`Power`] (through a reference) or an [`AnchoredPower`].
/// A trait rather than a closure so that the power is always inlined into
/// the stage that needs it.
pub trait Raise {
    /// `x^y`.
    fn raise(&mut self, x: f64) -> f64;
}

impl Raise for &Power {
    #[inline(always)]
    fn raise(&mut self, x: f64) -> f64 {
        self.pow(x)
    }
}

impl Raise for &mut AnchoredPower {
    #[inline(always)]
    fn raise(&mut self, x: f64) -> f64 {
        self.pow(x)
    }
}

/// Relative distance from the anchor within which [`AnchoredPower`] uses its
/// series: `|x/x₀ − 1| ≤ 2^-6`.
const ANCHOR_RADIUS: f64 = 1.0 / 64.0;
/// Terms of [`AnchoredPower`]'s series.
const ANCHOR_TERMS: usize = 9;

/// `x ↦ x^y` for a run of neighbouring bases (the rows of an output grid,
/// one after the other): the last base `x₀` that [`Power::pow`] raised is
/// kept with its power `x₀^y`, and a base with `|x/x₀ − 1| ≤ 2^-6` is raised
/// as `x₀^y (1 + ρ)^y`, `ρ = (x − x₀)/x₀`, by the binomial series
/// `(1 + ρ)^y = 1 + Σ_{j=1..9} C(y, j) ρʲ` (Abramowitz–Stegun 3.6.8): a
/// subtraction, a multiply and a degree-9 polynomial instead of the table
/// look-ups and the `exp2` of [`Power::pow`]. Any other base is raised by
/// [`Power::pow`] and becomes the anchor (if positive and normal, with a
/// normal power).
///
/// # Accuracy
/// `x − x₀` is exact (Sterbenz's lemma: `x` is within a factor 2 of `x₀`),
/// so `ρ` carries one rounding of the multiply by `1/x₀` and one of `1/x₀`
/// (relative error ≤ 2^-52, i.e. ≤ 2^-56 of the result for `|yρ| ≤ 2^-4`);
/// the first neglected term is below `0.02·2^-60`; the polynomial's rounding
/// is below 2^-57 of the result. What remains is the anchor's own error
/// (≤ 0.52 ulp of `x₀^y`, which is up to 1.07 ulp of the result when
/// the result is in the binade below) and the final rounding: within 1.7 ulp
/// (`tests/power.rs` asserts 2 over runs of neighbouring bases and measures
/// 1.35, mean 0.31, over 164,000 of them). Exponents
/// with a shortcut (1, 2, ½, 3/2) always take [`Power::pow`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AnchoredPower {
    power: Power,
    /// `C(y, j)` for `j = 1..=9`.
    binomial: [f64; ANCHOR_TERMS],
    /// `x₀` (NaN: no anchor yet, every comparison fails).
    base: f64,
    /// `1/x₀`.
    inv_base: f64,
    /// `x₀^y` as [`Power::pow`] gave it.
    value: f64,
}

impl AnchoredPower {
    /// `power` with no anchor yet.
    pub fn new(power: Power) -> Self {
        let y = power.exponent;
        let mut binomial = [0.0; ANCHOR_TERMS];
        let mut c = 1.0;
        for (j, b) in binomial.iter_mut().enumerate() {
            c *= (y - j as f64) / (j + 1) as f64;
            *b = c;
        }
        let none = if power.path == Path::General {
            f64::NAN
        } else {
            // Never near: the shortcut is cheaper than the series.
            f64::INFINITY
        };
        AnchoredPower {
            power,
            binomial,
            base: none,
            inv_base: 0.0,
            value: f64::NAN,
        }
    }

    /// The power it computes.
    pub fn power(&self) -> &Power {
        &self.power
    }

    /// `x^y`, within 1.7 ulp (see the type's docs); the special values as
    /// [`Power::pow`].
    #[inline(always)]
    pub fn pow(&mut self, x: f64) -> f64 {
        // NaN (no anchor, or x NaN) and ∞ fail the comparison.
        let rho = (x - self.base) * self.inv_base;
        if rho.abs() <= ANCHOR_RADIUS {
            // Σ C(y, j) ρ^(j−1), j = 1..9, by Estrin's scheme (a short
            // dependency chain: the rows are many and each waits for it).
            let b = &self.binomial;
            let rho2 = rho * rho;
            let rho4 = rho2 * rho2;
            let low = (b[0] + rho * b[1]) + rho2 * (b[2] + rho * b[3]);
            let high = (b[4] + rho * b[5]) + rho2 * (b[6] + rho * b[7]);
            let q = low + rho4 * (high + rho4 * b[8]);
            return self.value + self.value * (rho * q);
        }
        self.reanchor(x)
    }

    /// `x^y` by [`Power::pow`], and `x` the new anchor if it can be one.
    #[inline(never)]
    fn reanchor(&mut self, x: f64) -> f64 {
        let value = self.power.pow(x);
        if self.power.path == Path::General
            && (f64::MIN_POSITIVE..f64::INFINITY).contains(&x)
            && (f64::MIN_POSITIVE..f64::INFINITY).contains(&value)
        {
            self.base = x;
            self.inv_base = 1.0 / x;
            self.value = value;
        }
        value
    }
}

/// `scale·(1 + t)` when `|E| ≥ 1000` (`s` its head), where `scale`'s
/// exponent field may have wrapped: overflow, the subnormal range, and the
/// double rounding there avoided as in Arm's `exp`'s `specialcase`.
#[cold]
#[inline(never)]
fn extreme(s: f64, sbits: u64, t: f64) -> f64 {
    // |log2 (1 + t)| < 0.13 for y ≤ 4, so beyond these the result is surely
    // ∞ or rounds to 0.
    if s >= 1025.0 {
        return f64::INFINITY;
    }
    if s <= -1077.0 {
        return 0.0;
    }
    if s > 0.0 {
        // The exponent of scale may have overflowed: take 2^1009 out.
        let scale = f64::from_bits(sbits.wrapping_sub(1009 << 52));
        return (scale + scale * t) * TWO_POW_1009;
    }
    let scale = f64::from_bits(sbits.wrapping_add(1022 << 52));
    let mut y = scale + scale * t;
    if y < 1.0 {
        // Round y to the precision of the subnormal result before scaling
        // (1 + y has the same ulp as the subnormal range has after the
        // 2^-1022 scaling), so that there is a single rounding.
        let lo = scale - y + scale * t;
        let hi = 1.0 + y;
        let lo = 1.0 - hi + y + lo;
        y = (hi + lo) - 1.0;
    }
    y * TWO_POW_MINUS_1022
}

/// `z = x·2^-k` lies in `[OFF, 2·OFF)` (as bits: Arm's `pow.c`).
const OFF: u64 = 0x3fe6_9555_0000_0000;
const LOG_TABLE_BITS: u32 = 7;
const LOG_N: u64 = 1 << LOG_TABLE_BITS;
const EXP_TABLE_BITS: u32 = 7;
const EXP_N: u64 = 1 << EXP_TABLE_BITS;
/// Rounds to a multiple of 1/128 (`x + SHIFT − SHIFT`), the bits of
/// `x + SHIFT` holding that multiple's numerator.
const EXP2_SHIFT: f64 = 1.5 * pow2(45);

const TWO_POW_52: f64 = pow2(52);
const TWO_POW_600: f64 = pow2(600);
const TWO_POW_1009: f64 = pow2(1009);
const TWO_POW_MINUS_1022: f64 = pow2(-1022);

/// `2^e` for a normal power of two.
const fn pow2(e: i32) -> f64 {
    f64::from_bits(((1023 + e) as u64) << 52)
}

/// `2^r − 1 ≈ C1 r + … + C5 r⁵` on `|r| ≤ 1/256` (Arm's `exp2`, N = 128,
/// order 5: absolute error 1.2195·2^-65).
const EXP2_C: [f64; 5] = [
    std::f64::consts::LN_2,
    0.24022650695909065,
    0.0555041086686087,
    0.009618131975721055,
    0.0013332074570119598,
];

/// Arm's `__exp_data.tab` for N = 128: `2^(j/128) ≈ H_j (1 + T_j)` with
/// `[bits(T_j), bits(H_j) − (j << 45)]`.
#[rustfmt::skip]
const EXP2_TABLE: [[u64; 2]; EXP_N as usize] = [
    [0x0000000000000000, 0x3ff0000000000000],
    [0x3c9b3b4f1a88bf6e, 0x3feff63da9fb3335],
    [0xbc7160139cd8dc5d, 0x3fefec9a3e778061],
    [0xbc905e7a108766d1, 0x3fefe315e86e7f85],
    [0x3c8cd2523567f613, 0x3fefd9b0d3158574],
    [0xbc8bce8023f98efa, 0x3fefd06b29ddf6de],
    [0x3c60f74e61e6c861, 0x3fefc74518759bc8],
    [0x3c90a3e45b33d399, 0x3fefbe3ecac6f383],
    [0x3c979aa65d837b6d, 0x3fefb5586cf9890f],
    [0x3c8eb51a92fdeffc, 0x3fefac922b7247f7],
    [0x3c3ebe3d702f9cd1, 0x3fefa3ec32d3d1a2],
    [0xbc6a033489906e0b, 0x3fef9b66affed31b],
    [0xbc9556522a2fbd0e, 0x3fef9301d0125b51],
    [0xbc5080ef8c4eea55, 0x3fef8abdc06c31cc],
    [0xbc91c923b9d5f416, 0x3fef829aaea92de0],
    [0x3c80d3e3e95c55af, 0x3fef7a98c8a58e51],
    [0xbc801b15eaa59348, 0x3fef72b83c7d517b],
    [0xbc8f1ff055de323d, 0x3fef6af9388c8dea],
    [0x3c8b898c3f1353bf, 0x3fef635beb6fcb75],
    [0xbc96d99c7611eb26, 0x3fef5be084045cd4],
    [0x3c9aecf73e3a2f60, 0x3fef54873168b9aa],
    [0xbc8fe782cb86389d, 0x3fef4d5022fcd91d],
    [0x3c8a6f4144a6c38d, 0x3fef463b88628cd6],
    [0x3c807a05b0e4047d, 0x3fef3f49917ddc96],
    [0x3c968efde3a8a894, 0x3fef387a6e756238],
    [0x3c875e18f274487d, 0x3fef31ce4fb2a63f],
    [0x3c80472b981fe7f2, 0x3fef2b4565e27cdd],
    [0xbc96b87b3f71085e, 0x3fef24dfe1f56381],
    [0x3c82f7e16d09ab31, 0x3fef1e9df51fdee1],
    [0xbc3d219b1a6fbffa, 0x3fef187fd0dad990],
    [0x3c8b3782720c0ab4, 0x3fef1285a6e4030b],
    [0x3c6e149289cecb8f, 0x3fef0cafa93e2f56],
    [0x3c834d754db0abb6, 0x3fef06fe0a31b715],
    [0x3c864201e2ac744c, 0x3fef0170fc4cd831],
    [0x3c8fdd395dd3f84a, 0x3feefc08b26416ff],
    [0xbc86a3803b8e5b04, 0x3feef6c55f929ff1],
    [0xbc924aedcc4b5068, 0x3feef1a7373aa9cb],
    [0xbc9907f81b512d8e, 0x3feeecae6d05d866],
    [0xbc71d1e83e9436d2, 0x3feee7db34e59ff7],
    [0xbc991919b3ce1b15, 0x3feee32dc313a8e5],
    [0x3c859f48a72a4c6d, 0x3feedea64c123422],
    [0xbc9312607a28698a, 0x3feeda4504ac801c],
    [0xbc58a78f4817895b, 0x3feed60a21f72e2a],
    [0xbc7c2c9b67499a1b, 0x3feed1f5d950a897],
    [0x3c4363ed60c2ac11, 0x3feece086061892d],
    [0x3c9666093b0664ef, 0x3feeca41ed1d0057],
    [0x3c6ecce1daa10379, 0x3feec6a2b5c13cd0],
    [0x3c93ff8e3f0f1230, 0x3feec32af0d7d3de],
    [0x3c7690cebb7aafb0, 0x3feebfdad5362a27],
    [0x3c931dbdeb54e077, 0x3feebcb299fddd0d],
    [0xbc8f94340071a38e, 0x3feeb9b2769d2ca7],
    [0xbc87deccdc93a349, 0x3feeb6daa2cf6642],
    [0xbc78dec6bd0f385f, 0x3feeb42b569d4f82],
    [0xbc861246ec7b5cf6, 0x3feeb1a4ca5d920f],
    [0x3c93350518fdd78e, 0x3feeaf4736b527da],
    [0x3c7b98b72f8a9b05, 0x3feead12d497c7fd],
    [0x3c9063e1e21c5409, 0x3feeab07dd485429],
    [0x3c34c7855019c6ea, 0x3feea9268a5946b7],
    [0x3c9432e62b64c035, 0x3feea76f15ad2148],
    [0xbc8ce44a6199769f, 0x3feea5e1b976dc09],
    [0xbc8c33c53bef4da8, 0x3feea47eb03a5585],
    [0xbc845378892be9ae, 0x3feea34634ccc320],
    [0xbc93cedd78565858, 0x3feea23882552225],
    [0x3c5710aa807e1964, 0x3feea155d44ca973],
    [0xbc93b3efbf5e2228, 0x3feea09e667f3bcd],
    [0xbc6a12ad8734b982, 0x3feea012750bdabf],
    [0xbc6367efb86da9ee, 0x3fee9fb23c651a2f],
    [0xbc80dc3d54e08851, 0x3fee9f7df9519484],
    [0xbc781f647e5a3ecf, 0x3fee9f75e8ec5f74],
    [0xbc86ee4ac08b7db0, 0x3fee9f9a48a58174],
    [0xbc8619321e55e68a, 0x3fee9feb564267c9],
    [0x3c909ccb5e09d4d3, 0x3feea0694fde5d3f],
    [0xbc7b32dcb94da51d, 0x3feea11473eb0187],
    [0x3c94ecfd5467c06b, 0x3feea1ed0130c132],
    [0x3c65ebe1abd66c55, 0x3feea2f336cf4e62],
    [0xbc88a1c52fb3cf42, 0x3feea427543e1a12],
    [0xbc9369b6f13b3734, 0x3feea589994cce13],
    [0xbc805e843a19ff1e, 0x3feea71a4623c7ad],
    [0xbc94d450d872576e, 0x3feea8d99b4492ed],
    [0x3c90ad675b0e8a00, 0x3feeaac7d98a6699],
    [0x3c8db72fc1f0eab4, 0x3feeace5422aa0db],
    [0xbc65b6609cc5e7ff, 0x3feeaf3216b5448c],
    [0x3c7bf68359f35f44, 0x3feeb1ae99157736],
    [0xbc93091fa71e3d83, 0x3feeb45b0b91ffc6],
    [0xbc5da9b88b6c1e29, 0x3feeb737b0cdc5e5],
    [0xbc6c23f97c90b959, 0x3feeba44cbc8520f],
    [0xbc92434322f4f9aa, 0x3feebd829fde4e50],
    [0xbc85ca6cd7668e4b, 0x3feec0f170ca07ba],
    [0x3c71affc2b91ce27, 0x3feec49182a3f090],
    [0x3c6dd235e10a73bb, 0x3feec86319e32323],
    [0xbc87c50422622263, 0x3feecc667b5de565],
    [0x3c8b1c86e3e231d5, 0x3feed09bec4a2d33],
    [0xbc91bbd1d3bcbb15, 0x3feed503b23e255d],
    [0x3c90cc319cee31d2, 0x3feed99e1330b358],
    [0x3c8469846e735ab3, 0x3feede6b5579fdbf],
    [0xbc82dfcd978e9db4, 0x3feee36bbfd3f37a],
    [0x3c8c1a7792cb3387, 0x3feee89f995ad3ad],
    [0xbc907b8f4ad1d9fa, 0x3feeee07298db666],
    [0xbc55c3d956dcaeba, 0x3feef3a2b84f15fb],
    [0xbc90a40e3da6f640, 0x3feef9728de5593a],
    [0xbc68d6f438ad9334, 0x3feeff76f2fb5e47],
    [0xbc91eee26b588a35, 0x3fef05b030a1064a],
    [0x3c74ffd70a5fddcd, 0x3fef0c1e904bc1d2],
    [0xbc91bdfbfa9298ac, 0x3fef12c25bd71e09],
    [0x3c736eae30af0cb3, 0x3fef199bdd85529c],
    [0x3c8ee3325c9ffd94, 0x3fef20ab5fffd07a],
    [0x3c84e08fd10959ac, 0x3fef27f12e57d14b],
    [0x3c63cdaf384e1a67, 0x3fef2f6d9406e7b5],
    [0x3c676b2c6c921968, 0x3fef3720dcef9069],
    [0xbc808a1883ccb5d2, 0x3fef3f0b555dc3fa],
    [0xbc8fad5d3ffffa6f, 0x3fef472d4a07897c],
    [0xbc900dae3875a949, 0x3fef4f87080d89f2],
    [0x3c74a385a63d07a7, 0x3fef5818dcfba487],
    [0xbc82919e2040220f, 0x3fef60e316c98398],
    [0x3c8e5a50d5c192ac, 0x3fef69e603db3285],
    [0x3c843a59ac016b4b, 0x3fef7321f301b460],
    [0xbc82d52107b43e1f, 0x3fef7c97337b9b5f],
    [0xbc892ab93b470dc9, 0x3fef864614f5a129],
    [0x3c74b604603a88d3, 0x3fef902ee78b3ff6],
    [0x3c83c5ec519d7271, 0x3fef9a51fbc74c83],
    [0xbc8ff7128fd391f0, 0x3fefa4afa2a490da],
    [0xbc8dae98e223747d, 0x3fefaf482d8e67f1],
    [0x3c8ec3bc41aa2008, 0x3fefba1bee615a27],
    [0x3c842b94c3a9eb32, 0x3fefc52b376bba97],
    [0x3c8a64a931d185ee, 0x3fefd0765b6e4540],
    [0xbc8e37bae43be3ed, 0x3fefdbfdad9cbe14],
    [0x3c77893b4d91cd9d, 0x3fefe7c1819e90d8],
    [0x3c5305c14160cc89, 0x3feff3c22b8f71f1],
];

/// One subinterval of `z`: its point `c`, `1/c` rounded, and
/// `log₂ c = log2_c_hi + log2_c_lo` with `log2_c_hi` rounded to a multiple
/// of 2^-16 (`|log2_c_lo| < 2^-17`).
#[derive(Debug, Clone, Copy)]
struct Entry {
    c: f64,
    inv_c: f64,
    log2_c_hi: f64,
    log2_c_lo: f64,
}

/// For subinterval `i` (bits `OFF + i·2^45 ..= OFF + (i + 1)·2^45 − 1`), `c`
/// is its midpoint rounded to a double, except `c = 1` for the one holding
/// 1 (so `pow(1) = 1` exactly); `|z/c − 1| < 2^-7.58` throughout. Made with
/// 256-bit `mpmath`:
///
/// ```text
/// lo, hi = (from_bits(OFF + (i << 45)), from_bits(OFF + ((i + 1) << 45)))
/// c = 1.0 if lo <= 1 < hi else float((mpf(lo) + mpf(hi)) / 2)
/// inv_c = float(1 / mpf(c)); l = log(mpf(c), 2)
/// log2_c_hi = float(nint(l * 2**16) / 2**16); log2_c_lo = float(l - log2_c_hi)
/// ```
#[rustfmt::skip]
#[allow(clippy::excessive_precision, clippy::unreadable_literal)]
const LOG2_TABLE: [Entry; LOG_N as usize] = [
    Entry { c: 0.7076821327209473, inv_c: 1.4130637948355824, log2_c_hi: -0.4988250732421875, log2_c_lo: -1.5264815661554828e-06 },
    Entry { c: 0.7115883827209473, inv_c: 1.4053068097826924, log2_c_hi: -0.4908905029296875, log2_c_lo: 5.365629284721233e-06 },
    Entry { c: 0.7154946327209473, inv_c: 1.397634523402517, log2_c_hi: -0.4829864501953125, log2_c_lo: -7.000684306654815e-07 },
    Entry { c: 0.7194008827209473, inv_c: 1.390045555987865, log2_c_hi: -0.475128173828125, log2_c_lo: -3.991365828103973e-06 },
    Entry { c: 0.7233071327209473, inv_c: 1.3825385576362084, log2_c_hi: -0.467315673828125, log2_c_lo: -4.042534099104378e-06 },
    Entry { c: 0.7272133827209473, inv_c: 1.3751122074491977, log2_c_hi: -0.4595489501953125, log2_c_lo: -3.953697512592137e-07 },
    Entry { c: 0.7311196327209473, inv_c: 1.3677652127578397, log2_c_hi: -0.4518280029296875, log2_c_lo: 7.400966650514273e-06 },
    Entry { c: 0.7350258827209473, inv_c: 1.3604963083723818, log2_c_hi: -0.4441375732421875, log2_c_lo: 4.5313183837544976e-06 },
    Entry { c: 0.7389321327209473, inv_c: 1.3533042558559885, log2_c_hi: -0.436492919921875, log2_c_lo: 6.691052558398059e-06 },
    Entry { c: 0.7428383827209473, inv_c: 1.3461878428213334, log2_c_hi: -0.4288787841796875, log2_c_lo: -9.489473590192361e-07 },
    Entry { c: 0.7467446327209473, inv_c: 1.33914588224927, log2_c_hi: -0.4213104248046875, log2_c_lo: -2.7069804226379196e-06 },
    Entry { c: 0.7506508827209473, inv_c: 1.3321772118287747, log2_c_hi: -0.413787841796875, log2_c_lo: 1.8332456986082049e-06 },
    Entry { c: 0.7545571327209473, inv_c: 1.3252806933173915, log2_c_hi: -0.4062957763671875, log2_c_lo: -2.177247847268603e-06 },
    Entry { c: 0.7584633827209473, inv_c: 1.3184552119214417, log2_c_hi: -0.3988494873046875, log2_c_lo: 9.237899757290269e-07 },
    Entry { c: 0.7623696327209473, inv_c: 1.311699675695285, log2_c_hi: -0.3914337158203125, log2_c_lo: -3.7251857137135915e-06 },
    Entry { c: 0.7662758827209473, inv_c: 1.3050130149589576, log2_c_hi: -0.384063720703125, log2_c_lo: -4.742323529050975e-07 },
    Entry { c: 0.7701821327209473, inv_c: 1.298394181733531, log2_c_hi: -0.3767242431640625, log2_c_lo: -4.1969523055166485e-06 },
    Entry { c: 0.7740883827209473, inv_c: 1.2918421491935659, log2_c_hi: -0.3694305419921875, log2_c_lo: 7.447841344594012e-07 },
    Entry { c: 0.7779946327209473, inv_c: 1.285355911136063, log2_c_hi: -0.3621673583984375, log2_c_lo: -5.341998001992336e-07 },
    Entry { c: 0.7819008827209473, inv_c: 1.2789344814653318, log2_c_hi: -0.354949951171875, log2_c_lo: 7.59288365951853e-06 },
    Entry { c: 0.7858071327209473, inv_c: 1.2725768936932214, log2_c_hi: -0.347747802734375, log2_c_lo: -5.029046593671164e-06 },
    Entry { c: 0.7897133827209473, inv_c: 1.2662822004541863, log2_c_hi: -0.3405914306640625, log2_c_lo: -7.525307980289978e-06 },
    Entry { c: 0.7936196327209473, inv_c: 1.2600494730346725, log2_c_hi: -0.3334808349609375, log2_c_lo: 4.559178241836617e-07 },
    Entry { c: 0.7975258827209473, inv_c: 1.2538778009163347, log2_c_hi: -0.3264007568359375, log2_c_lo: 4.002477772134855e-06 },
    Entry { c: 0.8014321327209473, inv_c: 1.2477662913326095, log2_c_hi: -0.3193511962890625, log2_c_lo: 3.45592685277432e-06 },
    Entry { c: 0.8053383827209473, inv_c: 1.2417140688381962, log2_c_hi: -0.3123321533203125, log2_c_lo: -8.471621487624213e-07 },
    Entry { c: 0.8092446327209473, inv_c: 1.2357202748910059, log2_c_hi: -0.30535888671875, log2_c_lo: 6.683686841810198e-06 },
    Entry { c: 0.8131508827209473, inv_c: 1.2297840674461575, log2_c_hi: -0.29840087890625, log2_c_lo: -4.142208953141734e-06 },
    Entry { c: 0.8170571327209473, inv_c: 1.2239046205616246, log2_c_hi: -0.2914886474609375, log2_c_lo: -2.4850758717741034e-06 },
    Entry { c: 0.8209633827209473, inv_c: 1.2180811240151364, log2_c_hi: -0.28460693359375, log2_c_lo: -3.2861175868674145e-06 },
    Entry { c: 0.8248696327209473, inv_c: 1.2123127829319658, log2_c_hi: -0.2777557373046875, log2_c_lo: -6.232271320541063e-06 },
    Entry { c: 0.8287758827209473, inv_c: 1.2065988174232438, log2_c_hi: -0.2709503173828125, log2_c_lo: 4.2438776232459716e-06 },
    Entry { c: 0.8326821327209473, inv_c: 1.200938462234454, log2_c_hi: -0.26416015625, log2_c_lo: -2.0709769332523826e-06 },
    Entry { c: 0.8365883827209473, inv_c: 1.1953309664037737, log2_c_hi: -0.257415771484375, log2_c_lo: 5.640742900964623e-06 },
    Entry { c: 0.8404946327209473, inv_c: 1.1897755929299434, log2_c_hi: -0.2506866455078125, log2_c_lo: -2.8427338077518928e-06 },
    Entry { c: 0.8444008827209473, inv_c: 1.1842716184493547, log2_c_hi: -0.2440032958984375, log2_c_lo: 3.287863443289082e-06 },
    Entry { c: 0.8483071327209473, inv_c: 1.1788183329220603, log2_c_hi: -0.237335205078125, log2_c_lo: -6.1973899403960596e-06 },
    Entry { c: 0.8522133827209473, inv_c: 1.173415039326418, log2_c_hi: -0.230712890625, log2_c_lo: -4.972269290178289e-07 },
    Entry { c: 0.8561196327209473, inv_c: 1.1680610533620954, log2_c_hi: -0.22412109375, log2_c_lo: 5.40936021827904e-06 },
    Entry { c: 0.8600258827209473, inv_c: 1.1627557031611688, log2_c_hi: -0.2175445556640625, log2_c_lo: -3.46044198558989e-06 },
    Entry { c: 0.8639321327209473, inv_c: 1.1574983290070577, log2_c_hi: -0.2110137939453125, log2_c_lo: 3.6831681994338834e-06 },
    Entry { c: 0.8678383827209473, inv_c: 1.1522882830610515, log2_c_hi: -0.204498291015625, log2_c_lo: -3.408847991808592e-06 },
    Entry { c: 0.8717446327209473, inv_c: 1.1471249290961891, log2_c_hi: -0.198028564453125, log2_c_lo: 6.046008855105101e-06 },
    Entry { c: 0.8756508827209473, inv_c: 1.14200764223826, log2_c_hi: -0.1915740966796875, log2_c_lo: 1.7915285394214002e-06 },
    Entry { c: 0.8795571327209473, inv_c: 1.1369358087137076, log2_c_hi: -0.185150146484375, log2_c_lo: -6.55622052088942e-07 },
    Entry { c: 0.8834633827209473, inv_c: 1.1319088256042211, log2_c_hi: -0.1787567138671875, log2_c_lo: -1.0409933316847557e-06 },
    Entry { c: 0.8873696327209473, inv_c: 1.1269261006078082, log2_c_hi: -0.172393798828125, log2_c_lo: 8.864965506431247e-07 },
    Entry { c: 0.8912758827209473, inv_c: 1.1219870518061505, log2_c_hi: -0.1660614013671875, log2_c_lo: 5.3746208772857275e-06 },
    Entry { c: 0.8951821327209473, inv_c: 1.1170911074380518, log2_c_hi: -0.1597442626953125, log2_c_lo: -2.5908868231900863e-06 },
    Entry { c: 0.8990883827209473, inv_c: 1.1122377056787898, log2_c_hi: -0.1534576416015625, log2_c_lo: -7.509908972266348e-06 },
    Entry { c: 0.9029946327209473, inv_c: 1.1074262944251967, log2_c_hi: -0.147216796875, log2_c_lo: 6.1145333225580135e-06 },
    Entry { c: 0.9069008827209473, inv_c: 1.1026563310862927, log2_c_hi: -0.1409759521484375, log2_c_lo: -7.258821788659037e-06 },
    Entry { c: 0.9108071327209473, inv_c: 1.0979272823793087, log2_c_hi: -0.1347808837890625, log2_c_lo: -1.6215332443582718e-06 },
    Entry { c: 0.9147133827209473, inv_c: 1.093238624130933, log2_c_hi: -0.12860107421875, log2_c_lo: -7.2620848647590386e-06 },
    Entry { c: 0.9186196327209473, inv_c: 1.0885898410836317, log2_c_hi: -0.122467041015625, log2_c_lo: 6.563266999149848e-06 },
    Entry { c: 0.9225258827209473, inv_c: 1.0839804267068869, log2_c_hi: -0.1163330078125, log2_c_lo: -5.698558385940472e-06 },
    Entry { c: 0.9264321327209473, inv_c: 1.079409883013214, log2_c_hi: -0.1102447509765625, log2_c_lo: 1.9492622125495277e-06 },
    Entry { c: 0.9303383827209473, inv_c: 1.0748777203788094, log2_c_hi: -0.1041717529296875, log2_c_lo: -7.931760574307001e-07 },
    Entry { c: 0.9342446327209473, inv_c: 1.0703834573687012, log2_c_hi: -0.0981292724609375, log2_c_lo: 1.5478530064292755e-06 },
    Entry { c: 0.9381508827209473, inv_c: 1.0659266205662674, log2_c_hi: -0.09210205078125, log2_c_lo: -6.074192985713838e-06 },
    Entry { c: 0.9420571327209473, inv_c: 1.0615067444069939, log2_c_hi: -0.08612060546875, log2_c_lo: 7.067865013880495e-06 },
    Entry { c: 0.9459633827209473, inv_c: 1.0571233710163528, log2_c_hi: -0.08013916015625, log2_c_lo: -4.595341217418187e-06 },
    Entry { c: 0.9498696327209473, inv_c: 1.0527760500516812, log2_c_hi: -0.0742034912109375, log2_c_lo: 4.916995404617307e-06 },
    Entry { c: 0.9537758827209473, inv_c: 1.0484643385479446, log2_c_hi: -0.0682830810546875, log2_c_lo: 5.289219593202645e-06 },
    Entry { c: 0.9576821327209473, inv_c: 1.0441878007672756, log2_c_hi: -0.0623779296875, log2_c_lo: -3.279221720842023e-06 },
    Entry { c: 0.9615883827209473, inv_c: 1.039946008052179, log2_c_hi: -0.0565032958984375, log2_c_lo: -5.332528138022903e-06 },
    Entry { c: 0.9654946327209473, inv_c: 1.0357385386823021, log2_c_hi: -0.0506591796875, log2_c_lo: -6.760844187772378e-07 },
    Entry { c: 0.9694008827209473, inv_c: 1.0315649777346665, log2_c_hi: -0.044830322265625, log2_c_lo: -4.37642178445472e-06 },
    Entry { c: 0.9733071327209473, inv_c: 1.0274249169472651, log2_c_hi: -0.039031982421875, log2_c_lo: -9.848128089357926e-07 },
    Entry { c: 0.9772133827209473, inv_c: 1.0233179545859328, log2_c_hi: -0.0332489013671875, log2_c_lo: -5.572390507186427e-06 },
    Entry { c: 0.9811196327209473, inv_c: 1.0192436953143946, log2_c_hi: -0.027496337890625, log2_c_lo: -2.6949556650712156e-06 },
    Entry { c: 0.9850258827209473, inv_c: 1.0152017500674089, log2_c_hi: -0.021759033203125, log2_c_lo: -7.4280973927522245e-06 },
    Entry { c: 0.9889321327209473, inv_c: 1.011191735926914, log2_c_hi: -0.01605224609375, log2_c_lo: -4.332001884490665e-06 },
    Entry { c: 0.9928383827209473, inv_c: 1.0072132760011008, log2_c_hi: -0.0103759765625, log2_c_lo: 6.772214694357374e-06 },
    Entry { c: 0.9967446327209473, inv_c: 1.003265999306328, log2_c_hi: -0.00469970703125, log2_c_lo: -4.456249228099376e-06 },
    Entry { c: 1.0, inv_c: 1.0, log2_c_hi: 0.0, log2_c_lo: 0.0 },
    Entry { c: 1.0091142654418945, inv_c: 0.9909680541104001, log2_c_hi: 0.013092041015625, log2_c_lo: -2.496053277335382e-06 },
    Entry { c: 1.0169267654418945, inv_c: 0.9833549808923171, log2_c_hi: 0.0242156982421875, log2_c_lo: 8.819204918402882e-08 },
    Entry { c: 1.0247392654418945, inv_c: 0.9758579901481317, log2_c_hi: 0.0352630615234375, log2_c_lo: -6.184285421902904e-06 },
    Entry { c: 1.0325517654418945, inv_c: 0.9684744469658976, log2_c_hi: 0.0462188720703125, log2_c_lo: -4.761249562358126e-06 },
    Entry { c: 1.0403642654418945, inv_c: 0.9612017955799839, log2_c_hi: 0.0570831298828125, log2_c_lo: 5.621497321266823e-06 },
    Entry { c: 1.0481767654418945, inv_c: 0.9540375564215221, log2_c_hi: 0.0678863525390625, log2_c_lo: -4.317799260941181e-06 },
    Entry { c: 1.0559892654418945, inv_c: 0.9469793232997828, log2_c_hi: 0.0785980224609375, log2_c_lo: -2.8532687935313e-06 },
    Entry { c: 1.0638017654418945, inv_c: 0.940024760707751, log2_c_hi: 0.0892333984375, log2_c_lo: -4.062127442263235e-06 },
    Entry { c: 1.0716142654418945, inv_c: 0.9331716012455625, log2_c_hi: 0.09979248046875, log2_c_lo: -6.7887397522051295e-06 },
    Entry { c: 1.0794267654418945, inv_c: 0.9264176431558292, log2_c_hi: 0.110260009765625, log2_c_lo: 5.356134999574674e-06 },
    Entry { c: 1.0872392654418945, inv_c: 0.9197607479652262, log2_c_hi: 0.12066650390625, log2_c_lo: 2.9609130258054343e-06 },
    Entry { c: 1.0950517654418945, inv_c: 0.9131988382270334, log2_c_hi: 0.1309967041015625, log2_c_lo: 2.3666208677817546e-06 },
    Entry { c: 1.1028642654418945, inv_c: 0.9067298953596261, log2_c_hi: 0.1412506103515625, log2_c_lo: 4.632414710482265e-06 },
    Entry { c: 1.1106767654418945, inv_c: 0.9003519575761895, log2_c_hi: 0.1514434814453125, log2_c_lo: -4.463767896398114e-06 },
    Entry { c: 1.1184892654418945, inv_c: 0.8940631179011972, log2_c_hi: 0.1615447998046875, log2_c_lo: 6.61057709131601e-06 },
    Entry { c: 1.1263017654418945, inv_c: 0.8878615222694416, log2_c_hi: 0.171600341796875, log2_c_lo: -6.927185295267926e-06 },
    Entry { c: 1.1341142654418945, inv_c: 0.881745367703634, log2_c_hi: 0.1815643310546875, log2_c_lo: 1.6724366623233494e-06 },
    Entry { c: 1.1419267654418945, inv_c: 0.8757129005668128, log2_c_hi: 0.19146728515625, log2_c_lo: 2.8449475800143465e-06 },
    Entry { c: 1.1497392654418945, inv_c: 0.8697624148860018, log2_c_hi: 0.2013092041015625, log2_c_lo: -2.4760649861585257e-06 },
    Entry { c: 1.1575517654418945, inv_c: 0.8638922507437503, log2_c_hi: 0.2110748291015625, log2_c_lo: 1.88280849410141e-06 },
    Entry { c: 1.1653642654418945, inv_c: 0.858100792734373, log2_c_hi: 0.2207794189453125, log2_c_lo: 1.5589426729878408e-06 },
    Entry { c: 1.1731767654418945, inv_c: 0.8523864684818703, log2_c_hi: 0.2304229736328125, log2_c_lo: -2.5694622022215296e-06 },
    Entry { c: 1.1809892654418945, inv_c: 0.846747747216675, log2_c_hi: 0.239990234375, log2_c_lo: 5.617096626050671e-06 },
    Entry { c: 1.1888017654418945, inv_c: 0.8411831384085182, log2_c_hi: 0.24951171875, log2_c_lo: -3.5552706319342515e-06 },
    Entry { c: 1.1966142654418945, inv_c: 0.8356911904528505, log2_c_hi: 0.2589569091796875, log2_c_lo: 1.2581232117656457e-06 },
    Entry { c: 1.2044267654418945, inv_c: 0.8302704894083851, log2_c_hi: 0.268341064453125, log2_c_lo: 5.609450457675779e-06 },
    Entry { c: 1.2122392654418945, inv_c: 0.8249196577834595, log2_c_hi: 0.277679443359375, log2_c_lo: -4.964846673186286e-06 },
    Entry { c: 1.2200517654418945, inv_c: 0.8196373533690242, log2_c_hi: 0.2869415283203125, log2_c_lo: 8.327153543812349e-07 },
    Entry { c: 1.2278642654418945, inv_c: 0.814422268116184, log2_c_hi: 0.2961578369140625, log2_c_lo: -6.750470742011637e-06 },
    Entry { c: 1.2356767654418945, inv_c: 0.8092731270563194, log2_c_hi: 0.3052978515625, log2_c_lo: 3.553588333848087e-06 },
    Entry { c: 1.2434892654418945, inv_c: 0.804188687261915, log2_c_hi: 0.31439208984375, log2_c_lo: 1.963540912720936e-06 },
    Entry { c: 1.2513017654418945, inv_c: 0.7991677368463171, log2_c_hi: 0.32342529296875, log2_c_lo: 4.460569261814115e-06 },
    Entry { c: 1.2591142654418945, inv_c: 0.7942090940007286, log2_c_hi: 0.3324127197265625, log2_c_lo: -3.5052113257099257e-06 },
    Entry { c: 1.2669267654418945, inv_c: 0.7893116060668334, log2_c_hi: 0.341339111328125, log2_c_lo: -5.979262530543123e-06 },
    Entry { c: 1.2747392654418945, inv_c: 0.7844741486435229, log2_c_hi: 0.3502044677734375, log2_c_lo: -2.2786667034557638e-06 },
    Entry { c: 1.2825517654418945, inv_c: 0.7796956247262712, log2_c_hi: 0.3590240478515625, log2_c_lo: -6.991813256835793e-06 },
    Entry { c: 1.2903642654418945, inv_c: 0.774974963877772, log2_c_hi: 0.3677825927734375, log2_c_lo: -4.201727391432914e-06 },
    Entry { c: 1.2981767654418945, inv_c: 0.7703111214285242, log2_c_hi: 0.3764801025390625, log2_c_lo: 6.737857624086771e-06 },
    Entry { c: 1.3059892654418945, inv_c: 0.7657030777061097, log2_c_hi: 0.3851470947265625, log2_c_lo: -4.056002548816088e-06 },
    Entry { c: 1.3138017654418945, inv_c: 0.7611498372919693, log2_c_hi: 0.3937530517578125, log2_c_lo: -5.442451413799555e-06 },
    Entry { c: 1.3216142654418945, inv_c: 0.7566504283045403, log2_c_hi: 0.4022979736328125, log2_c_lo: 3.1907032877987186e-06 },
    Entry { c: 1.3294267654418945, inv_c: 0.7522039017076696, log2_c_hi: 0.410797119140625, log2_c_lo: 7.186040005537606e-06 },
    Entry { c: 1.3372392654418945, inv_c: 0.747809330643269, log2_c_hi: 0.41925048828125, log2_c_lo: 7.134355213604112e-06 },
    Entry { c: 1.3450517654418945, inv_c: 0.7434658097872289, log2_c_hi: 0.4276580810546875, log2_c_lo: 3.6161206673412807e-06 },
    Entry { c: 1.3528642654418945, inv_c: 0.7391724547276468, log2_c_hi: 0.4360198974609375, log2_c_lo: -2.798277410637355e-06 },
    Entry { c: 1.3606767654418945, inv_c: 0.7349284013644778, log2_c_hi: 0.4443206787109375, log2_c_lo: 3.71048303169276e-06 },
    Entry { c: 1.3684892654418945, inv_c: 0.7307328053297467, log2_c_hi: 0.4525909423828125, log2_c_lo: -6.824270724503263e-06 },
    Entry { c: 1.3763017654418945, inv_c: 0.7265848414275092, log2_c_hi: 0.4608001708984375, log2_c_lo: -3.3434635044651113e-06 },
    Entry { c: 1.3841142654418945, inv_c: 0.7224837030927779, log2_c_hi: 0.468963623046875, log2_c_lo: -5.735826550213397e-07 },
    Entry { c: 1.3919267654418945, inv_c: 0.7184286018686696, log2_c_hi: 0.477081298828125, log2_c_lo: 2.0086852326293516e-06 },
    Entry { c: 1.3997392654418945, inv_c: 0.7144187669010644, log2_c_hi: 0.4851531982421875, log2_c_lo: 4.9178664938713075e-06 },
    Entry { c: 1.4075517654418945, inv_c: 0.7104534444500906, log2_c_hi: 0.493194580078125, log2_c_lo: -6.5988930386530006e-06 },
];
