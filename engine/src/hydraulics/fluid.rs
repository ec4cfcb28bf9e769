//! Hydraulic fluid properties.

crate::parameters! {
    /// Properties of the hydraulic oil shared by all volumes and orifices.
    pub struct Fluid {
        /// Effective bulk modulus of the oil (including hose and entrained-air
        /// compliance), used in the pressure build-up equations.
        bulk_modulus: "Pa" = 1.0e9, [1.0e8, 2.0e9],
            "DESIGN assumption 1.0e9 Pa (seed 000 paper IV identified an effective 5.5e8 Pa)";
        /// Oil density (only needed to convert discharge coefficients, paper III eq. 5).
        density: "kg/m^3" = 870.0, [700.0, 1100.0],
            "assumption: typical mineral hydraulic oil, the seeds give no value";
        /// Vapour (cavitation) pressure as a gauge pressure: the floor of every
        /// chamber pressure.
        vapour_pressure: "Pa" = -0.97e5, [-1.0e5, 0.0],
            "assumption: ~3 kPa absolute vapour pressure of mineral oil at an atmospheric pressure of 1.0e5 Pa";
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::params::Parameters;

    #[test]
    fn defaults_and_paths() {
        let f = Fluid::default();
        assert_eq!(f.bulk_modulus, 1.0e9);
        assert_eq!(f.density, 870.0);
        // Gauge vapour pressure must lie above absolute vacuum (-1 bar gauge).
        assert!(f.vapour_pressure > -1.0e5 && f.vapour_pressure < 0.0);
        let paths: Vec<String> = f.entries().into_iter().map(|e| e.path).collect();
        assert_eq!(paths, ["bulk_modulus", "density", "vapour_pressure"]);
    }
}
