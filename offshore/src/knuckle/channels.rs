//! The recorded channels of the knuckle-boom crane (SI units). Pressures
//! follow paper IV Table 1: p1 line from DCV port B to the piston-side CBV,
//! p2 piston chamber, p3 rod chamber, p4 line from port A to the rod-side
//! CBV (the inner jib has no rod-side CBV; its p3 includes the line).

engine::channels! {
    X_INNER = "x_inner", "m", "cylinder 1 (inner jib) length, pin to pin";
    X_INTERMEDIATE = "x_intermediate", "m", "cylinder 2 (intermediate jib) length, pin to pin";
    X_OUTER = "x_outer", "m", "cylinder 3 (outer jib) length, pin to pin";
    V_OUTER = "v_outer", "m/s", "cylinder 3 rate of extension";
    P1_INNER = "p1_inner", "Pa", "inner jib: line DCV port B to CBV";
    P2_INNER = "p2_inner", "Pa", "inner jib: piston chamber";
    P3_INNER = "p3_inner", "Pa", "inner jib: rod chamber and line (CBV pilot)";
    P1_INTERMEDIATE = "p1_intermediate", "Pa", "intermediate jib: line DCV port B to CBV1";
    P2_INTERMEDIATE = "p2_intermediate", "Pa", "intermediate jib: piston chamber";
    P3_INTERMEDIATE = "p3_intermediate", "Pa", "intermediate jib: rod chamber";
    P4_INTERMEDIATE = "p4_intermediate", "Pa", "intermediate jib: line DCV port A to CBV2";
    P1_OUTER = "p1_outer", "Pa", "outer jib: line DCV port B to CBV1 (pilot of CBV2)";
    P2_OUTER = "p2_outer", "Pa", "outer jib: piston chamber";
    P3_OUTER = "p3_outer", "Pa", "outer jib: rod chamber";
    P4_OUTER = "p4_outer", "Pa", "outer jib: line DCV port A to CBV2 (pilot of CBV1)";
    U_OUTER = "u_outer", "-", "outer jib valve command (joystick in open loop)";
    U_SPOOL_OUTER = "u_spool_outer", "-", "outer jib DCV spool position";
    X_REF_OUTER = "x_ref_outer", "m", "cylinder 3 length reference (closed loop; NaN in open loop)";
    Q_CBV1_OUTER = "q_cbv1_outer", "m^3/s", "outer jib: net flow p1 -> piston chamber through CBV1 and its check valve";
    Q_CBV2_OUTER = "q_cbv2_outer", "m^3/s", "outer jib: net flow p4 -> rod chamber through CBV2 and its check valve";
    TIP_X = "tip_x", "m", "yoke centre of gravity, horizontal, base frame";
    TIP_Y = "tip_y", "m", "yoke centre of gravity, vertical, base frame";
    WAVE_ELEVATION = "wave_elevation", "m", "sea surface elevation at the vessel's centre of motion (0 in calm water)";
    VESSEL_HEAVE = "vessel_heave", "m", "the vessel's heave at its centre of motion (0 in calm water)";
    PAYLOAD_HEAVE = "payload_heave", "m", "vertical displacement of the yoke (and payload) in the world due to the base's motion (0 on a fixed base)";
}
