//! Derivative-free golden-section search for one bounded parameter.

use super::*;

/// Golden-section search for a 1-parameter fit on `[lo, hi]`; derivative
/// free, so robust to non-smooth (but unimodal) costs. With `Scale::Log`
/// (used only if `lo > 0`, otherwise falls back to linear) the search runs in
/// `ln x` and `tol` is a relative tolerance; with `Scale::Linear` `tol` is
/// absolute in `x`. Stops when the bracket is narrower than `tol` or after
/// `max_evals` evaluations of `f`. NaN costs count as +∞. Returns the best
/// evaluated `(x, f(x))`.
pub fn golden_section(
    f: &dyn Fn(f64) -> f64,
    lo: f64,
    hi: f64,
    scale: Scale,
    tol: f64,
    max_evals: usize,
) -> (f64, f64) {
    let (lo, hi) = if lo <= hi { (lo, hi) } else { (hi, lo) };
    let log = scale == Scale::Log && lo > 0.0;
    let fwd = |x: f64| if log { x.ln() } else { x };
    let inv = |t: f64| {
        let x = if log { t.exp() } else { t };
        x.clamp(lo, hi)
    };
    let eval = |t: f64| {
        let v = f(inv(t));
        if v.is_nan() {
            f64::INFINITY
        } else {
            v
        }
    };
    let (mut a, mut b) = (fwd(lo), fwd(hi));
    if max_evals == 0 {
        return (inv(0.5 * (a + b)), f64::NAN);
    }
    if max_evals == 1 || b - a <= tol {
        let t = 0.5 * (a + b);
        return (inv(t), eval(t));
    }
    const INV_PHI: f64 = 0.618_033_988_749_894_9;
    let mut c = b - INV_PHI * (b - a);
    let mut d = a + INV_PHI * (b - a);
    let mut fc = eval(c);
    let mut fd = eval(d);
    let mut evals = 2;
    let mut best = if fc <= fd { (c, fc) } else { (d, fd) };
    while b - a > tol && evals < max_evals {
        if fc <= fd {
            b = d;
            d = c;
            fd = fc;
            c = b - INV_PHI * (b - a);
            fc = eval(c);
            if fc < best.1 {
                best = (c, fc);
            }
        } else {
            a = c;
            c = d;
            fc = fd;
            d = a + INV_PHI * (b - a);
            fd = eval(d);
            if fd < best.1 {
                best = (d, fd);
            }
        }
        evals += 1;
    }
    (inv(best.0), best.1)
}
