//! Geometry and masses of the Ponsse C22+ 100 parallel crane, each declared
//! once with unit, default, range and source. Dotted paths:
//! `lifting_boom.length`, `pump.eye_y`, `extension_boom.mass`, ...
//!
//! Frame: origin on the slew axis at the mount plane, x outward, y up [m].
//! Points on moving bodies are given in the **reference pose**: lifting boom
//! horizontal, luffing boom in line with it (its axis through the knuckle),
//! extension retracted. Which body carries a point is stated per field.
//! "Derived (Dn)" refers to `harvester::derive` and the README table.

use engine::parameters;

parameters! {
    /// Slewing base: lower and upper part, slewing gear, rotation motor (Table 4 items 1-5).
    pub struct C22Base {
        /// Mass of the slewing base
        mass: "kg" = 185.87, [0.0, 5000.0], "derived (M3): Table 12 unstripped CAD mass 2161.5 kg minus every other body and cylinder";
        /// Radius of the base taken as a uniform disc centred on the slew axis, its centre of gravity on the axis (slewing inertia m r^2/2)
        radius: "m" = 0.4, [0.0, 2.0], "assumption: slewing ring and housings ~0.8 m across; adds < 0.3 % to Table 10 values";
    }
}

parameters! {
    /// Pillar: fixed on the base, carries the lifting-boom pivot P1.
    pub struct C22Pillar {
        /// Lifting-boom pivot P1, x
        pivot_x: "m" = 0.0, [-2.0, 2.0], "assumption: on the slew axis (no offset published)";
        /// Lifting-boom pivot P1, y
        pivot_y: "m" = 2.2, [0.5, 5.0], "Table 5 height from mount 2200-2700 mm: the lower value read as the fixed pivot (the rest varies with the crane position)";
        /// Length of the pillar from the top of the base to P1
        length: "m" = 1.75, [0.0, 5.0], "derived: P1 height minus the assumed 0.45 m base (A1)";
        /// Mass of the pillar
        mass: "kg" = 312.45, [0.0, 3000.0], "derived (M2): m' = c M^(2/3) with M = 215 kNm (Table 5) over 1.75 m";
        /// Centre of gravity below P1, on the slew axis
        cog: "m" = 0.875, [0.0, 5.0], "assumption: uniform member, mid-length";
    }
}

parameters! {
    /// Lifting boom: pivoted at P1, raised by the lift cylinder (Table 4 item 7).
    pub struct C22LiftingBoom {
        /// Length from P1 to the knuckle K
        length: "m" = 4.026434, [0.5, 15.0], "derived (D6): the length for which a luffing-only move over the full pump stroke ends level (parallel function)";
        /// Mass
        mass: "kg" = 718.9, [0.0, 3000.0], "derived (M2): m' = c M^(2/3) with the full 215 kNm (Table 5) at the root";
        /// Centre of gravity from P1 along the boom axis
        cog: "m" = 2.013217, [0.0, 15.0], "assumption: uniform member, mid-length";
    }
}

parameters! {
    /// Luffing boom: pivoted at K, folded by the luffing cylinder (Table 4 item 14).
    pub struct C22LuffingBoom {
        /// Length from K to the front end (where the extension leaves it)
        length: "m" = 3.915065, [0.3, 15.0], "derived (D4, A7): retracted knuckle-to-tip length 4.215 m minus the 0.3 m tip protrusion";
        /// Mass
        mass: "kg" = 498.9, [0.0, 3000.0], "derived (M2): m' = c M^(2/3), root moment 215 kNm x 6.115/10.141 at full reach";
        /// Centre of gravity from K along the boom axis
        cog: "m" = 1.957532, [0.0, 15.0], "assumption: uniform member, mid-length";
    }
}

parameters! {
    /// Extension: slides in the luffing boom, driven directly by the extension cylinder (Table 4 item 11); its front is the crane tip.
    pub struct C22ExtensionBoom {
        /// Length
        length: "m" = 2.5, [0.1, 10.0], "derived (A8): extension stroke 1.9 m (Table 5, C22+ 100) plus 0.6 m overlap";
        /// Front end (the crane tip, rotator link) from K along the boom axis, retracted
        front_retracted: "m" = 4.215065, [0.1, 15.0], "derived (D4): booms in line reach (9.9, 0) extended, minus the lifting boom and the 1.9 m stroke";
        /// Mass
        mass: "kg" = 161.15, [0.0, 2000.0], "derived (M2): m' = c M^(2/3), root moment 215 kNm x 2.2/10.141 at full reach";
        /// Centre of gravity from its front end (the tip), along the boom axis towards K
        cog: "m" = 1.25, [0.0, 10.0], "assumption: uniform member, mid-length";
    }
}

cylinder_params! {
    /// Lift cylinder: base pin on the pillar, rod eye on the lifting boom (Table 4 item 6, Table 6).
    C22LiftCylinder {
        bore: 0.130, "Table 6 outer diameter 130 mm (bore; Table 8 area A 0.01327 m^2)";
        rod: 0.080, "Table 6 inner diameter 80 mm (rod; Table 8 area B 0.00825 m^2)";
        stroke: 0.800, "Table 6 (and Appendix B piston stroke)";
        min_length: 1.236, "derived (A3): stroke + 0.15 m + 2.2 bore";
        count: 1.0, "Table 6";
        base: (0.0, 0.470376), "derived (D1): on the pillar axis, sqrt(0.689^2 + l_min l_max) = 1.730 m below P1";
        eye: (0.513181, 1.739838), "derived (D1, D2, D4): 0.689 m from P1 (215 kNm / (23.5 MPa x 0.01327 m^2)), direction putting the lower limit at the full-reach direction to (9.9, 0)";
        tube_mass: 48.27, "derived (M1): steel barrel for 1.5 x 23.5 MPa, from Table 6 dimensions";
        rod_mass: 46.1, "derived (M1): solid steel rod and piston, from Table 6 dimensions";
        tube_cog: 0.618, "derived (M1): mid-barrel";
        rod_cog: 0.5155, "derived (M1): mid-rod";
    }
}

cylinder_params! {
    /// Luffing cylinder: base pin on the lifting boom, rod eye on the luffing boom's lever; extending folds the luffing boom down (Table 4 item 16, Table 6).
    C22LuffCylinder {
        bore: 0.120, "Table 6 outer diameter 120 mm (bore; Table 8 area A 0.01131 m^2)";
        rod: 0.063, "Table 6 inner diameter 63 mm (rod; Table 8 area B 0.00819 m^2)";
        stroke: 1.005, "Table 6 (and Appendix B piston stroke)";
        min_length: 1.419, "derived (A3): stroke + 0.15 m + 2.2 bore";
        count: 1.0, "Table 6";
        base: (2.088235, 2.2), "derived (D1, D5): on the lifting-boom axis, 1.938 m behind K (equal end arms for a 126.4 deg fold)";
        eye: (3.49501, 2.385867), "derived (D1, D5): 0.563 m from K on the luffing boom's lever; in line at zero stroke, folded 126.4 deg at full stroke so (3, 0) is reached retracted";
        tube_mass: 45.11, "derived (M1): steel barrel for 1.5 x 23.5 MPa, from Table 6 dimensions";
        rod_mass: 34.21, "derived (M1): solid steel rod and piston, from Table 6 dimensions";
        tube_cog: 0.7095, "derived (M1): mid-barrel";
        rod_cog: 0.612, "derived (M1): mid-rod";
    }
}

cylinder_params! {
    /// Pump cylinder: on the luffing cylinder's pins, so it strokes with it; its rod side feeds the lift cylinder's cap side (parallel function, Table 4 item 9, Table 6).
    C22PumpCylinder {
        bore: 0.120, "Table 6 outer diameter 120 mm (bore; Table 8 area A 0.01131 m^2)";
        rod: 0.056, "Table 6 inner diameter 56 mm (rod; Table 8 area B 0.00885 m^2)";
        stroke: 1.005, "Table 6 (and Appendix B piston stroke)";
        min_length: 1.419, "derived (A3): stroke + 0.15 m + 2.2 bore (equal to the luffing cylinder's)";
        count: 1.0, "Table 6";
        base: (2.088235, 2.2), "§2.2.2: placed in parallel next to the luffing cylinder and mechanically connected; equal bore and stroke (Table 6) -> same pins in the plane";
        eye: (3.49501, 2.385867), "§2.2.2: on the luffing cylinder's pins (see base)";
        tube_mass: 45.11, "derived (M1): steel barrel for 1.5 x 23.5 MPa, from Table 6 dimensions";
        rod_mass: 27.93, "derived (M1): solid steel rod and piston, from Table 6 dimensions";
        tube_cog: 0.7095, "derived (M1): mid-barrel";
        rod_cog: 0.612, "derived (M1): mid-rod";
    }
}

cylinder_params! {
    /// Extension cylinder: base pin on the luffing boom, rod eye on the extension, both on the boom axis (Table 4 item 15, Table 6).
    C22ExtensionCylinder {
        bore: 0.063, "Table 6 outer diameter 63 mm (bore; Table 8 area A 0.00312 m^2)";
        rod: 0.040, "Table 6 inner diameter 40 mm (rod; Table 8 area B 0.00186 m^2)";
        stroke: 1.9, "Table 5 boom extension stroke of the C22+ 100 (direct drive: 44 kN pull = 23.5 MPa x 0.00186 m^2); Table 6's 2.5 m is the C22+ 110";
        min_length: 2.1886, "derived (A3): stroke + 0.15 m + 2.2 bore";
        count: 1.0, "Table 6";
        base: (5.691499, 2.2), "assumption (A9): on the boom axis 0.05 m behind the rear of the retracted extension";
        eye: (7.880099, 2.2), "derived (A3, A9): on the extension, l_min ahead of the base pin";
        tube_mass: 16.67, "derived (M1): steel barrel for 1.5 x 23.5 MPa, from Table 6 dimensions and the 1.9 m stroke";
        rod_mass: 20.85, "derived (M1): solid steel rod and piston, from Table 6 dimensions and the 1.9 m stroke";
        tube_cog: 1.0943, "derived (M1): mid-barrel";
        rod_cog: 1.0253, "derived (M1): mid-rod";
    }
}

parameters! {
    /// Tool at the tip.
    pub struct C22Head {
        /// Mass of rotator and harvester head at the tip (payload is separate)
        mass: "kg" = 0.0, [0.0, 5000.0], "seed 002 lists no rotator or head mass; Table 10 inertias are of the crane alone";
    }
}

parameters! {
    /// Geometry and masses of the Ponsse C22+ 100 (seed 002 §2.2.2, Tables 4-6, 8, 12).
    pub struct C22Params {
        groups {
            /// Slewing base
            base: C22Base;
            /// Pillar
            pillar: C22Pillar;
            /// Lifting boom
            lifting_boom: C22LiftingBoom;
            /// Luffing boom
            luffing_boom: C22LuffingBoom;
            /// Extension (tip)
            extension_boom: C22ExtensionBoom;
            /// Lift cylinder
            lift: C22LiftCylinder;
            /// Luffing cylinder
            luff: C22LuffCylinder;
            /// Pump cylinder
            pump: C22PumpCylinder;
            /// Extension cylinder
            extension: C22ExtensionCylinder;
            /// Rotator and head
            head: C22Head;
        }
    }
}
