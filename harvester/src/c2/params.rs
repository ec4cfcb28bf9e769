//! Geometry and masses of the Ponsse C2 sliding-boom crane, each declared
//! once with unit, default, range and source. Dotted paths: `pillar.top_y`,
//! `lift.eye_x`, `ext2.mass`, ...
//!
//! Frame: origin on the slew axis at the mount plane, x outward, y up [m].
//! Points on moving bodies are given in the **reference pose**: pillar
//! upright, main boom horizontal (its axis through the pillar-top pivot),
//! extensions retracted. Which body carries a point is stated per field.
//! "Derived (Dn)" refers to `harvester::derive` and the README table.

use engine::parameters;

parameters! {
    /// Slewing base: lower and upper part, slewing gear, rotation motor (Table 1 items 1-4).
    pub struct C2Base {
        /// Mass of the slewing base
        mass: "kg" = 264.46, [0.0, 5000.0], "derived (M3): Table 12 unstripped CAD mass 2164.1 kg minus every other body and cylinder";
        /// Radius of the base taken as a uniform disc centred on the slew axis, its centre of gravity on the axis (slewing inertia m r^2/2)
        radius: "m" = 0.4, [0.0, 2.0], "assumption: slewing ring and housings ~0.8 m across; adds < 0.3 % to Table 10 values";
    }
}

parameters! {
    /// Pillar: pivoted at its foot on the base, tilted by the two tilt cylinders (Table 1 item 7, §2.2.1).
    pub struct C2Pillar {
        /// Pillar-foot pivot P1, x
        foot_x: "m" = 0.0, [-2.0, 2.0], "assumption: on the slew axis (no offset published)";
        /// Pillar-foot pivot P1, y
        foot_y: "m" = 0.45, [0.0, 3.0], "assumption: slewing base 0.45 m tall (no dimension published)";
        /// Main-boom pivot P2 at the pillar top, x (pillar upright)
        top_x: "m" = 0.0, [-2.0, 2.0], "assumption: pillar upright in the reference pose, above P1";
        /// Main-boom pivot P2 at the pillar top, y (pillar upright)
        top_y: "m" = 2.6, [0.5, 5.0], "Table 2 height from mount 2600 mm, read as the main-boom pivot height with the pillar upright";
        /// Mass of the pillar
        mass: "kg" = 371.87, [0.0, 3000.0], "derived (M2): m' = c M^(2/3) with M = 205 kNm (Table 2) over the 2.15 m pillar";
        /// Centre of gravity from P1 along the pillar axis
        cog: "m" = 1.075, [0.0, 5.0], "assumption: uniform member, mid-length";
    }
}

parameters! {
    /// Main boom, pivoted at P2, raised by the lift cylinder (Table 1 item 8).
    pub struct C2MainBoom {
        /// Length from P2 to the front end (where extension 1 leaves it)
        length: "m" = 4.408048, [0.5, 15.0], "derived (D4, A7): retracted pivot-to-tip length 4.708 m minus the 0.3 m tip protrusion";
        /// Mass of the main boom
        mass: "kg" = 762.43, [0.0, 3000.0], "derived (M2): m' = c M^(2/3) with the full 205 kNm (Table 2) at the root";
        /// Centre of gravity from P2 along the boom axis
        cog: "m" = 2.204024, [0.0, 15.0], "assumption: uniform member, mid-length";
    }
}

parameters! {
    /// Extension 1: slides in the main boom, driven by the extension cylinder (Table 1 item 9).
    pub struct C2Extension1 {
        /// Length
        length: "m" = 2.75, [0.1, 10.0], "derived (A8): cylinder stroke 2.15 m (Table 3) plus 0.6 m overlap at full stroke";
        /// Front end from P2 along the boom axis, retracted
        front_retracted: "m" = 4.408048, [0.1, 15.0], "assumption: flush with the main boom's front when retracted";
        /// Mass
        mass: "kg" = 303.88, [0.0, 2000.0], "derived (M2): m' = c M^(2/3), root moment 205 kNm x (9.008 - 4.408)/9.008 at full extension";
        /// Centre of gravity from its front end, along the boom axis towards P2
        cog: "m" = 1.375, [0.0, 10.0], "assumption: uniform member, mid-length";
    }
}

parameters! {
    /// Extension 2: slides in extension 1, driven 2:1 by the chain (Table 1 item 10, §6.2); its front is the crane tip.
    pub struct C2Extension2 {
        /// Length
        length: "m" = 2.75, [0.1, 10.0], "derived (A8): travel per stage 2.15 m plus 0.6 m overlap";
        /// Front end (the crane tip, rotator link) from P2 along the boom axis, retracted
        front_retracted: "m" = 4.708048, [0.1, 15.0], "derived (D4): (9.9, 0) at full extension and forward tilt, minus the 4.3 m extension stroke (Table 2)";
        /// Travel of extension 2 relative to the main boom per unit travel of extension 1
        chain_ratio: "-" = 2.0, [1.0, 3.0], "Table 2/3: 4.3 m boom extension stroke = 2 x 2.15 m cylinder stroke (chain 2:1, §6.2)";
        /// Mass
        mass: "kg" = 199.67, [0.0, 2000.0], "derived (M2): m' = c M^(2/3), root moment 205 kNm x 2.45/9.008 at full extension";
        /// Centre of gravity from its front end (the tip), along the boom axis towards P2
        cog: "m" = 1.375, [0.0, 10.0], "assumption: uniform member, mid-length";
    }
}

cylinder_params! {
    /// Tilt cylinders, two in parallel: base pin on the base, rod eye on the pillar (Table 1 item 6, Table 3).
    C2TiltCylinder {
        bore: 0.080, "Table 3 outer diameter 80 mm (bore; Table 8 area A 0.00503 m^2)";
        rod: 0.050, "Table 3 inner diameter 50 mm (rod; Table 8 area B 0.00306 m^2)";
        stroke: 0.925, "Table 3 (and Appendix B piston stroke)";
        min_length: 1.251, "derived (A3): stroke + 0.15 m + 2.2 bore";
        count: 2.0, "Table 1 item 6 (2 pcs)";
        base: (0.803389, 0.777912), "derived (D1, D2, D4): 0.868 m from P1 (205 kNm / (23.5 MPa x 2 x 0.00503 m^2)), direction placing the tilt range at [-33.2, +31.2] deg";
        eye: (0.0, 2.314172), "derived (D1): on the pillar axis, sqrt(0.868^2 + l_min l_max) = 1.864 m above P1";
        tube_mass: 16.40, "derived (M1): steel barrel for 1.5 x 23.5 MPa, from Table 3 dimensions";
        rod_mass: 18.16, "derived (M1): solid steel rod and piston, from Table 3 dimensions";
        tube_cog: 0.6255, "derived (M1): mid-barrel";
        rod_cog: 0.548, "derived (M1): mid-rod";
    }
}

cylinder_params! {
    /// Lift cylinder: base pin on the pillar, rod eye on the main boom (Table 1 item 5, Table 3).
    C2LiftCylinder {
        bore: 0.140, "Table 3 outer diameter 140 mm (bore; Table 8 area A 0.01539 m^2)";
        rod: 0.090, "Table 3 inner diameter 90 mm (rod; Table 8 area B 0.00903 m^2)";
        stroke: 0.940, "Table 3 (and Appendix B piston stroke)";
        min_length: 1.398, "derived (A3): stroke + 0.15 m + 2.2 bore";
        count: 1.0, "Table 3";
        base: (0.0, 0.705362), "derived (D1): on the pillar axis, sqrt(0.567^2 + l_min l_max) = 1.895 m below P2";
        eye: (0.564213, 2.547147), "derived (D1, D2, D5): 0.567 m from P2 (205 kNm / (23.5 MPa x 0.01539 m^2)), direction putting the boom's lower limit at the start pose (3, 0)";
        tube_mass: 63.15, "derived (M1): steel barrel for 1.5 x 23.5 MPa, from Table 3 dimensions";
        rod_mass: 65.85, "derived (M1): solid steel rod and piston, from Table 3 dimensions";
        tube_cog: 0.699, "derived (M1): mid-barrel";
        rod_cog: 0.5915, "derived (M1): mid-rod";
    }
}

cylinder_params! {
    /// Extension cylinder: base pin on the main boom, rod eye on extension 1, both on the boom axis (Table 1 item 11, Table 3).
    C2ExtensionCylinder {
        bore: 0.075, "Table 3 outer diameter 75 mm (bore; Table 8 area A 0.00442 m^2)";
        rod: 0.050, "Table 3 inner diameter 50 mm (rod; Table 8 area B 0.00245 m^2)";
        stroke: 2.150, "Table 3 (and Appendix B piston stroke)";
        min_length: 2.465, "derived (A3): stroke + 0.15 m + 2.2 bore";
        count: 1.0, "Table 3";
        base: (1.608048, 2.6), "assumption (A9): on the boom axis 0.05 m behind the rear of the retracted extension 1";
        eye: (4.073048, 2.6), "derived (A3, A9): on extension 1, l_min ahead of the base pin";
        tube_mass: 26.95, "derived (M1): steel barrel for 1.5 x 23.5 MPa, from Table 3 dimensions";
        rod_mass: 36.72, "derived (M1): solid steel rod and piston, from Table 3 dimensions";
        tube_cog: 1.2325, "derived (M1): mid-barrel";
        rod_cog: 1.1575, "derived (M1): mid-rod";
    }
}

parameters! {
    /// Tool at the tip.
    pub struct C2Head {
        /// Mass of rotator and harvester head at the tip (payload is separate)
        mass: "kg" = 0.0, [0.0, 5000.0], "seed 002 lists no rotator or head mass; Table 10 inertias are of the crane alone";
    }
}

parameters! {
    /// Geometry and masses of the Ponsse C2 (seed 002 §2.2.1, Tables 1-3, 8, 12).
    pub struct C2Params {
        groups {
            /// Slewing base
            base: C2Base;
            /// Pillar
            pillar: C2Pillar;
            /// Main boom
            main_boom: C2MainBoom;
            /// Extension 1
            ext1: C2Extension1;
            /// Extension 2 (tip)
            ext2: C2Extension2;
            /// Tilt cylinders
            tilt: C2TiltCylinder;
            /// Lift cylinder
            lift: C2LiftCylinder;
            /// Extension cylinder
            extension: C2ExtensionCylinder;
            /// Rotator and head
            head: C2Head;
        }
    }
}
