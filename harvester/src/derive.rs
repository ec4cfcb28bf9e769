//! How every number the thesis does not print was derived (no CAD exists;
//! DESIGN.md "Assumptions where the seeds are silent": geometry from the
//! published reach, heights, strokes, areas and masses).
//!
//! This module *is* the derivation: it starts from [`crate::published`] and
//! the assumptions in [`assume`], and computes pivots, boom lengths, cylinder
//! pins, joint ranges and masses. The parameter defaults in `c2::params` and
//! `c22::params` are these numbers rounded (0.1 mm, 0.01 kg); a test re-runs
//! the derivation and fails if a default drifts from it. The crate README
//! lists every derived number with its derivation.
//!
//! The procedure (equation numbers refer to the README table):
//!
//! * **Cylinder drives** (all revolute joints): base pin at r_long from the
//!   pivot, rod eye at r_short, laid out so the moment arm is equal at both
//!   stroke ends (the layout that maximises the smallest arm):
//!   r_long^2 = r_short^2 + l_min l_max (D1, derived from
//!   arm(l_min) = arm(l_max) with arm = sqrt(4a^2b^2 - (a^2+b^2-l^2)^2) / 2l).
//!   The largest arm is then r_short, reached inside the stroke.
//! * **Arm from the published moment**: r_short = M / (p_max A_cap) (D2) for
//!   the lift cylinders (Tables 2, 5, 8; p_max = 23.5 MPa) and for the C2's
//!   two tilt cylinders (same 205 kNm, assumption A5).
//! * **Joint ranges** from the law of cosines over l_min..l_max (D3).
//! * **Work space extremes** fix the remaining offsets: (9.9, 0) is the
//!   full-reach point at y = 0 ("full reach", §5.1.2) and (3, 0), the start
//!   of every Table 9 run, is reached at the inner limits with the extensions
//!   retracted (Appendix B: extension initial stroke 0) (D4, D5).
//! * **C22 parallel function**: the pump cylinder's rod side feeds the lift
//!   cylinder's cap side (the only pairing whose full pump stroke fits the
//!   lift stroke: 1.005 m x 0.00885/0.01327 = 0.670 m < 0.800 m, Table 8),
//!   and the lifting-boom length is the one for which a luffing-only move
//!   over the full pump stroke ends at the height it started (D6).
//! * **Masses**: cylinders from their dimensions (steel barrel sized for the
//!   proof pressure, solid rod); boom members with a mass per metre
//!   m' = c M^(2/3) (geometrically similar box sections carrying the root
//!   moment M), c from Table 5 (the C22+ 110 is 100 kg heavier than the
//!   C22+ 100 for 0.4 m more luffing boom and 0.6 m more extension and
//!   extension stroke); the slewing base is the rest of the Table 12 mass.

use crate::common::{annulus_area, dist, piston_area, unit, Point};
use crate::published::{self as pb, CylinderTable};
use std::f64::consts::{FRAC_PI_2, PI};

/// The assumptions, each with its reason. Everything else in the derivation
/// comes from the thesis's tables.
pub mod assume {
    /// Height of the C2's pillar-foot pivot above the mount [m]: the slewing
    /// base (lower and upper part, Table 1 items 3-4) is assumed 0.45 m tall;
    /// no dimension is published. Also the top of the C22's base (its pillar
    /// starts there).
    pub const BASE_HEIGHT: f64 = 0.45;
    /// Horizontal position of the first pivot [m]: on the slew axis (the
    /// pillar stands on the slewing ring; no offset is published).
    pub const PIVOT_X: f64 = 0.0;
    /// Dead length of a cylinder, pin-to-pin retracted minus stroke [m]:
    /// 2 x 75 mm eye ends plus 2.2 bores (piston 0.4 D, gland 0.8 D, cap and
    /// end clearance 1.0 D), typical of mobile-hydraulic cylinders; the
    /// thesis gives no lengths.
    pub fn dead_length(bore: f64) -> f64 {
        0.15 + 2.2 * bore
    }
    /// Length of one eye end [m] (part of the dead length above).
    pub const EYE_END: f64 = 0.075;
    /// Proof pressure factor on p_max for the barrel wall (ISO 10100 tests
    /// cylinders at 1.5 x rated pressure).
    pub const PROOF_FACTOR: f64 = 1.5;
    /// Allowable hoop stress in the barrel at proof pressure [Pa] (E355
    /// tube, yield 355 MPa, with margin); gives 10 mm wall on the 140 mm bore.
    pub const BARREL_STRESS: f64 = 250.0e6;
    /// Steel density [kg/m^3].
    pub const STEEL_DENSITY: f64 = 7850.0;
    /// Protrusion of the last extension's tip (rotator link) beyond the front
    /// of its housing boom when retracted [m]; no drawing survives.
    pub const TIP_PROTRUSION: f64 = 0.3;
    /// Overlap of an extension inside its housing at full stroke [m]
    /// (extension length = stroke + overlap); typical 0.5-0.8 m.
    pub const OVERLAP: f64 = 0.6;
    /// Gap between the extension cylinder's base pin and the rear of the
    /// retracted extension it drives [m] (the pin stays clear of it).
    pub const EXTENSION_PIN_GAP: f64 = 0.05;
    /// Radius of the slewing base taken as a uniform disc [m] (slewing ring
    /// and housings), J = m r^2 / 2; it adds < 0.3 % to any Table 10 value.
    pub const BASE_RADIUS: f64 = 0.4;
    /// The C22+ 110 differs from the C22+ 100 by this much longer luffing
    /// boom [m] (reach +1.0 m = extension stroke +0.6 m, Table 5, plus
    /// 0.4 m of luffing boom); lifting boom, pillar and sections shared.
    pub const C22_110_LUFFING_EXTRA: f64 = 0.4;
}

/// Bisection root of `f` in [a, b] (f(a) f(b) <= 0).
pub fn bisect(mut a: f64, mut b: f64, f: impl Fn(f64) -> f64) -> f64 {
    let (mut fa, fb) = (f(a), f(b));
    assert!(fa * fb <= 0.0, "no sign change on [{a}, {b}]: {fa}, {fb}");
    for _ in 0..200 {
        let m = 0.5 * (a + b);
        let fm = f(m);
        if fa * fm <= 0.0 {
            b = m;
        } else {
            a = m;
            fa = fm;
        }
        if b - a < 1e-14 {
            break;
        }
    }
    0.5 * (a + b)
}

/// A cylinder-on-revolute-joint layout with equal moment arms at both stroke
/// ends (D1).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EqualArmDrive {
    /// Pin-to-pin length retracted [m].
    pub l_min: f64,
    /// Pin-to-pin length extended [m].
    pub l_max: f64,
    /// Long arm (pivot to one pin) [m].
    pub r_long: f64,
    /// Short arm (pivot to the other pin) = largest moment arm [m].
    pub r_short: f64,
    /// Angle at the pivot between the arms, retracted [rad].
    pub psi_min: f64,
    /// Angle at the pivot between the arms, extended [rad].
    pub psi_max: f64,
}

impl EqualArmDrive {
    fn psi(long: f64, short: f64, l: f64) -> f64 {
        ((long * long + short * short - l * l) / (2.0 * long * short))
            .clamp(-1.0, 1.0)
            .acos()
    }

    /// Layout for a given short arm `r_short` (D1).
    pub fn with_arm(bore: f64, stroke: f64, r_short: f64) -> Self {
        let l_min = stroke + assume::dead_length(bore);
        let l_max = l_min + stroke;
        let r_long = (r_short * r_short + l_min * l_max).sqrt();
        Self {
            l_min,
            l_max,
            r_long,
            r_short,
            psi_min: Self::psi(r_long, r_short, l_min),
            psi_max: Self::psi(r_long, r_short, l_max),
        }
    }

    /// Layout whose stroke sweeps the joint through `range` [rad] (D1 + D3);
    /// the short arm must exceed stroke/2 (range 180 deg there).
    pub fn with_range(bore: f64, stroke: f64, range: f64) -> Self {
        let r = bisect(0.5 * stroke * (1.0 + 1e-9), 10.0, |r| {
            Self::with_arm(bore, stroke, r).range() - range
        });
        Self::with_arm(bore, stroke, r)
    }

    /// Joint range swept by the stroke [rad].
    pub fn range(&self) -> f64 {
        self.psi_max - self.psi_min
    }

    /// Angle at the pivot [rad] at stroke `s` [m].
    pub fn psi_at(&self, s: f64) -> f64 {
        Self::psi(self.r_long, self.r_short, self.l_min + s)
    }

    /// Moment arm [m] at pin-to-pin length `l`.
    pub fn arm_at_length(&self, l: f64) -> f64 {
        let (a, b) = (self.r_long, self.r_short);
        let c = (a * a + b * b - l * l) / (2.0 * a * b);
        a * b * (1.0 - c * c).max(0.0).sqrt() / l
    }
}

/// Lumped masses of one cylinder estimated from its dimensions.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CylinderMass {
    /// Barrel with cap, gland and base eye [kg].
    pub tube_mass: f64,
    /// Rod with piston and rod eye [kg].
    pub rod_mass: f64,
    /// Barrel centre of gravity from the base pin [m].
    pub tube_cog: f64,
    /// Rod centre of gravity from the rod eye [m].
    pub rod_cog: f64,
}

/// Cylinder masses (M1): barrel wall t = 1.5 p_max D / (2 sigma) (thin-wall
/// hoop stress at proof pressure), barrel length = dead length - eye ends +
/// stroke, two end closures each pi (D/2 + t)^2 0.4 D; solid rod of length
/// stroke + 1.2 D + eye end, piston pi D^2/4 0.4 D; steel throughout, no oil
/// (Table 12 masses are "without oil").
pub fn cylinder_mass(c: CylinderTable) -> CylinderMass {
    let (d, rod, s) = (c.bore, c.rod, c.stroke);
    let rho = assume::STEEL_DENSITY;
    let t = assume::PROOF_FACTOR * pb::P_MAX * d / (2.0 * assume::BARREL_STRESS);
    let tube_len = s + assume::dead_length(d) - 2.0 * assume::EYE_END;
    let end = PI * (0.5 * d + t).powi(2) * 0.4 * d;
    let tube_mass = rho * (PI * (d + t) * t * tube_len + 2.0 * end);
    let rod_len = s + 1.2 * d + assume::EYE_END;
    let rod_mass = rho * (piston_area(rod) * rod_len + piston_area(d) * 0.4 * d);
    CylinderMass {
        tube_mass,
        rod_mass,
        tube_cog: assume::EYE_END + 0.5 * tube_len,
        rod_cog: 0.5 * rod_len,
    }
}

/// Mass per metre of a boom member [kg/m] carrying root moment `moment` [N m]
/// (M2): geometrically similar box sections have section modulus ~ b^3 and
/// mass per metre ~ b^2, so m' = c (M / 1 kNm)^(2/3).
pub fn mass_per_metre(c: f64, moment: f64) -> f64 {
    c * (moment / 1.0e3).powf(2.0 / 3.0)
}

/// Everything derived for the C2.
#[derive(Clone, Debug, PartialEq)]
pub struct C2Design {
    /// Pillar-foot pivot P1 [m].
    pub p1: Point,
    /// Main-boom pivot P2 with the pillar upright (reference pose) [m].
    pub p2: Point,
    /// Tilt drive (base pin on the base at r_short, eye on the pillar at r_long).
    pub tilt: EqualArmDrive,
    /// Lift drive (base pin on the pillar at r_long, eye on the main boom at r_short).
    pub lift: EqualArmDrive,
    /// Pillar tilt at zero tilt stroke (forward limit) [rad, ccw].
    pub tilt_forward: f64,
    /// Pillar tilt at full tilt stroke (back limit) [rad, ccw].
    pub tilt_back: f64,
    /// Boom angle relative to the pillar at zero lift stroke [rad].
    pub lift_low: f64,
    /// ... at full lift stroke [rad].
    pub lift_high: f64,
    /// Pivot-to-tip length retracted [m].
    pub l_min: f64,
    /// Pivot-to-tip length extended [m].
    pub l_max: f64,
    /// Tilt base pin (on the base) [m].
    pub tilt_base: Point,
    /// Tilt rod eye (on the pillar), reference pose [m].
    pub tilt_eye: Point,
    /// Lift base pin (on the pillar), reference pose [m].
    pub lift_base: Point,
    /// Lift rod eye (on the main boom), reference pose [m].
    pub lift_eye: Point,
    /// Extension cylinder base pin (main boom), reference pose [m].
    pub ext_base: Point,
    /// Extension cylinder rod eye (extension 1), reference pose [m].
    pub ext_eye: Point,
    /// Main boom length from P2 [m].
    pub main_len: f64,
    /// Length of each extension [m].
    pub ext_len: f64,
    /// Front of extension 1 from P2, retracted [m].
    pub ext1_front: f64,
    /// Front of extension 2 (the tip) from P2, retracted [m].
    pub ext2_front: f64,
    /// Root moments [N m]: main boom, extension 1, extension 2, pillar.
    pub moments: [f64; 4],
    /// Masses [kg]: main boom, extension 1, extension 2, pillar, base.
    pub masses: [f64; 5],
    /// Cylinder masses: tilt (one of two), lift, extension.
    pub cylinders: [CylinderMass; 3],
    /// Largest horizontal reach (boom horizontal, pillar forward, extended) [m].
    pub max_reach: f64,
}

/// C2 pillar top at pillar tilt `q` (ccw from upright).
fn c2_p2(p1: Point, height: f64, q: f64) -> Point {
    [p1[0] - height * q.sin(), p1[1] + height * q.cos()]
}

/// Derives the C2 (sliding boom): pillar pivoted at its foot on the base and
/// tilted by the two tilt cylinders; main boom on the pillar top, raised by
/// the lift cylinder; two extensions, the second driven 2:1 by chain (Table 1
/// bodies; §2.2.1 "the pillar with tilting and lifting cylinders").
pub fn c2() -> C2Design {
    let s_pt = pb::table9::START;
    let f_pt = pb::table10::POSITIONS[1];
    let p1 = [assume::PIVOT_X, assume::BASE_HEIGHT];
    let height = pb::c2::HEIGHT_FROM_MOUNT - assume::BASE_HEIGHT;
    let m = pb::c2::LIFTING_MOMENT;
    let lift_arm = m / (pb::P_MAX * piston_area(pb::c2::LIFT.bore));
    let tilt_arm = m / (pb::P_MAX * pb::c2::TILT_COUNT * piston_area(pb::c2::TILT.bore));
    let lift = EqualArmDrive::with_arm(pb::c2::LIFT.bore, pb::c2::LIFT.stroke, lift_arm);
    let tilt = EqualArmDrive::with_arm(pb::c2::TILT.bore, pb::c2::TILT.stroke, tilt_arm);
    let travel = pb::c2::BOOM_EXTENSION_STROKE;
    // D4: the tilt range is placed so that (9.9, 0) is reached fully extended at
    // the forward limit and (3, 0) retracted at the back limit.
    let tilt_forward = bisect((-60.0f64).to_radians(), 0.0, |qf| {
        let qb = qf + tilt.range();
        dist(c2_p2(p1, height, qf), f_pt) - dist(c2_p2(p1, height, qb), s_pt) - travel
    });
    let tilt_back = tilt_forward + tilt.range();
    let l_max = dist(c2_p2(p1, height, tilt_forward), f_pt);
    let l_min = l_max - travel;
    // D5: the lift's lower limit is the boom direction at the start pose.
    let p2s = c2_p2(p1, height, tilt_back);
    let theta_s = (s_pt[1] - p2s[1]).atan2(s_pt[0] - p2s[0]);
    let lift_low = theta_s - tilt_back;
    let lift_high = lift_low + lift.range();
    let p2 = [p1[0], p1[1] + height];
    // Pins in the reference pose (pillar upright, boom horizontal, retracted).
    // Tilt: eye on the pillar axis at r_long, base on the base at r_short; the
    // signed angle base->eye is psi_min - tilt_forward (extension tilts back).
    let beta = FRAC_PI_2 - (tilt.psi_min - tilt_forward);
    let tilt_base = add_pt(p1, scale_pt(unit(beta), tilt.r_short));
    let tilt_eye = [p1[0], p1[1] + tilt.r_long];
    // Lift: base on the pillar axis r_long below P2, eye on the boom at r_short.
    let lift_base = [p2[0], p2[1] - lift.r_long];
    let delta = -FRAC_PI_2 + lift.psi_min - lift_low;
    let lift_eye = add_pt(p2, scale_pt(unit(delta), lift.r_short));
    // Telescope: main boom to the tip minus the protrusion, extensions of
    // stroke + overlap, nested with their fronts at the main boom's front and
    // the tip.
    let stroke = pb::c2::EXTENSION.stroke;
    let ext_len = stroke + assume::OVERLAP;
    let main_len = l_min - assume::TIP_PROTRUSION;
    let ext1_front = main_len;
    let ext2_front = l_min;
    let ext_lmin = stroke + assume::dead_length(pb::c2::EXTENSION.bore);
    let base_u = ext1_front - ext_len - assume::EXTENSION_PIN_GAP;
    let ext_base = [p2[0] + base_u, p2[1]];
    let ext_eye = [p2[0] + base_u + ext_lmin, p2[1]];
    // Masses (M1, M2): root moments scale with the distance to the tip at full
    // extension (tip load), pillar and main boom carry the full moment.
    let c = c22_mass_coefficient();
    let moments = [
        m,
        m * (l_max - main_len) / l_max,
        m * (l_max - main_len - stroke) / l_max,
        m,
    ];
    let cylinders = [
        cylinder_mass(pb::c2::TILT),
        cylinder_mass(pb::c2::LIFT),
        cylinder_mass(pb::c2::EXTENSION),
    ];
    let main = mass_per_metre(c, moments[0]) * main_len;
    let e1 = mass_per_metre(c, moments[1]) * ext_len;
    let e2 = mass_per_metre(c, moments[2]) * ext_len;
    let pillar = mass_per_metre(c, moments[3]) * height;
    let cyl_total = pb::c2::TILT_COUNT * (cylinders[0].tube_mass + cylinders[0].rod_mass)
        + cylinders[1].tube_mass
        + cylinders[1].rod_mass
        + cylinders[2].tube_mass
        + cylinders[2].rod_mass;
    let base = pb::c2::MASSES.cad_unstripped - main - e1 - e2 - pillar - cyl_total;
    let p2f = c2_p2(p1, height, tilt_forward);
    C2Design {
        p1,
        p2,
        tilt,
        lift,
        tilt_forward,
        tilt_back,
        lift_low,
        lift_high,
        l_min,
        l_max,
        tilt_base,
        tilt_eye,
        lift_base,
        lift_eye,
        ext_base,
        ext_eye,
        main_len,
        ext_len,
        ext1_front,
        ext2_front,
        moments,
        masses: [main, e1, e2, pillar, base],
        cylinders,
        max_reach: p2f[0] + l_max,
    }
}

/// Everything derived for the C22.
#[derive(Clone, Debug, PartialEq)]
pub struct C22Design {
    /// Lifting-boom pivot P1 [m].
    pub p1: Point,
    /// Lifting-boom length P1 -> knuckle K [m].
    pub lifting_len: f64,
    /// Knuckle-to-tip length retracted [m].
    pub l2_min: f64,
    /// Knuckle-to-tip length extended [m].
    pub l2_max: f64,
    /// Lift drive (base pin on the pillar at r_long, eye on the lifting boom at r_short).
    pub lift: EqualArmDrive,
    /// Luffing drive (base pin on the lifting boom at r_long, eye on the luffing boom at r_short).
    pub luff: EqualArmDrive,
    /// Lifting-boom angle at zero lift stroke [rad].
    pub lift_low: f64,
    /// ... at full lift stroke [rad].
    pub lift_high: f64,
    /// Luffing-boom fold at full luffing stroke, relative to the lifting boom [rad] (negative).
    pub fold: f64,
    /// Lifting-boom angle at the start pose (3, 0) [rad].
    pub start_lift: f64,
    /// Hydraulic ratio of the parallel function: lift stroke per pump stroke
    /// (pump rod side A_B into lift cap side A_A) [-].
    pub parallel_ratio: f64,
    /// Tip height change over the coupled luffing sweep, lift centred [m] (zero by D6).
    pub parallel_dy: f64,
    /// Lift base pin, lift eye, luff base pin, luff eye, extension base, extension eye [m].
    pub pins: [Point; 6],
    /// Luffing boom length from K [m].
    pub luffing_len: f64,
    /// Extension length [m].
    pub ext_len: f64,
    /// Pillar length (base top to P1) [m].
    pub pillar_len: f64,
    /// Root moments [N m]: lifting boom, luffing boom, extension, pillar.
    pub moments: [f64; 4],
    /// Masses [kg]: lifting boom, luffing boom, extension, pillar, base.
    pub masses: [f64; 5],
    /// Cylinder masses: lift, luff, pump, extension.
    pub cylinders: [CylinderMass; 4],
    /// Mass-per-metre coefficient c of M2 [kg/m per (kNm)^(2/3)].
    pub mass_coefficient: f64,
    /// Extension cylinder mass difference C22+ 110 - C22+ 100 [kg].
    pub ext_cylinder_delta: f64,
    /// Largest horizontal reach (booms in line, horizontal, extended) [m].
    pub max_reach: f64,
}

fn add_pt(a: Point, b: Point) -> Point {
    [a[0] + b[0], a[1] + b[1]]
}

fn scale_pt(a: Point, s: f64) -> Point {
    [a[0] * s, a[1] * s]
}

/// The C22 geometry for a trial lifting-boom length (D4-D6 inner steps).
struct C22Trial {
    l2_min: f64,
    l2_max: f64,
    lift_low: f64,
    start_lift: f64,
    fold: f64,
    luff: EqualArmDrive,
    dy: f64,
}

fn c22_trial(lifting_len: f64, lift: &EqualArmDrive, k: f64) -> C22Trial {
    let s_pt = pb::table9::START;
    let f_pt = pb::table10::POSITIONS[1];
    let y1 = pb::c22::HEIGHT_FROM_MOUNT_MIN;
    let p1 = [assume::PIVOT_X, y1];
    let ext = pb::c22::EXTENSION_STROKE_100;
    // D4: full reach (9.9, 0) with the booms in line, extended, the lifting boom
    // at its lower limit.
    let reach = dist(p1, f_pt);
    let lift_low = (f_pt[1] - y1).atan2(f_pt[0] - p1[0]);
    let l2_max = reach - lifting_len;
    let l2_min = l2_max - ext;
    let knuckle = |phi: f64| add_pt(p1, scale_pt(unit(phi), lifting_len));
    // D5: (3, 0) retracted at the luffing fold limit; the highest lifting-boom
    // angle in range that puts the knuckle l2_min from (3, 0).
    let g = |phi: f64| dist(knuckle(phi), s_pt) - l2_min;
    let n = 400;
    let step = lift.range() / n as f64;
    let mut start_lift = f64::NAN;
    for i in (0..n).rev() {
        let (a, b) = (lift_low + i as f64 * step, lift_low + (i + 1) as f64 * step);
        if g(a) * g(b) <= 0.0 {
            start_lift = bisect(a, b, g);
            break;
        }
    }
    let k_s = knuckle(start_lift);
    let fold = (s_pt[1] - k_s[1]).atan2(s_pt[0] - k_s[0]) - start_lift;
    let luff = EqualArmDrive::with_range(pb::c22::LUFF.bore, pb::c22::LUFF.stroke, -fold);
    // D6: luffing-only move over the full stroke, lift driven by the pump
    // (k m per m), lift centred in its stroke.
    let phi_at = |s_lift: f64| lift_low + lift.psi_at(s_lift) - lift.psi_min;
    let q2_at = |s_luff: f64| -(luff.psi_at(s_luff) - luff.psi_min);
    let tip = |s_lift: f64, s_luff: f64| {
        let phi = phi_at(s_lift);
        add_pt(knuckle(phi), scale_pt(unit(phi + q2_at(s_luff)), l2_min))
    };
    let stroke = pb::c22::PUMP.stroke;
    let l0 = 0.5 * (pb::c22::LIFT.stroke - k * stroke);
    let dy = tip(l0 + k * stroke, stroke)[1] - tip(l0, 0.0)[1];
    C22Trial {
        l2_min,
        l2_max,
        lift_low,
        start_lift,
        fold,
        luff,
        dy,
    }
}

/// Member lengths and root moments of the C22 for given lengths (M2 inputs):
/// (lengths, moments) of lifting boom, luffing boom, extension, pillar.
fn c22_members(lifting_len: f64, l2_min: f64, ext_stroke: f64) -> ([f64; 4], [f64; 4]) {
    let m = pb::c22::LIFTING_TORQUE;
    let l2_max = l2_min + ext_stroke;
    let reach = lifting_len + l2_max;
    let luffing_len = l2_min - assume::TIP_PROTRUSION;
    (
        [
            lifting_len,
            luffing_len,
            ext_stroke + assume::OVERLAP,
            pb::c22::HEIGHT_FROM_MOUNT_MIN - assume::BASE_HEIGHT,
        ],
        [m, m * l2_max / reach, m * (l2_max - luffing_len) / reach, m],
    )
}

fn c22_geometry() -> (f64, EqualArmDrive, f64, C22Trial) {
    let lift_arm = pb::c22::LIFTING_TORQUE / (pb::P_MAX * piston_area(pb::c22::LIFT.bore));
    let lift = EqualArmDrive::with_arm(pb::c22::LIFT.bore, pb::c22::LIFT.stroke, lift_arm);
    let k = annulus_area(pb::c22::PUMP.bore, pb::c22::PUMP.rod) / piston_area(pb::c22::LIFT.bore);
    let a1 = bisect(3.6, 4.6, |a| c22_trial(a, &lift, k).dy);
    let trial = c22_trial(a1, &lift, k);
    (a1, lift, k, trial)
}

/// The mass-per-metre coefficient c of M2 from Table 5: the C22+ 110 weighs
/// 100 kg more than the C22+ 100; with 0.4 m more luffing boom, 0.6 m more
/// extension and a 0.6 m longer extension cylinder,
/// 100 kg = c (0.4 M_luff^(2/3) + 0.6 M_ext^(2/3)) + delta m_cylinder.
pub fn c22_mass_coefficient() -> f64 {
    let (a1, _, _, t) = c22_geometry();
    let (_, mom) = c22_members(a1, t.l2_min, pb::c22::EXTENSION_STROKE_100);
    let dcyl = c22_ext_cylinder_delta();
    let dlen_ext = pb::c22::EXTENSION_STROKE_110 - pb::c22::EXTENSION_STROKE_100;
    let per_c = assume::C22_110_LUFFING_EXTRA * (mom[1] / 1e3).powf(2.0 / 3.0)
        + dlen_ext * (mom[2] / 1e3).powf(2.0 / 3.0);
    (pb::c22::MASS_110 - pb::c22::MASS_100 - dcyl) / per_c
}

fn c22_ext_cylinder(stroke: f64) -> CylinderTable {
    CylinderTable {
        stroke,
        ..pb::c22::EXTENSION
    }
}

fn c22_ext_cylinder_delta() -> f64 {
    let m = |s: f64| {
        let c = cylinder_mass(c22_ext_cylinder(s));
        c.tube_mass + c.rod_mass
    };
    m(pb::c22::EXTENSION_STROKE_110) - m(pb::c22::EXTENSION_STROKE_100)
}

/// Derives the C22+ 100 (parallel crane): fixed pillar, lifting boom on the
/// lift cylinder, luffing boom on the luffing cylinder with the pump cylinder
/// on the same pins (§2.2.2, Table 4), one extension driven directly.
pub fn c22() -> C22Design {
    let (a1, lift, k, t) = c22_geometry();
    let y1 = pb::c22::HEIGHT_FROM_MOUNT_MIN;
    let p1 = [assume::PIVOT_X, y1];
    let kn = [p1[0] + a1, p1[1]];
    // Pins in the reference pose (lifting boom horizontal, luffing boom in
    // line, retracted). Lift: base r_long below P1 on the pillar, eye at
    // r_short on the lifting boom; signed angle base->eye psi_min - lift_low.
    let lift_base = [p1[0], p1[1] - lift.r_long];
    let lift_eye = add_pt(
        p1,
        scale_pt(unit(-FRAC_PI_2 + lift.psi_min - t.lift_low), lift.r_short),
    );
    // Luff: base on the lifting boom axis r_long behind K, eye on the luffing
    // boom's lever at r_short, clockwise from the base direction by psi_min
    // (extension folds the luffing boom down).
    let luff_base = [kn[0] - t.luff.r_long, kn[1]];
    let luff_eye = add_pt(kn, scale_pt(unit(PI - t.luff.psi_min), t.luff.r_short));
    let ext_stroke = pb::c22::EXTENSION_STROKE_100;
    let (lens, moments) = c22_members(a1, t.l2_min, ext_stroke);
    let ext_lmin = ext_stroke + assume::dead_length(pb::c22::EXTENSION.bore);
    let base_u = t.l2_min - lens[2] - assume::EXTENSION_PIN_GAP;
    let ext_base = [kn[0] + base_u, kn[1]];
    let ext_eye = [kn[0] + base_u + ext_lmin, kn[1]];
    let c = c22_mass_coefficient();
    let cylinders = [
        cylinder_mass(pb::c22::LIFT),
        cylinder_mass(pb::c22::LUFF),
        cylinder_mass(pb::c22::PUMP),
        cylinder_mass(c22_ext_cylinder(ext_stroke)),
    ];
    let mut masses = [0.0; 5];
    for i in 0..4 {
        masses[i] = mass_per_metre(c, moments[i]) * lens[i];
    }
    let cyl_total: f64 = cylinders.iter().map(|c| c.tube_mass + c.rod_mass).sum();
    masses[4] = pb::c22::MASSES.cad_unstripped - masses[..4].iter().sum::<f64>() - cyl_total;
    C22Design {
        p1,
        lifting_len: a1,
        l2_min: t.l2_min,
        l2_max: t.l2_max,
        lift,
        luff: t.luff,
        lift_low: t.lift_low,
        lift_high: t.lift_low + lift.range(),
        fold: t.fold,
        start_lift: t.start_lift,
        parallel_ratio: k,
        parallel_dy: t.dy,
        pins: [lift_base, lift_eye, luff_base, luff_eye, ext_base, ext_eye],
        luffing_len: lens[1],
        ext_len: lens[2],
        pillar_len: lens[3],
        moments,
        masses,
        cylinders,
        mass_coefficient: c,
        ext_cylinder_delta: c22_ext_cylinder_delta(),
        max_reach: a1 + t.l2_max,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The unrounded derivation meets its own defining conditions.
    #[test]
    fn derivation_meets_its_conditions() {
        let a = c2();
        let p2 = |q: f64| c2_p2(a.p1, a.p2[1] - a.p1[1], q);
        let (s, f) = (pb::table9::START, pb::table10::POSITIONS[1]);
        // D4: (9.9, 0) extended at the forward limit, (3, 0) retracted at the back limit.
        assert!((dist(p2(a.tilt_forward), f) - a.l_max).abs() < 1e-12);
        assert!((dist(p2(a.tilt_back), s) - a.l_min).abs() < 1e-9);
        assert!((a.l_max - a.l_min - pb::c2::BOOM_EXTENSION_STROKE).abs() < 1e-12);
        // D1: equal arms at both ends, largest arm = r_short (D2 moment).
        for d in [a.tilt, a.lift] {
            assert!((d.arm_at_length(d.l_min) - d.arm_at_length(d.l_max)).abs() < 1e-12);
            assert!((d.arm_at_length((d.l_min * d.l_max).sqrt()) - d.r_short).abs() < 1e-12);
        }
        assert!(
            (pb::P_MAX * piston_area(pb::c2::LIFT.bore) * a.lift.r_short - pb::c2::LIFTING_MOMENT).abs()
                < 1e-6
        );
        // M3: the masses add up to Table 12's unstripped CAD mass.
        let cyl: f64 = a
            .cylinders
            .iter()
            .zip([2.0, 1.0, 1.0])
            .map(|(c, n)| n * (c.tube_mass + c.rod_mass))
            .sum();
        assert!((a.masses.iter().sum::<f64>() + cyl - pb::c2::MASSES.cad_unstripped).abs() < 1e-9);

        let b = c22();
        // D4: in line at full reach; D6: the coupled sweep ends level.
        assert!((b.lifting_len + b.l2_max - dist(b.p1, f)).abs() < 1e-12);
        assert!(b.parallel_dy.abs() < 1e-9);
        assert!((b.luff.range() + b.fold).abs() < 1e-9);
        for d in [b.lift, b.luff] {
            assert!((d.arm_at_length(d.l_min) - d.arm_at_length(d.l_max)).abs() < 1e-12);
        }
        let cyl: f64 = b.cylinders.iter().map(|c| c.tube_mass + c.rod_mass).sum();
        assert!((b.masses.iter().sum::<f64>() + cyl - pb::c22::MASSES.cad_unstripped).abs() < 1e-9);
        // M2 calibration reproduces Table 5's 100 kg.
        let per = |i: usize| mass_per_metre(b.mass_coefficient, b.moments[i]);
        let d110 = 0.4 * per(1) + 0.6 * per(2) + b.ext_cylinder_delta;
        assert!((d110 - (pb::c22::MASS_110 - pb::c22::MASS_100)).abs() < 1e-9);
    }
}
