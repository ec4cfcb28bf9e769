//! Offshore cranes: the single-boom crane of seed 000 paper III (`boom`), the
//! knuckle-boom crane of seed 000 papers IV-V (`knuckle`) and the
//! heave-compensated crane of seed 001 (`ahc`), the last two on a vessel in a
//! sea (`sea`, `tip_compensation`).

pub mod ahc;
pub mod boom;
pub mod knuckle;
pub mod sea;
pub mod tip_compensation;

/// Declared sensor accuracy (±, SI) of the offshore cranes' replay outputs
/// (issue 11): a fitted offset inside it is no finding. Assumptions:
/// pressures 1.25e5 Pa (0.5 % of a 250 bar transducer's full scale);
/// strokes and lengths 1e-4 m (a magnetostrictive position sensor's
/// absolute accuracy, as the diagnosis's initial-stroke uncertainty).
pub fn sensor_accuracy(channel: &str) -> Option<f64> {
    match channel.chars().next()? {
        'p' => Some(1.25e5),
        'x' => Some(1e-4),
        _ => None,
    }
}

/// The first pressure of `axes` ((name, pressures [Pa])) that is not finite
/// or beyond `max_pressure` [Pa], as the divergence of a cycle at `time` [s].
pub fn check_pressures(
    axes: &[(&str, &[f64])],
    max_pressure: f64,
    time: f64,
) -> Result<(), engine::sim::ModelError> {
    for (name, p) in axes {
        if let Some(bad) = p.iter().find(|v| !v.is_finite() || v.abs() > max_pressure) {
            return Err(engine::sim::ModelError::Diverged {
                time,
                reason: format!(
                    "{name} pressure {bad:.4e} Pa beyond numerics.max_pressure = {max_pressure:.3e} Pa"
                ),
            });
        }
    }
    Ok(())
}

/// A model's default parameters with `overrides` applied.
pub fn with_overrides<P: engine::params::Parameters + Default>(
    overrides: &[(String, f64)],
) -> Result<P, engine::sim::ModelError> {
    let mut prm = P::default();
    for (path, value) in overrides {
        prm.set(path, *value)?;
    }
    Ok(prm)
}
