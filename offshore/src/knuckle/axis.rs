//! One hydraulic axis of the crane: a sub-system's pressures, its DCV spool
//! and its energy ledger, advanced over one mechanical step by substeps of
//! the linearly implicit Euler (engine::sim; the check valves and the stiff
//! line volumes need an implicit method at a 0.5 ms substep), along the
//! stroke the mechanics just took (the staggering of the boom, DESIGN.md
//! Numerics).

use super::circuit::{Flows, Subsystem, P2, P3};
use engine::hydraulics::{Cavitation, Cylinder, SpoolDynamics, SpoolState, SpoolStepCoefficients};
use engine::mechanics::{JointId, Mechanism, TwoPointElement, TwoPointKinematics};
use engine::sim::LinearlyImplicitEuler;

/// Energies of one axis over a run [J].
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct AxisEnergy {
    /// Delivered by the supply, p_s q_p - p_T q_T, and by the return line
    /// to the port valves, p_T (q_makeup - q_relief).
    pub supply: f64,
    /// Throttled in the DCV, the CBVs and the make-up checks.
    pub valve_loss: f64,
    /// Dumped over the chambers' shock valves (`relief_energy`).
    pub relief_loss: f64,
    /// Time any shock valve of the axis passed flow [s].
    pub relief_time: f64,
    /// Oil the make-up valves drew from the return line [m^3].
    pub makeup_volume: f64,
    /// Lost through the internal leakage.
    pub leakage_loss: f64,
    /// Change of the oil's compression energy, int p (V/beta) dp.
    pub compression: f64,
    /// Work of the oil on the piston, int (p2 A_p - p3 A_r) v dt.
    pub piston_work: f64,
}

/// State of one axis.
pub struct Axis<const N: usize> {
    /// Pressures [Pa].
    pub p: [f64; N],
    /// DCV spool.
    pub spool: SpoolState,
    spool_k: SpoolStepCoefficients,
    /// Cavitation bookkeeping per volume.
    pub cavitation: [Cavitation; N],
    integrator: LinearlyImplicitEuler<N>,
    /// Energy ledger.
    pub energy: AxisEnergy,
    /// Highest and lowest pressure met [Pa].
    pub extremes: (f64, f64),
    substeps: usize,
    h: f64,
}

impl<const N: usize> Axis<N> {
    /// An axis at pressures `p` [Pa], substeps of `h` [s], `substeps` per mechanical step.
    pub fn new(p: [f64; N], spool: &SpoolDynamics, h: f64, substeps: usize) -> Self {
        let lo = p.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = p.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        Self {
            p,
            spool: SpoolState::default(),
            spool_k: SpoolStepCoefficients::new(h, spool),
            cavitation: [Cavitation::default(); N],
            integrator: LinearlyImplicitEuler { scale: [1e5; N] },
            energy: AxisEnergy::default(),
            extremes: (lo, hi),
            substeps,
            h,
        }
    }

    /// Piston and rod chamber pressures [Pa].
    pub fn chambers(&self) -> (f64, f64) {
        (self.p[P2], self.p[P3])
    }

    /// Advances over one mechanical step with the valve command `u_ref`,
    /// from stroke `x` [m] at the stroke rate `v_half` [m/s]; `p_vapour` is
    /// the cavitation floor [Pa], `ps`, `pt` the supply and tank pressures.
    /// Returns false on a singular Jacobian.
    #[allow(clippy::too_many_arguments)]
    #[inline]
    pub fn step<S: Subsystem<N>>(
        &mut self,
        sys: &S,
        u_ref: f64,
        x: f64,
        v_half: f64,
        p_vapour: f64,
        ps: f64,
        pt: f64,
    ) -> bool {
        let h = self.h;
        let (ap, ar) = sys.areas();
        for k in 0..self.substeps {
            let x_end = x + v_half * ((k + 1) as f64 * h);
            self.spool.step_with(u_ref, &self.spool_k);
            let u = self.spool.position;
            let before = self.p;
            if !self
                .integrator
                .step(&mut self.p, h, |s| sys.flows(s, u, x_end, v_half).rates)
            {
                return false;
            }
            for (i, c) in self.cavitation.iter_mut().enumerate() {
                self.p[i] = c.clamp(self.p[i], p_vapour, h);
            }
            let f: Flows<N> = sys.flows(&self.p, u, x_end, v_half);
            let e = &mut self.energy;
            e.supply += (ps * f.dcv.q_p - pt * f.dcv.q_t + pt * f.return_inflow()) * h;
            e.valve_loss += f.valve_loss() * h;
            e.relief_loss += f.relief_loss() * h;
            e.makeup_volume += f.makeup_flow() * h;
            if f.relieving() {
                e.relief_time += h;
            }
            e.leakage_loss += f.q_leak * (self.p[P2] - self.p[P3]) * h;
            for ((b, a), c) in before.iter().zip(&self.p).zip(&f.capacitance) {
                e.compression += 0.5 * (b + a) * c * (a - b);
            }
            // The oil's work on the piston with p linear over the substep
            // (trapezoid): with the mechanics' centred kick work
            // (metrics::Samples::add_mechanics) the two differ by a
            // telescoping sum only.
            let (p2, p3) = (0.5 * (before[P2] + self.p[P2]), 0.5 * (before[P3] + self.p[P3]));
            e.piston_work += v_half * (p2 * ap - p3 * ar) * h;
            for &pi in &self.p {
                self.extremes.0 = self.extremes.0.min(pi);
                self.extremes.1 = self.extremes.1.max(pi);
            }
        }
        true
    }

    /// Total time any volume of the axis sat at the vapour pressure [s].
    pub fn cavitation_time(&self) -> f64 {
        self.cavitation.iter().map(|c| c.time).sum()
    }
}

/// The loads a cylinder put on the multibody for one step.
#[derive(Clone, Copy, Debug)]
pub struct CylinderLoad {
    /// Hydraulic force [N], positive pushing apart.
    pub hydraulic: f64,
    /// End-stop force [N].
    pub end_stop: f64,
    /// The friction's damping on the joint the cylinder drives [N m s/rad].
    pub joint_damping: f64,
}

/// Applies a cylinder's hydraulic and end-stop forces at stroke `x` [m]
/// with the chamber pressures `chambers` (piston, rod) [Pa] along the
/// element `element` at its kinematics, and its friction as implicit
/// damping of `joint`, the joint it drives: c = F_f(v)/|v| (F_f/v0 inside
/// the linear region of paper III eq. 8), c (dl/dq)^2 on the joint.
/// Explicit, its 2e6 N s/m linear region destabilises the light
/// intermediate jib of the knuckle crane (a limit cycle at 4 steps'
/// period); implicit it is unconditionally stable and reproduces the law.
pub fn apply_cylinder(
    mech: &mut Mechanism,
    (element, kin): (&TwoPointElement, &TwoPointKinematics),
    cyl: &Cylinder,
    chambers: (f64, f64),
    x: f64,
    joint: JointId,
) -> CylinderLoad {
    let v = kin.rate;
    let hydraulic = cyl.hydraulic_force(chambers.0, chambers.1);
    let end_stop = cyl.end_stop_force(x, v);
    element.apply(mech, kin, hydraulic + end_stop);
    let speed = v.abs().max(cyl.friction.v0);
    let c = cyl.friction_force(speed, hydraulic).abs() / speed;
    let lever = kin
        .direction
        .dot(mech.joint_lever(joint, element.body_b, element.local_b));
    let joint_damping = c * lever * lever;
    mech.set_joint_damping(joint, joint_damping);
    CylinderLoad {
        hydraulic,
        end_stop,
        joint_damping,
    }
}
