//! Planar kinematics, cylinder lengths, the parallel function and slewing
//! inertia of the C22 (pure functions, no rapier).
//!
//! Chain (seed 002 §2.2.2, Table 4): base/pillar —(P1, lift)— lifting boom
//! —(K, luff)— luffing boom —(prismatic s)— extension. Joint coordinates:
//! `lift` rotates the lifting boom about P1 from the horizontal
//! (counter-clockwise positive = up), `luff` rotates the luffing boom
//! relative to the lifting boom about the knuckle K (positive = up; its
//! range is negative: the luffing cylinder folds it down from in-line),
//! `extension` is the extension's travel. All zero is the reference pose of
//! the parameters. The tip lies on the luffing-boom axis through K:
//! tip = K + (extension_boom.front_retracted + s) u(lift + luff).
//!
//! The pump cylinder sits on the luffing cylinder's pins, so it strokes with
//! it; its rod side feeds the lift cylinder's cap side, so luffing out
//! (luffing cylinder retracting) lowers the lifting boom by
//! [`C22Params::parallel_ratio`] metres of lift stroke per metre of luffing
//! stroke and the tip moves roughly level (the parallel function, §2.2.2).

use super::params::C22Params;
use crate::common::{
    add, angle, dist, rod_slew_inertia, rotate_about, scale, search, sorted, unit, wrap, Point,
    RevoluteDrive, LIMIT_TOL,
};

/// Joint coordinates of the C22.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct C22Pose {
    /// Lifting-boom angle from the horizontal [rad] (positive = up).
    pub lift: f64,
    /// Luffing-boom angle relative to the lifting boom [rad] (negative = folded down).
    pub luff: f64,
    /// Travel of the extension [m] (= extension-cylinder stroke).
    pub extension: f64,
}

/// Cylinder strokes of the C22 [m] (0 = fully retracted).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct C22Strokes {
    /// Lift cylinder.
    pub lift: f64,
    /// Luffing cylinder.
    pub luff: f64,
    /// Pump cylinder.
    pub pump: f64,
    /// Extension cylinder.
    pub extension: f64,
}

/// Base pin and rod eye of every cylinder in a pose [m].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct C22Pins {
    /// Lift cylinder (base, eye).
    pub lift: (Point, Point),
    /// Luffing cylinder (base, eye).
    pub luff: (Point, Point),
    /// Pump cylinder (base, eye).
    pub pump: (Point, Point),
    /// Extension cylinder (base, eye).
    pub extension: (Point, Point),
}

/// How the inverse kinematics resolves the C22's redundancy (lift, luff and
/// extension for two tip coordinates); the knuckle is always above the line
/// from P1 to the tip.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum C22Redundancy {
    /// Shortest extension that reaches: the booms give the reach, the
    /// extension the rest (a parallel crane's working mode). The default.
    MinExtension,
    /// Longest extension that reaches.
    MaxExtension,
}

/// Slewing-inertia terms of one pose [kg m^2], by body.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct C22Inertia {
    /// Slewing base (disc).
    pub base: f64,
    /// Pillar (on the axis).
    pub pillar: f64,
    /// Lifting boom.
    pub lifting_boom: f64,
    /// Luffing boom.
    pub luffing_boom: f64,
    /// Extension.
    pub extension_boom: f64,
    /// Lift, luffing, pump and extension cylinders.
    pub cylinders: f64,
    /// Rotator/head and payload at the tip.
    pub tip: f64,
}

impl C22Inertia {
    /// Sum of all terms [kg m^2].
    pub fn total(&self) -> f64 {
        self.base
            + self.pillar
            + self.lifting_boom
            + self.luffing_boom
            + self.extension_boom
            + self.cylinders
            + self.tip
    }
}

impl C22Params {
    /// Lifting-boom pivot P1 [m].
    pub fn p1(&self) -> Point {
        [self.pillar.pivot_x, self.pillar.pivot_y]
    }

    /// Knuckle K in the reference pose [m].
    pub fn knuckle_ref(&self) -> Point {
        [
            self.pillar.pivot_x + self.lifting_boom.length,
            self.pillar.pivot_y,
        ]
    }

    /// Lift cylinder on the lifting-boom joint (pivot P1).
    pub fn lift_drive(&self) -> RevoluteDrive {
        self.lift.spec().drive(self.p1())
    }

    /// Luffing cylinder on the knuckle (pivot K), in the lifting boom's frame.
    pub fn luff_drive(&self) -> RevoluteDrive {
        self.luff.spec().drive(self.knuckle_ref())
    }

    /// Pump cylinder on the knuckle (pivot K), in the lifting boom's frame.
    pub fn pump_drive(&self) -> RevoluteDrive {
        self.pump.spec().drive(self.knuckle_ref())
    }

    /// Lifting-boom angle [rad] at lift stroke `s` [m].
    pub fn lift_at_stroke(&self, s: f64) -> Option<f64> {
        self.lift_drive().angle_at_length(self.lift.min_length + s)
    }

    /// Luffing angle [rad] at luffing stroke `s` [m].
    pub fn luff_at_stroke(&self, s: f64) -> Option<f64> {
        self.luff_drive().angle_at_length(self.luff.min_length + s)
    }

    /// Lift range (smallest, largest) [rad].
    pub fn lift_range(&self) -> (f64, f64) {
        sorted(self.lift_at_stroke(0.0), self.lift_at_stroke(self.lift.stroke))
    }

    /// Luffing range (smallest, largest) [rad].
    pub fn luff_range(&self) -> (f64, f64) {
        sorted(self.luff_at_stroke(0.0), self.luff_at_stroke(self.luff.stroke))
    }

    /// Extension travel range [m].
    pub fn extension_range(&self) -> (f64, f64) {
        (0.0, self.extension.stroke)
    }

    /// Whether every joint of `pose` is within the range its cylinder allows
    /// (the pump cylinder, on the luffing pins, is checked too).
    pub fn within_limits(&self, pose: &C22Pose) -> bool {
        let inside = |x: f64, (lo, hi): (f64, f64)| x >= lo - LIMIT_TOL && x <= hi + LIMIT_TOL;
        let pump = self.pump_drive().length(pose.luff) - self.pump.min_length;
        inside(pose.lift, self.lift_range())
            && inside(pose.luff, self.luff_range())
            && inside(pose.extension, self.extension_range())
            && (-LIMIT_TOL..=self.pump.stroke + LIMIT_TOL).contains(&pump)
    }

    /// Knuckle K in `pose` [m].
    pub fn knuckle(&self, pose: &C22Pose) -> Point {
        rotate_about(self.knuckle_ref(), self.p1(), pose.lift)
    }

    /// Absolute angle of the luffing-boom axis [rad].
    pub fn luffing_angle(&self, pose: &C22Pose) -> f64 {
        pose.lift + pose.luff
    }

    /// Distance from K to the tip along the luffing-boom axis [m].
    pub fn tip_distance(&self, extension: f64) -> f64 {
        self.extension_boom.front_retracted + extension
    }

    /// A point given in the reference pose on the lifting boom, in `pose`.
    fn on_lifting(&self, p: Point, pose: &C22Pose) -> Point {
        rotate_about(p, self.p1(), pose.lift)
    }

    /// A point given in the reference pose on the luffing boom, in `pose`.
    fn on_luffing(&self, p: Point, pose: &C22Pose) -> Point {
        rotate_about(
            rotate_about(p, self.knuckle_ref(), pose.luff),
            self.p1(),
            pose.lift,
        )
    }

    /// Crane tip (rotator link) [m].
    pub fn tip(&self, pose: &C22Pose) -> Point {
        add(
            self.knuckle(pose),
            scale(unit(self.luffing_angle(pose)), self.tip_distance(pose.extension)),
        )
    }

    /// Cylinder pins in `pose`.
    pub fn pins(&self, pose: &C22Pose) -> C22Pins {
        let (l, f, p, e) = (&self.lift, &self.luff, &self.pump, &self.extension);
        C22Pins {
            lift: ([l.base_x, l.base_y], self.on_lifting([l.eye_x, l.eye_y], pose)),
            luff: (
                self.on_lifting([f.base_x, f.base_y], pose),
                self.on_luffing([f.eye_x, f.eye_y], pose),
            ),
            pump: (
                self.on_lifting([p.base_x, p.base_y], pose),
                self.on_luffing([p.eye_x, p.eye_y], pose),
            ),
            extension: (
                self.on_luffing([e.base_x, e.base_y], pose),
                self.on_luffing([e.eye_x + pose.extension, e.eye_y], pose),
            ),
        }
    }

    /// Pin-to-pin cylinder lengths [m] in `pose`.
    pub fn cylinder_lengths(&self, pose: &C22Pose) -> C22Strokes {
        let p = self.pins(pose);
        C22Strokes {
            lift: dist(p.lift.0, p.lift.1),
            luff: dist(p.luff.0, p.luff.1),
            pump: dist(p.pump.0, p.pump.1),
            extension: dist(p.extension.0, p.extension.1),
        }
    }

    /// Cylinder strokes [m] in `pose`.
    pub fn strokes(&self, pose: &C22Pose) -> C22Strokes {
        let l = self.cylinder_lengths(pose);
        C22Strokes {
            lift: l.lift - self.lift.min_length,
            luff: l.luff - self.luff.min_length,
            pump: l.pump - self.pump.min_length,
            extension: l.extension - self.extension.min_length,
        }
    }

    /// The pose at given lift, luffing and extension strokes (the pump
    /// stroke follows from the luffing one and is not read).
    pub fn pose_from_strokes(&self, s: &C22Strokes) -> Option<C22Pose> {
        let e = &self.extension;
        let l_ref = dist([e.base_x, e.base_y], [e.eye_x, e.eye_y]);
        Some(C22Pose {
            lift: self.lift_at_stroke(s.lift)?,
            luff: self.luff_at_stroke(s.luff)?,
            extension: e.min_length + s.extension - l_ref,
        })
    }

    /// Lift stroke per luffing stroke through the pump (seed 002 §2.2.2; the
    /// pump's rod side A_B feeds the lift's cap side A_A, Table 8:
    /// 0.00885 / 0.01327 = 0.667): a luffing extension of ds extends the
    /// lift cylinder by ratio x ds when the lift valve is closed.
    pub fn parallel_ratio(&self) -> f64 {
        self.pump.spec().area_b() / self.lift.spec().area_a()
    }

    /// The pose reached from `pose` by a luffing stroke change `ds` [m] with
    /// the lift valve closed: the pump moves the lift by the oil it
    /// displaces (incompressible oil, pump stroke = luffing stroke change on
    /// the shared pins). `None` outside the strokes.
    pub fn parallel_move(&self, pose: &C22Pose, ds: f64) -> Option<C22Pose> {
        let s = self.strokes(pose);
        let pump_before = s.pump;
        let luff = self.luff_at_stroke(s.luff + ds)?;
        let pump_after = self.pump_drive().length(luff) - self.pump.min_length;
        let lift = self.lift_at_stroke(s.lift + self.parallel_ratio() * (pump_after - pump_before))?;
        let next = C22Pose {
            lift,
            luff,
            extension: pose.extension,
        };
        self.within_limits(&next).then_some(next)
    }

    /// The pose with extension `s` [m] that puts the tip at `target`, knuckle
    /// above the line P1-target, if lift and luff are within range (clamped
    /// onto a limit it misses by less than [`LIMIT_TOL`]).
    pub fn pose_with_extension(&self, target: Point, s: f64) -> Option<C22Pose> {
        let p1 = self.p1();
        let a = self.lifting_boom.length;
        let b = self.tip_distance(s);
        let d = dist(target, p1);
        if d > a + b || d < (a - b).abs() || d == 0.0 {
            return None;
        }
        let base = angle([target[0] - p1[0], target[1] - p1[1]]);
        let lift = base + ((a * a + d * d - b * b) / (2.0 * a * d)).clamp(-1.0, 1.0).acos();
        let k = add(p1, scale(unit(lift), a));
        let th = angle([target[0] - k[0], target[1] - k[1]]);
        let pose = C22Pose {
            lift,
            luff: wrap(th - lift),
            extension: s,
        };
        self.within_limits(&pose).then(|| self.clamped(pose))
    }

    /// `pose` with every joint clamped into its range (moves a pose that is
    /// within [`LIMIT_TOL`] outside a limit onto it).
    pub fn clamped(&self, pose: C22Pose) -> C22Pose {
        let c = |x: f64, (lo, hi): (f64, f64)| x.clamp(lo, hi);
        C22Pose {
            lift: c(pose.lift, self.lift_range()),
            luff: c(pose.luff, self.luff_range()),
            extension: c(pose.extension, self.extension_range()),
        }
    }

    /// Inverse kinematics: a pose with the tip at `target` [m], the
    /// redundancy resolved by `rule`; `None` if unreachable.
    pub fn pose_for_tip(&self, target: Point, rule: C22Redundancy) -> Option<C22Pose> {
        let (lo, hi) = self.extension_range();
        let ok = |s: f64| self.pose_with_extension(target, s).is_some();
        let s = match rule {
            C22Redundancy::MinExtension => search::smallest(lo, hi, ok),
            C22Redundancy::MaxExtension => search::largest(lo, hi, ok),
        }?;
        self.pose_with_extension(target, s)
    }

    /// Slewing-inertia terms [kg m^2] about the slew (y) axis in `pose` with
    /// `payload` [kg] at the tip (seed 002 §2.5, §3.4): members as uniform
    /// slender rods (parallel-axis theorem), cylinders as barrel and rod
    /// point masses on their pin line, base as a disc, head and payload as a
    /// point at the tip.
    pub fn slew_inertia_terms(&self, pose: &C22Pose, payload: f64) -> C22Inertia {
        let p1 = self.p1();
        let k = self.knuckle(pose);
        let th = self.luffing_angle(pose);
        let on_luffing = |u: f64| add(k, scale(unit(th), u));
        let pins = self.pins(pose);
        let cyl = self.lift.spec().slew_inertia(pins.lift.0, pins.lift.1)
            + self.luff.spec().slew_inertia(pins.luff.0, pins.luff.1)
            + self.pump.spec().slew_inertia(pins.pump.0, pins.pump.1)
            + self
                .extension
                .spec()
                .slew_inertia(pins.extension.0, pins.extension.1);
        let tip = self.tip(pose);
        let up = std::f64::consts::FRAC_PI_2;
        C22Inertia {
            base: 0.5 * self.base.mass * self.base.radius * self.base.radius,
            pillar: rod_slew_inertia(
                self.pillar.mass,
                [p1[0], p1[1] - self.pillar.cog],
                self.pillar.length,
                up,
            ),
            lifting_boom: rod_slew_inertia(
                self.lifting_boom.mass,
                add(p1, scale(unit(pose.lift), self.lifting_boom.cog)),
                self.lifting_boom.length,
                pose.lift,
            ),
            luffing_boom: rod_slew_inertia(
                self.luffing_boom.mass,
                on_luffing(self.luffing_boom.cog),
                self.luffing_boom.length,
                th,
            ),
            extension_boom: rod_slew_inertia(
                self.extension_boom.mass,
                on_luffing(
                    self.extension_boom.front_retracted - 0.5 * self.extension_boom.length + pose.extension,
                ),
                self.extension_boom.length,
                th,
            ),
            cylinders: cyl,
            tip: (self.head.mass + payload) * tip[0] * tip[0],
        }
    }

    /// Moment of inertia about the slew axis [kg m^2] of the whole crane in
    /// `pose` with `payload` [kg] at the tip.
    pub fn slew_inertia(&self, pose: &C22Pose, payload: f64) -> f64 {
        self.slew_inertia_terms(pose, payload).total()
    }

    /// Mass of the structure without cylinders and head [kg].
    pub fn structure_mass(&self) -> f64 {
        self.base.mass
            + self.pillar.mass
            + self.lifting_boom.mass
            + self.luffing_boom.mass
            + self.extension_boom.mass
    }

    /// Mass of all cylinders [kg].
    pub fn cylinder_mass(&self) -> f64 {
        self.lift.spec().total_mass()
            + self.luff.spec().total_mass()
            + self.pump.spec().total_mass()
            + self.extension.spec().total_mass()
    }

    /// Total crane mass [kg] (without oil, with the head).
    pub fn total_mass(&self) -> f64 {
        self.structure_mass() + self.cylinder_mass() + self.head.mass
    }

    /// Scales base, pillar, booms and extension by one factor so the crane
    /// (without head) weighs `total` [kg]; cylinders keep their masses.
    /// Returns the factor.
    pub fn scale_structure_to_total(&mut self, total: f64) -> f64 {
        let f = (total - self.cylinder_mass()) / self.structure_mass();
        self.base.mass *= f;
        self.pillar.mass *= f;
        self.lifting_boom.mass *= f;
        self.luffing_boom.mass *= f;
        self.extension_boom.mass *= f;
        f
    }

    /// The C22+ 110 (11 m) variant (Table 5): luffing boom 0.4 m longer,
    /// extension and its cylinder 0.6 m longer (2.5 m stroke, Table 6), the
    /// extra members at the C22+ 100's mass per metre (A10, M2), the
    /// extension cylinder's masses re-derived (M1). Lifting boom, pillar,
    /// base and the other cylinders are shared.
    pub fn plus_110() -> Self {
        use crate::derive::{self, assume};
        use crate::published as pb;
        let mut p = Self::default();
        let d = derive::c22();
        let extra_luff = assume::C22_110_LUFFING_EXTRA;
        let extra_ext = pb::c22::EXTENSION_STROKE_110 - pb::c22::EXTENSION_STROKE_100;
        let per_m = |i: usize| derive::mass_per_metre(d.mass_coefficient, d.moments[i]);
        p.luffing_boom.length += extra_luff;
        p.luffing_boom.cog += 0.5 * extra_luff;
        p.luffing_boom.mass += per_m(1) * extra_luff;
        p.extension_boom.length += extra_ext;
        p.extension_boom.front_retracted += extra_luff;
        p.extension_boom.mass += per_m(2) * extra_ext;
        p.extension_boom.cog += 0.5 * extra_ext;
        let cyl = derive::cylinder_mass(pb::c22::EXTENSION);
        let e = &mut p.extension;
        e.stroke = pb::c22::EXTENSION_STROKE_110;
        e.min_length += extra_ext;
        // Rear of the longer extension moves back by (extra_ext - extra_luff):
        // base pin with it, eye l_min ahead.
        e.base_x -= extra_ext - extra_luff;
        e.eye_x = e.base_x + e.min_length;
        e.tube_mass = cyl.tube_mass;
        e.rod_mass = cyl.rod_mass;
        e.tube_cog = cyl.tube_cog;
        e.rod_cog = cyl.rod_cog;
        p
    }
}
