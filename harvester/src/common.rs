//! What both cranes share: planar vectors, the cylinder-on-a-revolute-joint
//! triangle, cylinder parameters and the slewing-inertia terms.
//!
//! Frame (both cranes): origin on the slew axis at the mount plane, x
//! horizontal outward, y up, metres; angles counter-clockwise positive in
//! that plane (so a boom rising is a positive rotation).

/// Tolerance on joint limits [rad or m]: the published work-space extremes
/// (Table 9 start, Table 10 full reach) lie exactly on the limits by
/// construction (D4, D5), and the parameter defaults are rounded to 1e-6 m,
/// which moves those extremes by up to 8e-6 m (levers of ~5 m).
pub const LIMIT_TOL: f64 = 1e-5;

/// A point or vector in the crane's vertical plane (x outward, y up) [m].
pub type Point = [f64; 2];

/// a + b.
pub fn add(a: Point, b: Point) -> Point {
    [a[0] + b[0], a[1] + b[1]]
}

/// a - b.
pub fn sub(a: Point, b: Point) -> Point {
    [a[0] - b[0], a[1] - b[1]]
}

/// s a.
pub fn scale(a: Point, s: f64) -> Point {
    [a[0] * s, a[1] * s]
}

/// |a|.
pub fn norm(a: Point) -> f64 {
    a[0].hypot(a[1])
}

/// |a - b|.
pub fn dist(a: Point, b: Point) -> f64 {
    norm(sub(a, b))
}

/// Direction angle of `a` from the +x axis [rad].
pub fn angle(a: Point) -> f64 {
    a[1].atan2(a[0])
}

/// Unit vector at angle `t` [rad].
pub fn unit(t: f64) -> Point {
    [t.cos(), t.sin()]
}

/// `a` rotated counter-clockwise by `t` [rad].
pub fn rotate(a: Point, t: f64) -> Point {
    let (s, c) = t.sin_cos();
    [c * a[0] - s * a[1], s * a[0] + c * a[1]]
}

/// `p` rotated by `t` about `centre`.
pub fn rotate_about(p: Point, centre: Point, t: f64) -> Point {
    add(centre, rotate(sub(p, centre), t))
}

/// Wraps an angle into (-pi, pi].
pub fn wrap(t: f64) -> f64 {
    let mut t = t % std::f64::consts::TAU;
    if t > std::f64::consts::PI {
        t -= std::f64::consts::TAU;
    } else if t <= -std::f64::consts::PI {
        t += std::f64::consts::TAU;
    }
    t
}

/// Piston (cap-side) area pi D^2 / 4 [m^2] of bore `bore` [m].
pub fn piston_area(bore: f64) -> f64 {
    std::f64::consts::PI * bore * bore / 4.0
}

/// Annulus (rod-side) area pi (D^2 - d^2) / 4 [m^2].
pub fn annulus_area(bore: f64, rod: f64) -> f64 {
    piston_area(bore) - piston_area(rod)
}

/// A cylinder acting on one revolute joint: pivot P, base pin B on one body,
/// rod eye E on the other; the joint coordinate q rotates E about P relative
/// to B. With r_b = |PB|, r_e = |PE| and psi the angle BPE,
///
/// l(q)^2 = r_b^2 + r_e^2 - 2 r_b r_e cos(psi_0 + q)   (law of cosines)
///
/// and the moment arm of the cylinder force about P is r_b r_e sin(psi) / l.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RevoluteDrive {
    /// |PB| [m].
    pub r_base: f64,
    /// |PE| [m] in the reference pose.
    pub r_eye: f64,
    /// Signed angle from PB to PE at q = 0 [rad].
    pub psi0: f64,
}

impl RevoluteDrive {
    /// From the pivot, base pin and rod eye in the reference pose (q = 0).
    pub fn new(pivot: Point, base: Point, eye: Point) -> Self {
        let (pb, pe) = (sub(base, pivot), sub(eye, pivot));
        Self {
            r_base: norm(pb),
            r_eye: norm(pe),
            psi0: wrap(angle(pe) - angle(pb)),
        }
    }

    /// Pin-to-pin length [m] at joint coordinate `q` [rad].
    pub fn length(&self, q: f64) -> f64 {
        let (a, b) = (self.r_base, self.r_eye);
        (a * a + b * b - 2.0 * a * b * (self.psi0 + q).cos())
            .max(0.0)
            .sqrt()
    }

    /// Joint coordinate [rad] at pin-to-pin length `l` [m], on the branch of
    /// the reference pose (sign of psi_0 + q kept); `None` if no triangle has
    /// that side.
    pub fn angle_at_length(&self, l: f64) -> Option<f64> {
        let (a, b) = (self.r_base, self.r_eye);
        let c = (a * a + b * b - l * l) / (2.0 * a * b);
        if !(-1.0..=1.0).contains(&c) {
            return None;
        }
        let psi = c.acos();
        Some(if self.psi0 >= 0.0 {
            psi - self.psi0
        } else {
            -psi - self.psi0
        })
    }

    /// Moment arm of the cylinder line about the pivot [m] at `q`.
    pub fn moment_arm(&self, q: f64) -> f64 {
        let l = self.length(q);
        self.r_base * self.r_eye * (self.psi0 + q).sin().abs() / l
    }

    /// d l / d q [m/rad] at `q` (signed: positive when raising q extends the cylinder).
    pub fn length_rate(&self, q: f64) -> f64 {
        self.r_base * self.r_eye * (self.psi0 + q).sin() / self.length(q)
    }
}

/// A cylinder's dimensions, pins in the reference pose and lumped masses, as
/// read from one of the per-cylinder parameter groups.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CylinderSpec {
    /// Bore [m].
    pub bore: f64,
    /// Rod diameter [m].
    pub rod: f64,
    /// Stroke [m].
    pub stroke: f64,
    /// Pin-to-pin length fully retracted [m].
    pub min_length: f64,
    /// Number of identical cylinders on the same pins.
    pub count: f64,
    /// Base pin in the reference pose [m].
    pub base: Point,
    /// Rod eye in the reference pose [m].
    pub eye: Point,
    /// Mass of one barrel with cap and gland [kg] (lumped on the base body).
    pub tube_mass: f64,
    /// Mass of one rod with piston [kg] (lumped on the rod-eye body).
    pub rod_mass: f64,
    /// Distance of the barrel's centre of gravity from the base pin [m].
    pub tube_cog: f64,
    /// Distance of the rod's centre of gravity from the rod eye [m].
    pub rod_cog: f64,
}

impl CylinderSpec {
    /// Cap-side piston area [m^2] of one cylinder.
    pub fn area_a(&self) -> f64 {
        piston_area(self.bore)
    }
    /// Rod-side annulus area [m^2] of one cylinder.
    pub fn area_b(&self) -> f64 {
        annulus_area(self.bore, self.rod)
    }
    /// Fully extended pin-to-pin length [m].
    pub fn max_length(&self) -> f64 {
        self.min_length + self.stroke
    }
    /// The cylinder as a drive of the revolute joint at `pivot` (reference pose) [m].
    pub fn drive(&self, pivot: Point) -> RevoluteDrive {
        RevoluteDrive::new(pivot, self.base, self.eye)
    }
    /// Mass of all `count` cylinders [kg].
    pub fn total_mass(&self) -> f64 {
        self.count * (self.tube_mass + self.rod_mass)
    }
    /// Slewing-inertia contribution [kg m^2] of all `count` cylinders with
    /// the base pin at `base` and the rod eye at `eye` (actual pose): barrel
    /// and rod as point masses at their centres of gravity on the pin line.
    pub fn slew_inertia(&self, base: Point, eye: Point) -> f64 {
        let e = scale(sub(eye, base), 1.0 / dist(eye, base));
        let tube = add(base, scale(e, self.tube_cog));
        let rod = sub(eye, scale(e, self.rod_cog));
        self.count * (point_slew_inertia(self.tube_mass, tube) + point_slew_inertia(self.rod_mass, rod))
    }
}

/// The joint range (smallest, largest) [rad] from the angles at the two
/// stroke ends (an end the cylinder cannot reach counts as the other).
pub fn sorted(a: Option<f64>, b: Option<f64>) -> (f64, f64) {
    let (a, b) = (a.unwrap_or(f64::NAN), b.unwrap_or(f64::NAN));
    (a.min(b), a.max(b))
}

/// Slewing inertia [kg m^2] of a point mass `m` [kg] at `p` (distance from
/// the slew axis is |x|; the crane lies in the x-y plane).
pub fn point_slew_inertia(m: f64, p: Point) -> f64 {
    m * p[0] * p[0]
}

/// Slewing inertia [kg m^2] of a uniform slender rod of mass `m` [kg] and
/// length `len` [m] centred at `cog`, its axis at angle `theta` [rad] from
/// the horizontal: m x_c^2 + m (len cos theta)^2 / 12 (parallel-axis theorem,
/// seed 002 §2.5 uses J about the slew axis). The section's own width is
/// neglected (m b^2/12 with b = 0.25 m is below 0.1 % of the totals).
pub fn rod_slew_inertia(m: f64, cog: Point, len: f64, theta: f64) -> f64 {
    let h = len * theta.cos();
    m * cog[0] * cog[0] + m * h * h / 12.0
}

/// Declares one cylinder's parameter group with the common fields; every
/// default carries its own source string.
macro_rules! cylinder_params {
    (
        $(#[$meta:meta])*
        $name:ident {
            bore: $bore:expr, $bore_src:literal;
            rod: $rod:expr, $rod_src:literal;
            stroke: $stroke:expr, $stroke_src:literal;
            min_length: $lmin:expr, $lmin_src:literal;
            count: $count:expr, $count_src:literal;
            base: ($bx:expr, $by:expr), $base_src:literal;
            eye: ($ex:expr, $ey:expr), $eye_src:literal;
            tube_mass: $mt:expr, $mt_src:literal;
            rod_mass: $mr:expr, $mr_src:literal;
            tube_cog: $ct:expr, $ct_src:literal;
            rod_cog: $cr:expr, $cr_src:literal;
        }
    ) => {
        engine::parameters! {
            $(#[$meta])*
            pub struct $name {
                /// Bore (piston) diameter
                bore: "m" = $bore, [0.01, 0.5], $bore_src;
                /// Rod diameter
                rod: "m" = $rod, [0.005, 0.4], $rod_src;
                /// Stroke
                stroke: "m" = $stroke, [0.01, 10.0], $stroke_src;
                /// Pin-to-pin length fully retracted
                min_length: "m" = $lmin, [0.05, 15.0], $lmin_src;
                /// Number of identical cylinders on the same pins (in parallel)
                count: "-" = $count, [1.0, 4.0], $count_src;
                /// Base pin x in the reference pose
                base_x: "m" = $bx, [-20.0, 20.0], $base_src;
                /// Base pin y in the reference pose
                base_y: "m" = $by, [-20.0, 20.0], $base_src;
                /// Rod eye x in the reference pose
                eye_x: "m" = $ex, [-20.0, 20.0], $eye_src;
                /// Rod eye y in the reference pose
                eye_y: "m" = $ey, [-20.0, 20.0], $eye_src;
                /// Mass of one barrel with cap, gland and base eye (lumped on the base body)
                tube_mass: "kg" = $mt, [0.0, 2000.0], $mt_src;
                /// Mass of one rod with piston and rod eye (lumped on the rod-eye body)
                rod_mass: "kg" = $mr, [0.0, 2000.0], $mr_src;
                /// Distance of the barrel's centre of gravity from the base pin
                tube_cog: "m" = $ct, [0.0, 15.0], $ct_src;
                /// Distance of the rod's centre of gravity from the rod eye
                rod_cog: "m" = $cr, [0.0, 15.0], $cr_src;
            }
        }

        impl $name {
            /// The group as a plain [`CylinderSpec`](crate::common::CylinderSpec).
            pub fn spec(&self) -> $crate::common::CylinderSpec {
                $crate::common::CylinderSpec {
                    bore: self.bore,
                    rod: self.rod,
                    stroke: self.stroke,
                    min_length: self.min_length,
                    count: self.count,
                    base: [self.base_x, self.base_y],
                    eye: [self.eye_x, self.eye_y],
                    tube_mass: self.tube_mass,
                    rod_mass: self.rod_mass,
                    tube_cog: self.tube_cog,
                    rod_cog: self.rod_cog,
                }
            }
        }
    };
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn drive_inverts_and_matches_law_of_cosines() {
        let d = RevoluteDrive::new([0.0, 0.0], [0.0, -1.2], [0.8, 0.1]);
        for q in [-0.5, 0.0, 0.3, 0.9] {
            let l = d.length(q);
            let eye = rotate([0.8, 0.1], q);
            assert!((l - dist(eye, [0.0, -1.2])).abs() < 1e-12);
            assert!((d.angle_at_length(l).unwrap() - q).abs() < 1e-9);
            // arm = |dl/dq| (virtual work: F dl = M dq)
            let h = 1e-6;
            let num = (d.length(q + h) - d.length(q - h)) / (2.0 * h);
            assert!((num.abs() - d.moment_arm(q)).abs() < 1e-7);
            assert!((num - d.length_rate(q)).abs() < 1e-7);
        }
    }

    #[test]
    fn areas_and_wrap() {
        assert!((piston_area(0.14) - 0.015394).abs() < 1e-6);
        assert!((annulus_area(0.14, 0.09) - 0.009032).abs() < 1e-6);
        assert!((wrap(3.0 * std::f64::consts::PI) - std::f64::consts::PI).abs() < 1e-12);
        assert!((wrap(-0.5) + 0.5).abs() < 1e-15);
    }
}

/// One-dimensional searches over a joint coordinate for the inverse
/// kinematics: a dense scan (so a feasible set of any shape is found) refined
/// by bisection on the feasibility boundary or by golden section.
pub mod search {
    /// Samples of the scan over [lo, hi].
    pub const SCAN: usize = 4000;

    fn at(lo: f64, hi: f64, i: usize) -> f64 {
        lo + (hi - lo) * i as f64 / SCAN as f64
    }

    /// Bisects the boundary between a feasible `good` and an infeasible `bad`.
    pub fn boundary(mut good: f64, mut bad: f64, ok: &impl Fn(f64) -> bool) -> f64 {
        for _ in 0..100 {
            let m = 0.5 * (good + bad);
            if ok(m) {
                good = m;
            } else {
                bad = m;
            }
        }
        good
    }

    /// Largest x in [lo, hi] with `ok(x)`.
    pub fn largest(lo: f64, hi: f64, ok: impl Fn(f64) -> bool) -> Option<f64> {
        (0..=SCAN).rev().find(|&i| ok(at(lo, hi, i))).map(|i| {
            if i == SCAN {
                hi
            } else {
                boundary(at(lo, hi, i), at(lo, hi, i + 1), &ok)
            }
        })
    }

    /// Smallest x in [lo, hi] with `ok(x)`.
    pub fn smallest(lo: f64, hi: f64, ok: impl Fn(f64) -> bool) -> Option<f64> {
        (0..=SCAN).find(|&i| ok(at(lo, hi, i))).map(|i| {
            if i == 0 {
                lo
            } else {
                boundary(at(lo, hi, i), at(lo, hi, i - 1), &ok)
            }
        })
    }

    /// Feasible x in [lo, hi] closest to `target`.
    pub fn closest(lo: f64, hi: f64, target: f64, ok: impl Fn(f64) -> bool) -> Option<f64> {
        if (lo..=hi).contains(&target) && ok(target) {
            return Some(target);
        }
        let below = if target > lo {
            largest(lo, target.min(hi), &ok)
        } else {
            None
        };
        let above = if target < hi {
            smallest(target.max(lo), hi, &ok)
        } else {
            None
        };
        match (below, above) {
            (Some(b), Some(a)) => Some(if target - b <= a - target { b } else { a }),
            (b, a) => b.or(a),
        }
    }

    /// Feasible x in [lo, hi] minimising `f` (scan, then golden section in
    /// the best sample's feasible neighbourhood).
    pub fn minimise(lo: f64, hi: f64, ok: impl Fn(f64) -> bool, f: impl Fn(f64) -> f64) -> Option<f64> {
        let best = (0..=SCAN)
            .filter(|&i| ok(at(lo, hi, i)))
            .min_by(|&i, &j| f(at(lo, hi, i)).total_cmp(&f(at(lo, hi, j))))?;
        let x = at(lo, hi, best);
        let mut a = if best == 0 { lo } else { at(lo, hi, best - 1) };
        let mut b = if best == SCAN { hi } else { at(lo, hi, best + 1) };
        if !ok(a) {
            a = boundary(x, a, &ok);
        }
        if !ok(b) {
            b = boundary(x, b, &ok);
        }
        let g = 0.5 * (5f64.sqrt() - 1.0);
        for _ in 0..100 {
            let (c, d) = (b - g * (b - a), a + g * (b - a));
            if f(c) < f(d) {
                b = d;
            } else {
                a = c;
            }
        }
        let m = 0.5 * (a + b);
        Some(if f(m) <= f(x) { m } else { x })
    }
}
