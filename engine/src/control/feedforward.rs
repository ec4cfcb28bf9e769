//! Velocity feedforward for a pressure-compensated DCV (seed 000 paper III
//! eq. 26–29): u_FF = v_ref K_v with K_v = A / (C_v sqrt(p0)), where A is the
//! piston area when extending and the annulus area phi A_p when retracting.

/// Feedforward gains [1/(m/s)].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Feedforward {
    /// Gain when extending, K_v1 = A_p / (C_v sqrt(p0)).
    pub extend: f64,
    /// Gain when retracting, K_v2 = phi A_p / (C_v sqrt(p0)).
    pub retract: f64,
}

impl Feedforward {
    /// Gains from the areas [m^2], the metering flow coefficient [m^3/(s Pa^0.5)]
    /// and the compensator pressure drop p0 [Pa] (paper III eq. 29).
    pub fn from_valve(piston_area: f64, annulus_area: f64, cv: f64, p0: f64) -> Self {
        let q_max = cv * p0.sqrt();
        Self {
            extend: piston_area / q_max,
            retract: annulus_area / q_max,
        }
    }

    /// Control signal for a velocity reference [m/s] (paper III eq. 28).
    pub fn command(&self, v_ref: f64) -> f64 {
        if v_ref >= 0.0 {
            v_ref * self.extend
        } else {
            v_ref * self.retract
        }
    }
}
