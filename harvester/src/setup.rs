//! The parameters both harvester models share: the tip cycle and payload
//! (the common paths `cycle.*`, `payload.mass` of issue 8), the hydraulic
//! supply and valves of seed 002 Appendix B, friction, control and numerics.
//! Defaults are the *defensible* configuration; the thesis's Appendix B
//! values are the preset `thesis` (see [`crate::presets`]).

use engine::hydraulics::{CylinderFriction, DirectionalValve, Fluid, PortValves, ReliefValve, VariablePump};
use engine::parameters;

parameters! {
    /// The tip move (seed 002 §3.3.3, Table 9): a straight line in the
    /// vertical plane with a trapezoidal speed profile, then a hold.
    pub struct TipCycle {
        /// Tip start, horizontal distance from the slew axis
        start_x: "m" = 3.0, [0.0, 12.0], "seed 002 Table 9 (every run starts at (3, 0))";
        /// Tip start, height above the mount plane
        start_y: "m" = 0.0, [-3.0, 6.0], "seed 002 Table 9";
        /// Tip end, horizontal distance from the slew axis
        end_x: "m" = 8.5, [0.0, 12.0], "seed 002 Table 9 (the 8.5 m runs)";
        /// Tip end, height above the mount plane
        end_y: "m" = 0.8, [-3.0, 6.0], "seed 002 Table 9 (the 8.5 m runs)";
        /// Rest before the move
        start_time: "s" = 0.5, [0.0, 60.0], "assumption: lets the pressures settle on the held load";
        /// Duration of the move
        move_time: "s" = 6.0, [0.5, 120.0],
            "assumption: seed 002 gives no duration; 6 s keeps the flow of the 8.5 m move within the pump's 3.3e-3 m^3/s (Appendix B)";
        /// Acceleration (and deceleration) time of the trapezoidal speed profile
        ramp_time: "s" = 1.0, [0.01, 60.0], "assumption: 1 s, a smooth joystick-like start";
        /// Hold at the end of the move
        hold_time: "s" = 1.0, [0.0, 60.0], "assumption: long enough for the tip to settle";
        /// Slew speed for the slewing energy J w^2 / 2 at the final pose
        slew_speed: "rad/s" = 0.5, [0.0, 5.0],
            "assumption: ~30 deg/s, a brisk harvester-crane slew (seed 002 §2.5 gives the formula, not the speed)";
    }
}

parameters! {
    /// Load at the tip.
    pub struct Payload {
        /// Payload mass at the tip, rigidly held (grapple closed on a log)
        mass: "kg" = 0.0, [0.0, 3000.0], "seed 002 Table 9 (unloaded, 600 kg, 1200 kg)";
    }
}

parameters! {
    /// Pressure relief valve on the pump line (seed 002 Appendix B).
    pub struct PumpRelief {
        /// Cracking pressure
        p_crack: "Pa" = 23.5e6, [1.0e6, 6.0e7], "seed 002 Appendix B (valve pressure setting 23.5e6 Pa)";
        /// Pressure rise from cracking to full opening
        k_spring: "Pa" = 2.5e6, [1.0e4, 1.0e7], "seed 002 Appendix B (valve regulation range 25e5 Pa)";
        /// Flow coefficient fully open, C_d A sqrt(2/rho)
        cv: "m^3/(s*Pa^0.5)" = 6.712e-5, [1.0e-8, 1.0e-3],
            "seed 002 Appendix B (maximum passage area 2e-3 m^2, C_d 0.7) with rho = 870 kg/m^3";
        /// Half width of the regularised orifice region
        dp_laminar: "Pa" = 1.0e4, [1.0, 1.0e6], "assumption: as the engine's other orifices";
    }
}

parameters! {
    /// The directional valve of every function: a closed-centre 4/3 spool
    /// (the engine's DCV, seed 000 paper II eq. 2-6, with equal edges).
    pub struct HarvesterValve {
        /// Flow coefficient of every fully open edge
        cv: "m^3/(s*Pa^0.5)" = 3.0e-6, [1.0e-8, 1.0e-3],
            "assumption: ~150 L/min at the 7 bar compensator drop, a harvester-crane section (the extension needs ~0.5 m/s); 1.5 x the PVG32 of seed 000 paper III";
        /// Overlap of the metering edges (normalised spool position)
        overlap: "-" = 0.1, [0.0, 0.5], "seed 000 paper II Table 1 (10 %)";
        /// Pressure drop kept across the metering edge by the compensator
        p0: "Pa" = 7.0e5, [1.0e5, 3.0e6], "seed 000 paper III Table 2 (PVG32)";
        /// Half width of the regularised orifice region of every edge
        dp_laminar: "Pa" = 1.0e4, [1.0, 1.0e6], "assumption: as the engine's DCV";
    }
}

impl HarvesterValve {
    /// The engine's DCV with these settings: closed centre, every edge with
    /// the same overlap (the return edges' "underlap" of paper II eq. 3 and
    /// 5 set to the metering overlap, which makes u_AT = u_PB and u_BT =
    /// u_PA), so a centred spool holds the load as the harvester's
    /// load-holding sections do and meter-in and meter-out open together.
    pub fn dcv(&self) -> DirectionalValve {
        DirectionalValve {
            cv_pa: self.cv,
            cv_pb: self.cv,
            cv_at: self.cv,
            cv_bt: self.cv,
            ol_pb: self.overlap,
            ul_at: self.overlap,
            ol_pa: -self.overlap,
            ul_bt: -self.overlap,
            p0: self.p0,
            dp_laminar: self.dp_laminar,
            ..DirectionalValve::default()
        }
    }
}

parameters! {
    /// Hydraulic circuit layout and volumes.
    pub struct Circuit {
        /// Valve type: 1 = pressure-compensated sectional valve (PVG32 type,
        /// the engine's DCV with its ideal compensator); 0 = plain 4/3 valve,
        /// flow depends on the load (the thesis's SimHydraulics valve)
        compensated: "-" = 1.0, [0.0, 1.0],
            "assumption: harvester cranes use pressure-compensated sectional valves; seed 002 §3.1.3 used plain ones (preset `thesis`)";
        /// Hose volume of each cylinder port line
        line_volume: "m^3" = 1.0e-3, [1.0e-5, 2.0e-2],
            "assumption: ~5 m of 16 mm hose per port (no hose data in seed 002)";
        /// Dead volume of every cylinder chamber at its end of stroke
        dead_volume: "m^3" = 1.0e-4, [1.0e-6, 1.0e-2], "seed 002 Appendix B (dead volumes A and B 1e-4 m^3)";
        /// Volume of the pump line up to the valve block
        pump_line_volume: "m^3" = 1.0e-3, [1.0e-5, 2.0e-2], "assumption: ~5 m of 16 mm hose";
        /// Friction forces scale with the bore relative to 0.125 m (1) or are the same on every cylinder (0)
        friction_bore_scaling: "-" = 1.0, [0.0, 1.0],
            "assumption: seal friction grows with the seal circumference; the seed 000 value is for a 125 mm bore";
    }
}

parameters! {
    /// Tip-trajectory control: stroke references from the inverse kinematics,
    /// velocity feedforward through the valve plus proportional stroke feedback.
    pub struct Control {
        /// Bandwidth of the stroke feedback: command = K_v (v_ref + lambda (s_ref - s))
        bandwidth: "1/s" = 3.0, [0.0, 100.0],
            "assumption: well below the lowest oil-column mode (the C22 lift's ~13 rad/s); 2-4 1/s track best (tip error rms < 2 cm, measured)";
        /// Damping time of the load-pressure feedback (0: off)
        damping_time: "s" = 0.08, [0.0, 10.0],
            "assumption: damping ratio 1/(2 T omega) = 0.5 at the C22 lift's ~13 rad/s oil-column mode (its cap node carries the pump cylinder's rod chamber)";
        /// High-pass time constant of the load-pressure feedback
        pressure_high_pass: "s" = 1.0, [0.01, 100.0], "assumption: passes the oil-column modes (> 5 rad/s), blocks the slowly changing holding load";
        /// Samples of the inverse kinematics along the path (linearly interpolated)
        path_samples: "-" = 200.0, [10.0, 10000.0], "assumption: 200 keeps the interpolation error below 1 mm";
    }
}

parameters! {
    /// Time stepping and divergence bounds.
    pub struct Numerics {
        /// Mechanical (rapier) time step
        dt: "s" = 2.0e-3, [1.0e-5, 5.0e-3],
            "assumption: the fastest modes (unloaded chain ~320 rad/s, extension oil column ~240 rad/s) stay at omega dt < 0.7; halving it moves the Table 9 metrics < 0.1 % (measured)";
        /// Hydraulic substeps per mechanical step (linearly implicit Euler)
        substeps: "-" = 1.0, [1.0, 100.0],
            "assumption: the hydraulics are integrated implicitly (L-stable); 2 substeps move the Table 9 metrics < 0.1 % (measured), step halving < 1 % (tests)";
        /// Largest credible cylinder speed before the cycle is declared diverged
        max_velocity: "m/s" = 5.0, [0.1, 100.0], "assumption: 5x the fastest harvester-cylinder speed";
        /// Physics guard: largest |energy-ledger residual| over the supplied energy before the cycle is recorded `invalid`
        energy_tolerance: "-" = engine::sim::ENERGY_TOLERANCE, [1.0e-6, 10.0], "assumption: 1 %, a factor three above the largest residual of a sound default cycle (engine::sim::guard, issue 32)";
        /// Largest credible pressure before the cycle is declared diverged
        max_pressure: "Pa" = 1.0e8, [1.0e7, 1.0e9], "assumption: 4x the relief setting";
    }
}

parameters! {
    /// Everything the two harvester models share.
    pub struct CommonParams {
        groups {
            /// Tip cycle
            cycle: TipCycle;
            /// Payload
            payload: Payload;
            /// Pump (seed 002 Appendix B)
            pump: VariablePump;
            /// Pump-line relief valve
            relief: PumpRelief;
            /// Shock and anti-cavitation make-up valves on every cylinder port line
            ports: PortValves = port_valves();
            /// Directional control valves (one per function, all alike)
            valve: HarvesterValve;
            /// Circuit layout
            circuit: Circuit;
            /// Hydraulic fluid
            fluid: Fluid;
            /// Friction of every cylinder (engine model; Stribeck = model 1)
            friction: CylinderFriction;
            /// Control
            control: Control;
            /// Numerics
            numerics: Numerics;
        }
    }
}

/// Setting [Pa] of the port shock valves: 10 % above the pump-line
/// relief's 23.5 MPa (seed 002 Appendix B), rounded to 26 MPa, its pressure
/// fully open (23.5 + 2.5 MPa regulation range).
pub const SHOCK_SETTING: f64 = 26.0e6;

/// Flow coefficient [m^3/(s Pa^0.5)] of the make-up checks: 150 l/min (the
/// sections' rated flow, [`HarvesterValve`]) at 0.5 bar fully open.
pub const MAKEUP_CV: f64 = 150.0e-3 / 60.0 / 223.606_797_749_979;

/// Source of [`MAKEUP_CV`].
pub const MAKEUP_SOURCE: &str = "assumption: sized for the section's rated 150 l/min (valve.cv) at 0.5 bar, so a section's full flow refills an overrunning chamber within the ~1 bar the tank line has over the vapour pressure; the engine default (63 l/min at 1 bar) left the C2 extension's cap side at the floor for 57 % of a 600 kg Table 9 cycle (measured)";

/// Source of [`SHOCK_SETTING`] (`cranesim params c2` shows it).
pub const SHOCK_SOURCE: &str = "assumption: seed 002 gives no port reliefs; 26 MPa, 10 % above the pump-line relief's 23.5 MPa (Appendix B) and equal to its fully open pressure, the margin of the knuckle (275 over 250 bar) and AHC (330 over 300 bar) circuits: the port relief bounds a chamber the closed valve traps under an overrunning load, and never dumps pump flow";

/// The port valves of every cylinder line: seed 001's relief data
/// (`engine::hydraulics::ShockValve`) at [`SHOCK_SETTING`], make-up checks
/// from the tank line (0 Pa gauge, seed 002 Appendix B's tank).
fn port_valves() -> PortValves {
    let mut ports = PortValves::default();
    ports.shock.p_crack = SHOCK_SETTING;
    ports.makeup.cv = MAKEUP_CV;
    ports
}

impl PumpRelief {
    /// The engine's relief valve with these settings.
    pub fn valve(&self) -> ReliefValve {
        ReliefValve {
            p_crack: self.p_crack,
            k_spring: self.k_spring,
            cv: self.cv,
            dp_laminar: self.dp_laminar,
        }
    }
}
