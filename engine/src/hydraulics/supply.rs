//! Constant pressure hydraulic power unit (ring line), paper III §2, seed 000.

crate::parameters! {
    /// Constant supply and return pressures of the hydraulic power unit.
    pub struct ConstantPressureSupply {
        /// Supply pressure p_s (gauge).
        pressure: "Pa" = 210.0e5, [1.0e6, 5.0e7], "seed 000 paper III §2";
        /// Return (tank) pressure p_T (gauge).
        tank_pressure: "Pa" = 0.0, [0.0, 1.0e6], "seed 000 paper III §2 (p_T = 0)";
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults() {
        let s = ConstantPressureSupply::default();
        assert_eq!(s.pressure, 2.1e7);
        assert_eq!(s.tank_pressure, 0.0);
    }
}
