//! What turns a crane's parameters into an `engine::sim::Model`: both
//! harvester cranes share the cycle, the circuit, the controller and the
//! metrics; each provides its rig, kinematics and names ([`Crane`]).

use crate::metrics::{collect, declarations, CycleContext, MetricNames};
use crate::rig::{Rig, ValveNames};
use crate::setup::CommonParams;
use crate::simulate::{channel_infos, run_cycle};
use crate::trajectory::{TipKinematics, TipReference};
use engine::params::Parameters;
use engine::sim::{ChannelInfo, CycleOutput, Metric, ModelError, RunOptions};

/// A harvester crane's side of the model.
pub trait Crane: Clone + Default + Parameters {
    /// The shared parameters.
    fn common(&self) -> &CommonParams;
    /// The crane's kinematics (inverse kinematics with its redundancy rule).
    fn kinematics(&self) -> &dyn TipKinematics;
    /// The rig at joint coordinates `q` (crane order), at rest.
    fn build(&self, q: [f64; 3]) -> Rig;
    /// Slewing inertia [kg m^2] at joint coordinates `q` with the payload.
    fn slew_inertia(&self, q: &[f64; 3]) -> f64;
    /// Work-metric names of its cylinders and its valves' names.
    fn metric_names(&self) -> MetricNames;
    /// Channel names of its hydraulic nodes.
    fn node_channels(&self) -> &'static [&'static str; crate::circuit::NODES];
    /// The named parameter sets the crane ships ([`crate::presets`]).
    fn presets(&self) -> &'static [crate::presets::PresetTable];
    /// Checks combinations the per-parameter ranges cannot express.
    fn validate(&self) -> Result<(), ModelError> {
        Ok(())
    }
}

/// `prm` with the `path = value` overrides applied.
pub fn with_overrides<C: Crane>(overrides: &[(String, f64)]) -> Result<C, ModelError> {
    let mut prm = C::default();
    for (path, value) in overrides {
        prm.set(path, *value)?;
    }
    Ok(prm)
}

/// The channels of crane `prm`.
pub fn channels<C: Crane>(prm: &C) -> Vec<ChannelInfo> {
    let valves: Vec<ValveNames> = prm.metric_names().valves.to_vec();
    channel_infos(prm.node_channels(), &valves)
}

/// The metric declarations of crane `prm`.
pub fn metrics<C: Crane>(prm: &C) -> Vec<Metric> {
    declarations(&prm.metric_names())
}

/// Runs one cycle of crane `prm`.
pub fn simulate<C: Crane>(prm: &C, opts: &RunOptions) -> Result<CycleOutput, ModelError> {
    prm.validate()?;
    let common = prm.common();
    crate::guard::check_settings(common).map_err(ModelError::Invalid)?;
    let samples = common.control.path_samples.round() as usize;
    let reference = TipReference::new(prm.kinematics(), &common.cycle, samples)?;
    let rig = prm.build(reference.initial_joints);
    let raw = run_cycle(rig, common, &reference, opts)?;
    let c = &common.cycle;
    let ctx = CycleContext {
        path_length: ((c.end_x - c.start_x).powi(2) + (c.end_y - c.start_y).powi(2)).sqrt(),
        moving_mass: raw.moving_mass,
        slew_inertia: prm.slew_inertia(&raw.final_joints),
        slew_speed: c.slew_speed,
    };
    let metrics = collect(&raw, &prm.metric_names(), &ctx);
    let undefined = metrics
        .iter()
        .filter(|m| m.value.is_nan())
        .map(|m| (m.name, crate::metrics::why_undefined(m.name).to_string()))
        .collect();
    Ok(CycleOutput {
        violations: crate::guard::physics_guard(common).check(&metrics),
        undefined,
        metrics,
        recording: raw.recording,
    })
}

/// A harvester crane as an `engine::sim::Model`, by its parameter type.
pub struct HarvesterModel<C> {
    name: &'static str,
    description: &'static str,
    crane: std::marker::PhantomData<fn() -> C>,
}

impl<C> HarvesterModel<C> {
    /// The model called `name`.
    pub const fn new(name: &'static str, description: &'static str) -> Self {
        Self {
            name,
            description,
            crane: std::marker::PhantomData,
        }
    }
}

/// The Ponsse C2 sliding-boom crane (model `c2`).
pub const C2_MODEL: HarvesterModel<crate::c2::C2ModelParams> = HarvesterModel::new(
    "c2",
    "Ponsse C2 sliding-boom harvester crane: tilt, lift and 2:1 chain-driven telescopic extensions, tip-controlled (seed 002)",
);

/// The Ponsse C22 parallel crane (model `c22`).
pub const C22_MODEL: HarvesterModel<crate::c22::C22ModelParams> = HarvesterModel::new(
    "c22",
    "Ponsse C22 parallel harvester crane: lift, luffing and pump cylinder (parallel function) and extension, tip-controlled (seed 002)",
);

impl<C: Crane + 'static> engine::sim::Model for HarvesterModel<C> {
    fn name(&self) -> &'static str {
        self.name
    }

    fn description(&self) -> &'static str {
        self.description
    }

    fn parameters(&self) -> Vec<engine::params::ParamEntry> {
        let mut entries = C::default().entries();
        for e in &mut entries {
            match e.path.as_str() {
                "ports.shock.p_crack" => e.info.source = crate::setup::SHOCK_SOURCE,
                "ports.makeup.cv" => e.info.source = crate::setup::MAKEUP_SOURCE,
                _ => {}
            }
        }
        entries
    }

    fn channels(&self) -> Vec<ChannelInfo> {
        channels(&C::default())
    }

    fn metrics(&self) -> Vec<Metric> {
        metrics(&C::default())
    }

    fn presets(&self) -> Vec<engine::sim::Preset> {
        C::default()
            .presets()
            .iter()
            .map(|(name, description, values)| engine::sim::Preset {
                name,
                description,
                values: values.to_vec(),
            })
            .collect()
    }

    fn simulate(&self, overrides: &[(String, f64)], options: &RunOptions) -> Result<CycleOutput, ModelError> {
        simulate(&with_overrides::<C>(overrides)?, options)
    }
}
