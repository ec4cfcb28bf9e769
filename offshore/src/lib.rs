//! Offshore cranes: the single-boom crane of seed 000 paper III (more to come:
//! knuckle-boom, heave-compensated crane, sea states).

pub mod boom;
pub mod knuckle;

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
