//! Issue 38 item 6: a diagnose channel map that reads two channels from
//! one column (it was accepted, and reported a 15.7 MPa p3 "sensor
//! offset"), and a tolerance naming an unknown channel or path or given
//! twice, are refused before the fit with the field named.

mod common;

use common::{cranesim, scratch_dir};
use std::path::Path;

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

#[test]
fn channel_maps_and_tolerances_that_cannot_be_meant_are_refused() {
    let d = scratch_dir("channel-maps", "refused");
    let data = d.join("m.parquet");
    let o = cranesim(&["measure", "boom", "--out", s(&data)]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let map = |outputs: &str| {
        format!(
            "experiment = \"experiment\"\n[inputs]\nu_ref = {{ column = \"u_ref\", unit = \"-\" }}\n[outputs]\n{outputs}"
        )
    };
    let x = "x = { column = \"x\", unit = \"m\" }\n";
    let cases: Vec<(&str, String, Vec<&str>, Vec<&str>)> = vec![
        (
            "p2 and p3 from one column",
            map(&format!(
                "{x}p2 = {{ column = \"p2\", unit = \"Pa\" }}\np3 = {{ column = \"p2\", unit = \"Pa\" }}\n"
            )),
            vec![],
            vec![
                "map.toml:",
                "output `p3` reads column `p2`, which output `p2` reads too",
            ],
        ),
        (
            "an input and an output from one column",
            map("x = { column = \"u_ref\", unit = \"m\" }\n"),
            vec![],
            vec!["output `x` reads column `u_ref`, which input `u_ref` reads too"],
        ),
        (
            "an output from the time column",
            map("x = { column = \"t\", unit = \"m\" }\n"),
            vec![],
            vec!["output `x` reads column `t`, which time `time` reads too"],
        ),
        (
            "a sensor accuracy of an unknown channel",
            map(x),
            vec!["--tolerance", "offset.p9=1e5"],
            vec![
                "--tolerance offset.p9",
                "`p9` is not an output channel of `boom`",
                "offset.p2",
            ],
        ),
        (
            "a tolerance of an unknown path",
            map(x),
            vec!["--tolerance", "fluid.bulk=5%"],
            vec![
                "--tolerance fluid.bulk",
                "no cause of `boom` frees this parameter",
            ],
        ),
        (
            "a tolerance given twice",
            map(x),
            vec!["--tolerance", "offset.p2=1e5", "--tolerance", "offset.p2=2e5"],
            vec!["--tolerance offset.p2: given twice"],
        ),
    ];
    for (case, text, extra, want) in &cases {
        let m = d.join("map.toml");
        std::fs::write(&m, text).unwrap();
        let mut args = vec![
            "diagnose",
            "--model",
            "boom",
            "--measured",
            s(&data),
            "--map",
            s(&m),
            "--quiet",
        ];
        args.extend(extra.iter().copied());
        let t0 = std::time::Instant::now();
        let o = cranesim(&args);
        let e = String::from_utf8_lossy(&o.stderr).trim().to_string();
        assert_eq!(o.status.code(), Some(1), "{case}: {e}");
        assert!(e.starts_with("error: ") && e.lines().count() == 1, "{case}: {e}");
        for w in want {
            assert!(e.contains(w), "{case}: `{w}` not in {e}");
        }
        assert!(t0.elapsed().as_secs_f64() < 5.0, "{case}: refused before the fit");
    }
}
