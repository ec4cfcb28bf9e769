//! The recorded channels of the heave-compensated crane (SI units). World
//! heights are relative to their value at t = 0; pressures follow the
//! cylinders' numbering (p1 line from DCV port B to CBV1, p2 piston / hoist
//! side, p3 rod / lowering side, p4 line from port A to CBV2).

engine::channels! {
    WAVE_ELEVATION = "wave_elevation", "m", "sea surface elevation at the vessel's centre of motion (0 in calm water)";
    VESSEL_HEAVE = "vessel_heave", "m", "the vessel's heave at its centre of motion (0 in calm water)";
    TIP_Z = "tip_z", "m", "height of the tip sheave in the world, relative to its start";
    PAYLOAD_Z = "payload_z", "m", "height of the payload in the world, relative to its start";
    PAYLOAD_SWAY = "payload_sway", "m", "horizontal distance of the payload from the point below the tip sheave";
    ROPE_TENSION = "rope_tension", "N", "tension of the wire rope (0: slack)";
    PAYOUT = "payout", "m", "unstretched rope paid out below the tip sheave";
    PAYOUT_RATE = "payout_rate", "m/s", "rate of paying out (negative hoisting)";
    TIP_RATE_MEASURED = "tip_rate_measured", "m/s", "the motion sensor's vertical velocity of the tip sheave (the compensation's set point)";
    U_WINCH = "u_winch", "-", "winch valve command (positive hoists)";
    P1_WINCH = "p1_winch", "Pa", "winch: line DCV port B to CBV1";
    P2_WINCH = "p2_winch", "Pa", "winch: motor hoist side";
    P3_WINCH = "p3_winch", "Pa", "winch: motor lowering side";
    P4_WINCH = "p4_winch", "Pa", "winch: line DCV port A to CBV2";
    Q_WINCH = "q_winch", "m^3/s", "winch DCV: flow from the supply";
    P2_BOOM = "p2_boom", "Pa", "boom cylinder: piston chamber";
    P3_BOOM = "p3_boom", "Pa", "boom cylinder: rod chamber";
    P2_JIB = "p2_jib", "Pa", "jib cylinder: piston chamber";
    P3_JIB = "p3_jib", "Pa", "jib cylinder: rod chamber";
    X_BOOM = "x_boom", "m", "boom cylinder length, pin to pin";
    X_JIB = "x_jib", "m", "jib cylinder length, pin to pin";
    CONTACT_FORCE = "contact_force", "N", "force between payload and landing surface (0 without a landing site or a touch)";
    SLEW_ANGLE = "slew_angle", "rad", "slew angle theta1 from the vessel's bow, positive to port";
    U_SLEW = "u_slew", "-", "slew valve command (positive turns to port; 0 without anti-sway)";
    P2_SLEW = "p2_slew", "Pa", "slew motor: chamber turning to port";
    P3_SLEW = "p3_slew", "Pa", "slew motor: chamber turning to starboard";
    PAYLOAD_SWAY_ACROSS = "payload_sway_across", "m", "the payload's offset from the sheave across the crane's plane (base frame), positive in the slew's positive direction";
}
