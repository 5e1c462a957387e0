//! Sines and cosines of several angles at once, for the verification's poses.
//!
//! The check of a table against its source evaluates one `sin_cos` per joint and pose (100
//! poses a robot, both sides sharing them): a tenth of a URDF batch's instructions went to
//! libm's scalar `sincos`, which branches on the argument. Here each lane takes the same
//! straight-line path (a Cody–Waite reduction by π/2 in three parts, then fdlibm's kernel
//! polynomials on [−π/4, π/4] with the reduction's tail), so a block of [`LANES`] angles is a
//! few vector operations. Accuracy is that of fdlibm's `sin` and `cos` (under 1 ulp) for
//! |x| ≤ [`REDUCED_UP_TO`]; a block with any other argument (huge, infinite, NaN) takes
//! libm's `sin_cos` lane by lane.

/// Angles evaluated side by side (a block of poses in the verification).
pub const LANES: usize = 4;

/// One value per lane.
pub type Lanes = [f64; LANES];

/// The largest |x| the straight-line path reduces (the quadrant count `n` stays under 2^20,
/// where `n · PIO2_1` is exact: 33 bits of π/2 times 20 bits).
pub const REDUCED_UP_TO: f64 = 1.0e5;

// π/2 as fdlibm's `__rem_pio2` splits it: two heads of 33 significant bits each (their
// products with the quadrant count are exact) and the tail after them. Every constant is
// fdlibm's bit pattern (its decimal digits beside, which round to it).
const PIO2_1: f64 = f64::from_bits(0x3FF921FB54400000); // 1.570_796_326_734_125_614_17e0
const PIO2_2: f64 = f64::from_bits(0x3DD0B4611A600000); // 6.077_100_506_303_965_976_60e-11
const PIO2_2T: f64 = f64::from_bits(0x3BA3198A2E037073); // 2.022_266_248_795_950_631_54e-21
/// 1.5·2^52: adding and subtracting it rounds a double below 2^51 to the nearest integer,
/// whose low bits are then the low bits of the sum's representation.
const ROUNDER: f64 = 6_755_399_441_055_744.0;

// fdlibm's minimax coefficients of sin and cos on [−π/4, π/4] (`__kernel_sin`,
// `__kernel_cos`).
const S1: f64 = f64::from_bits(0xBFC5555555555549); // -1.666_666_666_666_663_243_48e-1
const S2: f64 = f64::from_bits(0x3F8111111110F8A6); // 8.333_333_333_322_489_461_24e-3
const S3: f64 = f64::from_bits(0xBF2A01A019C161D5); // -1.984_126_982_985_794_931_34e-4
const S4: f64 = f64::from_bits(0x3EC71DE357B1FE7D); // 2.755_731_370_707_006_767_89e-6
const S5: f64 = f64::from_bits(0xBE5AE5E68A2B9CEB); // -2.505_076_025_340_686_341_95e-8
const S6: f64 = f64::from_bits(0x3DE5D93A5ACFD57C); // 1.589_690_995_211_550_102_21e-10
const C1: f64 = f64::from_bits(0x3FA555555555554C); // 4.166_666_666_666_660_190_37e-2
const C2: f64 = f64::from_bits(0xBF56C16C16C15177); // -1.388_888_888_887_410_957_49e-3
const C3: f64 = f64::from_bits(0x3EFA01A019CB1590); // 2.480_158_728_947_672_941_78e-5
const C4: f64 = f64::from_bits(0xBE927E4F809C52AD); // -2.755_731_435_139_066_330_35e-7
const C5: f64 = f64::from_bits(0x3E21EE9EBDB4B1C4); // 2.087_572_321_298_174_827_90e-9
const C6: f64 = f64::from_bits(0xBDA8FAE9BE8838D4); // -1.135_964_755_778_819_482_65e-11

/// `(sin x, cos x)` of every lane.
///
/// ```
/// use dhx_extract::trig::sin_cos_lanes;
/// let x = [0.0, 1.0, -2.5, 1e4];
/// let (s, c) = sin_cos_lanes(x);
/// for (i, x) in x.into_iter().enumerate() {
///     assert!((s[i] - x.sin()).abs() < 2e-16 && (c[i] - x.cos()).abs() < 2e-16);
/// }
/// assert_eq!((s[0], c[0]), (0.0, 1.0));
/// ```
pub fn sin_cos_lanes(x: Lanes) -> (Lanes, Lanes) {
    // NaN is not within the range either
    if x.iter().any(|v| v.is_nan() || v.abs() > REDUCED_UP_TO) {
        let mut s = [0.0; LANES];
        let mut c = [0.0; LANES];
        for i in 0..LANES {
            (s[i], c[i]) = x[i].sin_cos();
        }
        return (s, c);
    }
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx2") {
        // SAFETY: the processor has AVX2, detected just now
        return unsafe { reduced_lanes_avx2(x) };
    }
    reduced_lanes(x)
}

/// [`reduced_lanes`] compiled for AVX2: a block is one 4-wide operation a step where SSE2
/// takes two and the register copies of its two-operand form. No FMA: the products round
/// as on every other processor, so reports do not depend on the machine.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn reduced_lanes_avx2(x: Lanes) -> (Lanes, Lanes) {
    reduced_lanes(x)
}

#[inline(always)]
fn reduced_lanes(x: Lanes) -> (Lanes, Lanes) {
    let mut s = [0.0; LANES];
    let mut c = [0.0; LANES];
    for i in 0..LANES {
        (s[i], c[i]) = reduced(x[i]);
    }
    (s, c)
}

/// One lane's `(sin x, cos x)` for |x| ≤ [`REDUCED_UP_TO`], without a branch on `x`.
#[inline(always)]
fn reduced(x: f64) -> (f64, f64) {
    let shifted = x * std::f64::consts::FRAC_2_PI + ROUNDER;
    let quadrant = shifted.to_bits() & 3;
    let n = shifted - ROUNDER;
    // x − n·π/2 as a head `y0` and a tail `y1`: fdlibm's first two rounds, both always
    // taken. `x − n·PIO2_1` is exact (Sterbenz: for n ≠ 0 the two are within a factor of
    // two), so is `n·PIO2_2`; `w` carries the rest of n·π/2 and the second subtraction's
    // rounding error, good to about 2^-118 relative to x.
    let t = x - n * PIO2_1;
    let u = n * PIO2_2;
    let r = t - u;
    let w = n * PIO2_2T - ((t - r) - u);
    let y0 = r - w;
    let y1 = (r - y0) - w;
    let (ks, kc) = (kernel_sin(y0, y1), kernel_cos(y0, y1));
    // the quadrant turns (sin, cos) by multiples of a right angle
    let (s, c) = if quadrant & 1 == 0 {
        (ks, kc)
    } else {
        (kc, -ks)
    };
    if quadrant & 2 == 0 { (s, c) } else { (-s, -c) }
}

/// sin(x + y) for |x| ≤ π/4 and |y| ≤ ulp(x)/2 (fdlibm's `__kernel_sin`).
#[inline(always)]
fn kernel_sin(x: f64, y: f64) -> f64 {
    let z = x * x;
    let v = z * x;
    let r = S2 + z * (S3 + z * (S4 + z * (S5 + z * S6)));
    x - ((z * (0.5 * y - v * r) - y) - v * S1)
}

/// cos(x + y) for |x| ≤ π/4 and |y| ≤ ulp(x)/2 (fdlibm's `__kernel_cos`).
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
    use proptest::prelude::*;

    /// The distance of `got` from `want` in units of the last place of `want` (at least that
    /// of 2^-60, so values near zero are judged by their absolute error).
    fn ulps(got: f64, want: f64) -> f64 {
        let unit = f64::EPSILON * want.abs().max(2f64.powi(-60));
        (got - want).abs() / unit
    }

    fn check(x: f64) {
        let (s, c) = sin_cos_lanes([x; LANES]);
        let (ws, wc) = x.sin_cos();
        assert!(
            ulps(s[0], ws) <= 1.0,
            "sin({x:e}) = {:e}, libm {ws:e}",
            s[0]
        );
        assert!(
            ulps(c[0], wc) <= 1.0,
            "cos({x:e}) = {:e}, libm {wc:e}",
            c[0]
        );
    }

    proptest! {
        /// Within an ulp of libm (itself within half an ulp or so) over the verification's
        /// range and a prismatic joint's, lane by lane.
        #[test]
        fn matches_libm_within_an_ulp(
            x in prop::array::uniform::<_, LANES>(-3.5..3.5f64),
            far in -REDUCED_UP_TO..REDUCED_UP_TO,
        ) {
            let (s, c) = sin_cos_lanes(x);
            for i in 0..LANES {
                let (ws, wc) = x[i].sin_cos();
                prop_assert!(ulps(s[i], ws) <= 1.0 && ulps(c[i], wc) <= 1.0, "{}", x[i]);
            }
            check(far);
        }
    }

    #[test]
    fn right_angles_and_their_neighbours() {
        use std::f64::consts::{FRAC_PI_2, FRAC_PI_4, PI};
        for k in -8..=8 {
            let x = f64::from(k) * FRAC_PI_2;
            for v in [x, x.next_up(), x.next_down(), x + FRAC_PI_4, x - FRAC_PI_4] {
                check(v);
            }
        }
        for v in [
            0.0,
            -0.0,
            1e-300,
            -1e-300,
            1e-8,
            PI,
            -PI,
            REDUCED_UP_TO,
            -REDUCED_UP_TO,
        ] {
            check(v);
        }
        // the home pose's angle gives the exact values both sides start from
        assert_eq!(sin_cos_lanes([0.0; LANES]), ([0.0; LANES], [1.0; LANES]));
    }

    #[test]
    fn other_arguments_take_libm_and_keep_nan() {
        for odd in [1e6, f64::NAN, f64::INFINITY, -f64::INFINITY] {
            let mut x = [0.5; LANES];
            x[LANES - 1] = odd;
            let (s, c) = sin_cos_lanes(x);
            assert_eq!((s[0], c[0]), 0.5f64.sin_cos());
            let (ws, wc) = odd.sin_cos();
            let same = |a: f64, b: f64| a == b || (a.is_nan() && b.is_nan());
            assert!(same(s[LANES - 1], ws) && same(c[LANES - 1], wc), "{odd}");
        }
    }
}
