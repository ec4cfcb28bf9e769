//! Vessel motion (issue 10): the crane foundation's heave, roll and pitch
//! from response amplitude operators (RAOs) under a realised sea state, as
//! the [`BaseState`] a crane's moving base follows
//! (`mechanics::base_motion`).
//!
//! Parametric RAOs: each degree of freedom is a second-order system driven
//! by the wave, `H(w) = G(w) / (1 - (w/wn)^2 + 2 j zeta w/wn)` (the
//! single-DOF RAO of seakeeping texts, e.g. Faltinsen, "Sea loads on ships
//! and offshore structures", ch. 7), with G the quasi-static response of a
//! box-shaped waterplane of length L and beam B to the wave's hydrostatic
//! pressure: heave is the mean elevation over the waterplane, roll and pitch
//! the hydrostatic moments of the elevation over the restoring moments.
//! For a wave a cos(kx x + ky y) (k = w^2/g, kx = k cos b, ky = k sin b, b
//! the wave's direction relative to the bow), with sx = kx L/2, sy = ky B/2:
//! * heave G = S(sx) S(sy), S(s) = sin(s)/s (the mean of cos over the hull);
//! * pitch G = kx P(sx) S(sy), roll G = ky P(sy) S(sx), with
//!   P(s) = 3 (sin s - s cos s)/s^3 = (12/L^3) int x sin(kx x) dx / kx: the
//!   wave's moment about midships over the waterplane's (L^3/12).
//!
//! Long waves give G -> 1, k cos b, k sin b (the vessel follows the surface
//! and its slope); waves as long as the hull give pitch 0.30 k (a wave
//! crest and trough on the hull cancel), the right order for a 100 m
//! vessel. The response to a component of amplitude a is
//! `a |H| cos(w t + phi + arg H)`: exact for one regular wave by
//! construction, an assumption for a real hull, whose RAOs come from a
//! diffraction code: [`RaoTable`] reads those from CSV.
//!
//! Signs: heave up, roll port side up, pitch bow down. Frames: x forward
//! (bow), y to port, z up; the sea's directions are
//! measured in the same frame (the vessel heading is 0). The crane's base
//! is mapped to the model's frame (y up) by [`VesselMotion::base_state`].

pub mod table;

pub use table::RaoTable;

use crate::mechanics::{BaseMotion, BaseState, Vec3};
use crate::waves::SeaRealisation;
use rapier3d_f64::math::Rotation;

crate::parameters! {
    /// Parametric RAOs of an offshore vessel of about 100 m (a construction
    /// or supply vessel of 90-110 m length, 20 m beam).
    pub struct VesselRao {
        /// Heave natural period
        heave_period: "s" = 8.0, [1.0, 60.0], "assumption: 7-9 s for a 100 m monohull (heave T_n ~ 2 pi sqrt(draft-ish added-mass depth / g))";
        /// Heave damping ratio
        heave_damping: "-" = 0.2, [0.0, 2.0], "assumption: heave is strongly damped by wave radiation, 0.1-0.3";
        /// Roll natural period
        roll_period: "s" = 12.0, [1.0, 60.0], "assumption: 10-14 s for a 20 m beam (roll T_n ~ 0.8 B / sqrt(GM), GM ~ 2 m)";
        /// Roll damping ratio
        roll_damping: "-" = 0.05, [0.0, 2.0], "assumption: lightly damped roll without bilge keels or tanks, 0.03-0.08";
        /// Pitch natural period
        pitch_period: "s" = 7.0, [1.0, 60.0], "assumption: 6-8 s for 100 m length";
        /// Pitch damping ratio
        pitch_damping: "-" = 0.2, [0.0, 2.0], "assumption: as heave";
        /// Waterplane length (between perpendiculars)
        length: "m" = 100.0, [1.0, 500.0], "assumption: the 100 m vessel of these defaults";
        /// Waterplane beam
        beam: "m" = 20.0, [1.0, 100.0], "assumption: the 100 m vessel of these defaults";
        /// Crane foundation forward of the centre of motion
        crane_x: "m" = 30.0, [-200.0, 200.0], "assumption: a crane on the aft-ship quarter, 30 m from midships";
        /// Crane foundation to port of the centre of motion
        crane_y: "m" = 8.0, [-100.0, 100.0], "assumption: near the side, 8 m off the centre line";
        /// Crane foundation above the centre of motion
        crane_z: "m" = 5.0, [-50.0, 100.0], "assumption: main deck 5 m above the centre of motion";
    }
}

/// Phase of the quasi-static response relative to the elevation at the
/// centre of motion [rad]: heave 0; roll -pi/2 and pitch +pi/2 (for
/// `eta = a cos(w t - k.x + phi)` the waterplane's moments are in sin(w t +
/// phi): roll (port up positive) = ky P a cos(w t + phi - pi/2), pitch (bow
/// down positive) = kx P a cos(w t + phi + pi/2)).
pub const QUASI_STATIC_PHASE: [f64; 3] = [0.0, -std::f64::consts::FRAC_PI_2, std::f64::consts::FRAC_PI_2];

/// sin(s)/s, 1 at s = 0.
fn sinc(s: f64) -> f64 {
    if s.abs() < 1e-4 {
        1.0 - s * s / 6.0
    } else {
        s.sin() / s
    }
}

/// 3 (sin s - s cos s) / s^3, 1 at s = 0 (the waterplane's moment factor).
fn moment_factor(s: f64) -> f64 {
    if s.abs() < 1e-3 {
        1.0 - s * s / 10.0
    } else {
        3.0 * (s.sin() - s * s.cos()) / s.powi(3)
    }
}

/// Quasi-static gains (heave [m/m], roll and pitch [rad/m]) of a box
/// waterplane `length` x `beam` [m] to a wave of number `k` [rad/m] travelling
/// at `direction` [rad] from the bow (module doc).
pub fn quasi_static_gains(k: f64, direction: f64, length: f64, beam: f64) -> [f64; 3] {
    let (kx, ky) = (k * direction.cos(), k * direction.sin());
    let (sx, sy) = (0.5 * kx * length, 0.5 * ky * beam);
    [
        sinc(sx) * sinc(sy),
        ky * moment_factor(sy) * sinc(sx),
        kx * moment_factor(sx) * sinc(sy),
    ]
}

/// A second-order RAO `gain / (1 - r^2 + 2 j zeta r)`, r = w / wn: (|H|, arg H [rad]).
pub fn second_order(w: f64, period: f64, zeta: f64, gain: f64) -> (f64, f64) {
    let r = w * period / (2.0 * std::f64::consts::PI);
    let (re, im) = (1.0 - r * r, 2.0 * zeta * r);
    let den = re.hypot(im);
    (gain / den, -im.atan2(re))
}

/// Motions of the centre of motion at one instant: heave [m], roll and pitch
/// [rad], and their first and second time derivatives.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Motion {
    /// (heave, roll, pitch).
    pub position: [f64; 3],
    /// Their rates.
    pub velocity: [f64; 3],
    /// Their accelerations.
    pub acceleration: [f64; 3],
}

/// One component's response per DOF: amplitude and phase.
#[derive(Clone, Copy, Debug)]
struct Response {
    omega: f64,
    amp: [f64; 3],
    phase: [f64; 3],
}

/// A component's response as complex amplitudes A = amp e^(j phase) per
/// DOF (re, im), so that a(t) = Re(A e^(j w t)) = re cos(w t) - im sin(w t)
/// needs one sin_cos of w t per component instead of one per DOF (the
/// trigonometry was a quarter of an `ahc` cycle's time).
#[derive(Clone, Copy, Debug)]
struct Phasor {
    omega: f64,
    re: [f64; 3],
    im: [f64; 3],
}

impl From<Response> for Phasor {
    fn from(r: Response) -> Self {
        let (mut re, mut im) = ([0.0; 3], [0.0; 3]);
        for i in 0..3 {
            let (s, c) = r.phase[i].sin_cos();
            re[i] = r.amp[i] * c;
            im[i] = r.amp[i] * s;
        }
        Self {
            omega: r.omega,
            re,
            im,
        }
    }
}

/// The vessel's motion under a realised sea.
#[derive(Debug)]
pub struct VesselMotion {
    responses: Vec<Phasor>,
    /// Where the crane stands, vessel frame [m].
    crane: [f64; 3],
    /// The rotating phasors of the last evaluation (see [`Clock`]).
    clock: std::sync::Mutex<Option<Clock>>,
}

impl Clone for VesselMotion {
    fn clone(&self) -> Self {
        Self {
            responses: self.responses.clone(),
            crane: self.crane,
            clock: std::sync::Mutex::new(None),
        }
    }
}

/// How often [`Clock`] recomputes its phasors from the time itself [steps]:
/// each advance rounds at ~1e-16, so 256 steps keep the phasors within
/// ~1e-13 of e^(j w t).
const REANCHOR_STEPS: u32 = 256;

/// e^(j w t) of every component at the last time evaluated, and its
/// advance over one step: a run evaluates the motion at t = n dt, so the
/// next step's phasors are the last times e^(j w dt), a complex product
/// instead of a sin_cos per component (which was a tenth of an `ahc`
/// cycle's time). Any other time is evaluated directly.
#[derive(Debug)]
struct Clock {
    /// Time of `phasors` [s].
    t: f64,
    /// The step [s] once two evaluations have set it (0 before).
    dt: f64,
    /// Steps since the phasors were last computed from the time.
    since_anchor: u32,
    /// (cos w t, sin w t) per component.
    phasors: Vec<(f64, f64)>,
    /// (cos w dt, sin w dt) per component (empty before `dt` is set).
    advance: Vec<(f64, f64)>,
    /// The motion at `t`.
    motion: Motion,
}

impl VesselMotion {
    /// The response of a vessel with the tabulated RAOs `table` to `sea`,
    /// the crane at `rao.crane_*` (the other fields of `rao` unused).
    pub fn from_table(table: &RaoTable, rao: &VesselRao, sea: &SeaRealisation) -> Self {
        let responses = sea
            .components
            .iter()
            .map(|c| {
                let r = table.at(c.omega, c.direction);
                Phasor::from(Response {
                    omega: c.omega,
                    amp: r.map(|(a, _)| c.amplitude * a),
                    phase: r.map(|(_, p)| c.phase + p),
                })
            })
            .collect();
        Self {
            responses,
            crane: [rao.crane_x, rao.crane_y, rao.crane_z],
            clock: std::sync::Mutex::new(None),
        }
    }

    /// The response of a vessel with RAOs `rao` to `sea`.
    pub fn new(rao: &VesselRao, sea: &SeaRealisation) -> Self {
        let responses = sea
            .components
            .iter()
            .map(|c| {
                let gains = quasi_static_gains(c.wavenumber, c.direction, rao.length, rao.beam);
                let dof = [
                    (rao.heave_period, rao.heave_damping),
                    (rao.roll_period, rao.roll_damping),
                    (rao.pitch_period, rao.pitch_damping),
                ];
                let mut amp = [0.0; 3];
                let mut phase = [0.0; 3];
                for i in 0..3 {
                    let (h, arg) = second_order(c.omega, dof[i].0, dof[i].1, gains[i]);
                    amp[i] = c.amplitude * h;
                    phase[i] = c.phase + arg + QUASI_STATIC_PHASE[i];
                }
                Phasor::from(Response {
                    omega: c.omega,
                    amp,
                    phase,
                })
            })
            .collect();
        Self {
            responses,
            crane: [rao.crane_x, rao.crane_y, rao.crane_z],
            clock: std::sync::Mutex::new(None),
        }
    }

    /// Heave, roll, pitch and their derivatives at `t` [s] (at the origin of
    /// the sea; the vessel's centre of motion).
    pub fn motion(&self, t: f64) -> Motion {
        let mut clock = self.clock.lock().unwrap_or_else(|e| e.into_inner());
        let mut dt = 0.0;
        let mut advance = Vec::new();
        if let Some(c) = clock.as_mut() {
            if t == c.t {
                return c.motion;
            }
            let next = t - c.t;
            let on_step = if c.dt > 0.0 {
                (next - c.dt).abs() <= 1e-9 * c.dt
            } else {
                next > 0.0
            };
            if on_step && c.since_anchor < REANCHOR_STEPS {
                if c.dt == 0.0 {
                    c.dt = next;
                    c.advance = self.phasors(next);
                }
                for (z, a) in c.phasors.iter_mut().zip(&c.advance) {
                    *z = (z.0 * a.0 - z.1 * a.1, z.0 * a.1 + z.1 * a.0);
                }
                c.t = t;
                c.since_anchor += 1;
                c.motion = self.sum(&c.phasors);
                return c.motion;
            }
            if on_step {
                // Re-anchor below: the same step, the phasors from the time itself.
                dt = c.dt;
                advance = std::mem::take(&mut c.advance);
            }
        }
        let phasors = self.phasors(t);
        let motion = self.sum(&phasors);
        *clock = Some(Clock {
            t,
            dt,
            since_anchor: 0,
            phasors,
            advance,
            motion,
        });
        motion
    }

    /// (cos w t, sin w t) of every component.
    fn phasors(&self, t: f64) -> Vec<(f64, f64)> {
        self.responses
            .iter()
            .map(|r| {
                let (s, c) = (r.omega * t).sin_cos();
                (c, s)
            })
            .collect()
    }

    /// The motion for the phasors (cos w t, sin w t) of every component.
    fn sum(&self, phasors: &[(f64, f64)]) -> Motion {
        let mut m = Motion::default();
        for (r, &(c, s)) in self.responses.iter().zip(phasors) {
            let w = r.omega;
            // amp cos(w t + phase) = re cos(w t) - im sin(w t).
            for i in 0..3 {
                let x = r.re[i] * c - r.im[i] * s;
                m.position[i] += x;
                m.velocity[i] -= w * (r.re[i] * s + r.im[i] * c);
                m.acceleration[i] -= w * w * x;
            }
        }
        m
    }

    /// The crane base's state at `t` [s] in the crane model's frame (x
    /// outwards along the vessel's x, y up, z = -vessel y): the centre of
    /// motion's heave, roll about x and pitch about the model's z (bow
    /// down positive in the vessel frame), carried to the crane's position
    /// on deck (rigid-body kinematics, exact for the given angles).
    pub fn base_state(&self, t: f64) -> BaseState {
        let m = self.motion(t);
        // Vessel frame (x fwd, y port, z up) -> model frame (x fwd, y up, z starboard).
        let to_model = |v: [f64; 3]| Vec3::new(v[0], v[2], -v[1]);
        let [_, roll, pitch] = m.position;
        // Roll about vessel x = model x; pitch about vessel y = model -z.
        let rotation = Rotation::from_rotation_x(roll) * Rotation::from_rotation_z(-pitch);
        // R = Rx(roll) Rz(-pitch): w = roll' e_x + Rx(roll) (-pitch' e_z),
        // and its derivative.
        let (rd, pd) = (m.velocity[1], m.velocity[2]);
        let (rdd, pdd) = (m.acceleration[1], m.acceleration[2]);
        let rx = Rotation::from_rotation_x(roll);
        let pitch_axis = rx.mul_vec3(Vec3::new(0.0, 0.0, -1.0));
        let omega = Vec3::X * rd + pitch_axis * pd;
        let alpha = Vec3::X * rdd + pitch_axis * pdd + (Vec3::X * rd).cross(pitch_axis * pd);
        let r = rotation.mul_vec3(to_model(self.crane));
        let heave = Vec3::new(0.0, m.position[0], 0.0);
        let v0 = Vec3::new(0.0, m.velocity[0], 0.0);
        let a0 = Vec3::new(0.0, m.acceleration[0], 0.0);
        BaseState {
            position: heave + r,
            rotation,
            velocity: v0 + omega.cross(r),
            angular_velocity: omega,
            acceleration: a0 + alpha.cross(r) + omega.cross(omega.cross(r)),
            angular_acceleration: alpha,
        }
    }
}

impl BaseMotion for VesselMotion {
    fn state(&self, t: f64) -> BaseState {
        self.base_state(t)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::waves::{SeaRealisation, WaveComponent};

    use crate::mechanics::GRAVITY;

    fn regular(omega: f64, amplitude: f64, direction: f64) -> SeaRealisation {
        SeaRealisation {
            components: vec![WaveComponent {
                omega,
                amplitude,
                phase: 0.3,
                direction,
                wavenumber: omega * omega / GRAVITY,
            }],
            bin_width: 0.0,
        }
    }

    /// One regular wave: each DOF moves with the RAO's amplitude and phase
    /// (the check), read off a sampled record by least squares on
    /// cos and sin at the wave frequency, to 1e-9.
    #[test]
    fn regular_wave_moves_the_vessel_with_the_rao() {
        let rao = VesselRao::default();
        let (w, a, b) = (0.7, 1.5, 0.6);
        let v = VesselMotion::new(&rao, &regular(w, a, b));
        let g = quasi_static_gains(w * w / GRAVITY, b, rao.length, rao.beam);
        let expected = [
            second_order(w, rao.heave_period, rao.heave_damping, g[0]),
            second_order(w, rao.roll_period, rao.roll_damping, g[1]),
            second_order(w, rao.pitch_period, rao.pitch_damping, g[2]),
        ];
        let period = 2.0 * std::f64::consts::PI / w;
        let n = 1000;
        for (i, &(h, arg)) in expected.iter().enumerate() {
            let (mut c, mut s) = (0.0, 0.0);
            for j in 0..n {
                let t = period * j as f64 / n as f64;
                let x = v.motion(t).position[i];
                c += x * (w * t).cos() * 2.0 / n as f64;
                s += x * (w * t).sin() * 2.0 / n as f64;
            }
            let amp = c.hypot(s);
            let phase = (-s).atan2(c);
            assert!((amp / (a * h) - 1.0).abs() < 1e-9, "dof {i}: {amp} vs {}", a * h);
            let dphi = (phase - (0.3 + arg + QUASI_STATIC_PHASE[i])).rem_euclid(2.0 * std::f64::consts::PI);
            assert!(
                dphi.min(2.0 * std::f64::consts::PI - dphi) < 1e-9,
                "dof {i}: phase {phase}"
            );
        }
    }

    /// The waterplane factors against their integrals (midpoint rule over
    /// the hull) and their long-wave limits.
    #[test]
    fn waterplane_gains_are_the_hull_averages() {
        let (l, bm) = (100.0, 20.0);
        for (k, dir) in [(0.01, 0.3), (0.0628, 0.0), (0.0628, 1.2), (0.2, 2.5)] {
            let g = quasi_static_gains(k, dir, l, bm);
            let (kx, ky) = (k * f64::cos(dir), k * f64::sin(dir));
            let n = 400;
            let (mut mean, mut mx, mut my) = (0.0, 0.0, 0.0);
            for i in 0..n {
                for j in 0..n {
                    let x = -l / 2.0 + (i as f64 + 0.5) * l / n as f64;
                    let y = -bm / 2.0 + (j as f64 + 0.5) * bm / n as f64;
                    let eta = (kx * x + ky * y).cos();
                    let da = (l / n as f64) * (bm / n as f64);
                    mean += eta * da / (l * bm);
                    // Moments of the elevation's slope-equivalent: d(eta)/dx
                    // integrated by parts gives the moment x eta; pitch is
                    // -int x eta / (L^3 B / 12) for a surface sin(kx x).
                    let s = (kx * x + ky * y).sin();
                    mx += x * s * da / (l.powi(3) * bm / 12.0);
                    my += y * s * da / (bm.powi(3) * l / 12.0);
                }
            }
            assert!((g[0] - mean).abs() < 1e-4, "heave {} vs {mean}", g[0]);
            assert!(
                (g[2] - mx).abs() < 1e-4 * k.max(1e-3) + 1e-6,
                "pitch {} vs {mx}",
                g[2]
            );
            assert!(
                (g[1] - my).abs() < 1e-4 * k.max(1e-3) + 1e-6,
                "roll {} vs {my}",
                g[1]
            );
        }
        let g = quasi_static_gains(1e-6, 0.5, 100.0, 20.0);
        assert!((g[0] - 1.0).abs() < 1e-9);
    }

    /// Stepping through a record (t = n dt, the phasors advanced by complex
    /// products and re-anchored every 256 steps) gives the motion of a
    /// direct evaluation at each time to 1e-12 of its size, over 50 000
    /// steps of a 200-component sea; a time off the step is evaluated
    /// directly (exactly the direct value).
    #[test]
    fn stepping_through_a_record_equals_evaluating_each_time() {
        let mut u = 0.123_f64;
        let mut uniform = move || {
            u = (u * 997.0 + 0.271).fract();
            u
        };
        let sea = SeaRealisation::new(
            &crate::waves::WaveSpectrum::new(2.0, 8.0, crate::waves::SpectrumKind::Jonswap { gamma: 3.3 }),
            crate::waves::Spreading::LongCrested { heading: 0.4 },
            120.0,
            &mut uniform,
        );
        let stepped = VesselMotion::new(&VesselRao::default(), &sea);
        let dt = 2.5e-3;
        let mut worst = 0.0f64;
        for n in 0..50_000 {
            let t = n as f64 * dt;
            let a = stepped.motion(t);
            let b = stepped.clone().motion(t);
            for i in 0..3 {
                let scale = b.position[i].abs().max(b.velocity[i].abs()).max(1e-3);
                worst = worst
                    .max((a.position[i] - b.position[i]).abs() / scale)
                    .max((a.acceleration[i] - b.acceleration[i]).abs() / scale.max(b.acceleration[i].abs()));
            }
        }
        assert!(worst < 1e-12, "relative error {worst:e}");
        let off = stepped.motion(7.0001);
        assert_eq!(off, stepped.clone().motion(7.0001));
    }

    /// A table written from the parametric RAOs on a fine grid reproduces
    /// the parametric vessel's motion (to the interpolation's 1e-3).
    #[test]
    fn a_table_of_the_parametric_raos_moves_the_vessel_alike() {
        let rao = VesselRao::default();
        let mut csv = table::COLUMNS.join(",") + "\n";
        for i in 0..400 {
            let w = 0.05 + i as f64 * 0.005;
            for h in 0..36 {
                let b = (h as f64 * 10.0).to_radians();
                let g = quasi_static_gains(w * w / GRAVITY, b, rao.length, rao.beam);
                let dof = [
                    (rao.heave_period, rao.heave_damping, 1.0),
                    (rao.roll_period, rao.roll_damping, 1f64.to_radians()),
                    (rao.pitch_period, rao.pitch_damping, 1f64.to_radians()),
                ];
                csv += &format!("{w},{}", h * 10);
                for k in 0..3 {
                    let (amp, arg) = second_order(w, dof[k].0, dof[k].1, g[k]);
                    // A table's amplitudes are >= 0: a negative gain is a half turn of phase.
                    let flip = if amp < 0.0 { std::f64::consts::PI } else { 0.0 };
                    let phase = arg + QUASI_STATIC_PHASE[k] + flip;
                    csv += &format!(",{},{}", amp.abs() / dof[k].2, phase.to_degrees());
                }
                csv += "\n";
            }
        }
        let t = RaoTable::parse("param.csv", &csv).unwrap();
        let sea = regular(0.7, 1.0, 0.35);
        let (a, b) = (
            VesselMotion::new(&rao, &sea),
            VesselMotion::from_table(&t, &rao, &sea),
        );
        for k in 0..3 {
            let (x, y) = (a.motion(2.0).position[k], b.motion(2.0).position[k]);
            assert!(
                (x - y).abs() < 2e-3 * a.responses[0].re[k].hypot(a.responses[0].im[k]).max(1e-6),
                "dof {k}: {x} vs {y}"
            );
        }
    }

    /// At resonance the lightly damped roll amplifies by 1/(2 zeta).
    #[test]
    fn resonance_and_quasi_static_limits() {
        let (h, arg) = second_order(2.0 * std::f64::consts::PI / 12.0, 12.0, 0.05, 1.0);
        assert!((h - 10.0).abs() < 1e-9 && (arg + std::f64::consts::FRAC_PI_2).abs() < 1e-12);
        let (h0, a0) = second_order(1e-6, 8.0, 0.2, 1.0);
        assert!((h0 - 1.0).abs() < 1e-9 && a0.abs() < 1e-6);
    }

    /// The base's velocity and acceleration are the time derivatives of its
    /// position (central differences, to 1e-6 relative).
    #[test]
    fn base_state_is_consistent() {
        let v = VesselMotion::new(&VesselRao::default(), &regular(0.6, 2.0, 1.0));
        let (t, h) = (3.7, 1e-4);
        let (a, b, c) = (v.base_state(t - h), v.base_state(t), v.base_state(t + h));
        let vel = (c.position - a.position) / (2.0 * h);
        let acc = (c.position - 2.0 * b.position + a.position) / (h * h);
        assert!(
            (vel - b.velocity).length() < 1e-6 * b.velocity.length().max(1e-3),
            "{vel:?} vs {:?}",
            b.velocity
        );
        assert!(
            (acc - b.acceleration).length() < 1e-4 * b.acceleration.length().max(1e-3),
            "{acc:?} vs {:?}",
            b.acceleration
        );
    }
}
