//! The README's tables are generated from the code: every parameter with its
//! default and source, the derived quantities, the Table 10 and Table 12
//! comparisons. This test fails when the README and the code disagree; run it
//! with `HARVESTER_README_UPDATE=1` to rewrite the generated sections.

use engine::params::Parameters;
use harvester::c2::{C2Params, C2Redundancy};
use harvester::c22::{C22Params, C22Pose, C22Redundancy};
use harvester::derive;
use harvester::published as pb;
use std::fmt::Write;

fn params_table(prefix: &str, entries: Vec<engine::params::ParamEntry>) -> String {
    let mut s =
        String::from("| path | value | unit | description | source or derivation |\n|---|---|---|---|---|\n");
    for e in entries {
        writeln!(
            s,
            "| `{prefix}.{}` | {} | {} | {} | {} |",
            e.path, e.value, e.info.unit, e.info.doc, e.info.source
        )
        .unwrap();
    }
    s
}

fn deg(x: f64) -> f64 {
    x.to_degrees()
}

fn derived_table() -> String {
    let a = derive::c2();
    let b = derive::c22();
    let p2 = C2Params::default();
    let p22 = C22Params::default();
    let mut s = String::from("| quantity | value | derivation |\n|---|---|---|\n");
    let mut row = |q: &str, v: String, d: &str| writeln!(s, "| {q} | {v} | {d} |").unwrap();
    row(
        "C2 tilt: largest arm r_short",
        format!("{:.4} m", a.tilt.r_short),
        "D2: 205 kNm / (23.5 MPa x 2 x 0.005027 m^2)",
    );
    row(
        "C2 tilt: long arm r_long",
        format!("{:.4} m", a.tilt.r_long),
        "D1: sqrt(r_short^2 + l_min l_max), l = 1.251 / 2.176 m (A3)",
    );
    row(
        "C2 tilt range (pillar from upright, + = back)",
        format!(
            "{:.2} .. {:.2} deg ({:.2} deg)",
            deg(a.tilt_forward),
            deg(a.tilt_back),
            deg(a.tilt.range())
        ),
        "D3 range; D4 placement: (9.9, 0) extended at the forward limit, (3, 0) retracted at the back limit",
    );
    row(
        "C2 tilt arm at both stroke ends",
        format!("{:.4} m", a.tilt.arm_at_length(a.tilt.l_min)),
        "D1",
    );
    row(
        "C2 lift: largest arm r_short",
        format!("{:.4} m", a.lift.r_short),
        "D2: 205 kNm / (23.5 MPa x 0.015394 m^2)",
    );
    row(
        "C2 lift: long arm r_long",
        format!("{:.4} m", a.lift.r_long),
        "D1, l = 1.398 / 2.338 m (A3)",
    );
    row(
        "C2 lift range (boom relative to pillar normal)",
        format!(
            "{:.2} .. {:.2} deg ({:.2} deg)",
            deg(a.lift_low),
            deg(a.lift_high),
            deg(a.lift.range())
        ),
        "D3; D5: lower limit = boom direction at the start (3, 0)",
    );
    row(
        "C2 lift arm at both stroke ends",
        format!("{:.4} m", a.lift.arm_at_length(a.lift.l_min)),
        "D1",
    );
    row(
        "C2 pivot-to-tip length retracted / extended",
        format!("{:.4} / {:.4} m", a.l_min, a.l_max),
        "D4: dist(P2 at the forward limit, (9.9, 0)); minus 4.3 m (Table 2)",
    );
    row(
        "C2 largest horizontal reach",
        format!("{:.3} m", a.max_reach),
        "boom horizontal, pillar forward, extended (Table 2: 10 m)",
    );
    row(
        "C2 extension pulling force, rod side / 2",
        format!(
            "{:.1} kN",
            pb::P_MAX * p2.extension.spec().area_b() / p2.ext2.chain_ratio / 1e3
        ),
        "check of the 2:1 chain against Table 2's 27 kN",
    );
    row(
        "C2 root moments: main boom, ext 1, ext 2, pillar",
        format!(
            "{:.1}, {:.1}, {:.1}, {:.1} kNm",
            a.moments[0] / 1e3,
            a.moments[1] / 1e3,
            a.moments[2] / 1e3,
            a.moments[3] / 1e3
        ),
        "M2: 205 kNm x (distance from the member's exit to the tip) / (P2 to tip) at full extension",
    );
    row(
        "C22 lift: largest arm r_short",
        format!("{:.4} m", b.lift.r_short),
        "D2: 215 kNm / (23.5 MPa x 0.013273 m^2)",
    );
    row(
        "C22 lift: long arm r_long",
        format!("{:.4} m", b.lift.r_long),
        "D1, l = 1.236 / 2.036 m (A3)",
    );
    row(
        "C22 lift range (lifting boom from horizontal)",
        format!(
            "{:.2} .. {:.2} deg ({:.2} deg)",
            deg(b.lift_low),
            deg(b.lift_high),
            deg(b.lift.range())
        ),
        "D3; D4: lower limit = direction P1 -> (9.9, 0)",
    );
    row(
        "C22 lifting boom P1 -> K",
        format!("{:.4} m", b.lifting_len),
        "D6: coupled luffing sweep ends level",
    );
    row(
        "C22 knuckle-to-tip retracted / extended",
        format!("{:.4} / {:.4} m", b.l2_min, b.l2_max),
        "D4: dist(P1, (9.9, 0)) - lifting boom; minus 1.9 m (Table 5)",
    );
    row(
        "C22 largest horizontal reach",
        format!("{:.3} m", b.max_reach),
        "booms in line, horizontal, extended (Table 5: 10 m)",
    );
    row(
        "C22 luffing range (relative to lifting boom)",
        format!("{:.2} .. 0 deg", deg(b.fold)),
        "D5: (3, 0) retracted at the fold limit, lifting boom at the highest such angle",
    );
    row(
        "C22 lifting-boom angle at (3, 0)",
        format!("{:.2} deg", deg(b.start_lift)),
        "D5",
    );
    row(
        "C22 luff: r_short / r_long",
        format!("{:.4} / {:.4} m", b.luff.r_short, b.luff.r_long),
        "D1 with the fold range (equal end arms)",
    );
    row(
        "C22 luff arm at both stroke ends",
        format!("{:.4} m", b.luff.arm_at_length(b.luff.l_min)),
        "D1",
    );
    row(
        "C22 lift arm at both stroke ends",
        format!("{:.4} m", b.lift.arm_at_length(b.lift.l_min)),
        "D1",
    );
    row(
        "C22 parallel ratio (lift stroke per pump stroke)",
        format!("{:.4}", b.parallel_ratio),
        "D6: pump A_B / lift A_A = 0.008847 / 0.013273 (Table 8)",
    );
    // Coupled sweep band, as in the parallel-function test.
    let k = p22.parallel_ratio();
    let l0 = 0.5 * (p22.lift.stroke - k * p22.pump.stroke);
    let mut pose = C22Pose {
        lift: p22.lift_at_stroke(l0).unwrap(),
        luff: 0.0,
        extension: 0.0,
    };
    let first = p22.tip(&pose);
    let (mut lo, mut hi) = (first[1], first[1]);
    for _ in 0..200 {
        pose = p22.parallel_move(&pose, p22.luff.stroke / 200.0).unwrap();
        let t = p22.tip(&pose)[1];
        lo = lo.min(t);
        hi = hi.max(t);
    }
    let last = p22.tip(&pose);
    row(
        "C22 coupled luffing sweep (lift valve closed)",
        format!(
            "tip ({:.2}, {:.2}) -> ({:.2}, {:.2}), height band {:.3} m",
            first[0],
            first[1],
            last[0],
            last[1],
            hi - lo
        ),
        "D6 check: the parallel function keeps the tip within this band",
    );
    row(
        "mass-per-metre coefficient c",
        format!("{:.4} kg/m per (kNm)^(2/3)", b.mass_coefficient),
        "M2 from Table 5 (C22+ 110 - C22+ 100 = 100 kg)",
    );
    row(
        "extension cylinder 2.5 m - 1.9 m stroke",
        format!("{:.2} kg", b.ext_cylinder_delta),
        "M1, part of the 100 kg",
    );
    row(
        "C22 root moments: lifting, luffing, extension, pillar",
        format!(
            "{:.1}, {:.1}, {:.1}, {:.1} kNm",
            b.moments[0] / 1e3,
            b.moments[1] / 1e3,
            b.moments[2] / 1e3,
            b.moments[3] / 1e3
        ),
        "M2: 215 kNm x (distance to the tip) / (P1 to tip), booms in line at full reach",
    );
    row(
        "C22 extension pulling force, rod side",
        format!("{:.1} kN", pb::P_MAX * p22.extension.spec().area_b() / 1e3),
        "check of the direct drive against Table 5's 44 kN",
    );
    s
}

fn table10() -> String {
    let c2 = C2Params::default();
    let c22 = C22Params::default();
    let pos = pb::table10::POSITIONS;
    let mut s = String::from(
        "| crane | tip (x, y) [m] | Table 10 [kg m^2] | ours [kg m^2] | error | pose (default rule) | other rule |\n|---|---|---|---|---|---|---|\n",
    );
    for (i, t) in pos.iter().enumerate() {
        let p = c2.pose_for_tip(*t, C2Redundancy::ExtensionFirst).unwrap();
        let j = c2.slew_inertia(&p, 0.0);
        let alt = |r| c2.slew_inertia(&c2.pose_for_tip(*t, r).unwrap(), 0.0);
        writeln!(
            s,
            "| C2 | ({}, {}) | {:.1} | {:.1} | {:+.1} % | tilt {:.1} deg, lift {:.1} deg, extension {:.3} m | min-extension {:.0}, upright {:.0} |",
            t[0],
            t[1],
            pb::table10::C2[i],
            j,
            100.0 * (j / pb::table10::C2[i] - 1.0),
            p.tilt.to_degrees(),
            p.lift.to_degrees(),
            p.extension,
            alt(C2Redundancy::MinExtension),
            alt(C2Redundancy::UprightPillar)
        )
        .unwrap();
    }
    for (i, t) in pos.iter().enumerate() {
        let p = c22.pose_for_tip(*t, C22Redundancy::MinExtension).unwrap();
        let j = c22.slew_inertia(&p, 0.0);
        let alt = c22.slew_inertia(&c22.pose_for_tip(*t, C22Redundancy::MaxExtension).unwrap(), 0.0);
        writeln!(
            s,
            "| C22 | ({}, {}) | {:.1} | {:.1} | {:+.1} % | lift {:.1} deg, luff {:.1} deg, extension {:.3} m | max-extension {:.0} |",
            t[0],
            t[1],
            pb::table10::C22[i],
            j,
            100.0 * (j / pb::table10::C22[i] - 1.0),
            p.lift.to_degrees(),
            p.luff.to_degrees(),
            p.extension,
            alt
        )
        .unwrap();
    }
    s
}

fn masses() -> String {
    let c2 = C2Params::default();
    let c22 = C22Params::default();
    let mut s = String::from("| body | C2 [kg] | C22 [kg] |\n|---|---|---|\n");
    let mut row = |b: &str, x: String, y: String| writeln!(s, "| {b} | {x} | {y} |").unwrap();
    let f = |x: f64| format!("{x:.2}");
    row("slewing base (M3: the rest)", f(c2.base.mass), f(c22.base.mass));
    row("pillar", f(c2.pillar.mass), f(c22.pillar.mass));
    row(
        "main boom / lifting boom",
        f(c2.main_boom.mass),
        f(c22.lifting_boom.mass),
    );
    row(
        "extension 1 / luffing boom",
        f(c2.ext1.mass),
        f(c22.luffing_boom.mass),
    );
    row(
        "extension 2 / extension",
        f(c2.ext2.mass),
        f(c22.extension_boom.mass),
    );
    row(
        "cylinders (M1)",
        format!("{:.2} (2 tilt, lift, extension)", c2.cylinder_mass()),
        format!("{:.2} (lift, luff, pump, extension)", c22.cylinder_mass()),
    );
    row("**total (default)**", f(c2.total_mass()), f(c22.total_mass()));
    row(
        "Table 12 unstripped (Table 10's basis)",
        f(pb::c2::MASSES.cad_unstripped),
        f(pb::c22::MASSES.cad_unstripped),
    );
    row(
        "Table 12 stripped (the Simulink runs)",
        f(pb::c2::MASSES.cad_stripped),
        f(pb::c22::MASSES.cad_stripped),
    );
    row(
        "Table 12 without oil (Table 2 / Table 5)",
        format!("{:.2}", pb::c2::MASSES.without_oil),
        format!(
            "{:.2} (C22+ 110; C22+ 100: {:.0})",
            pb::c22::MASSES.without_oil,
            pb::c22::MASS_100
        ),
    );
    let rest = |total: f64, p: f64, base: f64| total - (p - base);
    row(
        "base left by the stripped total",
        f(rest(pb::c2::MASSES.cad_stripped, c2.total_mass(), c2.base.mass)),
        f(rest(
            pb::c22::MASSES.cad_stripped,
            c22.total_mass(),
            c22.base.mass,
        )),
    );
    row(
        "base left by the without-oil total",
        f(rest(pb::c2::MASSES.without_oil, c2.total_mass(), c2.base.mass)),
        format!(
            "{} (2900) / {} (2800)",
            f(rest(pb::c22::MASSES.without_oil, c22.total_mass(), c22.base.mass)),
            f(rest(pb::c22::MASS_100, c22.total_mass(), c22.base.mass))
        ),
    );
    row(
        "C22+ 110 total (`C22Params::plus_110`)",
        "-".into(),
        format!(
            "{:.2} (+{:.2}, Table 5: +100)",
            C22Params::plus_110().total_mass(),
            C22Params::plus_110().total_mass() - c22.total_mass()
        ),
    );
    s
}

fn replace_section(text: &str, name: &str, body: &str) -> Result<String, String> {
    let begin = format!("<!-- BEGIN {name} -->\n");
    let end = format!("<!-- END {name} -->");
    let i = text.find(&begin).ok_or(format!("no {begin}"))? + begin.len();
    let j = text[i..].find(&end).ok_or(format!("no {end}"))? + i;
    Ok(format!("{}{}{}", &text[..i], body, &text[j..]))
}

#[test]
fn readme_tables_are_generated_from_the_code() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/README.md");
    let text = std::fs::read_to_string(path).unwrap();
    let mut new = text.clone();
    for (name, body) in [
        ("c2-params", params_table("c2", C2Params::default().entries())),
        ("c22-params", params_table("c22", C22Params::default().entries())),
        ("derived", derived_table()),
        ("table10", table10()),
        ("masses", masses()),
    ] {
        new = replace_section(&new, name, &body).unwrap();
    }
    if std::env::var_os("HARVESTER_README_UPDATE").is_some() {
        std::fs::write(path, &new).unwrap();
    } else if new != text {
        let at = text
            .bytes()
            .zip(new.bytes())
            .position(|(a, b)| a != b)
            .unwrap_or(text.len().min(new.len()));
        panic!(
            "README.md is out of date at byte {at}: run `HARVESTER_README_UPDATE=1 cargo test -p harvester --test readme`\n...{}",
            &new[at.saturating_sub(80)..(at + 200).min(new.len())]
        );
    }
}
