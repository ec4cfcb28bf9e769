//! Parameters of the knuckle-boom crane of seed 000 paper IV, each declared
//! once with unit, default, range and source. Dotted paths:
//! `structure.stiffness_scale`, `outer.cbv.c1`, `outer.cylinder.friction.fs`,
//! `cycle.extend_time`, ...
//!
//! The three motion-control sub-systems reuse the engine's component
//! structs (cylinder, DCV, CBVs) with the paper IV data as group defaults;
//! [`SOURCES`] states the source of every value that differs from the
//! engine struct's own default (`cranesim params knuckle` prints them).

use engine::hydraulics::{
    BlackBoxCbv, ConstantPressureSupply, CounterbalanceValve, Cylinder, CylinderFriction, DirectionalValve,
    Fluid, PortValves, SpoolDynamics,
};
use engine::parameters;

pub use crate::sea::Sea;

parameters! {
    /// Structural flexibility (paper IV §3.2-3.3, Tables 2-3, §5.3).
    pub struct Structure {
        /// Flexible members: 1 = pedestal, inner and outer jib as finite segments (2, 5, 4), 0 = rigid bodies
        flexible: "-" = 1.0, [0.0, 1.0], "seed 000 paper IV §3.2 (Fig. 6); 0 is the preset `rigid`";
        /// Factor on every segment and connection stiffness of Table 2
        stiffness_scale: "-" = 1.0, [0.05, 10.0], "seed 000 paper IV Table 2 (1); §5.3 calibrated 0.55";
        /// Stiffness-proportional damping multiplier beta_k of the pedestal
        pedestal_damping: "s" = 1.0e-3, [0.0, 0.1], "seed 000 paper IV Table 3 range 0.0006-0.0015 (mid); §5.3 calibrated 0.002";
        /// Stiffness-proportional damping multiplier beta_k of the inner jib
        inner_jib_damping: "s" = 1.5e-3, [0.0, 0.1], "seed 000 paper IV Table 3 range 0.001-0.002 (mid); §5.3 calibrated 0.003";
        /// Stiffness-proportional damping multiplier beta_k of the outer jib
        outer_jib_damping: "s" = 3.0e-3, [0.0, 0.1], "seed 000 paper IV Table 3 range 0.002-0.004 (mid); §5.3 calibrated 0.007";
    }
}

parameters! {
    /// Masses and centres of gravity (paper IV Table 7, after identification; positions in each body's frame, Fig. 4).
    pub struct Bodies {
        /// Pedestal mass (body 1)
        pedestal_mass: "kg" = 8000.0, [100.0, 1.0e6], "assumption: paper IV gives none (bodies 1-2 not identified); a 6 m steel column of 1.5 m diameter and 35 mm wall";
        /// King mass (body 2), lumped on the pedestal top
        king_mass: "kg" = 6000.0, [100.0, 1.0e6], "assumption: paper IV gives none; chosen with the pedestal so that the pedestal-with-king cantilever mode is of the 94 rad/s of Table 3 (tested)";
        /// Inner jib mass m3
        inner_jib_mass: "kg" = 5600.0, [100.0, 1.0e6], "seed 000 paper IV Table 7 (after; 5500 before)";
        /// Inner jib centre of gravity along the jib from B, x3
        inner_jib_cog_x: "m" = 5.4, [0.1, 9.9], "seed 000 paper IV Table 7 (after)";
        /// Inner jib centre of gravity across the jib, z3
        inner_jib_cog_z: "m" = 0.35, [-2.0, 2.0], "seed 000 paper IV Table 7 (after)";
        /// Intermediate jib mass m4
        intermediate_jib_mass: "kg" = 1150.0, [10.0, 1.0e6], "seed 000 paper IV Table 7 (after)";
        /// Intermediate jib centre of gravity along the jib from C, x4
        intermediate_jib_cog_x: "m" = 1.1, [-2.0, 4.0], "seed 000 paper IV Table 7 (after)";
        /// Intermediate jib centre of gravity across the jib, z4
        intermediate_jib_cog_z: "m" = -0.15, [-2.0, 2.0], "seed 000 paper IV Table 7 (after)";
        /// Outer jib mass m5
        outer_jib_mass: "kg" = 3000.0, [10.0, 1.0e6], "seed 000 paper IV Table 7 (after)";
        /// Outer jib centre of gravity along the jib from D, x5
        outer_jib_cog_x: "m" = 4.8, [0.1, 8.9], "seed 000 paper IV Table 7 (after)";
        /// Outer jib centre of gravity across the jib, z5
        outer_jib_cog_z: "m" = -0.21, [-2.0, 2.0], "seed 000 paper IV Table 7 (after)";
        /// Gripping yoke mass m6 (its rotary DOF held by its motor, so lumped on the outer jib tip)
        yoke_mass: "kg" = 2710.0, [0.0, 1.0e6], "seed 000 paper IV Table 7 (after)";
        /// Gripping yoke centre of gravity beyond E along the outer jib, x6
        yoke_cog_x: "m" = 1.57, [0.0, 5.0], "seed 000 paper IV Table 7 (after; x6 in the yoke frame, assumed in line with the outer jib)";
        /// Payload held by the yoke, at its centre of gravity
        payload_mass: "kg" = 0.0, [0.0, 5.0e4], "assumption: the paper IV test runs without payload";
    }
}

parameters! {
    /// A cylinder's pin-to-pin length and mass (paper IV Table 6).
    pub struct Mounting {
        /// Pin-to-pin length at zero stroke l0
        min_length: "m" = 2.315, [0.1, 20.0], "seed 000 paper IV Table 6 (int. & outer jibs)";
        /// Mass of barrel and rod, half lumped on each attached body
        mass: "kg" = 750.0, [0.0, 1.0e5], "seed 000 paper IV Table 6 (int. & outer jibs); half on each body is an assumption";
        /// Volume of each line between the DCV and a CBV on the cylinder
        line_volume: "m^3" = 2.0e-3, [1.0e-6, 0.1], "assumption: ~10 m of 16 mm hose per line along the jibs; paper IV gives none";
    }
}

parameters! {
    /// Inner jib sub-system (paper IV Fig. 2): servo DCV, externally vented CBV on the piston side.
    pub struct InnerSubsystem {
        groups {
            /// Cylinder 1 mounting (Table 6)
            mounting: Mounting = inner_mounting();
            /// Cylinder 1 (Table 6)
            cylinder: Cylinder = inner_cylinder();
            /// Servo DCV, no pressure compensator (Table 4, inner jib)
            dcv: DirectionalValve = servo_valve();
            /// Externally vented CBV with check valve (Table 5, inner jib; paper IV eq. 13)
            cbv: CounterbalanceValve = inner_cbv();
            /// Shock and anti-cavitation make-up valves of each chamber (issue 32)
            ports: PortValves = chamber_ports();
        }
    }
}

parameters! {
    /// Intermediate or outer jib sub-system (paper IV Fig. 3): PVG32-type
    /// pressure-compensated DCV, a non-vented CBV on each cylinder line.
    pub struct PcSubsystem {
        groups {
            /// Cylinder mounting (Table 6)
            mounting: Mounting;
            /// Cylinder (Table 6)
            cylinder: Cylinder = int_outer_cylinder(intermediate_friction());
            /// Pressure-compensated DCV (Table 4; paper II)
            dcv: DirectionalValve;
            /// Black-box CBVs, the same law on both lines (Tables 5 and 8)
            cbv: BlackBoxCbv;
            /// Shock and anti-cavitation make-up valves of each chamber (issue 32)
            ports: PortValves = chamber_ports();
        }
    }
}

parameters! {
    /// The paper IV test sequence of the outer jib (Fig. 12: extend, hold, retract); the other jibs hold.
    pub struct Sequence {
        /// Rest before the extension
        start_time: "s" = 10.0, [0.0, 1000.0], "assumption: Fig. 12 lost; its time axis spans 150 s";
        /// Extension (including ramps)
        extend_time: "s" = 40.0, [0.1, 1000.0], "assumption (Fig. 12 lost)";
        /// Hold between extension and retraction
        hold_time: "s" = 40.0, [0.0, 1000.0], "assumption (Fig. 12 lost)";
        /// Retraction (including ramps)
        retract_time: "s" = 30.0, [0.1, 1000.0], "assumption: 3/4 of the extension, the area ratio, so open loop returns close to the start";
        /// Rest after the retraction
        rest_time: "s" = 30.0, [0.0, 1000.0], "assumption (Fig. 12 lost)";
        /// Ramp time of the joystick or the velocity reference, each end of a move
        ramp_time: "s" = 0.5, [0.0, 100.0], "assumption: a joystick moved by hand in half a second (Fig. 12 lost); t_r w_hm ~ 3 < 6, so the move excites the crane mode (paper V eq. 16)";
        /// Open loop: joystick command while extending
        extend_command: "-" = 0.7, [0.0, 1.0], "assumption: ~67 l/min of the PVG32, 0.86 m of stroke in 40 s";
        /// Open loop: joystick command while retracting (magnitude)
        retract_command: "-" = 0.7, [0.0, 1.0], "assumption: as the extension";
        /// Closed loop: travel of the outer cylinder's position reference
        travel: "m" = 0.8, [0.0, 20.0], "assumption: as the open-loop stroke";
        /// Initial stroke of cylinder 1 (inner jib)
        inner_stroke: "m" = 0.9, [0.0, 20.0], "assumption: inner jib near 40 deg";
        /// Initial stroke of cylinder 2 (intermediate jib)
        intermediate_stroke: "m" = 1.25, [0.0, 20.0], "assumption: intermediate jib folded about 10 deg below the inner jib";
        /// Initial stroke of cylinder 3 (outer jib)
        outer_stroke: "m" = 0.2, [0.0, 20.0], "assumption: 0.2 m off the end stop";
    }
}

parameters! {
    /// Motion control (paper V §2, Fig. 1): joystick straight to the DCV, or feedforward + PI.
    pub struct Control {
        /// 0 = open loop (joystick to the DCV, paper IV §5), 1 = closed loop (feedforward paper V eq. 1-4 plus PI position feedback)
        mode: "-" = 0.0, [0.0, 1.0], "seed 000 paper IV §5 (open loop in the identification)";
        /// Closed loop: proportional gain of the position feedback
        kp: "1/m" = 2.0, [0.0, 1.0e3], "assumption: 2 per m, a 0.5 rad/s position loop, well below the ~10 rad/s crane mode (paper V eq. 5)";
        /// Closed loop: integral gain
        ki: "1/(m*s)" = 0.2, [0.0, 1.0e3], "assumption: integral time 10 s";
        /// Closed loop: compensate the DCV's metering overlap (paper V §4 sets the dead band to zero)
        deadband_compensation: "-" = 0.0, [0.0, 1.0], "seed 000 paper V §2 (not considered), §4 (dead band compensated)";
    }
}

parameters! {
    /// Crane-kinematic heave compensation of the gripping yoke (issue 10 item 7, seed 001 §4.3 applied to the knuckle crane; `super::compensation`).
    pub struct YokeCompensation {
        /// 0 off (the paper IV sequence), 3 crane-kinematic: the crane holds its pose and the intermediate and outer jibs keep the yoke still in the world (1 and 2 need a winch, which this crane lacks)
        mode: "-" = 0.0, [0.0, 3.0], "issue 10 item 7 (the `ahc.mode` numbering shared by both cranes); off by default, so a fixed-base run is paper IV's";
        /// Standard deviation of the motion sensor's vertical-velocity noise (white, per 100 Hz reading)
        sensor_noise: "m/s" = 0.005, [0.0, 10.0], "assumption: an MRU's heave-rate noise of ~5 mm/s (as `ahc`)";
        /// First-order lag of the motion sensor
        sensor_lag: "s" = 0.02, [0.0, 5.0], "assumption: an MRU's filter delay of ~20 ms (as `ahc`)";
        /// Proportional return of the yoke to its starting world height
        tip_gain: "1/s" = 1.0, [0.0, 100.0], "assumption: a 1 s time constant (as `ahc`), slow beside the PVG valves, so it does not fight the velocity feedforward";
        /// Proportional return of the yoke to its starting reach (base frame)
        reach_gain: "1/s" = 0.5, [0.0, 100.0], "assumption: a 2 s time constant; the yoke has no pendulum to leave alone, so faster than `ahc`'s 10 s";
        /// Time before the yoke's heave metrics start while the crane holds (mode 3 and its reference run): the compensator's start-up from rest on a moving deck
        settle_time: "s" = 10.0, [0.0, 1.0e4], "as `ahc`'s cycle.settle_time (measured here: the start-up transient, valves saturated while the yoke catches up with the deck's motion, lasts ~5 s)";
        /// |sin| of the intermediate-outer jib angle below which the Jacobian's inverse is damped (`tip_compensation::damped_rates`)
        singular_sine: "-" = 0.3, [1.0e-3, 1.0], "measured (Hs 0.5 m, 3 seas, outer stroke 1 m): the 2 m intermediate jib lies almost along the outer jib (|sin| = 0.12), and the undamped inverse (limit 0.1) demands opposed joint rates beyond the PVG32 valves: ratio 0.51-0.71; damped within 0.3: 0.14-0.24; 0.6: 0.20-0.31";
    }
}

parameters! {
    /// Time stepping (engine::sim scheme).
    pub struct Numerics {
        /// Mechanical (rapier) step
        dt: "s" = 2.5e-3, [1.0e-5, 1.0e-2], "convergence test: halving to 1.25 ms changes oscillation_p3 by 1.3 %, the other headline metrics by < 0.2 %";
        /// Hydraulic substeps per mechanical step (linearly implicit Euler)
        substeps: "-" = 2.0, [1.0, 1000.0], "convergence test: 1.25 ms implicit substeps (the spools are integrated exactly); 4 instead of 2 changes the metrics < 0.1 %";
        /// Physics guard: largest |energy-ledger residual| over the supplied energy before the cycle is recorded `invalid`
        energy_tolerance: "-" = engine::sim::ENERGY_TOLERANCE, [1.0e-6, 10.0], "assumption: 1 %, a factor three above the largest residual of a sound default cycle (engine::sim::guard, issue 32)";
        /// Sanity bound on any pressure; beyond it the cycle is recorded as diverged
        max_pressure: "Pa" = 1.0e9, [1.0e6, 1.0e12], "assumption: 10x above any rating, only catches blow-ups";
        /// Sanity bound on any cylinder velocity
        max_velocity: "m/s" = 10.0, [0.01, 1.0e4], "assumption: far above the 0.03 m/s of the sequence, only catches blow-ups";
    }
}

parameters! {
    /// Settings of the metrics.
    pub struct MetricSettings {
        /// Cut-off of the zero-phase low-pass giving the steady pressure level (paper III eq. 30)
        lowpass_cutoff: "Hz" = 0.3, [0.01, 100.0], "assumption: below the 0.65-1.9 Hz crane mode of paper V Fig. 7, above the 2 s ramps";
    }
}

parameters! {
    /// The knuckle-boom crane of seed 000 paper IV.
    pub struct KnuckleParams {
        groups {
            /// Structural flexibility
            structure: Structure;
            /// Masses and centres of gravity
            bodies: Bodies;
            /// Inner jib sub-system
            inner: InnerSubsystem;
            /// Intermediate jib sub-system
            intermediate: PcSubsystem;
            /// Outer jib sub-system
            outer: PcSubsystem = outer_subsystem();
            /// Constant-pressure supply (210 bar, return 0)
            supply: ConstantPressureSupply;
            /// Hydraulic fluid
            fluid: Fluid;
            /// Test sequence
            cycle: Sequence;
            /// Motion control
            control: Control;
            /// Heave compensation of the yoke on a vessel
            ahc: YokeCompensation;
            /// Time stepping
            numerics: Numerics;
            /// Metric settings
            metrics: MetricSettings;
            /// Sea state (issue 10)
            sea: Sea;
            /// The vessel's RAOs and the crane's position on deck (issue 10)
            vessel: engine::vessel::VesselRao;
        }
    }
}

/// Bar in Pa.
const BAR: f64 = 1.0e5;
/// Flow coefficient of 1 l/(min bar^0.5) in m^3/(s Pa^0.5).
const LPM_PER_SQRT_BAR: f64 = 1.0e-3 / 60.0 / 316.227_766_016_837_9;

fn inner_mounting() -> Mounting {
    Mounting {
        min_length: 3.145,
        mass: 1500.0,
        ..Mounting::default()
    }
}

/// Paper IV eq. 26 / §4.3: F_s = A_p 1e5 Pa ("1 bar on the piston side"), c_p = 0.02.
fn paper_friction(piston_diameter: f64) -> CylinderFriction {
    CylinderFriction {
        fs: std::f64::consts::PI / 4.0 * piston_diameter * piston_diameter * BAR,
        cp: 0.02,
        ..CylinderFriction::default()
    }
}

fn intermediate_friction() -> CylinderFriction {
    paper_friction(0.25)
}

fn inner_cylinder() -> Cylinder {
    Cylinder {
        piston_diameter: 0.3,
        rod_diameter: 0.18,
        stroke: 1.755,
        dead_volume_piston: 0.5e-3,
        dead_volume_rod: 0.5e-3,
        end_stop_stiffness: 1.0e9,
        end_stop_damping: 1.0e7,
        friction: paper_friction(0.3),
        ..Cylinder::default()
    }
}

fn int_outer_cylinder(friction: CylinderFriction) -> Cylinder {
    Cylinder {
        piston_diameter: 0.25,
        rod_diameter: 0.125,
        stroke: 1.33,
        dead_volume_piston: 0.5e-3,
        dead_volume_rod: 0.5e-3,
        end_stop_stiffness: 1.0e9,
        end_stop_damping: 1.0e7,
        friction,
        ..Cylinder::default()
    }
}

fn outer_subsystem() -> PcSubsystem {
    PcSubsystem {
        cylinder: int_outer_cylinder(CylinderFriction {
            fs: 6.4e3,
            cp: 0.029,
            ..CylinderFriction::default()
        }),
        ..PcSubsystem::default()
    }
}

fn servo_valve() -> DirectionalValve {
    let cv = 3.0e-6;
    DirectionalValve {
        cv_pa: cv,
        cv_pb: cv,
        cv_at: cv,
        cv_bt: cv,
        ol_pb: 0.05,
        ol_pa: -0.05,
        ul_at: 0.0,
        ul_bt: 0.0,
        spool: SpoolDynamics {
            natural_frequency: 250.0,
            damping_ratio: 0.8,
        },
        ..DirectionalValve::default()
    }
}

/// Setting [Pa] of the chambers' shock valves: 10 % above the circuit's
/// highest working setting, the CBVs' 250 bar (Table 5).
pub const SHOCK_SETTING: f64 = 275.0 * BAR;

/// The chambers' shock and make-up valves: seed 001's relief data
/// (`engine::hydraulics::ShockValve`) at [`SHOCK_SETTING`].
fn chamber_ports() -> PortValves {
    let mut ports = PortValves::default();
    ports.shock.p_crack = SHOCK_SETTING;
    ports
}

fn inner_cbv() -> CounterbalanceValve {
    let cv = 89.4 * LPM_PER_SQRT_BAR;
    CounterbalanceValve {
        p_crack: 250.0 * BAR,
        check_p_crack: 1.0 * BAR,
        check_k_spring: 1.0 * BAR,
        check_cv: cv,
        cv,
        ..CounterbalanceValve::default()
    }
}

/// Sources of the values that differ from the engine structs' own defaults
/// (path, source); `cranesim params knuckle` shows these.
pub const SOURCES: &[(&str, &str)] = &[
    ("inner.mounting.min_length", "seed 000 paper IV Table 6 (inner jib: l0 3.145 m)"),
    ("inner.mounting.mass", "seed 000 paper IV Table 6 (inner jib: 1500 kg); half on each body is an assumption"),
    ("inner.cylinder.piston_diameter", "seed 000 paper IV Table 6 (inner jib: 0.3 m)"),
    ("inner.cylinder.rod_diameter", "seed 000 paper IV Table 6 (inner jib: 0.18 m)"),
    ("inner.cylinder.stroke", "seed 000 paper IV Table 6 (inner jib: 1.755 m)"),
    ("inner.cylinder.friction.fs", "seed 000 paper IV §4.3: F_s = A_p x 1 bar"),
    ("inner.dcv.cv_pa", "assumption: a 300 l/min-class servo valve (35 bar per edge); paper IV gives no flow data and the inner jib holds in the test"),
    ("inner.dcv.cv_pb", "assumption: as cv_pa"),
    ("inner.dcv.cv_at", "assumption: as cv_pa"),
    ("inner.dcv.cv_bt", "assumption: as cv_pa"),
    ("inner.dcv.ol_pb", "seed 000 paper IV Table 4 (inner jib: overlap 5 %)"),
    ("inner.dcv.ol_pa", "seed 000 paper IV Table 4 (inner jib: overlap 5 %)"),
    ("inner.dcv.ul_at", "seed 000 paper IV Table 4 (inner jib: underlap 0)"),
    ("inner.dcv.ul_bt", "seed 000 paper IV Table 4 (inner jib: underlap 0)"),
    ("inner.dcv.spool.natural_frequency", "seed 000 paper IV Table 4 (inner jib: 250 rad/s, 40 Hz)"),
    ("inner.cbv.p_crack", "seed 000 paper IV Table 5 (250 bar)"),
    ("inner.cbv.check_p_crack", "seed 000 paper IV Table 5 (1 bar)"),
    ("inner.cbv.check_k_spring", "seed 000 paper IV Table 5 (1 bar)"),
    ("inner.cbv.check_cv", "seed 000 paper IV Table 5 (inner jib: 89.4 l/(min bar^0.5))"),
    ("inner.cbv.cv", "assumption: as the check valve (DESIGN.md rule of the boom)"),
    ("intermediate.cylinder.piston_diameter", "seed 000 paper IV Table 6 (int. & outer jibs: 0.25 m)"),
    ("intermediate.cylinder.rod_diameter", "seed 000 paper IV Table 6 (0.125 m)"),
    ("intermediate.cylinder.stroke", "seed 000 paper IV Table 6 (1.33 m)"),
    ("intermediate.cylinder.friction.fs", "seed 000 paper IV §4.3: F_s = A_p x 1 bar (identified for the outer jib only)"),
    ("outer.cylinder.piston_diameter", "seed 000 paper IV Table 6 (int. & outer jibs: 0.25 m)"),
    ("outer.cylinder.rod_diameter", "seed 000 paper IV Table 6 (0.125 m)"),
    ("outer.cylinder.stroke", "seed 000 paper IV Table 6 (1.33 m)"),
    ("outer.cylinder.friction.fs", "seed 000 paper IV Table 7 (outer jib, identified: 6.4 kN)"),
    ("outer.cylinder.friction.cp", "seed 000 paper IV Table 7 (outer jib, identified: 0.029)"),
    ("inner.ports.shock.p_crack", SHOCK_SOURCE),
    ("intermediate.ports.shock.p_crack", SHOCK_SOURCE),
    ("outer.ports.shock.p_crack", SHOCK_SOURCE),
];

/// Source of the chambers' shock setting [`SHOCK_SETTING`].
const SHOCK_SOURCE: &str = "assumption: 275 bar, 10 % above the CBVs' 250 bar (seed 000 paper IV Table 5), the usual margin of a port relief over the working setting: the CBV stays the chamber's relief in normal work (paper I §4.1) and the shock valve bounds the chamber when the DCV has closed the line the CBV relieves into";

/// Source of the cylinder end stops and dead volumes of all three cylinders.
pub const END_STOP_SOURCE: &str = "assumption: 1e9 N/m (a few mm under the full 1 MN of cylinder 1), 1e7 N s/m; dead volumes 0.5 l (larger cylinders than paper III's)";
