//! Multibody mechanics on rapier3d-f64 multibody joints (reduced coordinates).
//!
//! * [`mechanism`]: bodies, revolute and prismatic joints with limits → a rapier world, stepping,
//!   kinematic queries, energies.
//! * [`flexible`]: flexible members by the finite segment method (seed 000,
//!   paper I eq. 1–3, paper IV §3.2–3.3).
//! * [`statics`]: static equilibrium with prescribed cylinder lengths (start at rest).
//! * [`base_motion`]: a foundation that moves (a vessel), as inertial loads in the base frame.
//! * [`two_point`]: a force element between attachment points on two bodies
//!   (hydraulic cylinders close kinematic loops this way, DESIGN.md Numerics).

pub mod base_motion;
pub mod flexible;
pub mod mechanism;
pub mod statics;
pub mod two_point;

pub use base_motion::{apply_base_motion, base_work, BaseLoad, BaseMotion, BaseState};
pub use flexible::{FlexibleMember, Segment, SegmentChain, SegmentedMember};
pub use mechanism::{
    BodyId, BodyMotion, BodySpec, ContactId, JointId, JointKind, JointSpec, Mechanism, MechanismBuilder,
    SurfaceId, Touch, Vec3,
};
pub use two_point::{TwoPointElement, TwoPointKinematics};

/// Standard acceleration of gravity g_n [m/s^2] (ISO 80000-3; the 3rd
/// CGPM, 1901): the gravity of every crane and the deep-water dispersion
/// relation omega^2 = g k of the waves. The one declaration (issue 37 item 3).
pub const GRAVITY: f64 = 9.80665;

/// Gravity in the world frame [m/s^2]: every model's y axis points up.
pub const GRAVITY_DOWN: Vec3 = Vec3::new(0.0, -GRAVITY, 0.0);

/// Rotation of rapier's math (base frame to world in [`BaseState`]).
pub use rapier3d_f64::math::Rotation;
