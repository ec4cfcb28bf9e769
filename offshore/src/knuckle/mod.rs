//! The offshore pipe-handling knuckle-boom crane of seed 000 (paper IV,
//! "Analysis of Offshore Knuckle Boom Crane - Part One"; paper V): pedestal,
//! king, inner, intermediate and outer jib and gripping yoke, with the
//! pedestal and the inner and outer jibs flexible by the finite segment
//! method, and three motion-control sub-systems (servo DCV + vented CBV for
//! the inner jib, PVG32-type DCVs + two black-box CBVs each for the
//! intermediate and outer jibs). Model `knuckle`.
//!
//! * [`geometry`]: the assumed dimensions and the Table 2 stiffnesses;
//! * [`mechanism`]: the rapier multibody;
//! * [`circuit`] and [`axis`]: the hydraulics of each jib;
//! * [`drive`]: open or closed loop, the paper IV sequence or a hold;
//! * [`compensation`]: crane-kinematic heave compensation of the yoke;
//! * [`simulate`]: the stepping, optionally on a moving base;
//! * [`metrics`], [`channels`], [`presets`];
//! * [`replay`] and [`causes`]: measured data and the diagnosis;
//! * [`outer_jib`]: the paper I check of the outer jib alone.

pub mod axis;
pub mod causes;
pub mod channels;
pub mod circuit;
pub mod compensation;
pub mod drive;
pub mod geometry;
pub mod guard;
pub mod mechanism;
pub mod metrics;
pub mod outer_jib;
pub mod params;
pub mod presets;
pub mod replay;
pub mod simulate;

pub use params::KnuckleParams;
pub use simulate::{simulate, simulate_with};

use engine::params::{ParamEntry, Parameters};
use engine::sim::{
    ChannelInfo, CycleOutput, Metric, Model, ModelError, PlausibleRange, Preset, ReplayChannels, ReplayInput,
    RunOptions,
};

/// The knuckle-boom crane as seen by the CLI and the batch runner.
#[derive(Clone, Copy, Debug, Default)]
pub struct KnuckleModel;

/// The parameters with `overrides` applied.
pub fn with_overrides(overrides: &[(String, f64)]) -> Result<KnuckleParams, ModelError> {
    crate::with_overrides(overrides)
}

impl Model for KnuckleModel {
    fn name(&self) -> &'static str {
        "knuckle"
    }

    fn description(&self) -> &'static str {
        "offshore knuckle-boom crane, flexible pedestal and jibs, three motion-control sub-systems (seed 000, papers I, II, IV, V)"
    }

    fn parameters(&self) -> Vec<ParamEntry> {
        let mut entries = KnuckleParams::default().entries();
        for e in &mut entries {
            if let Some((_, source)) = params::SOURCES.iter().find(|(p, _)| *p == e.path) {
                e.info.source = source;
            } else if e.path.contains(".cylinder.")
                && [
                    "dead_volume_piston",
                    "dead_volume_rod",
                    "end_stop_stiffness",
                    "end_stop_damping",
                ]
                .iter()
                .any(|s| e.path.ends_with(s))
            {
                e.info.source = params::END_STOP_SOURCE;
            }
        }
        entries
    }

    fn channels(&self) -> Vec<ChannelInfo> {
        channels::channel_infos()
    }

    fn metrics(&self) -> Vec<Metric> {
        metrics::declarations()
    }

    fn presets(&self) -> Vec<Preset> {
        presets::presets()
    }

    fn replay_channels(&self) -> ReplayChannels {
        let all = channels::channel_infos();
        let pick = |names: &[&str]| all.iter().filter(|c| names.contains(&c.name)).cloned().collect();
        ReplayChannels {
            inputs: pick(replay::INPUTS),
            outputs: pick(replay::OUTPUTS),
        }
    }

    fn plausible_range(&self, channel: &str, overrides: &[(String, f64)]) -> Option<PlausibleRange> {
        let mut prm = KnuckleParams::default();
        // Invalid overrides are reported where they are applied (replay).
        prm.set_valid(overrides);
        replay::plausible_range(&prm, channel)
    }

    fn max_sample_step(&self) -> Option<f64> {
        Some(replay::MAX_SAMPLE_STEP)
    }

    fn replay(
        &self,
        overrides: &[(String, f64)],
        input: &ReplayInput,
        options: &RunOptions,
    ) -> Result<CycleOutput, ModelError> {
        replay::replay(&with_overrides(overrides)?, input, options)
    }

    fn causes(&self) -> Vec<engine::identify::cause::Cause> {
        causes::knuckle_causes()
    }

    fn sensor_accuracy(&self, channel: &str) -> Option<f64> {
        crate::sensor_accuracy(channel)
    }

    fn measurement_experiments(&self) -> Vec<(&'static str, Vec<(&'static str, f64)>)> {
        replay::experiments()
    }

    fn simulate(&self, overrides: &[(String, f64)], options: &RunOptions) -> Result<CycleOutput, ModelError> {
        simulate(&with_overrides(overrides)?, options)
    }
}
