//! (sin x, cos x) for `f64`, inlinable: musl's (and fdlibm's) algorithm for |x| < 2²⁰·π/2,
//! the one reduction round that is good to 85 bits and the degree-13 and degree-14
//! kernels, written so that it inlines into generated bodies. A call to libm's `sincos`
//! clobbers every vector register in the System V ABI, so an n-joint body spilled all its
//! live values n times around the calls; inlined, the n angles also overlap.
//!
//! Results are those of musl's `sin` and `cos` (the `libm` crate, a port of musl) bit for
//! bit wherever this path is taken, |x| ≤ π/4 without reduction as musl does; the rest
//! (|x| ≥ 2²⁰·π/2, x within 2⁻¹⁶|x| of a multiple of π/2 where the reduction would lose
//! bits, inf and NaN) goes to musl's `sincos` out of line. So an f64 solver computes the
//! same numbers with and without `std`, on every platform. Tests: `sincos::tests`
//! (against `libm` bit for bit, against `std` within 1 ulp).

/// 2/π. The constants are musl's, as its bit patterns.
const INV_PIO2: f64 = f64::from_bits(0x3FE4_5F30_6DC9_C883);
/// The first 33 bits of π/2, so k·PIO2_1 is exact for |k| < 2²⁰.
const PIO2_1: f64 = f64::from_bits(0x3FF9_21FB_5440_0000);
/// π/2 − PIO2_1.
const PIO2_1T: f64 = f64::from_bits(0x3DD0_B461_1A62_6331);
/// 1.5·2⁵²: adding and subtracting it rounds to the nearest integer.
const TO_INT: f64 = 1.5 / f64::EPSILON;
/// musl's bound of its medium case, 2²⁰·π/2 (as the high word 0x413921fb).
const MEDIUM: f64 = 1_647_099.0;

const S1: f64 = f64::from_bits(0xBFC5_5555_5555_5549);
const S2: f64 = f64::from_bits(0x3F81_1111_1110_F8A6);
const S3: f64 = f64::from_bits(0xBF2A_01A0_19C1_61D5);
const S4: f64 = f64::from_bits(0x3EC7_1DE3_57B1_FE7D);
const S5: f64 = f64::from_bits(0xBE5A_E5E6_8A2B_9CEB);
const S6: f64 = f64::from_bits(0x3DE5_D93A_5ACF_D57C);

const C1: f64 = f64::from_bits(0x3FA5_5555_5555_554C);
const C2: f64 = f64::from_bits(0xBF56_C16C_16C1_5177);
const C3: f64 = f64::from_bits(0x3EFA_01A0_19CB_1590);
const C4: f64 = f64::from_bits(0xBE92_7E4F_809C_52AD);
const C5: f64 = f64::from_bits(0x3E21_EE9E_BDB4_B1C4);
const C6: f64 = f64::from_bits(0xBDA8_FAE9_BE88_38D4);

/// (sin x, cos x); see the module's documentation.
#[inline(always)]
pub(crate) fn sin_cos(x: f64) -> (f64, f64) {
    match branch_free(x) {
        (_, _, true) => fallback(x),
        (s, c, false) => (s, c),
    }
}

/// (sin, cos) of K angles: the same numbers as [`sin_cos`] on each, from a branch-free
/// body (selects instead of branches, so it unrolls and pairs into SIMD lanes) and one
/// out-of-line fallback for the whole array when any angle is hard. One call site
/// instead of K keeps the generated body's values in registers around it.
#[inline(always)]
pub(crate) fn sin_cos_all<const K: usize>(x: [f64; K]) -> [(f64, f64); K] {
    let mut out = [(0.0, 0.0); K];
    let mut hard = false;
    for (o, &x) in out.iter_mut().zip(&x) {
        let (s, c, h) = branch_free(x);
        *o = (s, c);
        hard |= h;
    }
    if hard {
        return fallback_all(x);
    }
    out
}

/// musl's easy cases with selects, and whether `x` is a hard one (then the values are
/// to be thrown away). |x| ≲ π/4 is not reduced, as in musl, and below 2⁻²⁷·√2 sin x = x
/// and cos x = 1 to the last bit; otherwise one reduction round, good to 85 bits unless
/// it cancels more than 16 bits (musl's second and third rounds: the fallback).
#[inline(always)]
fn branch_free(x: f64) -> (f64, f64, bool) {
    let high = (x.to_bits() >> 32) as u32 & 0x7fff_ffff;
    let small = high <= 0x3fe9_21fb;
    let k = if small {
        0.0
    } else {
        x * INV_PIO2 + TO_INT - TO_INT
    };
    let r = x - k * PIO2_1;
    let w = k * PIO2_1T;
    let y0 = r - w;
    let y1 = (r - y0) - w;
    let hard = !medium(x) || (!small && exponent(x) - exponent(y0) > 16);
    let s = if small {
        kernel_sin_exact(x)
    } else {
        kernel_sin(y0, y1)
    };
    let c = kernel_cos(y0, y1);
    let tiny = high < 0x3e46_a09e;
    let (s, c) = (if tiny { x } else { s }, if tiny { 1.0 } else { c });
    let quadrant = k as i32;
    let (s, c) = if quadrant & 1 == 1 { (c, -s) } else { (s, c) };
    let (s, c) = if quadrant & 2 == 2 { (-s, -c) } else { (s, c) };
    (s, c, hard)
}

#[cold]
#[inline(never)]
fn fallback_all<const K: usize>(x: [f64; K]) -> [(f64, f64); K] {
    x.map(libm::sincos)
}

#[cold]
#[inline(never)]
fn fallback(x: f64) -> (f64, f64) {
    libm::sincos(x)
}

/// |x| < MEDIUM; false for NaN, which takes the fallback.
#[inline(always)]
fn medium(x: f64) -> bool {
    x.abs() < MEDIUM
}

fn exponent(x: f64) -> i64 {
    ((x.to_bits() >> 52) & 0x7ff) as i64
}

/// x², x³ and the polynomial r of fdlibm's `__kernel_sin`.
#[inline(always)]
fn sin_terms(x: f64) -> (f64, f64, f64) {
    let z = x * x;
    let w = z * z;
    (z, z * x, S2 + z * (S3 + z * S4) + z * w * (S5 + z * S6))
}

/// sin(x + y) for |x| ≤ π/4, y the tail of x (fdlibm's `__kernel_sin` with iy = 1).
#[inline(always)]
fn kernel_sin(x: f64, y: f64) -> f64 {
    let (z, v, r) = sin_terms(x);
    x - ((z * (0.5 * y - v * r) - y) - v * S1)
}

/// sin x for |x| ≤ π/4 and no tail (`__kernel_sin` with iy = 0, a different rounding).
#[inline(always)]
fn kernel_sin_exact(x: f64) -> f64 {
    let (z, v, r) = sin_terms(x);
    x + v * (S1 + z * r)
}

/// cos(x + y) for |x| ≤ π/4 (fdlibm's `__kernel_cos`).
#[inline(always)]
fn kernel_cos(x: f64, y: f64) -> f64 {
    let z = x * x;
    let w = z * z;
    let r = z * (C1 + z * (C2 + z * C3)) + w * w * (C4 + z * (C5 + z * C6));
    let hz = 0.5 * z;
    let w = 1.0 - hz;
    w + (((1.0 - w) - hz) + (z * r - x * y))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Distance in units in the last place (0 for equal values, and for two NaNs).
    fn ulps(a: f64, b: f64) -> u64 {
        if a.is_nan() && b.is_nan() {
            return 0;
        }
        let key = |x: f64| {
            let i = x.to_bits() as i64;
            if i < 0 { i64::MIN - i } else { i }
        };
        key(a).abs_diff(key(b))
    }

    /// x_{k+1} = frac(x_k·φ⁻¹)-spread points over ±range, deterministic.
    fn points(range: f64, count: usize) -> impl Iterator<Item = f64> {
        let golden = 0.618_033_988_749_894_9;
        (0..count).map(move |i| {
            let u = (i as f64 * golden).fract();
            (2.0 * u - 1.0) * range
        })
    }

    #[test]
    fn equals_musl_bit_for_bit() {
        for range in [
            1e-8,
            1.0,
            core::f64::consts::FRAC_PI_4,
            10.0,
            8.0 * core::f64::consts::PI,
            1e3,
            1e6,
            1e9,
        ] {
            for x in points(range, 200_000) {
                let (s, c) = sin_cos(x);
                assert_eq!(s.to_bits(), libm::sin(x).to_bits(), "sin({x:e})");
                assert_eq!(c.to_bits(), libm::cos(x).to_bits(), "cos({x:e})");
            }
        }
    }

    #[cfg(feature = "std")]
    #[test]
    fn within_one_ulp_of_std() {
        let mut worst = 0;
        for range in [1.0, 8.0 * core::f64::consts::PI, 1e3, 1e6] {
            for x in points(range, 500_000) {
                let (s, c) = sin_cos(x);
                let (ss, cc) = x.sin_cos();
                worst = worst.max(ulps(s, ss)).max(ulps(c, cc));
            }
        }
        assert!(worst <= 1, "{worst} ulp");
    }

    #[test]
    fn all_at_once_equals_one_by_one() {
        let hard = [
            f64::NAN,
            f64::INFINITY,
            1e9,
            core::f64::consts::FRAC_PI_2,
            0.0,
            -0.0,
            1e-300,
        ];
        for (i, x) in points(50.0, 20_000).chain(hard).enumerate() {
            let xs = [x, 0.5 * x + 0.1, -x, 3.0 * x];
            let all = sin_cos_all(xs);
            for (y, (s, c)) in xs.into_iter().zip(all) {
                let (ss, cc) = sin_cos(y);
                assert_eq!(
                    (s.to_bits(), c.to_bits()),
                    (ss.to_bits(), cc.to_bits()),
                    "{i}: {y:e}"
                );
            }
        }
    }

    #[test]
    fn near_multiples_of_half_pi_and_edges() {
        // the reduction's hard cases take the fallback, which is musl again
        for k in 1..2000 {
            let x = k as f64 * core::f64::consts::FRAC_PI_2;
            for y in [
                x,
                f64::from_bits(x.to_bits() + 1),
                f64::from_bits(x.to_bits() - 1),
                -x,
            ] {
                let (s, c) = sin_cos(y);
                assert_eq!(s.to_bits(), libm::sin(y).to_bits(), "sin({y:e})");
                assert_eq!(c.to_bits(), libm::cos(y).to_bits(), "cos({y:e})");
            }
        }
        for x in [
            0.0,
            -0.0,
            MEDIUM,
            -MEDIUM,
            f64::MAX,
            f64::MIN_POSITIVE,
            5e-324,
        ] {
            let (s, c) = sin_cos(x);
            assert_eq!(
                (s.to_bits(), c.to_bits()),
                (libm::sin(x).to_bits(), libm::cos(x).to_bits()),
                "{x:e}"
            );
        }
        for x in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            let (s, c) = sin_cos(x);
            assert!(s.is_nan() && c.is_nan(), "{x}");
        }
    }
}
