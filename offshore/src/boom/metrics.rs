//! Metrics of one boom cycle: energy ledger (issue 2: supply = losses +
//! potential + kinetic + compression, within 1 %), oscillation levels over
//! the lowering (paper III eq. 30–31), tracking error.

use super::circuit::{CircuitFlows, P1, P2, P3, PC, STATES};
use super::params::BoomParams;
use engine::control::Feedforward;
use engine::hydraulics::Cavitation;
use engine::mechanics::Mechanism;
use engine::metrics::{oscillation_level, EnergyLedger, TrackingError};
use engine::sim::Metric;

/// Running sums of a cycle.
pub struct Accumulators {
    supply: f64,
    loss_compensator: f64,
    loss_metering: f64,
    loss_return: f64,
    loss_cbv: f64,
    loss_leakage: f64,
    compression: f64,
    hydraulic_work: f64,
    mechanical_work: f64,
    /// The previous step's stroke change [m] (0 before the first: at rest).
    last_dx: f64,
    friction: f64,
    end_stop: f64,
    potential0: f64,
    kinetic0: f64,
    /// Tracking error of the stroke.
    pub tracking: TrackingError,
    lowering_p2: Vec<f64>,
    lowering_p3: Vec<f64>,
    /// Sum and count of the CBV opening over the lowering (paper III eq. 33).
    lowering_cbv_opening: (f64, usize),
    hold_p2: (f64, usize),
    steady_lowering: [(f64, usize); 2],
    p_max: f64,
    sample_dt: f64,
}

impl Accumulators {
    /// Starts the ledger at the initial state of `mech`.
    pub fn new(mech: &Mechanism) -> Self {
        Self {
            supply: 0.0,
            loss_compensator: 0.0,
            loss_metering: 0.0,
            loss_return: 0.0,
            loss_cbv: 0.0,
            loss_leakage: 0.0,
            compression: 0.0,
            hydraulic_work: 0.0,
            mechanical_work: 0.0,
            last_dx: 0.0,
            friction: 0.0,
            end_stop: 0.0,
            potential0: mech.potential_energy(),
            kinetic0: mech.kinetic_energy(),
            tracking: TrackingError::default(),
            lowering_p2: Vec::new(),
            lowering_p3: Vec::new(),
            lowering_cbv_opening: (0.0, 0),
            hold_p2: (0.0, 0),
            steady_lowering: [(0.0, 0); 2],
            p_max: f64::NEG_INFINITY,
            sample_dt: mech.dt(),
        }
    }

    /// Adds one hydraulic substep of length `h` [s] from state `before` to
    /// `after`, with `f` the flows at `after` and `piston_power` [W] the
    /// hydraulic power on the piston, (p2 A_p - p3 phi A_p) v.
    #[allow(clippy::too_many_arguments)]
    #[inline]
    pub fn add_hydraulics(
        &mut self,
        f: &CircuitFlows,
        before: &[f64; STATES],
        after: &[f64; STATES],
        h: f64,
        prm: &BoomParams,
        full_compensator: bool,
        beta: f64,
        piston_power: f64,
    ) {
        let (ps, pt) = (prm.supply.pressure, prm.supply.tank_pressure);
        self.supply += (ps * f.dcv.q_p - pt * f.dcv.q_t) * h;
        self.loss_compensator += f.dcv.loss_compensator * h;
        self.loss_metering += f.dcv.loss_meter * h;
        self.loss_return += f.dcv.loss_return * h;
        self.loss_cbv += f.cbv.loss * h;
        self.loss_leakage += f.q_leak * (after[P2] - after[P3]) * h;
        // Compression work ∫ p (V/beta) dp, trapezoidal in p (paper III eq. 7
        // times p: p Q = p dV/dt + p (V/beta) dp/dt).
        for i in [P1, P2, P3] {
            self.compression += 0.5 * (before[i] + after[i]) * f.capacitance[i] * (after[i] - before[i]);
        }
        if full_compensator {
            self.compression +=
                0.5 * (before[PC] + after[PC]) * prm.dcv.v_c / beta * (after[PC] - before[PC]);
        }
        self.hydraulic_work += piston_power * h;
        self.p_max = self.p_max.max(after[P2]).max(after[P3]).max(after[P1]);
    }

    /// Adds one mechanical step: hydraulic, friction and end-stop forces [N]
    /// of the kick at t_n over the stroke change `dx` = x_{n+1} - x_n [m].
    ///
    /// The work of a kick is counted over the centred displacement
    /// (x_{n+1} - x_{n-1})/2, the staggering of the scheme (forces at integer
    /// times, velocities at half steps): so counted, the mechanical work of
    /// the pressures p_n and the oil's work with p over [t_n, t_{n+1}] differ
    /// by a telescoping sum, and `mechanical_coupling_error` measures the
    /// coupling's real energy error instead of the O(dt) offset between two
    /// quadratures of the same integral (issue 12 item 6).
    #[inline]
    pub fn add_mechanics(&mut self, f_hydraulic: f64, f_friction: f64, f_end_stop: f64, dx: f64) {
        let centred = 0.5 * (dx + self.last_dx);
        self.last_dx = dx;
        self.mechanical_work += f_hydraulic * centred;
        self.friction -= f_friction * centred;
        self.end_stop -= f_end_stop * centred;
    }
}

/// Time windows of the duty cycle where pressures are sampled.
pub struct Windows {
    lowering: (f64, f64),
    hold_end: (f64, f64),
    steady_lowering: (f64, f64),
}

impl Windows {
    /// The windows of `prm`'s duty cycle.
    pub fn new(prm: &BoomParams) -> Self {
        let c = &prm.cycle;
        let l0 = c.start_time + c.move_time + c.hold_time;
        let l1 = l0 + c.move_time;
        Self {
            lowering: (l0, l1),
            hold_end: (l0 - c.hold_time.min(1.0), l0),
            steady_lowering: (l0 + c.ramp_time, l1 - c.ramp_time),
        }
    }

    /// Samples the pressures `p` at time `t` (once per mechanical step),
    /// and over the lowering the CBV opening `cbv_opening()` [-] (evaluated
    /// only there).
    #[inline]
    pub fn sample(
        &self,
        acc: &mut Accumulators,
        t: f64,
        p: &[f64; STATES],
        cbv_opening: impl FnOnce() -> f64,
    ) {
        let inside = |w: (f64, f64)| t >= w.0 && t < w.1;
        if inside(self.lowering) {
            acc.lowering_p2.push(p[P2]);
            acc.lowering_p3.push(p[P3]);
            acc.lowering_cbv_opening.0 += cbv_opening();
            acc.lowering_cbv_opening.1 += 1;
        }
        if inside(self.hold_end) {
            acc.hold_p2.0 += p[P2];
            acc.hold_p2.1 += 1;
        }
        if inside(self.steady_lowering) {
            acc.steady_lowering[0].0 += p[P2];
            acc.steady_lowering[0].1 += 1;
            acc.steady_lowering[1].0 += p[P3];
            acc.steady_lowering[1].1 += 1;
        }
    }
}

fn mean((sum, n): (f64, usize)) -> f64 {
    if n > 0 {
        sum / n as f64
    } else {
        f64::NAN
    }
}

/// The energy ledger of the finished cycle.
pub fn ledger(acc: &Accumulators, mech: &Mechanism) -> EnergyLedger {
    EnergyLedger {
        supply: acc.supply,
        dissipated: vec![
            ("loss_compensator", acc.loss_compensator),
            ("loss_metering", acc.loss_metering),
            ("loss_return", acc.loss_return),
            ("loss_cbv", acc.loss_cbv),
            ("loss_leakage", acc.loss_leakage),
            ("friction_loss", acc.friction),
            ("end_stop_loss", acc.end_stop),
        ],
        stored: vec![
            (
                "potential_energy_change",
                mech.potential_energy() - acc.potential0,
            ),
            ("kinetic_energy_change", mech.kinetic_energy() - acc.kinetic0),
            ("compression_energy_change", acc.compression),
        ],
    }
}

/// What the ledger term `name` of [`ledger`] is (`cranesim metrics boom`;
/// issue 36 item 6: each term says where its energy goes). The DCV's edges
/// and compensator are paper III eqs. 3-6, the CBV eq. 10, the friction
/// eq. 8, the chambers' compression eq. 7.
fn ledger_term_doc(name: &str) -> &'static str {
    match name {
        "loss_compensator" => "ledger, dissipated: throttling across the DCV's pressure compensator (supply to the compensated inlet)",
        "loss_metering" => "ledger, dissipated: throttling across the DCV's meter-in edge (P to A or B)",
        "loss_return" => "ledger, dissipated: throttling across the DCV's meter-out edge (A or B to tank)",
        "loss_cbv" => "ledger, dissipated: throttling across the counterbalance valve (lowering, and its check on lifting)",
        "loss_leakage" => "ledger, dissipated: internal leakage across the piston, Q_leak (p2 - p3)",
        "friction_loss" => "ledger, dissipated: cylinder friction (Coulomb, Stribeck and viscous), F_f x_dot",
        "end_stop_loss" => "ledger, dissipated: damping of the cylinder's end-stop contacts",
        "potential_energy_change" => "ledger, stored: boom and payload potential energy, end minus start",
        "kinetic_energy_change" => "ledger, stored: kinetic energy of the multibody, end minus start",
        "compression_energy_change" => "ledger, stored: oil compression energy in the lines and chambers, end minus start",
        _ => "energy ledger term",
    }
}

/// All metrics of the cycle.
pub fn collect_metrics(
    prm: &BoomParams,
    acc: &Accumulators,
    mech: &Mechanism,
    cav: &[Cavitation; 3],
    duration: f64,
    final_stroke: f64,
    ff: &Feedforward,
) -> Vec<Metric> {
    let led = ledger(acc, mech);
    let m = |name, value, unit, doc| Metric {
        name,
        value,
        unit,
        doc,
    };
    let fc = prm.metrics.lowpass_cutoff;
    let mut out = vec![
        m(
            "supply_energy",
            led.supply,
            "J",
            "energy delivered by the constant-pressure supply",
        ),
        m(
            "mean_supply_power",
            led.supply / duration,
            "W",
            "supply energy over the cycle duration",
        ),
    ];
    for (name, e) in led.dissipated.iter().chain(&led.stored) {
        out.push(m(name, *e, "J", ledger_term_doc(name)));
    }
    out.extend([
        m(
            "energy_residual",
            led.residual(),
            "J",
            "supply - losses - stored-energy changes",
        ),
        m(
            "energy_residual_relative",
            led.relative_residual(),
            "-",
            "|energy_residual| / supply_energy",
        ),
        m(
            "mechanical_coupling_error",
            acc.hydraulic_work - acc.mechanical_work,
            "J",
            "hydraulic piston work minus work of the same force on the rapier bodies",
        ),
        m(
            "oscillation_p2",
            oscillation_level(&acc.lowering_p2, acc.sample_dt, fc),
            "Pa^2*s",
            "paper III eq. 30-31 over the lowering, piston pressure",
        ),
        m(
            "oscillation_p3",
            oscillation_level(&acc.lowering_p3, acc.sample_dt, fc),
            "Pa^2*s",
            "paper III eq. 30-31 over the lowering, rod pressure",
        ),
        m(
            "p2_hold",
            mean(acc.hold_p2),
            "Pa",
            "mean piston pressure over the last second of the hold",
        ),
        m(
            "p2_lowering",
            mean(acc.steady_lowering[0]),
            "Pa",
            "mean piston pressure at constant lowering velocity",
        ),
        m(
            "p3_lowering",
            mean(acc.steady_lowering[1]),
            "Pa",
            "mean rod pressure at constant lowering velocity",
        ),
        m("p_max", acc.p_max, "Pa", "highest of p1, p2, p3"),
        m(
            "cbv_opening_lowering",
            mean(acc.lowering_cbv_opening),
            "-",
            "mean CBV relative opening over the lowering (paper III eq. 33 xi_cbv)",
        ),
        m(
            "tracking_rms",
            acc.tracking.rms(),
            "m",
            "rms stroke error over the cycle",
        ),
        m(
            "tracking_max",
            acc.tracking.max_abs,
            "m",
            "largest |stroke error|",
        ),
        m(
            "tracking_final",
            acc.tracking.last,
            "m",
            "stroke error at the end of the cycle",
        ),
        m(
            "final_stroke",
            final_stroke,
            "m",
            "stroke at the end of the cycle",
        ),
        m(
            "cavitation_time",
            cav.iter().map(|c| c.time).sum(),
            "s",
            "time any of p1, p2, p3 sat at the vapour pressure (summed)",
        ),
        m(
            "cavitation_time_p3",
            cav[2].time,
            "s",
            "time the rod chamber sat at the vapour pressure",
        ),
        m(
            "feedforward_gain_extend",
            ff.extend,
            "s/m",
            "paper III eq. 29 K_v1",
        ),
        m(
            "feedforward_gain_retract",
            ff.retract,
            "s/m",
            "paper III eq. 29 K_v2",
        ),
    ]);
    out
}

/// The metric names, units and descriptions in output order (values NaN):
/// the same function that reports a cycle, applied to an empty ledger, so
/// the list cannot drift from what a cycle reports.
pub fn metric_declarations() -> Vec<Metric> {
    let prm = BoomParams::default();
    let boom = super::mechanism::build_mechanism(&prm, prm.cycle.stroke_low);
    let acc = Accumulators::new(&boom.mech);
    let ff = Feedforward {
        extend: 0.0,
        retract: 0.0,
    };
    let mut m = collect_metrics(&prm, &acc, &boom.mech, &[Cavitation::default(); 3], 1.0, 0.0, &ff);
    for x in &mut m {
        x.value = f64::NAN;
    }
    m
}
