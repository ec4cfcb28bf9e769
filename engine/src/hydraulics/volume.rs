//! Pressure dynamics of a fluid volume (cylinder chamber, hose), paper III
//! eq. (7), (10), (11), seed 000, plus cavitation floor and stored energy.

/// Pressure rate of a volume, Pa/s: `dp/dt = beta/V * (Q - dV/dt)`.
///
/// - `bulk_modulus` beta, Pa;
/// - `volume` V, m^3 (must be > 0);
/// - `net_inflow` Q, m^3/s, sum of the flows INTO the volume;
/// - `volume_rate` dV/dt, m^3/s (e.g. `v*A_p` for the piston chamber).
///
/// Paper III eq. (7) (hose, dV/dt = 0), eq. (10) (piston side:
/// `p2' = beta/V1 (Q1 - v A_p)`) and eq. (11) (rod side:
/// `p3' = beta/V2 (v phi A_p - Q2)`, i.e. `net_inflow = -Q2`,
/// `volume_rate = -v phi A_p`), seed 000.
#[inline]
pub fn pressure_rate(bulk_modulus: f64, volume: f64, net_inflow: f64, volume_rate: f64) -> f64 {
    bulk_modulus / volume * (net_inflow - volume_rate)
}

/// Cavitation floor: returns `(max(p, p_vapour), p < p_vapour)`, pressures in
/// Pa (gauge). Assumption: the liquid cannot carry a pressure below its vapour
/// pressure, because it would boil (paper III §5 notes that the negative p3
/// of its simulation "cannot occur in reality"); the flag lets the caller
/// count cavitation time.
#[inline]
pub fn clamp_cavitation(p: f64, p_vapour: f64) -> (f64, bool) {
    if p < p_vapour {
        (p_vapour, true)
    } else {
        (p, false)
    }
}

/// Energy stored by compressing a liquid volume V (m^3) from 0 Pa to p (Pa)
/// with bulk modulus beta (Pa): `E = V*p^2/(2*beta)`, J. Assumption: constant
/// beta and small volumetric strain, because then `dV = -V dp/beta` and
/// `E = ∫ p dV_compressed = V p^2 /(2 beta)`; used in the energy balance.
#[inline]
pub fn compression_energy(bulk_modulus: f64, volume: f64, p: f64) -> f64 {
    volume * p * p / (2.0 * bulk_modulus)
}

/// Cavitation bookkeeping for one volume: accumulated time spent at the
/// vapour-pressure floor (s) and number of entries into cavitation (-).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Cavitation {
    /// Total time with the pressure clamped at the vapour pressure, s.
    pub time: f64,
    /// Number of transitions from non-cavitating to cavitating, -.
    pub events: u64,
    /// Whether the last call clamped.
    pub active: bool,
}

impl Cavitation {
    /// Applies [`clamp_cavitation`] to `p` (Pa) and, when clamped, adds `dt`
    /// (s) to the cavitation time. Returns the floored pressure, Pa.
    #[inline]
    pub fn clamp(&mut self, p: f64, p_vapour: f64, dt: f64) -> f64 {
        let (p, clamped) = clamp_cavitation(p, p_vapour);
        if clamped {
            self.time += dt;
            if !self.active {
                self.events += 1;
            }
        }
        self.active = clamped;
        p
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pressure_rate_signs_and_magnitude() {
        // 1 l at beta = 1e9: 1e-6 m^3/s inflow raises the pressure by 1e6 Pa/s.
        assert!((pressure_rate(1.0e9, 1.0e-3, 1.0e-6, 0.0) - 1.0e6).abs() < 1e-6);
        // Expanding the volume at the inflow rate keeps the pressure constant.
        assert_eq!(pressure_rate(1.0e9, 1.0e-3, 1.0e-6, 1.0e-6), 0.0);
        // Compressing with no flow raises the pressure.
        assert!(pressure_rate(1.0e9, 1.0e-3, 0.0, -1.0e-6) > 0.0);
    }

    #[test]
    fn cavitation_floor() {
        assert_eq!(clamp_cavitation(-2.0e5, -0.97e5), (-0.97e5, true));
        assert_eq!(clamp_cavitation(1.0e5, -0.97e5), (1.0e5, false));
        let mut c = Cavitation::default();
        c.clamp(-2.0e5, -0.97e5, 0.1);
        c.clamp(-2.0e5, -0.97e5, 0.1);
        c.clamp(1.0e5, -0.97e5, 0.1);
        c.clamp(-2.0e5, -0.97e5, 0.1);
        assert!((c.time - 0.3).abs() < 1e-12);
        assert_eq!(c.events, 2);
    }

    #[test]
    fn compression_energy_matches_integral() {
        // Integrate p dV with dV = V/beta dp numerically (midpoint, 1000
        // steps: exact for a linear integrand up to rounding, 1e-9 relative).
        let (beta, v, p) = (1.0e9, 2.0e-3, 2.1e7);
        let n = 1000;
        let dp = p / n as f64;
        let num: f64 = (0..n).map(|i| (i as f64 + 0.5) * dp * v / beta * dp).sum();
        let e = compression_energy(beta, v, p);
        assert!((e - num).abs() < 1e-9 * e);
        assert!((e - 441.0).abs() < 1e-9);
    }
}
