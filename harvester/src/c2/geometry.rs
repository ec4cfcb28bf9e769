//! Planar kinematics, cylinder lengths and slewing inertia of the C2 (pure
//! functions, no rapier).
//!
//! Chain (seed 002 §2.2.1, Table 1): base —(P1, tilt)— pillar —(P2, lift)—
//! main boom —(prismatic s)— extension 1 —(prismatic, chain 2:1)—
//! extension 2. Joint coordinates: `tilt` rotates the pillar about P1
//! (counter-clockwise positive, i.e. positive tilts it back), `lift` rotates
//! the main boom relative to the pillar about P2 (positive raises it),
//! `extension` is the travel of extension 1 in the main boom; extension 2
//! travels `ext2.chain_ratio` times as far relative to the main boom. All
//! zero is the reference pose of the parameters (pillar upright, boom
//! horizontal, retracted). The tip lies on the boom axis through P2, so
//! tip = P2 + (ext2.front_retracted + chain_ratio s) u(tilt + lift).

use super::params::C2Params;
use crate::common::{
    add, angle, dist, rod_slew_inertia, rotate_about, scale, search, sorted, sub, unit, Point, RevoluteDrive,
    LIMIT_TOL,
};

/// Joint coordinates of the C2.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct C2Pose {
    /// Pillar rotation about P1 from upright [rad] (positive = tilted back).
    pub tilt: f64,
    /// Main-boom rotation about P2 relative to the pillar [rad] (positive = up).
    pub lift: f64,
    /// Travel of extension 1 in the main boom [m] (= extension-cylinder stroke).
    pub extension: f64,
}

/// Cylinder strokes of the C2 [m] (0 = fully retracted).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct C2Strokes {
    /// Tilt cylinders.
    pub tilt: f64,
    /// Lift cylinder.
    pub lift: f64,
    /// Extension cylinder.
    pub extension: f64,
}

/// Base pin and rod eye of every cylinder in a pose [m].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct C2Pins {
    /// Tilt cylinders (base, eye).
    pub tilt: (Point, Point),
    /// Lift cylinder (base, eye).
    pub lift: (Point, Point),
    /// Extension cylinder (base, eye).
    pub extension: (Point, Point),
}

/// How the inverse kinematics resolves the C2's redundancy (three joints,
/// two tip coordinates): which pillar tilt to use.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum C2Redundancy {
    /// Keep the pillar tilted back as far as the target allows and reach with
    /// the extensions; tilt forward only where they cannot reach. Seed 002
    /// §2.2.1: "the extensions booms contribute the most to the outreaching
    /// ability"; the Table 9 start (3, 0) is at the back tilt limit (D4).
    /// The default.
    ExtensionFirst,
    /// Shortest extension that reaches (booms first).
    MinExtension,
    /// Pillar as close to upright as the target allows.
    UprightPillar,
}

/// Slewing-inertia terms of one pose [kg m^2], by body.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct C2Inertia {
    /// Slewing base (disc).
    pub base: f64,
    /// Pillar.
    pub pillar: f64,
    /// Main boom.
    pub main_boom: f64,
    /// Extension 1.
    pub ext1: f64,
    /// Extension 2.
    pub ext2: f64,
    /// Tilt, lift and extension cylinders.
    pub cylinders: f64,
    /// Rotator/head and payload at the tip.
    pub tip: f64,
}

impl C2Inertia {
    /// Sum of all terms [kg m^2].
    pub fn total(&self) -> f64 {
        self.base + self.pillar + self.main_boom + self.ext1 + self.ext2 + self.cylinders + self.tip
    }
}

impl C2Params {
    /// Pillar-foot pivot P1 [m].
    pub fn p1(&self) -> Point {
        [self.pillar.foot_x, self.pillar.foot_y]
    }

    /// Main-boom pivot P2 in the reference pose [m].
    pub fn p2_ref(&self) -> Point {
        [self.pillar.top_x, self.pillar.top_y]
    }

    /// Tilt cylinders on the pillar joint (pivot P1, base on the base, eye on the pillar).
    pub fn tilt_drive(&self) -> RevoluteDrive {
        self.tilt.spec().drive(self.p1())
    }

    /// Lift cylinder on the boom joint (pivot P2, base on the pillar, eye on
    /// the boom), in the pillar's frame: its joint coordinate is `lift`.
    pub fn lift_drive(&self) -> RevoluteDrive {
        self.lift.spec().drive(self.p2_ref())
    }

    /// Pillar tilt [rad] at tilt-cylinder stroke `s` [m].
    pub fn tilt_at_stroke(&self, s: f64) -> Option<f64> {
        self.tilt_drive().angle_at_length(self.tilt.min_length + s)
    }

    /// Boom lift relative to the pillar [rad] at lift-cylinder stroke `s` [m].
    pub fn lift_at_stroke(&self, s: f64) -> Option<f64> {
        self.lift_drive().angle_at_length(self.lift.min_length + s)
    }

    /// Tilt range (smallest, largest) [rad] swept by the tilt stroke.
    pub fn tilt_range(&self) -> (f64, f64) {
        sorted(self.tilt_at_stroke(0.0), self.tilt_at_stroke(self.tilt.stroke))
    }

    /// Lift range (smallest, largest) [rad] swept by the lift stroke.
    pub fn lift_range(&self) -> (f64, f64) {
        sorted(self.lift_at_stroke(0.0), self.lift_at_stroke(self.lift.stroke))
    }

    /// Extension travel range [m].
    pub fn extension_range(&self) -> (f64, f64) {
        (0.0, self.extension.stroke)
    }

    /// Whether every joint of `pose` lies within the range its cylinder's
    /// stroke allows (tolerance [`LIMIT_TOL`]).
    pub fn within_limits(&self, pose: &C2Pose) -> bool {
        let inside = |x: f64, (lo, hi): (f64, f64)| x >= lo - LIMIT_TOL && x <= hi + LIMIT_TOL;
        inside(pose.tilt, self.tilt_range())
            && inside(pose.lift, self.lift_range())
            && inside(pose.extension, self.extension_range())
    }

    /// Main-boom pivot P2 in `pose` [m].
    pub fn p2(&self, pose: &C2Pose) -> Point {
        rotate_about(self.p2_ref(), self.p1(), pose.tilt)
    }

    /// Absolute angle of the boom axis from the horizontal [rad].
    pub fn boom_angle(&self, pose: &C2Pose) -> f64 {
        pose.tilt + pose.lift
    }

    /// Distance from P2 to the tip along the boom axis [m] (seed 002 §6.2
    /// chain: extension 2 travels chain_ratio x extension 1).
    pub fn tip_distance(&self, extension: f64) -> f64 {
        self.ext2.front_retracted + self.ext2.chain_ratio * extension
    }

    /// A point given in the reference pose on the main boom, in `pose`.
    fn on_boom(&self, p: Point, pose: &C2Pose) -> Point {
        rotate_about(rotate_about(p, self.p2_ref(), pose.lift), self.p1(), pose.tilt)
    }

    /// A point given in the reference pose on the pillar, in `pose`.
    fn on_pillar(&self, p: Point, pose: &C2Pose) -> Point {
        rotate_about(p, self.p1(), pose.tilt)
    }

    /// Crane tip (rotator link) [m].
    pub fn tip(&self, pose: &C2Pose) -> Point {
        add(
            self.p2(pose),
            scale(unit(self.boom_angle(pose)), self.tip_distance(pose.extension)),
        )
    }

    /// Cylinder pins in `pose`.
    pub fn pins(&self, pose: &C2Pose) -> C2Pins {
        let t = &self.tilt;
        let l = &self.lift;
        let e = &self.extension;
        C2Pins {
            tilt: ([t.base_x, t.base_y], self.on_pillar([t.eye_x, t.eye_y], pose)),
            lift: (
                self.on_pillar([l.base_x, l.base_y], pose),
                self.on_boom([l.eye_x, l.eye_y], pose),
            ),
            extension: (
                self.on_boom([e.base_x, e.base_y], pose),
                self.on_boom([e.eye_x + pose.extension, e.eye_y], pose),
            ),
        }
    }

    /// Pin-to-pin cylinder lengths [m] in `pose`.
    pub fn cylinder_lengths(&self, pose: &C2Pose) -> C2Strokes {
        let p = self.pins(pose);
        C2Strokes {
            tilt: dist(p.tilt.0, p.tilt.1),
            lift: dist(p.lift.0, p.lift.1),
            extension: dist(p.extension.0, p.extension.1),
        }
    }

    /// Cylinder strokes [m] in `pose` (length minus retracted length).
    pub fn strokes(&self, pose: &C2Pose) -> C2Strokes {
        let l = self.cylinder_lengths(pose);
        C2Strokes {
            tilt: l.tilt - self.tilt.min_length,
            lift: l.lift - self.lift.min_length,
            extension: l.extension - self.extension.min_length,
        }
    }

    /// The pose at given strokes (inverse of [`Self::strokes`]); `None` if a
    /// length admits no triangle.
    pub fn pose_from_strokes(&self, s: &C2Strokes) -> Option<C2Pose> {
        let e = &self.extension;
        let l_ref = dist([e.base_x, e.base_y], [e.eye_x, e.eye_y]);
        Some(C2Pose {
            tilt: self.tilt_at_stroke(s.tilt)?,
            lift: self.lift_at_stroke(s.lift)?,
            extension: e.min_length + s.extension - l_ref,
        })
    }

    /// The pose with pillar tilt `tilt` that puts the tip at `target`, if the
    /// extension and lift needed are within their ranges (clamped onto a
    /// limit it misses by less than [`LIMIT_TOL`], so the tip may then be off
    /// by ~1e-4 m at most).
    pub fn pose_with_tilt(&self, target: Point, tilt: f64) -> Option<C2Pose> {
        let probe = C2Pose {
            tilt,
            lift: 0.0,
            extension: 0.0,
        };
        let p2 = self.p2(&probe);
        let d = sub(target, p2);
        let pose = C2Pose {
            tilt,
            lift: crate::common::wrap(angle(d) - tilt),
            extension: (dist(target, p2) - self.ext2.front_retracted) / self.ext2.chain_ratio,
        };
        self.within_limits(&pose).then(|| self.clamped(pose))
    }

    /// `pose` with every joint clamped into its range (moves a pose that is
    /// within [`LIMIT_TOL`] outside a limit onto it).
    pub fn clamped(&self, pose: C2Pose) -> C2Pose {
        let c = |x: f64, (lo, hi): (f64, f64)| x.clamp(lo, hi);
        C2Pose {
            tilt: c(pose.tilt, self.tilt_range()),
            lift: c(pose.lift, self.lift_range()),
            extension: c(pose.extension, self.extension_range()),
        }
    }

    /// Inverse kinematics: a pose with the tip at `target` [m], the
    /// redundancy resolved by `rule`; `None` if unreachable.
    pub fn pose_for_tip(&self, target: Point, rule: C2Redundancy) -> Option<C2Pose> {
        let (lo, hi) = self.tilt_range();
        let ok = |q: f64| self.pose_with_tilt(target, q).is_some();
        let q = match rule {
            C2Redundancy::ExtensionFirst => search::largest(lo, hi, ok),
            C2Redundancy::UprightPillar => search::closest(lo, hi, 0.0, ok),
            C2Redundancy::MinExtension => search::minimise(lo, hi, ok, |q| {
                dist(
                    target,
                    self.p2(&C2Pose {
                        tilt: q,
                        lift: 0.0,
                        extension: 0.0,
                    }),
                )
            }),
        }?;
        self.pose_with_tilt(target, q)
    }

    /// Slewing-inertia terms [kg m^2] about the slew (y) axis in `pose` with
    /// `payload` [kg] at the tip (seed 002 §2.5, §3.4): members as uniform
    /// slender rods (parallel-axis theorem), cylinders as barrel and rod
    /// point masses on their pin line, base as a disc, head and payload as a
    /// point at the tip.
    pub fn slew_inertia_terms(&self, pose: &C2Pose, payload: f64) -> C2Inertia {
        let p1 = self.p1();
        let p2 = self.p2(pose);
        let th = self.boom_angle(pose);
        let ub = unit(th);
        let pillar_dir = std::f64::consts::FRAC_PI_2 + pose.tilt;
        let pillar_len = dist(self.p2_ref(), p1);
        let on_axis = |u: f64| add(p2, scale(ub, u));
        let s = pose.extension;
        let pins = self.pins(pose);
        let cyl = self.tilt.spec().slew_inertia(pins.tilt.0, pins.tilt.1)
            + self.lift.spec().slew_inertia(pins.lift.0, pins.lift.1)
            + self
                .extension
                .spec()
                .slew_inertia(pins.extension.0, pins.extension.1);
        let tip = self.tip(pose);
        C2Inertia {
            base: 0.5 * self.base.mass * self.base.radius * self.base.radius,
            pillar: rod_slew_inertia(
                self.pillar.mass,
                add(p1, scale(unit(pillar_dir), self.pillar.cog)),
                pillar_len,
                pillar_dir,
            ),
            main_boom: rod_slew_inertia(
                self.main_boom.mass,
                on_axis(self.main_boom.cog),
                self.main_boom.length,
                th,
            ),
            ext1: rod_slew_inertia(
                self.ext1.mass,
                on_axis(self.ext1.front_retracted - self.ext1.cog + s),
                self.ext1.length,
                th,
            ),
            ext2: rod_slew_inertia(
                self.ext2.mass,
                on_axis(self.ext2.front_retracted - self.ext2.cog + self.ext2.chain_ratio * s),
                self.ext2.length,
                th,
            ),
            cylinders: cyl,
            tip: (self.head.mass + payload) * tip[0] * tip[0],
        }
    }

    /// Moment of inertia about the slew axis [kg m^2] of the whole crane in
    /// `pose` with `payload` [kg] at the tip.
    pub fn slew_inertia(&self, pose: &C2Pose, payload: f64) -> f64 {
        self.slew_inertia_terms(pose, payload).total()
    }

    /// Mass of the structure without cylinders and head [kg].
    pub fn structure_mass(&self) -> f64 {
        self.base.mass + self.pillar.mass + self.main_boom.mass + self.ext1.mass + self.ext2.mass
    }

    /// Mass of all cylinders [kg].
    pub fn cylinder_mass(&self) -> f64 {
        self.tilt.spec().total_mass() + self.lift.spec().total_mass() + self.extension.spec().total_mass()
    }

    /// Total crane mass [kg] (without oil, with the head).
    pub fn total_mass(&self) -> f64 {
        self.structure_mass() + self.cylinder_mass() + self.head.mass
    }

    /// Scales base, pillar, booms and extensions by one factor so the crane
    /// (without head) weighs `total` [kg], e.g. another Table 12 column; the
    /// cylinders keep their dimension-derived masses. Returns the factor.
    pub fn scale_structure_to_total(&mut self, total: f64) -> f64 {
        let f = (total - self.cylinder_mass()) / self.structure_mass();
        self.base.mass *= f;
        self.pillar.mass *= f;
        self.main_boom.mass *= f;
        self.ext1.mass *= f;
        self.ext2.mass *= f;
        f
    }
}
