//! `forcetrack_core::power::Power` against a double-double reference and
//! against `f64::powf`.
//!
//! The reference (`reference::pow`) computes `x^y` as `2^K (h + l)` with
//! `h + l` a double-double in `[1, 2)`: `ln x` by one Newton step on
//! `f64::ln`, `exp` by Taylor series after reduction by `ln 2` and `2^10`
//! followed by ten squarings, everything in double-double (products exact by
//! `mul_add`). Its relative error is about 2^-96, i.e. below 2^-43 ulp, so
//! the ulp errors printed here are exact to many digits. It is itself
//! checked against values computed with 300-bit `mpmath`
//! (`reference_matches_mpmath`).
//!
//! Error of a result `v` for the exact value `T`: `|v − T| / ulp(T)` with
//! `ulp(T) = 2^(K − 52)` for `T ≥ 2^-1022` and `2^-1074` below; `+∞` stands
//! for `2^1024` (so rounding up past `f64::MAX` costs what it should).
//!
//! Sample counts keep the whole file at about a second in a debug build;
//! `cargo test --release -p forcetrack-tests --test power -- --ignored`
//! runs the large version (tens of millions of pairs) and prints its figures.

use forcetrack_core::power::{AnchoredPower, Power, MAX_EXPONENT, MIN_EXPONENT};
use forcetrack_core::step_power::TablePower;

/// The bound asserted for the general path (measured: about 0.52 ulp).
const GENERAL_BOUND_ULP: f64 = 1.0;
/// The bound asserted for `y = 3/2` (`x·√x`, two roundings).
const SQRT_CUBE_BOUND_ULP: f64 = 1.5;

/// The bound asserted for `AnchoredPower` (its docs derive 1.7 ulp).
const ANCHORED_BOUND_ULP: f64 = 2.0;

/// SplitMix64: a small deterministic generator (the tests need no crate).
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }

    /// Uniform in `[0, 1)`.
    fn unit(&mut self) -> f64 {
        (self.next() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    /// Uniform in `[a, b)`.
    fn uniform(&mut self, a: f64, b: f64) -> f64 {
        a + (b - a) * self.unit()
    }

    /// Log-uniform in `[a, b)`.
    fn log_uniform(&mut self, a: f64, b: f64) -> f64 {
        (a.ln() + (b.ln() - a.ln()) * self.unit()).exp()
    }

    /// A positive finite double with uniformly random bits: log-uniform over
    /// the whole range, subnormals included (about 1 in 2,000).
    fn positive_finite(&mut self) -> f64 {
        let bits = 1 + self.next() % (f64::MAX.to_bits());
        f64::from_bits(bits)
    }

    /// A base for the accuracy tests: mostly anywhere, sometimes subnormal,
    /// near 1, or an exact power of two.
    fn base(&mut self) -> f64 {
        match self.next() % 16 {
            0 => f64::from_bits(1 + self.next() % (1u64 << 52)), // subnormal
            1 => {
                // 1 ± a few ulps to 1 ± 1/2: ln x ≈ 0.
                let offset = (self.next() % 52 + 1) as i32;
                let d = self.unit() * 2f64.powi(-offset);
                if self.next() % 2 == 0 {
                    1.0 + d
                } else {
                    1.0 - d
                }
            }
            2 => ldexp(1.0, (self.next() % 2098) as i32 - 1074), // 2^k, k in [-1074, 1023]
            3 => self.log_uniform(1e-7, 100.0),                  // what the simulation passes
            _ => self.positive_finite(),
        }
    }
}

/// `v·2^e` exactly (for results that do not under- or overflow).
fn ldexp(mut v: f64, mut e: i32) -> f64 {
    while e > 1000 {
        v *= 2f64.powi(1000);
        e -= 1000;
    }
    while e < -1000 {
        v *= 2f64.powi(-1000);
        e += 1000;
    }
    v * 2f64.powi(e)
}

mod reference {
    //! `x^y` in double-double.

    /// `hi + lo`, `|lo| ≤ ulp(hi)/2`.
    #[derive(Debug, Clone, Copy)]
    pub struct Dd {
        pub hi: f64,
        pub lo: f64,
    }

    fn fast_two_sum(a: f64, b: f64) -> Dd {
        let s = a + b;
        Dd {
            hi: s,
            lo: b - (s - a),
        }
    }

    fn two_sum(a: f64, b: f64) -> Dd {
        let s = a + b;
        let bb = s - a;
        Dd {
            hi: s,
            lo: (a - (s - bb)) + (b - bb),
        }
    }

    fn two_prod(a: f64, b: f64) -> Dd {
        let p = a * b;
        Dd {
            hi: p,
            lo: a.mul_add(b, -p),
        }
    }

    fn add(a: Dd, b: Dd) -> Dd {
        let s = two_sum(a.hi, b.hi);
        let t = two_sum(a.lo, b.lo);
        let u = fast_two_sum(s.hi, s.lo + t.hi);
        fast_two_sum(u.hi, u.lo + t.lo)
    }

    fn mul(a: Dd, b: Dd) -> Dd {
        let p = two_prod(a.hi, b.hi);
        fast_two_sum(p.hi, p.lo + (a.hi * b.lo + a.lo * b.hi))
    }

    fn mul_f(a: Dd, b: f64) -> Dd {
        let p = two_prod(a.hi, b);
        fast_two_sum(p.hi, p.lo + a.lo * b)
    }

    fn scale(a: Dd, s: f64) -> Dd {
        Dd {
            hi: a.hi * s,
            lo: a.lo * s,
        }
    }

    /// ln 2 = LN2[0] + LN2[1] + LN2[2] (to about 2^-160).
    const LN2: [f64; 3] = [
        std::f64::consts::LN_2,
        2.319_046_813_846_299_6e-17,
        5.707_708_438_416_212e-34,
    ];

    /// `n ln 2` in double-double, for an integer `n` of at most 20 bits.
    fn n_ln2(n: f64) -> Dd {
        add(
            add(two_prod(n, LN2[0]), two_prod(n, LN2[1])),
            Dd {
                hi: n * LN2[2],
                lo: 0.0,
            },
        )
    }

    /// `1/i!` in double-double (`i!` is exact for `i ≤ 18`).
    fn inv_factorial(i: u32) -> Dd {
        let f: f64 = (1..=i).map(f64::from).product();
        let q = 1.0 / f;
        let rem = -q.mul_add(f, -1.0);
        fast_two_sum(q, rem / f)
    }

    /// `e^a = 2^K m` with `m` in `[1, 2)`.
    pub fn exp(a: Dd) -> (i32, Dd) {
        let n = (a.hi / LN2[0]).round();
        let r = add(a, scale(n_ln2(n), -1.0));
        let r = scale(r, 1.0 / 1024.0);
        let mut p = inv_factorial(14);
        for i in (0..14).rev() {
            p = add(mul(p, r), inv_factorial(i));
        }
        for _ in 0..10 {
            p = mul(p, p);
        }
        let mut k = n as i32;
        while p.hi >= 2.0 {
            p = scale(p, 0.5);
            k += 1;
        }
        while p.hi < 1.0 {
            p = scale(p, 2.0);
            k -= 1;
        }
        (k, p)
    }

    /// `ln x` for positive finite `x`, in double-double (absolute error
    /// about 2^-96).
    pub fn ln(x: f64) -> Dd {
        let (x, mut e) = if x < f64::MIN_POSITIVE {
            (x * 2f64.powi(54), -54)
        } else {
            (x, 0)
        };
        let bits = x.to_bits();
        e += ((bits >> 52) as i32) - 1023;
        let mut m = f64::from_bits((bits & ((1 << 52) - 1)) | (1023 << 52)); // [1, 2)
        if m > std::f64::consts::SQRT_2 {
            m *= 0.5;
            e += 1;
        }
        let a = m.ln();
        // ln m = a + ln(m e^-a), m e^-a = 1 + t, |t| ≈ 2^-53.
        let (k, w) = exp(Dd { hi: -a, lo: 0.0 });
        let p = mul_f(scale(w, 2f64.powi(k)), m);
        let t = (p.hi - 1.0) + p.lo;
        let ln_m = add(
            two_sum(a, t),
            Dd {
                hi: -0.5 * t * t,
                lo: 0.0,
            },
        );
        add(n_ln2(f64::from(e)), ln_m)
    }

    /// `x^y = 2^K (h + l)`, `h + l` in `[1, 2)`, for positive finite `x`.
    pub fn pow(x: f64, y: f64) -> (i32, Dd) {
        exp(mul_f(ln(x), y))
    }
}

/// The ulp error of `v` as `x^y` (see the file's docs).
fn ulp_error(v: f64, x: f64, y: f64) -> f64 {
    let (k, m) = reference::pow(x, y);
    if v.is_nan() || v < 0.0 {
        return f64::INFINITY;
    }
    if v == f64::INFINITY {
        // As 2^1024 = 2^1023 · 2.
        return match k {
            1024.. => 0.0,
            1023 => ((2.0 - m.hi) - m.lo).abs() * 2f64.powi(52),
            _ => f64::INFINITY,
        };
    }
    if k >= -1022 {
        ((ldexp(v, -k) - m.hi) - m.lo).abs() * 2f64.powi(52)
    } else {
        // Subnormal range: ulp = 2^-1074.
        let got = ldexp(v, 1074);
        ((got - ldexp(m.hi, k + 1074)) - ldexp(m.lo, k + 1074)).abs()
    }
}

/// The ulp error of `power.pow(x)`.
fn power_error(power: &Power, x: f64) -> f64 {
    ulp_error(power.pow(x), x, power.exponent())
}

/// Max and mean ulp error over `count` pairs from `sample`.
#[derive(Debug, Default)]
struct Stats {
    max: f64,
    worst: (f64, f64),
    sum: f64,
    count: u64,
}

impl Stats {
    fn add(&mut self, error: f64, x: f64, y: f64) {
        if error > self.max || error.is_nan() {
            self.max = error;
            self.worst = (x, y);
        }
        self.sum += error;
        self.count += 1;
    }

    fn mean(&self) -> f64 {
        self.sum / self.count as f64
    }

    fn report(&self, what: &str) {
        println!(
            "{what}: max {:.4} ulp (x = {:e}, y = {}), mean {:.4} ulp over {} pairs",
            self.max,
            self.worst.0,
            self.worst.1,
            self.mean(),
            self.count
        );
    }
}

/// Pairs with `y` from `exponent` and `x` from `Rng::base`, each error
/// against the reference; also `f64::powf`'s own error on the same pairs.
fn accuracy(seed: u64, pairs: u64, exponent: impl Fn(&mut Rng) -> f64) -> (Stats, Stats) {
    let mut rng = Rng(seed);
    let (mut ours, mut powf) = (Stats::default(), Stats::default());
    for _ in 0..pairs {
        let y = exponent(&mut rng);
        let power = Power::new(y);
        let x = rng.base();
        ours.add(power_error(&power, x), x, y);
        powf.add(ulp_error(x.powf(y), x, y), x, y);
    }
    (ours, powf)
}

#[test]
fn reference_matches_mpmath() {
    // (x, y, K, h, l): x^y = 2^K (h + l), from 300-bit mpmath.
    // Data, not approximations of constants (2^-1022·(3/4) etc.).
    #[allow(clippy::excessive_precision, clippy::approx_constant)]
    let cases: [(f64, f64, i32, f64, f64); 24] = [
        (0.003, 1.8, -16, 1.884942858022124, 1.165600783498627e-17),
        (7.5, 1.8, 5, 1.1747901479735197, -1.9099923644746677e-17),
        (1e-06, 1.05, -21, 1.0510658093759007, -2.926080888357807e-17),
        (
            10.0,
            1.9999999999990905,
            6,
            1.5624999999967277,
            1.0112019078482618e-16,
        ),
        (
            0.5,
            0.5555555555555556,
            -1,
            1.360790000174377,
            3.9586289110745305e-17,
        ),
        (
            123.456,
            0.5555555555555556,
            3,
            1.8149356698457784,
            -8.98535223145492e-17,
        ),
        (
            0.0001,
            0.9523809523809523,
            -13,
            1.2701825268388867,
            7.117717588577503e-17,
        ),
        (5e-324, 0.5, -537, 1.0, 0.0),
        (
            5e-324,
            0.0625,
            -68,
            1.8340080864093424,
            3.283107224245627e-17,
        ),
        (
            2.2250738585072014e-308,
            0.75,
            -767,
            1.4142135623730951,
            -9.667293313452913e-17,
        ),
        (
            1.7976931348623157e+308,
            0.5,
            511,
            1.9999999999999998,
            1.1102230246251565e-16,
        ),
        (
            1.7976931348623157e+308,
            1.0000001,
            1024,
            1.0000709807903478,
            -7.304824053207688e-17,
        ),
        (
            1.0000000000000002,
            1.8,
            0,
            1.0000000000000004,
            -4.4408920985006215e-17,
        ),
        (
            0.9999999999999999,
            0.7,
            -1,
            1.9999999999999998,
            6.66133814775094e-17,
        ),
        (
            1e-300,
            3.5,
            -3489,
            1.9663230564141694,
            -4.500744884078148e-17,
        ),
        (
            1e+300,
            1.02,
            1016,
            1.4240472694446265,
            -1.5806618268397228e-17,
        ),
        (3.0, 4.0, 6, 1.265625, 0.0),
        (0.1, 0.001, -1, 1.9954001276451065, 8.72122224245797e-17),
        (1e+200, 0.001, 0, 1.5848931924611136, -9.760986922844308e-17),
        (
            1.3998954277548283e-301,
            1.0721,
            -1072,
            1.4410678832604757,
            -1.1754754281285749e-17,
        ),
        (
            7e-200,
            1.5,
            -993,
            1.550360712184408,
            -2.3353050265884412e-17,
        ),
        (
            0.7071067811865476,
            1.9,
            -1,
            1.0352649238413776,
            8.838380269296616e-17,
        ),
        (
            1.4142135623730951,
            0.55,
            0,
            1.2099940892192926,
            2.966961203188992e-17,
        ),
        (
            1e-310,
            1.3,
            -1339,
            1.1999528845718095,
            -9.48969452444474e-17,
        ),
    ];
    for (x, y, k, h, l) in cases {
        let (rk, m) = reference::pow(x, y);
        // The same value may be written 2^K (2 − ε) or 2^(K+1) (1 − ε/2).
        assert!((rk - k).abs() <= 1, "exponent of {x:e}^{y}: {rk} vs {k}");
        let s = ldexp(1.0, rk - k);
        let diff = ((m.hi * s - h) + (m.lo * s - l)).abs();
        assert!(
            diff < 2f64.powi(-90),
            "{x:e}^{y}: reference off by {diff:e}"
        );
    }
}

#[test]
fn within_one_ulp_for_exponents_in_half_to_two() {
    let (ours, powf) = accuracy(1, 40_000, |rng| rng.uniform(0.5, 2.0));
    ours.report("Power::pow, y in [0.5, 2]");
    powf.report("f64::powf, y in [0.5, 2]");
    assert!(ours.max <= GENERAL_BOUND_ULP, "{ours:?}");
}

#[test]
fn within_one_ulp_for_the_simulations_exponents() {
    // n and 1/n on the slider's grid (1 to 2 by 0.05), the default 1.8.
    let mut rng = Rng(2);
    let mut stats = Stats::default();
    for step in 0..=20 {
        let n = 1.0 + 0.05 * f64::from(step);
        for y in [n, 1.0 / n] {
            let power = Power::new(y);
            let bound = if y == 1.5 {
                SQRT_CUBE_BOUND_ULP
            } else {
                GENERAL_BOUND_ULP
            };
            for _ in 0..1_000 {
                let x = rng.base();
                let error = power_error(&power, x);
                assert!(error <= bound, "{x:e}^{y}: {error} ulp");
                stats.add(error, x, y);
            }
        }
    }
    stats.report("Power::pow, n and 1/n for n = 1, 1.05, ..., 2");
}

#[test]
fn within_one_ulp_over_the_whole_domain() {
    let (ours, _) = accuracy(3, 20_000, |rng| rng.log_uniform(MIN_EXPONENT, MAX_EXPONENT));
    ours.report("Power::pow, y log-uniform in [2^-10, 4]");
    assert!(ours.max <= GENERAL_BOUND_ULP, "{ours:?}");
    for y in [MIN_EXPONENT, MAX_EXPONENT, 3.0, 2.5, 0.25, 0.04, 0.17] {
        let power = Power::new(y);
        let mut rng = Rng(4);
        for _ in 0..2_000 {
            let x = rng.base();
            let error = power_error(&power, x);
            assert!(error <= GENERAL_BOUND_ULP, "{x:e}^{y}: {error} ulp");
        }
    }
}

#[test]
fn every_table_subinterval_and_binade_edge() {
    // Bases just around each of the 128 subinterval boundaries of the
    // mantissa (bits OFF + i·2^45) in a few binades, and around 2^k.
    const OFF: u64 = 0x3fe6_9555_0000_0000;
    let mut stats = Stats::default();
    for y in [0.5555555555555556, 1.8, 1.05, 3.7] {
        let power = Power::new(y);
        for i in 0..=128u64 {
            for binade in [-1000i64, -30, 0, 7, 900] {
                let edge = OFF + (i << 45);
                let edge = (edge as i64 + (binade << 52)) as u64;
                for d in [-2i64, -1, 0, 1, 2] {
                    let x = f64::from_bits((edge as i64 + d) as u64);
                    let error = power_error(&power, x);
                    stats.add(error, x, y);
                    assert!(error <= GENERAL_BOUND_ULP, "{x:e}^{y}: {error} ulp");
                }
            }
        }
    }
    stats.report("Power::pow at subinterval edges");
}

#[test]
fn results_near_overflow_underflow_and_the_switch_at_2_pow_1000() {
    // Bases whose power is near 2^1024, 2^-1022, 2^-1074, 2^-1075 and
    // 2^±1000 (where the general path hands over to its careful end).
    let mut rng = Rng(9);
    let mut stats = Stats::default();
    for _ in 0..400 {
        let y = rng.log_uniform(0.25, MAX_EXPONENT);
        let power = Power::new(y);
        for target in [1024.0, 1000.0, -1000.0, -1022.0, -1074.0, -1075.0, -1060.0] {
            let e = target / y;
            if !(-1074.0..1024.0).contains(&e) {
                continue;
            }
            for _ in 0..8 {
                let x = 2f64.powf(e + rng.uniform(-1e-3, 1e-3));
                let x = if x > 0.0 && x.is_finite() {
                    x
                } else {
                    continue;
                };
                let error = power_error(&power, x);
                stats.add(error, x, y);
                assert!(error <= GENERAL_BOUND_ULP, "{x:e}^{y}: {error} ulp");
            }
        }
    }
    stats.report("Power::pow near overflow, underflow and 2^±1000");
    assert!(stats.count > 10_000);
}

#[test]
fn agrees_with_powf_to_one_ulp_on_millions() {
    // f64::powf (glibc's pow here, < 0.52 ulp) as a fast second opinion:
    // both within about half an ulp of the exact value, so their bits
    // differ by at most one (∞ sits one above f64::MAX, 0 one below the
    // least subnormal: the overflow and underflow edges count the same).
    let mut rng = Rng(5);
    let mut differ = 0u64;
    let pairs = 2_000_000u64;
    let mut power = Power::new(1.8);
    for i in 0..pairs {
        if i % 64 == 0 {
            power = Power::new(if i % 128 == 0 {
                rng.uniform(0.5, 2.0)
            } else {
                rng.log_uniform(MIN_EXPONENT, MAX_EXPONENT)
            });
        }
        let y = power.exponent();
        let x = rng.base();
        let (a, b) = (power.pow(x), x.powf(y));
        if a.to_bits() != b.to_bits() {
            differ += 1;
            let gap = a.to_bits().abs_diff(b.to_bits());
            let bound = if y == 1.5 { 2 } else { 1 };
            assert!(gap <= bound, "{x:e}^{y}: {a:e} vs powf {b:e} ({gap} ulp)");
        }
    }
    println!(
        "Power::pow and f64::powf differ (by one ulp) on {differ} of {pairs} pairs ({:.3} %)",
        100.0 * differ as f64 / pairs as f64
    );
}

#[test]
fn new_n_pow_matches_powf_n() {
    // What the integration will rely on: Power::new(n).pow(x) for x.powf(n).
    let mut rng = Rng(6);
    for step in 0..=20 {
        let n = 1.0 + 0.05 * f64::from(step);
        for y in [n, 1.0 / n] {
            let power = Power::new(y);
            assert_eq!(power.exponent(), y);
            for _ in 0..2_000 {
                let x = rng.log_uniform(1e-9, 1e3);
                let (a, b) = (power.pow(x), x.powf(y));
                let gap = a.to_bits().abs_diff(b.to_bits());
                assert!(gap <= 1, "{x:e}^{y}: {a:e} vs powf {b:e}");
            }
        }
    }
}

#[test]
fn special_values_as_powf() {
    let bases = [
        0.0,
        -0.0,
        1.0,
        -1.0,
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::NAN,
        -f64::NAN,
        f64::MIN_POSITIVE,
        -f64::MIN_POSITIVE,
        5e-324,
        -5e-324,
        f64::MAX,
        -f64::MAX,
        -2.5,
        -0.75,
        2.0,
        0.5,
    ];
    let exponents = [
        MIN_EXPONENT,
        0.04,
        0.5,
        0.5555555555555556,
        1.0,
        1.5,
        1.8,
        2.0,
        3.0,
        4.0,
        2.5,
    ];
    for y in exponents {
        let power = Power::new(y);
        for x in bases {
            let (a, b) = (power.pow(x), x.powf(y));
            if b.is_nan() {
                assert!(a.is_nan(), "{x:e}^{y}: {a:e}, powf NaN");
            } else if b == 0.0 || b.is_infinite() {
                assert_eq!(a.to_bits(), b.to_bits(), "{x:e}^{y}: {a:e} vs powf {b:e}");
            } else {
                let gap = a.to_bits().abs_diff(b.to_bits());
                assert!(gap <= 1, "{x:e}^{y}: {a:e} vs powf {b:e}");
            }
        }
    }
}

#[test]
fn exact_cases() {
    let mut rng = Rng(7);
    for _ in 0..10_000 {
        let y = rng.log_uniform(MIN_EXPONENT, MAX_EXPONENT);
        assert_eq!(Power::new(y).pow(1.0), 1.0, "1^{y}");
    }
    for k in -1074..=1023 {
        let x = ldexp(1.0, k);
        // (2^k)^y = 2^(ky) exactly when ky is an integer in range.
        for (y, divisor) in [(0.5, 2), (1.5, 2), (0.25, 4), (1.75, 4), (3.0, 1), (1.0, 1)] {
            if k % divisor == 0 {
                let e = f64::from(k) * y;
                if (-1074.0..1024.0).contains(&e) {
                    assert_eq!(Power::new(y).pow(x), ldexp(1.0, e as i32), "2^{k}^{y}");
                }
            }
        }
        assert_eq!(Power::new(2.0).pow(x), x * x);
        assert_eq!(Power::new(1.0).pow(x), x);
        assert_eq!(Power::new(0.5).pow(x), x.sqrt());
    }
    for _ in 0..10_000 {
        let x = rng.positive_finite();
        assert_eq!(Power::new(2.0).pow(x).to_bits(), (x * x).to_bits());
        assert_eq!(Power::new(0.5).pow(x).to_bits(), x.sqrt().to_bits());
        assert_eq!(Power::new(1.0).pow(x).to_bits(), x.to_bits());
    }
}

#[test]
fn monotone_on_runs_of_neighbouring_bases() {
    // Not guaranteed by the method (nor by glibc's pow), checked where it
    // would break first: across subinterval and binade edges, near 1, and at
    // random places, 200 neighbouring doubles each.
    const OFF: u64 = 0x3fe6_9555_0000_0000;
    let mut rng = Rng(8);
    let mut starts: Vec<u64> = (0..=128u64).map(|i| OFF + (i << 45) - 100).collect();
    starts.extend((0..200).map(|_| rng.positive_finite().to_bits()));
    starts.push(1.0f64.to_bits() - 100);
    starts.push(5e-324f64.to_bits());
    let mut checked = 0u64;
    for y in [0.5555555555555556, 1.8, 1.05, 1.5, 0.9] {
        let power = Power::new(y);
        for &start in &starts {
            let mut previous = power.pow(f64::from_bits(start));
            for d in 1..200u64 {
                let x = f64::from_bits(start + d);
                let v = power.pow(x);
                assert!(
                    v >= previous,
                    "{x:e}^{y} = {v:e} < the power of its predecessor"
                );
                previous = v;
                checked += 1;
            }
        }
    }
    println!("monotone over {checked} neighbouring pairs");
}

#[test]
fn domain_of_the_exponent() {
    for y in [0.0, -1.0, 4.000000000000001, 1e-4, f64::NAN, f64::INFINITY] {
        assert!(Power::try_new(y).is_none(), "{y}");
    }
    for y in [MIN_EXPONENT, MAX_EXPONENT, 1.0, 0.5] {
        assert_eq!(Power::try_new(y).map(|p| p.exponent()), Some(y));
    }
}

#[test]
#[should_panic(expected = "outside")]
fn new_panics_outside_the_domain() {
    let _ = Power::new(5.0);
}

/// The large run: `cargo test --release -p forcetrack-tests --test power --
/// --ignored --nocapture`.
#[test]
#[ignore = "large: a minute in release"]
fn large_accuracy_run() {
    let (ours, powf) = accuracy(11, 4_000_000, |rng| rng.uniform(0.5, 2.0));
    ours.report("Power::pow, y in [0.5, 2]");
    powf.report("f64::powf, y in [0.5, 2]");
    let (ours, powf) = accuracy(12, 2_000_000, |rng| {
        rng.log_uniform(MIN_EXPONENT, MAX_EXPONENT)
    });
    ours.report("Power::pow, y log-uniform in [2^-10, 4]");
    powf.report("f64::powf, y log-uniform in [2^-10, 4]");
    for y in [1.8, 1.0 / 1.8, 1.5] {
        let (ours, powf) = accuracy(13, 1_000_000, |_| y);
        ours.report(&format!("Power::pow, y = {y}"));
        powf.report(&format!("f64::powf, y = {y}"));
    }
}

/// Runs of neighbouring bases, as the rows of a trace give them: each base a
/// random relative step (up to 2^-4, so that both the series and the
/// re-anchoring are taken) from the last, for the simulation's exponents
/// and across the whole domain of `y`, every result within
/// `ANCHORED_BOUND_ULP` of the reference.
#[test]
fn anchored_power_within_two_ulp_on_runs_of_neighbouring_bases() {
    let mut rng = Rng(11);
    let mut stats = Stats::default();
    let mut exponents: Vec<f64> = (0..=20)
        .flat_map(|step| {
            let n = 1.0 + 0.05 * f64::from(step);
            [n, 1.0 / n]
        })
        .collect();
    exponents.extend((0..40).map(|_| rng.log_uniform(MIN_EXPONENT, MAX_EXPONENT)));
    for &y in &exponents {
        let mut anchored = AnchoredPower::new(Power::new(y));
        let mut x = rng.log_uniform(1e-6, 1e3);
        for _ in 0..2_000 {
            let scale = if rng.unit() < 0.1 {
                1.0 / 16.0
            } else {
                1.0 / 256.0
            };
            x *= 1.0 + scale * rng.uniform(-1.0, 1.0);
            let error = ulp_error(anchored.pow(x), x, y);
            assert!(error <= ANCHORED_BOUND_ULP, "{x:e}^{y}: {error} ulp");
            stats.add(error, x, y);
        }
    }
    stats.report("AnchoredPower::pow, runs of neighbouring bases");
}

/// `AnchoredPower` returns what `Power::pow` does on special bases, at the
/// anchor itself, and after them still works near its anchor.
#[test]
fn anchored_power_special_values_and_the_anchor_itself() {
    for y in [0.3, 1.0 / 1.8, 1.5, 1.8, 2.0, 3.0] {
        let power = Power::new(y);
        let mut anchored = AnchoredPower::new(power);
        let x0 = 0.11;
        assert_eq!(anchored.pow(x0).to_bits(), power.pow(x0).to_bits());
        assert_eq!(anchored.pow(x0).to_bits(), power.pow(x0).to_bits());
        for x in [
            0.0,
            -0.0,
            -1.0,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NAN,
            5e-324,
        ] {
            let (a, b) = (anchored.pow(x), power.pow(x));
            assert!(
                a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan()),
                "{x}^{y}"
            );
        }
        let x = x0 * (1.0 + 1e-3);
        assert!(ulp_error(anchored.pow(x), x, y) <= ANCHORED_BOUND_ULP);
    }
}

/// `TablePower` (the step-size controller's `err^-0.17` and `err^0.04`, as
/// powers −0.085 and 0.02 of `err²`; also −0.2 and ½) within its documented
/// bound of `f64::powf` (itself within an ulp, far below the bound): the
/// first neglected term `|q(q − 1)|/2 · 2^-14`, 1 % for the later terms and
/// 1e-15 for the roundings. Bases log-uniform over the held binades
/// `[2^-64, 2^64)`, and each cell's edges, centre and the doubles beside
/// the edges in six binades.
#[test]
fn table_powers_within_their_bound() {
    let mut checked = 0;
    for (seed, q) in [-0.085, 0.02, -0.2, 0.5].into_iter().enumerate() {
        let table = TablePower::new(q);
        let bound = (q * (q - 1.0)).abs() / 2.0 * 2f64.powi(-14) * 1.01 + 1e-15;
        let mut worst: f64 = 0.0;
        let mut check = |x: f64| {
            let exact = x.powf(q);
            let relative = ((table.pow(x) - exact) / exact).abs();
            assert!(
                relative <= bound,
                "q = {q}, x = {x:e}: {} against {exact} ({relative:e} > {bound:e})",
                table.pow(x)
            );
            worst = worst.max(relative);
            checked += 1;
        };
        let mut rng = Rng(0x5eed + seed as u64);
        for _ in 0..100_000 {
            check(rng.log_uniform(2f64.powi(-64), 2f64.powi(64)));
        }
        for e in [-64, -27, -1, 0, 1, 63] {
            for i in 0..128 {
                let m = 1.0 + i as f64 / 128.0;
                for x in [
                    m,
                    f64::from_bits(m.to_bits() + 1),
                    f64::from_bits(m.to_bits() - 1),
                ] {
                    if (1.0..2.0).contains(&x) {
                        check(ldexp(x, e));
                    }
                }
            }
        }
        println!("TablePower({q}): worst relative error {worst:.3e}, bound {bound:.3e}");
    }
    assert_eq!(checked, 4 * (100_000 + 6 * (128 * 3 - 1)));
}

/// Outside the held binades `TablePower` raises the base as if its binary
/// exponent were −64 or 63 (zero and subnormals as `2^-64`): for the
/// controller's `err^-0.17` that is a factor above 40 below 2^-64 and below
/// 0.025 from 2^64 on, which its clamp to `[0.2, 10]` (after `0.9 · err_prev^0.04
/// ≥ 0.9 · 0.69`) turns into the bounds, as it would the exact power.
#[test]
fn table_powers_outside_the_held_binades() {
    let factor = TablePower::new(-0.085);
    for tiny in [
        0.0,
        f64::from_bits(1),
        f64::MIN_POSITIVE,
        1e-30,
        2f64.powi(-65),
    ] {
        let value = factor.pow(tiny);
        assert!(value >= 40.0, "err² = {tiny:e}: {value}");
        assert!(0.9 * 1e-8f64.powf(0.02) * value > 10.0);
    }
    for huge in [2f64.powi(64), 1e30, f64::MAX] {
        let value = factor.pow(huge);
        assert!(value <= 0.025, "err² = {huge:e}: {value}");
        assert!(0.9 * value < 0.2);
    }
    // The memory's power takes err² in [1e-8, 1], inside the tables.
    let memory = TablePower::new(0.02);
    for x in [1e-8, 1e-4, 0.5, 1.0] {
        assert!(((memory.pow(x) - x.powf(0.02)) / x.powf(0.02)).abs() < 1e-6);
    }
}
