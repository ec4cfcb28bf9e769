//! The sea state an offshore crane's vessel rides (issue 10), shared by the
//! cranes on a vessel (`knuckle`, `ahc`): the `sea.*` parameters and their
//! realisation from the cycle's own random stream.

use engine::parameters;
use engine::sim::{ModelStream, RunOptions};
use engine::vessel::{VesselMotion, VesselRao};
use engine::waves::{SeaRealisation, SpectrumKind, Spreading, WaveSpectrum};

parameters! {
    /// The sea state the crane's vessel rides (issue 10; `engine::waves`).
    pub struct Sea {
        /// Significant wave height Hs; 0: calm water, the base fixed (bit for bit the fixed crane)
        hs: "m" = 0.0, [0.0, 20.0], "assumption: paper IV's crane stands on a fixed test rig";
        /// Peak period Tp
        tp: "s" = 8.0, [2.0, 30.0], "assumption: a typical North Sea operating sea (DNV-RP-C205 Hs-Tp scatter)";
        /// JONSWAP peak enhancement gamma (spectrum 0)
        gamma: "-" = 3.3, [1.0, 10.0], "DNV-RP-C205 §3.5.5 (mean JONSWAP value 3.3)";
        /// Spectrum: 0 JONSWAP, 1 Pierson-Moskowitz
        spectrum: "-" = 0.0, [0.0, 1.0], "choice: JONSWAP, the usual design spectrum for fetch-limited seas";
        /// Mean direction the waves travel to, vessel frame (0: from astern towards the bow)
        heading: "rad" = 0.0, [-3.15, 3.15], "assumption: head or following seas";
        /// cos-2s spreading exponent s; 0: long-crested
        spreading: "-" = 0.0, [0.0, 100.0], "assumption: long-crested (the largest heave and pitch); wind seas s ~ 2-10 (DNV-RP-C205 §3.5.8)";
    }
}

/// The sea state `s` realised for a record of `duration` [s] from
/// the cycle's own stream (`opts.random_stream`, (0, 0) outside a batch),
/// and the response of the vessel `rao` (its parametric RAOs, or the table
/// of `opts.vessel_rao` with `rao`'s crane position); `None` in calm water
/// (`sea.hs` = 0).
pub fn sea_and_vessel(
    s: &Sea,
    rao: &VesselRao,
    duration: f64,
    opts: &RunOptions,
) -> Option<(SeaRealisation, VesselMotion)> {
    if s.hs <= 0.0 {
        return None;
    }
    let kind = if s.spectrum >= 0.5 {
        SpectrumKind::PiersonMoskowitz
    } else {
        SpectrumKind::Jonswap { gamma: s.gamma }
    };
    let spreading = if s.spreading > 0.0 {
        Spreading::Cos2s {
            heading: s.heading,
            s: s.spreading,
        }
    } else {
        Spreading::LongCrested { heading: s.heading }
    };
    let (seed, cycle) = opts.random_stream.unwrap_or((0, 0));
    let mut stream = ModelStream::new(seed, cycle);
    let sea = SeaRealisation::new(
        &WaveSpectrum::new(s.hs, s.tp, kind),
        spreading,
        duration,
        &mut || stream.uniform(),
    );
    let vessel = match &opts.vessel_rao {
        Some(table) => VesselMotion::from_table(table, rao, &sea),
        None => VesselMotion::new(rao, &sea),
    };
    Some((sea, vessel))
}
