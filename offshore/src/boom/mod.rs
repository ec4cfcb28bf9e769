//! The single-boom offshore crane of seed 000 paper III ("Model Based Design
//! Optimization of Operational Reliability in Offshore Boom Cranes"): a
//! 5000 kg boom on a hinge, lifted by one cylinder through a
//! pressure-compensated DCV and a counterbalance valve.

pub mod channels;
pub mod circuit;
pub mod geometry;
pub mod metrics;
pub mod params;
pub mod simulate;

pub use params::BoomParams;
pub use simulate::simulate;

use engine::params::{ParamEntry, Parameters};
use engine::sim::{ChannelInfo, CycleOutput, Model, ModelError, RunOptions};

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
