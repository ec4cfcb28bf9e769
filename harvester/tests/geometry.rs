//! Geometry and masses of the C2 and C22 against seed 002: published areas,
//! strokes and masses; the derived geometry against the reach, strokes and
//! work space it was derived from; slewing inertia against Table 10.
//!
//! Run with `-- --nocapture` to see the Table 10 comparison.

use engine::params::Parameters;
use harvester::c2::{C2Params, C2Pose, C2Redundancy};
use harvester::c22::{C22Params, C22Pose, C22Redundancy};
use harvester::common::{annulus_area, dist, piston_area, CylinderSpec};
use harvester::derive;
use harvester::published::{self as pb, AreasTable, CylinderTable};

fn rel(a: f64, b: f64) -> f64 {
    (a - b) / b
}

fn assert_close(what: &str, got: f64, want: f64, tol: f64) {
    assert!(
        (got - want).abs() <= tol,
        "{what}: got {got}, want {want} (tol {tol})"
    );
}

fn check_cylinder(what: &str, c: &CylinderSpec, table: CylinderTable, areas: AreasTable) {
    assert_eq!(c.bore, table.bore, "{what} bore");
    assert_eq!(c.rod, table.rod, "{what} rod");
    assert_eq!(c.stroke, table.stroke, "{what} stroke");
    // Table 8 prints five decimals: equal to the printed digit.
    assert_close(&format!("{what} area A"), c.area_a(), areas.a, 5.0e-6);
    assert_close(&format!("{what} area B"), c.area_b(), areas.b, 5.0e-6);
}

#[test]
fn cylinders_equal_tables_3_6_and_areas_table_8() {
    let c2 = C2Params::default();
    check_cylinder("C2 tilt", &c2.tilt.spec(), pb::c2::TILT, pb::c2::TILT_AREAS);
    check_cylinder("C2 lift", &c2.lift.spec(), pb::c2::LIFT, pb::c2::LIFT_AREAS);
    check_cylinder(
        "C2 extension",
        &c2.extension.spec(),
        pb::c2::EXTENSION,
        pb::c2::EXTENSION_AREAS,
    );
    assert_eq!(c2.tilt.count, pb::c2::TILT_COUNT);
    let c22 = C22Params::default();
    check_cylinder("C22 lift", &c22.lift.spec(), pb::c22::LIFT, pb::c22::LIFT_AREAS);
    check_cylinder("C22 luff", &c22.luff.spec(), pb::c22::LUFF, pb::c22::LUFF_AREAS);
    check_cylinder("C22 pump", &c22.pump.spec(), pb::c22::PUMP, pb::c22::PUMP_AREAS);
    // The C22+ 100's extension strokes 1.9 m (Table 5); Table 6's 2.5 m is the
    // C22+ 110's, which plus_110() carries.
    let ext100 = CylinderTable {
        stroke: pb::c22::EXTENSION_STROKE_100,
        ..pb::c22::EXTENSION
    };
    check_cylinder(
        "C22 extension",
        &c22.extension.spec(),
        ext100,
        pb::c22::EXTENSION_AREAS,
    );
    let c110 = C22Params::plus_110();
    check_cylinder(
        "C22+ 110 extension",
        &c110.extension.spec(),
        pb::c22::EXTENSION,
        pb::c22::EXTENSION_AREAS,
    );
    // Areas are the circle formulas, not typed numbers.
    assert_close("pi D^2/4", piston_area(0.14), 0.0153938, 1e-7);
    assert_close("annulus", annulus_area(0.12, 0.056), 0.0088468, 1e-7);
}

#[test]
fn total_masses_equal_table_12_and_table_5() {
    let c2 = C2Params::default();
    let c22 = C22Params::default();
    // Defaults: the unstripped CAD masses, the ones Table 10 was computed with (§5.1.4).
    assert_close("C2 total", c2.total_mass(), pb::c2::MASSES.cad_unstripped, 0.05);
    assert_close(
        "C22 total",
        c22.total_mass(),
        pb::c22::MASSES.cad_unstripped,
        0.05,
    );
    // Every Table 12 column (and Table 2/5) by scaling the structure.
    for t in [
        pb::c2::MASSES.without_oil,
        pb::c2::MASSES.cad_unstripped,
        pb::c2::MASSES.cad_stripped,
    ] {
        let mut p = C2Params::default();
        let f = p.scale_structure_to_total(t);
        assert_close("C2 scaled", p.total_mass(), t, 1e-9);
        println!("C2 structure scaled by {f:.4} to {t} kg");
    }
    for t in [
        pb::c22::MASS_100,
        pb::c22::MASSES.without_oil,
        pb::c22::MASSES.cad_unstripped,
        pb::c22::MASSES.cad_stripped,
    ] {
        let mut p = C22Params::default();
        let f = p.scale_structure_to_total(t);
        assert_close("C22 scaled", p.total_mass(), t, 1e-9);
        println!("C22 structure scaled by {f:.4} to {t} kg");
    }
    // Table 5: the C22+ 110 weighs 100 kg more than the C22+ 100 (M2 calibration).
    let d = C22Params::plus_110().total_mass() - c22.total_mass();
    assert_close(
        "C22+ 110 - C22+ 100",
        d,
        pb::c22::MASS_110 - pb::c22::MASS_100,
        0.05,
    );
    // The base is what remains of the Table 12 mass: positive for the
    // unstripped CAD (the basis of the defaults), and similar for both
    // cranes, which share the base (§3.4).
    assert!(c2.base.mass > 100.0 && c22.base.mass > 100.0);
    assert!((c2.base.mass - c22.base.mass).abs() < 0.5 * c2.base.mass.max(c22.base.mass));
    // The cylinders of the C2: 2 tilt + lift + extension; C22: lift, luff, pump, extension.
    let cyl2 = 2.0 * (c2.tilt.tube_mass + c2.tilt.rod_mass)
        + c2.lift.tube_mass
        + c2.lift.rod_mass
        + c2.extension.tube_mass
        + c2.extension.rod_mass;
    assert_close("C2 cylinders", c2.cylinder_mass(), cyl2, 1e-9);
}

/// The defaults are the derivation's numbers (rounded): a drifted default or
/// a changed derivation fails here.
#[test]
fn defaults_equal_the_derivation() {
    let d = derive::c2();
    let p = C2Params::default();
    let m = 1.0e-6; // coordinates and lengths rounded to the micrometre
    let kg = 0.006; // masses to 0.01 kg
    assert_close("P1 y", p.pillar.foot_y, d.p1[1], m);
    assert_close("P2 y", p.pillar.top_y, d.p2[1], m);
    assert_close("tilt base x", p.tilt.base_x, d.tilt_base[0], m);
    assert_close("tilt base y", p.tilt.base_y, d.tilt_base[1], m);
    assert_close("tilt eye y", p.tilt.eye_y, d.tilt_eye[1], m);
    assert_close("tilt l_min", p.tilt.min_length, d.tilt.l_min, m);
    assert_close("lift base y", p.lift.base_y, d.lift_base[1], m);
    assert_close("lift eye x", p.lift.eye_x, d.lift_eye[0], m);
    assert_close("lift eye y", p.lift.eye_y, d.lift_eye[1], m);
    assert_close("lift l_min", p.lift.min_length, d.lift.l_min, m);
    assert_close("ext base x", p.extension.base_x, d.ext_base[0], m);
    assert_close("ext eye x", p.extension.eye_x, d.ext_eye[0], m);
    assert_close("main boom", p.main_boom.length, d.main_len, m);
    assert_close("main cog", p.main_boom.cog, 0.5 * d.main_len, m);
    assert_close("ext1 front", p.ext1.front_retracted, d.ext1_front, m);
    assert_close("ext2 front", p.ext2.front_retracted, d.ext2_front, m);
    assert_close("ext lengths", p.ext1.length, d.ext_len, m);
    assert_close("ext lengths", p.ext2.length, d.ext_len, m);
    assert_close("ext1 cog", p.ext1.cog, 0.5 * d.ext_len, m);
    assert_close("ext2 cog", p.ext2.cog, 0.5 * d.ext_len, m);
    assert_close("pillar cog", p.pillar.cog, 0.5 * dist(d.p1, d.p2), m);
    for (got, want) in [
        p.main_boom.mass,
        p.ext1.mass,
        p.ext2.mass,
        p.pillar.mass,
        p.base.mass,
    ]
    .into_iter()
    .zip(d.masses)
    {
        assert_close("C2 member mass", got, want, kg);
    }
    for (c, dm) in [
        (p.tilt.spec(), d.cylinders[0]),
        (p.lift.spec(), d.cylinders[1]),
        (p.extension.spec(), d.cylinders[2]),
    ] {
        assert_close("tube", c.tube_mass, dm.tube_mass, kg);
        assert_close("rod", c.rod_mass, dm.rod_mass, kg);
        assert_close("tube cog", c.tube_cog, dm.tube_cog, 1e-4);
        assert_close("rod cog", c.rod_cog, dm.rod_cog, 1e-4);
    }

    let d = derive::c22();
    let p = C22Params::default();
    assert_close("P1 y", p.pillar.pivot_y, d.p1[1], m);
    assert_close("lifting boom", p.lifting_boom.length, d.lifting_len, m);
    assert_close("lifting cog", p.lifting_boom.cog, 0.5 * d.lifting_len, m);
    assert_close("luffing boom", p.luffing_boom.length, d.luffing_len, m);
    assert_close("luffing cog", p.luffing_boom.cog, 0.5 * d.luffing_len, m);
    assert_close("extension front", p.extension_boom.front_retracted, d.l2_min, m);
    assert_close("extension length", p.extension_boom.length, d.ext_len, m);
    assert_close("pillar", p.pillar.length, d.pillar_len, m);
    assert_close("pillar cog", p.pillar.cog, 0.5 * d.pillar_len, m);
    assert_close("extension cog", p.extension_boom.cog, 0.5 * d.ext_len, m);
    let pins = [
        p.lift.base_x,
        p.lift.base_y,
        p.lift.eye_x,
        p.lift.eye_y,
        p.luff.base_x,
        p.luff.base_y,
        p.luff.eye_x,
        p.luff.eye_y,
        p.extension.base_x,
        p.extension.base_y,
        p.extension.eye_x,
        p.extension.eye_y,
    ];
    for (got, want) in pins.into_iter().zip(d.pins.iter().flatten().copied()) {
        assert_close("C22 pin", got, want, m);
    }
    assert_eq!(
        [p.pump.base_x, p.pump.base_y, p.pump.eye_x, p.pump.eye_y],
        [p.luff.base_x, p.luff.base_y, p.luff.eye_x, p.luff.eye_y]
    );
    assert_close("lift l_min", p.lift.min_length, d.lift.l_min, m);
    assert_close("luff l_min", p.luff.min_length, d.luff.l_min, m);
    assert_close("pump l_min", p.pump.min_length, d.luff.l_min, m);
    for (got, want) in [
        p.lifting_boom.mass,
        p.luffing_boom.mass,
        p.extension_boom.mass,
        p.pillar.mass,
        p.base.mass,
    ]
    .into_iter()
    .zip(d.masses)
    {
        assert_close("C22 member mass", got, want, kg);
    }
    for (c, dm) in [
        (p.lift.spec(), d.cylinders[0]),
        (p.luff.spec(), d.cylinders[1]),
        (p.pump.spec(), d.cylinders[2]),
        (p.extension.spec(), d.cylinders[3]),
    ] {
        assert_close("tube", c.tube_mass, dm.tube_mass, kg);
        assert_close("rod", c.rod_mass, dm.rod_mass, kg);
        assert_close("tube cog", c.tube_cog, dm.tube_cog, 1e-4);
        assert_close("rod cog", c.rod_cog, dm.rod_cog, 1e-4);
    }
}

#[test]
fn every_parameter_has_a_source_and_a_default_in_range() {
    for e in C2Params::default()
        .entries()
        .into_iter()
        .chain(C22Params::default().entries())
    {
        assert!(!e.info.source.trim().is_empty(), "{} has no source", e.path);
        assert!(!e.info.unit.is_empty(), "{} has no unit", e.path);
        assert!(
            e.value >= e.info.min && e.value <= e.info.max,
            "{} = {} outside its range",
            e.path,
            e.value
        );
    }
    // Paths are dotted and unique.
    let paths: Vec<String> = C2Params::default()
        .entries()
        .into_iter()
        .map(|e| e.path)
        .collect();
    assert!(paths.contains(&"lift.eye_x".to_string()) && paths.contains(&"ext2.chain_ratio".to_string()));
    let mut sorted = paths.clone();
    sorted.sort();
    sorted.dedup();
    assert_eq!(sorted.len(), paths.len());
}

fn c2_extremes(p: &C2Params) -> (C2Pose, C2Pose) {
    let (tlo, thi) = p.tilt_range();
    let (llo, _) = p.lift_range();
    // Start (3, 0): back tilt limit, lift lower limit, retracted (D4, D5).
    let start = C2Pose {
        tilt: thi,
        lift: llo,
        extension: 0.0,
    };
    // Full reach (9.9, 0): forward tilt limit, fully extended.
    let reach = p
        .pose_for_tip(pb::table10::POSITIONS[1], C2Redundancy::ExtensionFirst)
        .unwrap();
    assert_close("full reach tilt at forward limit", reach.tilt, tlo, 5e-5);
    (start, reach)
}

#[test]
fn c2_geometry_reproduces_reach_strokes_and_work_space() {
    let p = C2Params::default();
    // Table 2: 2600 mm height; 4.3 m boom extension stroke = 2 x 2.15 m.
    assert_close(
        "P2 height",
        p.p2(&C2Pose {
            tilt: 0.0,
            lift: 0.0,
            extension: 0.0,
        })[1],
        pb::c2::HEIGHT_FROM_MOUNT,
        1e-12,
    );
    assert_close(
        "tip travel",
        p.tip_distance(p.extension.stroke) - p.tip_distance(0.0),
        pb::c2::BOOM_EXTENSION_STROKE,
        1e-12,
    );
    let (start, reach) = c2_extremes(&p);
    let s = p.tip(&start);
    assert!(dist(s, pb::table9::START) < 1e-4, "start pose tip {s:?}");
    assert_close("full reach extension", reach.extension, p.extension.stroke, 1e-9);
    assert!(dist(p.tip(&reach), pb::table10::POSITIONS[1]) < 1e-4);
    // Nothing beyond (9.9, 0) at y = 0: (9.95, 0) is out of reach.
    for rule in [
        C2Redundancy::ExtensionFirst,
        C2Redundancy::MinExtension,
        C2Redundancy::UprightPillar,
    ] {
        assert!(p.pose_for_tip([9.95, 0.0], rule).is_none());
    }
    // Strokes at the extremes: the start is at tilt full stroke, lift zero
    // stroke, extension zero; full reach at tilt zero, extension full.
    let ss = p.strokes(&start);
    assert_close("start tilt stroke", ss.tilt, p.tilt.stroke, 2e-5);
    assert_close("start lift stroke", ss.lift, 0.0, 2e-5);
    assert_close("start extension stroke", ss.extension, 0.0, 2e-5);
    let sr = p.strokes(&reach);
    assert_close("reach tilt stroke", sr.tilt, 0.0, 2e-5);
    assert_close("reach extension stroke", sr.extension, p.extension.stroke, 2e-5);
    // Every Table 9 and Table 10 point is reachable within the strokes.
    for t in [pb::table9::START, pb::table9::END_6, pb::table9::END_8_5]
        .into_iter()
        .chain(pb::table10::POSITIONS)
    {
        let pose = p
            .pose_for_tip(t, C2Redundancy::ExtensionFirst)
            .unwrap_or_else(|| panic!("{t:?}"));
        assert!(dist(p.tip(&pose), t) < 1e-4 && p.within_limits(&pose));
        let st = p.strokes(&pose);
        for (x, max) in [
            (st.tilt, p.tilt.stroke),
            (st.lift, p.lift.stroke),
            (st.extension, p.extension.stroke),
        ] {
            assert!(x > -1e-6 && x < max + 1e-6, "{t:?}: stroke {x} of {max}");
        }
    }
    // Reach 10 m (Table 2): the largest horizontal reach (boom horizontal,
    // pillar forward, extended) is 10.19 m, 1.9 % above the nominal figure.
    let (tlo, _) = p.tilt_range();
    let flat = C2Pose {
        tilt: tlo,
        lift: -tlo,
        extension: p.extension.stroke,
    };
    assert!(p.within_limits(&flat));
    let r = p.tip(&flat)[0];
    assert!(r > pb::c2::REACH && r < pb::c2::REACH * 1.025, "max reach {r}");
    // Lifting moment 205 kNm (Table 2) = 23.5 MPa x A x largest arm (D2),
    // both for the lift cylinder and for the two tilt cylinders (A5).
    let max_arm = |d: harvester::common::RevoluteDrive, (lo, hi): (f64, f64)| {
        (0..=2000)
            .map(|i| d.moment_arm(lo + (hi - lo) * i as f64 / 2000.0))
            .fold(0.0, f64::max)
    };
    let m_lift = pb::P_MAX * p.lift.spec().area_a() * max_arm(p.lift_drive(), p.lift_range());
    let m_tilt = pb::P_MAX * 2.0 * p.tilt.spec().area_a() * max_arm(p.tilt_drive(), p.tilt_range());
    assert!(
        rel(m_lift, pb::c2::LIFTING_MOMENT).abs() < 1e-4,
        "lift moment {m_lift}"
    );
    assert!(
        rel(m_tilt, pb::c2::LIFTING_MOMENT).abs() < 1e-4,
        "tilt moment {m_tilt}"
    );
    // Equal moment arms at both stroke ends (D1), and no dead centre inside.
    for (d, (lo, hi)) in [(p.lift_drive(), p.lift_range()), (p.tilt_drive(), p.tilt_range())] {
        assert!((d.moment_arm(lo) - d.moment_arm(hi)).abs() < 1e-4);
        assert!((0..=200).all(|i| d.moment_arm(lo + (hi - lo) * i as f64 / 200.0) > 0.3));
    }
    // Extension pulling force 27 kN (Table 2) is the rod-side force at
    // 23.5 MPa halved by the 2:1 chain (28.8 kN, +6.6 %), which supports the
    // chain ratio; 1:1 would be 57.6 kN.
    let pull = pb::P_MAX * p.extension.spec().area_b() / p.ext2.chain_ratio;
    assert!(
        rel(pull, pb::c2::EXTENSION_PULLING_FORCE).abs() < 0.07,
        "pull {pull}"
    );
}

#[test]
fn c2_strokes_and_poses_invert() {
    let p = C2Params::default();
    let (tlo, thi) = p.tilt_range();
    let (llo, lhi) = p.lift_range();
    for i in 0..=10 {
        for j in 0..=10 {
            let f = |a: f64, b: f64, k: usize| a + (b - a) * k as f64 / 10.0;
            let pose = C2Pose {
                tilt: f(tlo, thi, i),
                lift: f(llo, lhi, j),
                extension: f(0.0, 2.15, (i + j) % 11),
            };
            let back = p.pose_from_strokes(&p.strokes(&pose)).unwrap();
            assert!((back.tilt - pose.tilt).abs() < 1e-9 && (back.lift - pose.lift).abs() < 1e-9);
            assert!((back.extension - pose.extension).abs() < 1e-9);
            // Drive lengths agree with the pin positions.
            let l = p.cylinder_lengths(&pose);
            assert!((l.tilt - p.tilt_drive().length(pose.tilt)).abs() < 1e-12);
            assert!((l.lift - p.lift_drive().length(pose.lift)).abs() < 1e-12);
        }
    }
    // Stroke zero and full stroke are the range ends.
    let s0 = p.strokes(
        &p.pose_from_strokes(&harvester::c2::C2Strokes {
            tilt: 0.0,
            lift: 0.0,
            extension: 0.0,
        })
        .unwrap(),
    );
    assert!(s0.tilt.abs() < 1e-9 && s0.lift.abs() < 1e-9 && s0.extension.abs() < 1e-9);
}

#[test]
fn c22_geometry_reproduces_reach_strokes_and_work_space() {
    let p = C22Params::default();
    let (llo, lhi) = p.lift_range();
    let (flo, fhi) = p.luff_range();
    // Full reach (9.9, 0): booms in line, extended, lifting boom at its lower limit (D4).
    let reach = p
        .pose_for_tip(pb::table10::POSITIONS[1], C22Redundancy::MinExtension)
        .unwrap();
    assert_close("reach extension", reach.extension, p.extension.stroke, 1e-6);
    assert_close("reach luff in line", reach.luff, 0.0, 1e-5);
    assert_close("reach lift lower limit", reach.lift, llo, 1e-5);
    assert_close("luff outward limit in line", fhi, 0.0, 1e-5);
    assert!(p.pose_for_tip([9.95, 0.0], C22Redundancy::MaxExtension).is_none());
    // Start (3, 0): retracted, luffing boom at its fold limit (D5).
    let start = p
        .pose_for_tip(pb::table9::START, C22Redundancy::MinExtension)
        .unwrap();
    assert_close("start extension", start.extension, 0.0, 1e-9);
    assert_close("start fold limit", start.luff, flo, 1e-4);
    let ss = p.strokes(&start);
    assert_close("start luff stroke full", ss.luff, p.luff.stroke, 1e-4);
    // Pump and luffing cylinder on the same pins: equal strokes everywhere, as
    // Appendix B's equal initial strokes (0.91139 m both) require.
    for pose in [start, reach] {
        let s = p.strokes(&pose);
        assert!((s.pump - s.luff).abs() < 1e-12);
    }
    for t in [pb::table9::START, pb::table9::END_6, pb::table9::END_8_5]
        .into_iter()
        .chain(pb::table10::POSITIONS)
    {
        let pose = p
            .pose_for_tip(t, C22Redundancy::MinExtension)
            .unwrap_or_else(|| panic!("{t:?}"));
        assert!(dist(p.tip(&pose), t) < 1e-4 && p.within_limits(&pose), "{t:?}");
        // The knuckle is above (or, at full reach, on) the line P1-tip.
        let k = p.knuckle(&pose);
        let (a, b) = (p.p1(), t);
        assert!((b[0] - a[0]) * (k[1] - a[1]) - (b[1] - a[1]) * (k[0] - a[0]) > -1e-4);
    }
    // Reach 10 m / 11 m (Table 5): booms in line and horizontal.
    let flat = C22Pose {
        lift: 0.0,
        luff: 0.0,
        extension: p.extension.stroke,
    };
    let r = p.tip(&flat)[0];
    assert!(
        r > pb::c22::REACH_100 && r < pb::c22::REACH_100 * 1.025,
        "max reach {r}"
    );
    let q = C22Params::plus_110();
    let r = q.tip(&C22Pose {
        lift: 0.0,
        luff: 0.0,
        extension: q.extension.stroke,
    })[0];
    assert!(
        r > pb::c22::REACH_110 && r < pb::c22::REACH_110 * 1.025,
        "C22+ 110 max reach {r}"
    );
    // Lifting torque 215 kNm (Table 5) = 23.5 MPa x A x largest arm (D2).
    let d = p.lift_drive();
    let arm = (0..=2000)
        .map(|i| d.moment_arm(llo + (lhi - llo) * i as f64 / 2000.0))
        .fold(0.0, f64::max);
    let m = pb::P_MAX * p.lift.spec().area_a() * arm;
    assert!(rel(m, pb::c22::LIFTING_TORQUE).abs() < 1e-4, "lifting torque {m}");
    for (d, (lo, hi)) in [(p.lift_drive(), (llo, lhi)), (p.luff_drive(), (flo, fhi))] {
        assert!(
            (d.moment_arm(lo) - d.moment_arm(hi)).abs() < 1e-4,
            "equal end arms"
        );
        assert!((0..=200).all(|i| d.moment_arm(lo + (hi - lo) * i as f64 / 200.0) > 0.25));
    }
    // Extension pulling force 44 kN (Table 5): rod side at 23.5 MPa, direct drive.
    let pull = pb::P_MAX * p.extension.spec().area_b();
    assert!(
        rel(pull, pb::c22::EXTENSION_PULLING_FORCE).abs() < 0.01,
        "pull {pull}"
    );
    // Strokes and poses invert.
    for i in 0..=10 {
        let f = |a: f64, b: f64| a + (b - a) * i as f64 / 10.0;
        let pose = C22Pose {
            lift: f(llo, lhi),
            luff: f(flo, fhi),
            extension: f(0.0, p.extension.stroke),
        };
        let back = p.pose_from_strokes(&p.strokes(&pose)).unwrap();
        assert!((back.lift - pose.lift).abs() < 1e-9 && (back.luff - pose.luff).abs() < 1e-9);
        assert!((back.extension - pose.extension).abs() < 1e-9);
    }
}

/// The parallel function (§2.2.2): with the lift valve closed, a luffing move
/// drives the lift through the pump and the tip moves roughly level.
#[test]
fn c22_parallel_function_keeps_the_tip_level() {
    let p = C22Params::default();
    let k = p.parallel_ratio();
    assert!(
        rel(k, pb::c22::PUMP_AREAS.b / pb::c22::LIFT_AREAS.a).abs() < 1e-3,
        "ratio {k}"
    );
    // The full pump stroke fits in the lift stroke (the pairing's reason, D6).
    assert!(k * p.pump.stroke < p.lift.stroke);
    // Start: luffing in line (zero stroke), lift centred for the coupled sweep.
    let l0 = 0.5 * (p.lift.stroke - k * p.pump.stroke);
    let mut pose = C22Pose {
        lift: p.lift_at_stroke(l0).unwrap(),
        luff: 0.0,
        extension: 0.0,
    };
    let first = p.tip(&pose);
    let (mut ymin, mut ymax) = (first[1], first[1]);
    let n = 200;
    for _ in 0..n {
        pose = p
            .parallel_move(&pose, p.luff.stroke / n as f64)
            .expect("within strokes");
        let t = p.tip(&pose);
        ymin = ymin.min(t[1]);
        ymax = ymax.max(t[1]);
    }
    let last = p.tip(&pose);
    // Without the pump the same luffing sweep would move the tip vertically by:
    let free = |s: f64| {
        p.tip(&C22Pose {
            lift: p.lift_at_stroke(0.4).unwrap(),
            luff: p.luff_at_stroke(s).unwrap(),
            extension: 0.0,
        })[1]
    };
    let free_span = (0..=50)
        .map(|i| free(p.luff.stroke * i as f64 / 50.0))
        .fold(f64::MIN, f64::max)
        - (0..=50)
            .map(|i| free(p.luff.stroke * i as f64 / 50.0))
            .fold(f64::MAX, f64::min);
    println!(
        "parallel sweep: tip ({:.2}, {:.2}) -> ({:.2}, {:.2}), height band {:.3} m; without the pump {:.2} m",
        first[0],
        first[1],
        last[0],
        last[1],
        ymax - ymin,
        free_span
    );
    assert!((last[1] - first[1]).abs() < 1e-3, "ends level (D6)");
    assert!(first[0] - last[0] > 4.0, "the sweep moves the tip in by > 4 m");
    assert!(ymax - ymin < 0.5, "height band {}", ymax - ymin);
    assert!(free_span > 10.0 * (ymax - ymin));
}

/// Table 10: slewing inertia at (5, 0), (9.9, 0), (10, 0.9). Asserts the
/// 10 % band where the derivation reaches it and the orderings the thesis
/// draws its conclusion from (§4.2) everywhere; prints every number.
#[test]
fn slewing_inertia_against_table_10() {
    let c2 = C2Params::default();
    let c22 = C22Params::default();
    let pos = pb::table10::POSITIONS;
    let j2 = |rule| pos.map(|t| c2.slew_inertia(&c2.pose_for_tip(t, rule).unwrap(), 0.0));
    let j22 = |rule| pos.map(|t| c22.slew_inertia(&c22.pose_for_tip(t, rule).unwrap(), 0.0));
    let ours2 = j2(C2Redundancy::ExtensionFirst);
    let ours22 = j22(C22Redundancy::MinExtension);
    println!("Table 10 (kg m^2)    published      ours   rel. error");
    for i in 0..3 {
        println!(
            "C2  ({:>4}, {:>3})   {:>9.1} {:>9.1}   {:+6.1} %",
            pos[i][0],
            pos[i][1],
            pb::table10::C2[i],
            ours2[i],
            100.0 * rel(ours2[i], pb::table10::C2[i])
        );
    }
    for i in 0..3 {
        println!(
            "C22 ({:>4}, {:>3})   {:>9.1} {:>9.1}   {:+6.1} %",
            pos[i][0],
            pos[i][1],
            pb::table10::C22[i],
            ours22[i],
            100.0 * rel(ours22[i], pb::table10::C22[i])
        );
    }
    for (name, v) in [
        ("C2 min-extension", j2(C2Redundancy::MinExtension)),
        ("C2 upright pillar", j2(C2Redundancy::UprightPillar)),
    ] {
        println!("  other rule {name}: {:?}", v.map(|x| x.round()));
    }
    println!(
        "  other rule C22 max-extension: {:?}",
        j22(C22Redundancy::MaxExtension).map(|x| x.round())
    );
    for t in pos {
        let pose = c2.pose_for_tip(t, C2Redundancy::ExtensionFirst).unwrap();
        println!(
            "  C2 {t:?}: {pose:?}\n      {:?}",
            c2.slew_inertia_terms(&pose, 0.0)
        );
        let pose = c22.pose_for_tip(t, C22Redundancy::MinExtension).unwrap();
        println!(
            "  C22 {t:?}: {pose:?}\n      {:?}",
            c22.slew_inertia_terms(&pose, 0.0)
        );
    }
    // C2: within 10 % at all three positions.
    for i in 0..3 {
        assert!(
            rel(ours2[i], pb::table10::C2[i]).abs() < 0.10,
            "C2 at {:?}: {}",
            pos[i],
            ours2[i]
        );
    }
    // C22: within 10 % at full reach (9.9, 0); at (5, 0) and (10, 0.9) the
    // derivation gives 33 % and 19 % more (reported in the README, not tuned).
    assert!(
        rel(ours22[1], pb::table10::C22[1]).abs() < 0.10,
        "C22 at (9.9, 0): {}",
        ours22[1]
    );
    for i in [0, 2] {
        let e = rel(ours22[i], pb::table10::C22[i]);
        assert!(
            e > 0.0 && e < 0.40,
            "C22 at {:?}: {:+.3} (the documented discrepancy changed)",
            pos[i],
            e
        );
    }
    // What the physics does support, as the thesis concludes (§4.2, §5.1.2):
    // the C22 is the heavier to slew near the pillar, the C2 at full reach.
    assert!(ours22[0] > ours2[0] && pb::table10::C22[0] > pb::table10::C2[0]);
    assert!(ours2[1] > ours22[1] && pb::table10::C2[1] > pb::table10::C22[1]);
    assert!(ours2[2] > ours22[2] && pb::table10::C2[2] > pb::table10::C22[2]);
    // Far/near ratio: published C2 4.65, C22 2.56; ours within 20 %.
    let ratio = |a: [f64; 3]| a[1] / a[0];
    assert!(rel(ratio(ours2), ratio(pb::table10::C2)).abs() < 0.20);
    assert!(rel(ratio(ours22), ratio(pb::table10::C22)).abs() < 0.20);
    // A payload adds m x^2.
    let pose = c2.pose_for_tip(pos[1], C2Redundancy::ExtensionFirst).unwrap();
    let with = c2.slew_inertia(&pose, 600.0) - c2.slew_inertia(&pose, 0.0);
    let x = c2.tip(&pose)[0];
    assert_close("payload", with, 600.0 * x * x, 1e-6);
    assert!((x - 9.9).abs() < 1e-4);
}

#[test]
fn appendix_b_initial_strokes_beside_ours() {
    // Appendix B's initial strokes were measured in the CAD models (§3.1.4),
    // in a pose the thesis does not state. Both agree that the extensions
    // start retracted; the rest are printed beside ours at (3, 0).
    let c2 = C2Params::default();
    let s = c2.strokes(
        &c2.pose_for_tip(pb::table9::START, C2Redundancy::ExtensionFirst)
            .unwrap(),
    );
    println!(
        "C2 at (3,0): tilt {:.4} lift {:.4} ext {:.4}; Appendix B {:?}",
        s.tilt,
        s.lift,
        s.extension,
        pb::c2::APPENDIX_B_INITIAL_STROKES
    );
    assert!(s.extension.abs() < 1e-6 && pb::c2::APPENDIX_B_INITIAL_STROKES[2] == 0.0);
    let c22 = C22Params::default();
    let s = c22.strokes(
        &c22.pose_for_tip(pb::table9::START, C22Redundancy::MinExtension)
            .unwrap(),
    );
    println!(
        "C22 at (3,0): lift {:.4} pump {:.4} luff {:.4} ext {:.4}; Appendix B {:?}",
        s.lift,
        s.pump,
        s.luff,
        s.extension,
        pb::c22::APPENDIX_B_INITIAL_STROKES
    );
    assert!(s.extension.abs() < 1e-6 && pb::c22::APPENDIX_B_INITIAL_STROKES[3] == 0.0);
}
