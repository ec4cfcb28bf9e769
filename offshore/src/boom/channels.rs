//! The recorded channels of the boom model (SI units).

engine::channels! {
    X = "x", "m", "cylinder stroke (0 = fully retracted)";
    V = "v", "m/s", "cylinder stroke rate";
    THETA = "theta", "rad", "boom angle from horizontal";
    P1 = "p1", "Pa", "line pressure between DCV port B and CBV";
    P2 = "p2", "Pa", "piston chamber pressure";
    P3 = "p3", "Pa", "rod chamber pressure (CBV pilot)";
    PC = "pc", "Pa", "DCV compensated (gallery) pressure";
    UREF = "u_ref", "-", "valve command";
    USPOOL = "u_spool", "-", "normalised main spool position";
    XREF = "x_ref", "m", "stroke reference";
    VREF = "v_ref", "m/s", "stroke velocity reference";
    QMETER = "q_meter", "m^3/s", "flow through the DCV metering edge";
    QCBV = "q_cbv", "m^3/s", "net flow from line p1 into the piston chamber through CBV and check valve";
    XICBV = "xi_cbv", "-", "CBV relative opening";
    FH = "f_hydraulic", "N", "hydraulic cylinder force, positive extending";
    FF = "f_friction", "N", "cylinder friction force";
}
