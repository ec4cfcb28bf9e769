//! The Student-t distribution's two-sided critical value, for confidence
//! intervals of a mean (paired) or of a difference of means (Welch, with
//! fractional degrees of freedom).
//!
//! Kept our own (issue 11 item 8 asked for statrs where it does the job):
//! statrs 0.19's `StudentsT::inverse_cdf` did not return within 60 s for
//! df = 1e9 (the normal limit this module's test checks), so the critical
//! value stays a bisection on our incomplete beta function.

use engine::identify::features::ln_gamma;

/// Regularised incomplete beta function I_x(a, b), 0 <= x <= 1, by the
/// continued fraction of Numerical Recipes §6.4 (modified Lentz), using
/// the symmetry I_x(a, b) = 1 - I_{1-x}(b, a) where it converges faster.
pub fn incomplete_beta(a: f64, b: f64, x: f64) -> f64 {
    if x <= 0.0 {
        return 0.0;
    }
    if x >= 1.0 {
        return 1.0;
    }
    let ln_front = ln_gamma(a + b) - ln_gamma(a) - ln_gamma(b) + a * x.ln() + b * (1.0 - x).ln();
    if x < (a + 1.0) / (a + b + 2.0) {
        ln_front.exp() * beta_fraction(a, b, x) / a
    } else {
        1.0 - ln_front.exp() * beta_fraction(b, a, 1.0 - x) / b
    }
}

/// The continued fraction of I_x(a, b) (converges for x < (a+1)/(a+b+2)).
fn beta_fraction(a: f64, b: f64, x: f64) -> f64 {
    const TINY: f64 = 1e-300;
    let (qab, qap, qam) = (a + b, a + 1.0, a - 1.0);
    let mut c = 1.0;
    let mut d = 1.0 - qab * x / qap;
    if d.abs() < TINY {
        d = TINY;
    }
    d = 1.0 / d;
    let mut h = d;
    for m in 1..=300 {
        let m = m as f64;
        let m2 = 2.0 * m;
        for aa in [
            m * (b - m) * x / ((qam + m2) * (a + m2)),
            -(a + m) * (qab + m) * x / ((a + m2) * (qap + m2)),
        ] {
            d = 1.0 + aa * d;
            if d.abs() < TINY {
                d = TINY;
            }
            c = 1.0 + aa / c;
            if c.abs() < TINY {
                c = TINY;
            }
            d = 1.0 / d;
            h *= d * c;
        }
        if (d * c - 1.0).abs() < 1e-15 {
            break;
        }
    }
    h
}

/// Two-sided tail probability P(|T| > t) of Student's t with `df` degrees
/// of freedom (df > 0, t >= 0).
pub fn two_sided_p(t: f64, df: f64) -> f64 {
    incomplete_beta(df / 2.0, 0.5, df / (df + t * t))
}

/// The critical value t with P(|T| > t) = 1 - `level` (e.g. level 0.95 gives
/// 1.96 for df = inf, 2.228 for df = 10), for any df > 0 (fractional df from
/// Welch's formula included); NaN for df <= 0 or NaN. Found by bisection on
/// [`two_sided_p`], to 1e-12 relative.
pub fn critical_value(level: f64, df: f64) -> f64 {
    if df.is_nan() || df <= 0.0 {
        return f64::NAN;
    }
    let alpha = 1.0 - level;
    let (mut lo, mut hi) = (0.0f64, 1.0f64);
    while two_sided_p(hi, df) > alpha {
        hi *= 2.0;
        if hi > 1e300 {
            return f64::INFINITY;
        }
    }
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if two_sided_p(mid, df) > alpha {
            lo = mid;
        } else {
            hi = mid;
        }
        if hi - lo <= 1e-12 * hi {
            break;
        }
    }
    0.5 * (lo + hi)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn critical_values_match_the_tables() {
        // Two-sided 95 %: tables of Student's t (e.g. NIST/SEMATECH e-Handbook 1.3.6.7.2).
        for (df, t) in [
            (1.0, 12.706_205),
            (2.0, 4.302_653),
            (3.0, 3.182_446),
            (5.0, 2.570_582),
            (10.0, 2.228_139),
            (30.0, 2.042_272),
            (1e9, 1.959_964),
        ] {
            let c = critical_value(0.95, df);
            assert!((c - t).abs() < 1e-5, "df {df}: {c} vs {t}");
        }
        assert!((critical_value(0.99, 20.0) - 2.845_340).abs() < 1e-5);
        assert!(critical_value(0.95, 0.0).is_nan());
        assert!(critical_value(0.95, f64::NAN).is_nan());
    }

    #[test]
    fn incomplete_beta_edges_and_symmetry() {
        assert_eq!(incomplete_beta(2.0, 3.0, 0.0), 0.0);
        assert_eq!(incomplete_beta(2.0, 3.0, 1.0), 1.0);
        // I_x(1, 1) = x; I_x(a, b) = 1 - I_{1-x}(b, a).
        assert!((incomplete_beta(1.0, 1.0, 0.3) - 0.3).abs() < 1e-14);
        let (a, b, x) = (2.5, 0.5, 0.7);
        assert!((incomplete_beta(a, b, x) + incomplete_beta(b, a, 1.0 - x) - 1.0).abs() < 1e-13);
    }
}
