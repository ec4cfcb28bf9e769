//! Differential hydraulic cylinder: areas, chamber volumes, hydraulic force,
//! end stops and friction (paper III §3.2.1, eq. (8)-(11), Table 1, seed 000;
//! Stribeck friction, seed 002 eq. 2.7-2.10).
//!
//! Sign convention: `x` is the stroke position, 0 = fully retracted,
//! `stroke` = fully extended; positive velocity and positive force extend the
//! cylinder. The piston side (pressure p2 in paper III) is the chamber that
//! grows with `x`, the rod side (p3) the annulus that shrinks.

use std::f64::consts::PI;

crate::parameters! {
    /// Cylinder friction. `model` selects between paper III eq. (8)-(9)
    /// (0) and the Stribeck model of seed 002 eq. 2.8-2.10 (1).
    pub struct CylinderFriction {
        /// Friction model selector: 0 = static + pressure dependent friction
        /// with a linear region |v| < v0 (paper III eq. 8-9); 1 = Stribeck
        /// (breakaway, Coulomb, viscous, linear region |v| < v_linear; seed 002 eq. 2.8-2.10).
        model: "-" = 0.0, [0.0, 1.0], "DESIGN choice; 0 reproduces paper III (seed 000)";
        /// Static friction force F_s of paper III eq. (9).
        fs: "N" = 580.0, [0.0, 1.0e5],
            "seed 000 paper III §3.2.1 (Ottestad et al. 2012 measured 580 N for this cylinder size)";
        /// Pressure dependent friction coefficient c_p of paper III eq. (9):
        /// fraction of |F_h|.
        cp: "-" = 0.02, [0.0, 0.1], "seed 000 paper III §3.2.1 (2...3 % of the hydraulic force)";
        /// Half width of the linear friction region of paper III eq. (8).
        v0: "m/s" = 0.005, [1.0e-6, 0.1], "seed 000 paper III §3.2.1";
        /// Model 0: Stribeck excess F_st added to F_s, decaying as exp(-|v|/v_stribeck)
        /// (the breakaway hump of seed 002 eq. 2.8 on top of paper III eq. 9).
        stribeck_excess: "N" = 0.0, [0.0, 1.0e5],
            "assumption: none in paper III's model (0); a cause in the diagnosis library";
        /// Stribeck model: breakaway (stiction) force F_brk of seed 002 eq. 2.8.
        f_breakaway: "N" = 870.0, [0.0, 1.0e5],
            "assumption: 1.5 x f_coulomb, a typical breakaway/Coulomb ratio of cylinder seals; seed 002 gives no value";
        /// Stribeck model: Coulomb force F_C of seed 002 eq. 2.8.
        f_coulomb: "N" = 580.0, [0.0, 1.0e5],
            "assumption: equal to paper III F_s (seed 000) so that both models agree at low pressure; seed 002 gives no value";
        /// Stribeck model: viscous friction coefficient f of seed 002 eq. 2.8.
        viscous: "N*s/m" = 1000.0, [0.0, 1.0e8],
            "assumption: 100 N at 0.1 m/s, small against F_C as for lubricated seals; seed 002 gives no value";
        /// Stribeck model: Stribeck velocity v_S; the decay coefficient of seed
        /// 002 eq. 2.8 is c_v = 1/v_S.
        v_stribeck: "m/s" = 0.01, [1.0e-5, 1.0],
            "assumption: typical order for hydraulic cylinder seals; seed 002 gives no value";
        /// Stribeck model: velocity threshold v_th of the linear region (seed 002 eq. 2.9-2.10).
        v_linear: "m/s" = 1.0e-4, [1.0e-7, 0.1],
            "seed 002 §2.4 (1e-4...1e-6 m/s recommended; the largest, least stiff value is taken)";
    }
}

crate::parameters! {
    /// Differential cylinder geometry, end stops and friction.
    pub struct Cylinder {
        /// Piston (bore) diameter D_p.
        piston_diameter: "m" = 0.125, [0.01, 1.0], "seed 000 paper III Table 1";
        /// Rod diameter D_r.
        rod_diameter: "m" = 0.08, [0.005, 1.0], "seed 000 paper III Table 1";
        /// Stroke h.
        stroke: "m" = 1.0, [0.01, 20.0], "seed 000 paper III Table 1 (h)";
        /// Dead volume of the piston side chamber (and its hose) at x = 0.
        dead_volume_piston: "m^3" = 1.0e-4, [1.0e-6, 1.0e-1], "DESIGN assumption (0.1 l)";
        /// Dead volume of the rod side chamber (and its hose) at x = stroke.
        dead_volume_rod: "m^3" = 1.0e-4, [1.0e-6, 1.0e-1], "DESIGN assumption (0.1 l)";
        /// Penalty stiffness of the end stops.
        end_stop_stiffness: "N/m" = 1.0e8, [1.0e5, 1.0e11],
            "assumption: ~2.5x the oil-column stiffness at mid stroke (both chambers ~3.8e7 N/m) so the full hydraulic force (2.6e5 N at 210 bar) penetrates only ~2.6 mm, yet far softer than steel contact so it does not dictate the time step";
        /// Damping of the end-stop contact (acts only while in contact, never adhesive).
        end_stop_damping: "N*s/m" = 1.0e6, [0.0, 1.0e9],
            "assumption: ~0.3 of critical damping for ~3e4 kg equivalent rod mass (paper III: 5000 kg at 4 m through a ~1.5 m lever)";
        /// Internal leakage coefficient across the piston seal, Q = k (p_piston - p_rod).
        leakage: "m^3/(s*Pa)" = 0.0, [0.0, 1.0e-9],
            "assumption: a sound seal does not leak (seed 000 paper III models none); a cause in the diagnosis library";
        groups {
            /// Friction between piston/rod seals and barrel.
            friction: CylinderFriction;
        }
    }
}

impl Cylinder {
    /// Piston area A_p = pi/4*D_p^2, m^2.
    #[inline]
    pub fn piston_area(&self) -> f64 {
        0.25 * PI * self.piston_diameter * self.piston_diameter
    }

    /// Annulus (rod side) area phi*A_p = pi/4*(D_p^2 - D_r^2), m^2.
    #[inline]
    pub fn rod_side_area(&self) -> f64 {
        0.25 * PI * (self.piston_diameter * self.piston_diameter - self.rod_diameter * self.rod_diameter)
    }

    /// Area ratio phi = A_rod_side/A_p, - (paper III Table 1: 0.59).
    #[inline]
    pub fn area_ratio(&self) -> f64 {
        self.rod_side_area() / self.piston_area()
    }

    /// Chamber volumes `(V_piston, V_rod)`, m^3, at stroke position `x` (m):
    /// `V1 = V_dead,p + A_p x`, `V2 = V_dead,r + phi A_p (h - x)` (the
    /// volumes of paper III eq. (10)-(11), seed 000). `x` is clamped to
    /// [0, stroke]: penetration into the penalty end stops is a contact
    /// artefact of a few mm and must not drive the volumes below the dead volumes.
    #[inline]
    pub fn chamber_volumes(&self, x: f64) -> (f64, f64) {
        let x = x.clamp(0.0, self.stroke);
        (
            self.dead_volume_piston + self.piston_area() * x,
            self.dead_volume_rod + self.rod_side_area() * (self.stroke - x),
        )
    }

    /// The oil-column stiffness [N/m] beyond what it is at `margin` [m] from
    /// the nearer end of the stroke, with the bulk modulus `beta` [Pa]:
    /// per chamber `beta A^2 (1/V - 1/V_margin)` where positive (the
    /// linearisation of paper III eq. (10)-(11), seed 000, CBVs closed, the
    /// stiffest case). Zero over the stroke but the last `margin` at either
    /// end, where a chamber shrinks to its dead volume and its column
    /// stiffens without bound.
    #[inline]
    pub fn column_stiffness_beyond(&self, x: f64, beta: f64, margin: f64) -> f64 {
        let (v1, v2) = self.chamber_volumes(x);
        let m = margin.min(0.5 * self.stroke);
        let r1 = self.chamber_volumes(m).0;
        let r2 = self.chamber_volumes(self.stroke - m).1;
        let a1 = self.piston_area().powi(2) * (1.0 / v1 - 1.0 / r1).max(0.0);
        let a2 = self.rod_side_area().powi(2) * (1.0 / v2 - 1.0 / r2).max(0.0);
        beta * (a1 + a2)
    }

    /// The end stop the piston is in contact with at `x` [m]: `Some(end)`,
    /// the stroke end it passed (0 or `stroke`), `None` inside the stroke.
    #[inline]
    pub fn end_stop_contact(&self, x: f64) -> Option<f64> {
        if x < 0.0 {
            Some(0.0)
        } else if x > self.stroke {
            Some(self.stroke)
        } else {
            None
        }
    }

    /// Internal leakage flow from the piston to the rod chamber, m^3/s
    /// (laminar, Q = k (p_piston - p_rod)).
    #[inline]
    pub fn leakage_flow(&self, p_piston: f64, p_rod: f64) -> f64 {
        self.leakage * (p_piston - p_rod)
    }

    /// Hydraulic force, N, positive extending: `F_h = p2 A_p - p3 phi A_p`
    /// (paper III §3.2.1, seed 000). Pressures in Pa.
    #[inline]
    pub fn hydraulic_force(&self, p_piston: f64, p_rod: f64) -> f64 {
        p_piston * self.piston_area() - p_rod * self.rod_side_area()
    }

    /// End-stop contact force, N, positive extending, at position `x` (m) and
    /// velocity `v` (m/s). Zero inside [0, stroke]; outside a unilateral
    /// spring-damper `k*penetration + c*penetration_rate` that only pushes the
    /// piston back into the stroke range: the damping part is clamped so the
    /// total never becomes adhesive (assumption: penalty contact, because
    /// the seeds model no end stops).
    #[inline]
    pub fn end_stop_force(&self, x: f64, v: f64) -> f64 {
        let (k, c) = (self.end_stop_stiffness, self.end_stop_damping);
        if x < 0.0 {
            (k * (-x) - c * v).max(0.0)
        } else if x > self.stroke {
            -(k * (x - self.stroke) + c * v).max(0.0)
        } else {
            0.0
        }
    }

    /// Friction force, N, to ADD to the hydraulic force (it opposes `v`), see
    /// [`CylinderFriction::friction_force`].
    #[inline]
    pub fn friction_force(&self, v: f64, f_hydraulic: f64) -> f64 {
        self.friction.friction_force(v, f_hydraulic)
    }
}

impl CylinderFriction {
    /// Friction force, N, to ADD to the hydraulic force (sign convention of
    /// paper III eq. (8): the cylinder force is `F = F_h + friction_force`),
    /// at piston velocity `v` (m/s) and hydraulic force `f_hydraulic` (N).
    ///
    /// Model 0 (paper III eq. (8)-(9), seed 000): `F_f = F_s + c_p |F_h|`
    /// (+ `F_st exp(-max(|v|, v0)/v_S)`, the Stribeck excess, 0 by default),
    /// returns `-sign(v) F_f` for `|v| >= v0` and `-F_f v/v0` inside.
    ///
    /// Model 1 (seed 002 eq. 2.8-2.10):
    /// `F_f(v) = (F_C + (F_brk - F_C) exp(-|v|/v_S)) sign(v) + f v` for
    /// `|v| >= v_th`, and the linear law `v (f v_th + F_C + (F_brk - F_C)
    /// exp(-v_th/v_S))/v_th` inside; returns `-F_f(v)`. `f_hydraulic` is not used.
    /// (Seed 002 eq. 2.7, the stick state `F = F_e` for `|F_e| < F_S` at
    /// `v = 0`, is replaced by the linear region, as seed 002 itself does.)
    #[inline]
    pub fn friction_force(&self, v: f64, f_hydraulic: f64) -> f64 {
        if self.model < 0.5 {
            // Paper III eq. (9), plus the Stribeck hump of seed 002 eq. 2.8
            // (zero by default), evaluated at least at v0 so the linear
            // region of eq. (8) stays linear.
            let hump = self.stribeck_excess * (-v.abs().max(self.v0) / self.v_stribeck).exp();
            let ff = self.fs + self.cp * f_hydraulic.abs() + hump;
            if v.abs() >= self.v0 {
                -v.signum() * ff
            } else {
                -ff * v / self.v0
            }
        } else {
            let vth = self.v_linear;
            let stribeck = |a: f64| {
                self.f_coulomb
                    + (self.f_breakaway - self.f_coulomb) * (-a / self.v_stribeck).exp()
                    + self.viscous * a
            };
            if v.abs() >= vth {
                -v.signum() * stribeck(v.abs())
            } else {
                -v * stribeck(vth) / vth
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn stribeck() -> CylinderFriction {
        CylinderFriction {
            model: 1.0,
            ..CylinderFriction::default()
        }
    }

    #[test]
    fn areas_and_ratio() {
        let c = Cylinder::default();
        assert!((c.piston_area() - 0.012_271_846).abs() < 1e-9);
        // Paper III Table 1 gives phi = 0.59 (2 digits): 0.005 tolerance.
        assert!((c.area_ratio() - 0.59).abs() < 0.005, "{}", c.area_ratio());
        assert!((c.rod_side_area() - c.area_ratio() * c.piston_area()).abs() < 1e-15);
    }

    #[test]
    fn volumes_at_ends() {
        let c = Cylinder::default();
        let (v1, v2) = c.chamber_volumes(0.0);
        assert_eq!(v1, c.dead_volume_piston);
        assert!((v2 - (c.dead_volume_rod + c.rod_side_area())).abs() < 1e-15);
        let (v1, v2) = c.chamber_volumes(c.stroke);
        assert!((v1 - (c.dead_volume_piston + c.piston_area())).abs() < 1e-15);
        assert_eq!(v2, c.dead_volume_rod);
        // Clamped outside the stroke.
        assert_eq!(c.chamber_volumes(-0.01), c.chamber_volumes(0.0));
        assert_eq!(c.chamber_volumes(1.01), c.chamber_volumes(1.0));
    }

    #[test]
    fn hydraulic_force_paper_iii() {
        let c = Cylinder::default();
        let ap = c.piston_area();
        let phi = c.area_ratio();
        let f = c.hydraulic_force(1.0e7, 2.0e6);
        assert!((f - (1.0e7 * ap - 2.0e6 * phi * ap)).abs() < 1e-6);
        // Balanced when p3 = p2/phi.
        assert!(c.hydraulic_force(1.0e6 * phi, 1.0e6).abs() < 1e-8);
    }

    #[test]
    fn end_stops() {
        let c = Cylinder::default();
        for &x in &[0.0, 0.3, 1.0] {
            assert_eq!(c.end_stop_force(x, -1.0), 0.0);
            assert_eq!(c.end_stop_force(x, 1.0), 0.0);
        }
        // Repulsive outside: pushes back towards the stroke range.
        assert!((c.end_stop_force(-1.0e-3, 0.0) - 1.0e5).abs() < 1e-6);
        assert!((c.end_stop_force(1.0 + 1.0e-3, 0.0) + 1.0e5).abs() < 1e-6);
        // Approaching adds damping.
        assert!(c.end_stop_force(-1.0e-3, -0.1) > 1.0e5);
        assert!(c.end_stop_force(1.001, 0.1) < -1.0e5);
        // Fast separation: never adhesive.
        assert_eq!(c.end_stop_force(-1.0e-3, 10.0), 0.0);
        assert_eq!(c.end_stop_force(1.001, -10.0), 0.0);
    }

    #[test]
    fn friction_model0_odd_and_continuous() {
        let f = CylinderFriction::default();
        let fh = 1.0e5;
        let ff = 580.0 + 0.02 * 1.0e5;
        for &v in &[1.0e-4, 2.0e-3, 0.005, 0.1] {
            assert_eq!(f.friction_force(v, fh), -f.friction_force(-v, fh));
            assert!(f.friction_force(v, fh) < 0.0);
        }
        assert_eq!(f.friction_force(0.0, fh), 0.0);
        // Continuity at ±v0: jump below 1e-9 relative for a 1e-12 m/s step.
        for &s in &[1.0, -1.0] {
            let a = f.friction_force(s * (0.005 - 1.0e-12), fh);
            let b = f.friction_force(s * (0.005 + 1.0e-12), fh);
            assert!((a - b).abs() < 1e-6, "{a} {b}");
            assert!((b + s * ff).abs() < 1e-9);
        }
        // Inside the linear region: -F_f v/v0 (eq. 8).
        assert!((f.friction_force(0.001, fh) + ff * 0.2).abs() < 1e-9);
        // Pressure dependence uses |F_h|.
        assert_eq!(f.friction_force(0.1, fh), f.friction_force(0.1, -fh));
    }

    #[test]
    fn friction_stribeck_hump() {
        let f = stribeck();
        let vth = f.v_linear;
        // Odd.
        for &v in &[5.0e-5, 1.0e-3, 0.02, 0.3] {
            assert_eq!(f.friction_force(v, 0.0), -f.friction_force(-v, 0.0));
        }
        // Continuous at ±v_th.
        let a = f.friction_force(vth * (1.0 - 1e-12), 0.0);
        let b = f.friction_force(vth * (1.0 + 1e-12), 0.0);
        assert!((a - b).abs() < 1e-6);
        // Near v_th the magnitude is close to the breakaway force (exp(-0.01)),
        // well above the Coulomb + viscous level at 5 v_S (the Stribeck hump).
        let near = -f.friction_force(vth, 0.0);
        let far = -f.friction_force(5.0 * f.v_stribeck, 0.0);
        assert!(near > 0.98 * f.f_breakaway, "{near}");
        assert!(far < f.f_coulomb + f.viscous * 0.05 + 0.01 * (f.f_breakaway - f.f_coulomb));
        assert!(near > far + 200.0);
        // Negative slope region: magnitude decreases between v_th and v_S.
        assert!(-f.friction_force(0.5 * f.v_stribeck, 0.0) < near);
        // At high speed the viscous term dominates the growth.
        let v = 1.0;
        let expect = f.f_coulomb + (f.f_breakaway - f.f_coulomb) * (-v / f.v_stribeck).exp() + f.viscous * v;
        assert!((-f.friction_force(v, 0.0) - expect).abs() < 1e-9);
        // Hydraulic force has no influence in model 1.
        assert_eq!(f.friction_force(0.01, 0.0), f.friction_force(0.01, 2.0e5));
    }
}
