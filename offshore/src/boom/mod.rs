//! The single-boom offshore crane of seed 000 paper III ("Model Based Design
//! Optimization of Operational Reliability in Offshore Boom Cranes"): a
//! 5000 kg boom on a hinge, lifted by one cylinder through a
//! pressure-compensated DCV and a counterbalance valve.

pub mod causes;
pub mod channels;
pub mod circuit;
pub mod drive;
pub mod geometry;
pub mod guard;
pub mod mechanism;
pub mod metrics;
pub mod params;
pub mod plausible;
pub mod sensors;
pub mod simulate;

pub use params::BoomParams;
pub use simulate::simulate;

use engine::params::{ParamEntry, Parameters};
use engine::sim::{
    ChannelInfo, CycleOutput, Model, ModelError, PlausibleRange, ReplayChannels, ReplayInput, RunOptions,
};

/// The boom model as seen by the CLI and the batch runner.
#[derive(Clone, Copy, Debug, Default)]
pub struct BoomModel;

impl Model for BoomModel {
    fn name(&self) -> &'static str {
        "boom"
    }

    fn description(&self) -> &'static str {
        "single-boom offshore crane with pressure-compensated DCV and counterbalance valve (seed 000, paper III)"
    }

    fn parameters(&self) -> Vec<ParamEntry> {
        BoomParams::default().entries()
    }

    fn channels(&self) -> Vec<ChannelInfo> {
        channels::channel_infos()
    }

    fn replay_channels(&self) -> ReplayChannels {
        let all = channels::channel_infos();
        let pick = |names: &[&str]| all.iter().filter(|c| names.contains(&c.name)).cloned().collect();
        ReplayChannels {
            inputs: pick(&["u_ref"]),
            outputs: pick(&["x", "p1", "p2", "p3"]),
        }
    }

    fn plausible_range(&self, channel: &str, overrides: &[(String, f64)]) -> Option<PlausibleRange> {
        let mut prm = BoomParams::default();
        // Invalid overrides are reported where they are applied (replay).
        prm.set_valid(overrides);
        plausible::plausible_range(&prm, channel)
    }

    fn max_sample_step(&self) -> Option<f64> {
        Some(plausible::MAX_SAMPLE_STEP)
    }

    fn replay(
        &self,
        overrides: &[(String, f64)],
        input: &ReplayInput,
        options: &RunOptions,
    ) -> Result<CycleOutput, ModelError> {
        let mut prm = BoomParams::default();
        for (path, value) in overrides {
            prm.set(path, *value)?;
        }
        let u_ref = input
            .inputs
            .iter()
            .find(|(n, _)| n == "u_ref")
            .map(|(_, v)| v.as_slice())
            .ok_or_else(|| ModelError::Invalid("replaying the boom needs the input `u_ref`".into()))?;
        // The stroke sensor reads x + offset: the true initial stroke is the reading minus the offset.
        let x_read = input
            .initial
            .iter()
            .find(|(n, _)| n == "x")
            .map(|(_, v)| *v)
            .unwrap_or(prm.cycle.stroke_low);
        let x0 = (x_read - prm.sensors.x_offset).clamp(0.0, prm.cylinder.stroke);
        simulate::simulate_with(
            &prm,
            drive::Drive::Replay {
                dt: input.dt,
                u_ref,
                x0,
            },
            options,
        )
    }

    fn causes(&self) -> Vec<engine::identify::cause::Cause> {
        causes::boom_causes()
    }

    fn sensor_accuracy(&self, channel: &str) -> Option<f64> {
        crate::sensor_accuracy(channel)
    }

    fn metrics(&self) -> Vec<engine::sim::Metric> {
        metrics::metric_declarations()
    }

    fn simulate(&self, overrides: &[(String, f64)], options: &RunOptions) -> Result<CycleOutput, ModelError> {
        let mut prm = BoomParams::default();
        for (path, value) in overrides {
            prm.set(path, *value)?;
        }
        simulate(&prm, options)
    }
}
