//! Kinematics and statics of the single boom (seed 000 paper III Fig. 1).
//!
//! Pivot A at the origin, cylinder base B = (0, -b), rod eye C at distance r
//! from A along the boom at angle theta from the horizontal:
//! |BC|^2 = r^2 + b^2 + 2 r b sin(theta). The stroke is x = |BC| - l_min.

use super::params::BoomGeometry;

impl BoomGeometry {
    /// Cylinder length [m] at boom angle `theta` [rad].
    pub fn cylinder_length(&self, theta: f64) -> f64 {
        let (r, b) = (self.rod_eye_distance, self.base_below_pivot);
        (r * r + b * b + 2.0 * r * b * theta.sin()).sqrt()
    }

    /// Boom angle [rad] at stroke `x` [m] (inverse of [`Self::cylinder_length`]).
    pub fn angle_at_stroke(&self, x: f64) -> f64 {
        let (r, b) = (self.rod_eye_distance, self.base_below_pivot);
        let l = self.cylinder_min_length + x;
        ((l * l - r * r - b * b) / (2.0 * r * b)).clamp(-1.0, 1.0).asin()
    }

    /// Cylinder force [N] that holds the boom still at stroke `x` under
    /// gravity `g` [m/s^2]: moment balance about A, m g d cos(theta) =
    /// F r b cos(theta) / l, so F = m g d l / (r b).
    pub fn static_cylinder_force(&self, x: f64, g: f64) -> f64 {
        let l = self.cylinder_min_length + x;
        self.mass * g * self.cog_distance * l / (self.rod_eye_distance * self.base_below_pivot)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// DESIGN.md: the geometry reproduces l_min = 1.536 m at -30.0 deg and
    /// l_max = 2.536 m at +31.9 deg (paper III Table 1).
    #[test]
    fn reproduces_table1_lengths() {
        let g = BoomGeometry::default();
        assert!((g.angle_at_stroke(0.0).to_degrees() + 30.0).abs() < 0.1);
        assert!((g.angle_at_stroke(1.0).to_degrees() - 31.9).abs() < 0.1);
        let th = 0.3;
        let x = g.cylinder_length(th) - g.cylinder_min_length;
        assert!((g.angle_at_stroke(x) - th).abs() < 1e-12);
    }
}
