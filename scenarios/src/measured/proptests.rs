//! Property-based tests (issue 7) of the channel-map parser and the
//! measured-data reader: arbitrary text, arbitrary numbers (NaN, inf,
//! 1e308, negative, huge timestamps) and arbitrary bytes never panic, and
//! every refusal is one line naming the file. Case counts are modest
//! (`CASES`) so the whole set runs in seconds.

use super::*;
use arrow_array::{ArrayRef, Float64Array, RecordBatch, StringArray};
use proptest::prelude::*;
use std::path::PathBuf;
use std::sync::Arc;

/// Cases per property.
const CASES: u32 = 96;

/// Loads of `csv_arbitrary_numbers` that succeeded: the generator must
/// reach the repair paths, not only the refusals (checked in
/// `csv_arbitrary_numbers_reaches_success`).
static LOADED: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);

fn config() -> ProptestConfig {
    ProptestConfig {
        cases: CASES,
        failure_persistence: None,
        ..ProptestConfig::default()
    }
}

/// The boom's channels with its plausible ranges and sample-step limit.
fn boom() -> ModelChannels {
    ModelChannels::of_model(crate::models::find("boom").unwrap(), &[])
}

/// Channels without ranges (a model that states none).
fn bare() -> ModelChannels {
    ModelChannels::new(
        &[("u_ref", "-")],
        &[("x", "m"), ("p1", "Pa"), ("p2", "Pa"), ("p3", "Pa")],
    )
}

/// A scratch file `name` for this process and property.
fn scratch(name: &str, bytes: &[u8]) -> PathBuf {
    let p = std::env::temp_dir().join(format!("cranesim_prop_{}_{name}", std::process::id()));
    std::fs::write(&p, bytes).unwrap();
    p
}

/// A refusal is one line naming `origin`.
fn one_line_naming(e: &str, origin: &str) -> Result<(), TestCaseError> {
    prop_assert!(!e.contains('\n') && !e.contains('\r'), "not one line: {e:?}");
    prop_assert!(e.contains(origin), "does not name {origin}: {e}");
    Ok(())
}

/// A loaded set is sound: per experiment finite, strictly increasing,
/// uniform time; finite values of the time's length; a mask as long; and
/// the resampling bound held.
fn sound(set: &MeasuredSet, rows: usize) -> Result<(), TestCaseError> {
    for e in &set.experiments {
        let n = e.time.len();
        prop_assert!(n >= 2);
        prop_assert!(n as f64 <= MAX_RESAMPLE_GROWTH * rows as f64 + 1.0);
        prop_assert!(e.time.iter().all(|t| t.is_finite()));
        prop_assert!(e.time.windows(2).all(|w| w[1] > w[0]));
        prop_assert_eq!(e.mask.len(), n);
        for (_, v) in e.inputs.iter().chain(&e.outputs) {
            prop_assert_eq!(v.len(), n);
            prop_assert!(v.iter().all(|x| x.is_finite()), "non-finite value in {}", e.name);
        }
    }
    Ok(())
}

/// A special value for a cell: extreme, non-finite or negative.
fn special() -> impl Strategy<Value = f64> {
    prop_oneof![
        4 => Just(f64::NAN),
        1 => Just(f64::INFINITY),
        1 => Just(f64::NEG_INFINITY),
        1 => Just(1e308),
        1 => Just(-1e308),
        2 => Just(1e200),
        1 => Just(5e-324),
        1 => Just(-1.0e4),
        2 => Just(0.0),
        1 => any::<f64>(),
    ]
}

/// A cell's disturbance: a special value with probability `rate`.
fn disturbance(rate: f64) -> impl Strategy<Value = Option<f64>> {
    proptest::option::weighted(rate, special())
}

/// A time column: a start (possibly huge or negative), a step (possibly
/// tiny or huge) and with probability `rate` per row a disturbance (a
/// jump that shifts the later rows, a repeat, a step back, NaN, inf).
fn time_column(rows: usize, rate: f64) -> impl Strategy<Value = Vec<f64>> {
    let jolt = prop_oneof![
        Just(f64::NAN),
        Just(1e5),
        Just(0.5),
        Just(-1.0),
        Just(-1e-3),
        Just(f64::INFINITY)
    ];
    (
        prop_oneof![8 => Just(0.0), 1 => -1e9..1e9f64, 1 => Just(1e15), 1 => Just(1e300), 1 => Just(-1e308)],
        prop_oneof![12 => Just(0.01), 2 => 1e-9..0.2f64, 1 => Just(1e5), 1 => Just(1e306)],
        proptest::collection::vec(proptest::option::weighted(rate, jolt), rows),
    )
        .prop_map(|(t0, dt, jolts): (f64, f64, Vec<Option<f64>>)| {
            let mut shift = 0.0;
            jolts
                .iter()
                .enumerate()
                .map(|(i, j)| {
                    let t = t0 + i as f64 * dt + shift;
                    match j {
                        Some(j) if j.is_finite() && *j > 0.0 => {
                            shift += j;
                            t + j
                        }
                        Some(j) => t + j,
                        None => t,
                    }
                })
                .collect()
        })
}

/// A CSV file `t,experiment,u_ref,x,p2` (command in -, stroke in mm,
/// pressure in bar: smooth plausible signals with noise) of `rows` rows in
/// up to two experiments; with a per-file rate (~none, rare, frequent) a
/// cell holds a special value, a time is disturbed, an experiment name is
/// empty or repeated.
fn measured_csv() -> impl Strategy<Value = (String, usize)> {
    (
        prop_oneof![1 => 0usize..20, 6 => 20usize..120],
        prop_oneof![2 => Just(1e-9), 2 => Just(0.004), 1 => Just(0.05)],
    )
        .prop_flat_map(|(rows, rate)| {
            (
                time_column(rows, rate),
                prop_oneof![3 => Just(rows), 1 => Just(rows / 2), 1 => 0..=rows],
                proptest::collection::vec(
                    (
                        proptest::option::weighted(rate, prop_oneof![Just(""), Just("a")]),
                        disturbance(rate),
                        disturbance(rate),
                        disturbance(rate),
                        -1.0..1.0f64,
                    ),
                    rows,
                ),
            )
                .prop_map(move |(t, split, cells)| {
                    let mut s = String::from("t,experiment,u_ref,x,p2\n");
                    for (i, (t, (name, du, dx, dp, noise))) in t.iter().zip(cells).enumerate() {
                        let e = name.unwrap_or(if i < split { "a" } else { "b" });
                        let phase = i as f64 * 0.2;
                        let u = du.unwrap_or(0.5 * phase.sin());
                        let x = dx.unwrap_or(500.0 + 300.0 * phase.sin() + 0.1 * noise);
                        let p = dp.unwrap_or(150.0 + 20.0 * phase.cos() + 0.25 * noise);
                        s.push_str(&format!("{t},{e},{u},{x},{p}\n"));
                    }
                    (s, rows)
                })
        })
}

/// Channel-map text assembled from plausible and hostile pieces.
fn channel_map_text() -> impl Strategy<Value = String> {
    let name = prop_oneof![
        Just("u_ref".to_string()),
        Just("x".to_string()),
        Just("p2".to_string()),
        Just("nosuch".to_string()),
        "[a-z_]{1,8}",
        ".{0,6}",
    ];
    let unit = prop_oneof![
        Just("-".to_string()),
        Just("m".to_string()),
        Just("mm".to_string()),
        Just("bar".to_string()),
        Just("Pa".to_string()),
        Just("BAR".to_string()),
        ".{0,4}",
    ];
    let column = prop_oneof![Just("x".to_string()), ".{0,8}"];
    let number = prop_oneof![
        Just("2.0".to_string()),
        Just("nan".to_string()),
        Just("inf".to_string()),
        Just("-1".to_string()),
        Just("1e308".to_string()),
        Just("\"2\"".to_string()),
        "[0-9.e+-]{1,6}",
    ];
    let policy = prop_oneof![
        Just("error".to_string()),
        Just("mask".to_string()),
        Just("interpolate".to_string()),
        ".{0,6}",
    ];
    (
        proptest::collection::vec((name.clone(), column.clone(), unit.clone()), 0..3),
        proptest::collection::vec((name, column, unit), 0..3),
        number,
        policy.clone(),
        policy,
        any::<bool>(),
    )
        .prop_map(|(inputs, outputs, min, gaps, outliers, time)| {
            let q = |s: &str| format!("{s:?}");
            let mut t = String::new();
            if time {
                t.push_str("time = { column = \"t\", unit = \"ms\" }\nexperiment = \"experiment\"\n");
            }
            for (table, list) in [("inputs", &inputs), ("outputs", &outputs)] {
                t.push_str(&format!("[{table}]\n"));
                for (n, c, u) in list {
                    t.push_str(&format!("{} = {{ column = {}, unit = {} }}\n", q(n), q(c), q(u)));
                }
            }
            t.push_str(&format!(
                "[options]\nmin_duration = {min}\ngaps = {}\noutliers = {}\n",
                q(&gaps),
                q(&outliers)
            ));
            t
        })
}

proptest! {
    #![proptest_config(config())]

    /// Arbitrary text as a channel map: Ok or a one-line refusal naming it.
    #[test]
    fn channel_map_arbitrary_text(text in "(?s).{0,300}") {
        if let Err(e) = parse_channel_map(&text, "prop.toml") {
            one_line_naming(&e, "prop.toml")?;
        }
    }

    /// Assembled channel maps (hostile names, units, numbers, policies):
    /// Ok (then every field is sound) or a one-line refusal; checking a
    /// parsed map against the model never panics either.
    #[test]
    fn channel_map_assembled(text in channel_map_text()) {
        match parse_channel_map(&text, "prop.toml") {
            Ok(m) => {
                prop_assert!(m.min_duration.is_finite() && m.min_duration >= 0.0);
                prop_assert!(m.channels().all(|c| !c.column.is_empty()));
                // An omitted [inputs] or [outputs] table is filled in from
                // the columns named like the model's (or refused).
                let columns = ["t".to_string(), "u_ref".into(), "x".into()];
                let completed = complete_from_columns(&m, &columns, &boom());
                if let Ok(full) = &completed {
                    prop_assert!(!full.inputs.is_empty() && !full.outputs.is_empty());
                }
                for e in [completed.err(), check_channel_map(&m, &boom()).err()].into_iter().flatten() {
                    prop_assert!(!e.contains('\n'), "{e}");
                }
            }
            Err(e) => one_line_naming(&e, "prop.toml")?,
        }
    }

    /// Arbitrary text as a CSV file: Ok or a one-line refusal naming it.
    #[test]
    fn csv_arbitrary_text(text in "(?s).{0,400}") {
        let p = scratch("arbitrary.csv", text.as_bytes());
        let file = p.display().to_string();
        for model in [boom(), bare()] {
            match load_measured(&p, None, &model) {
                Ok(set) => sound(&set, text.lines().count())?,
                Err(e) => one_line_naming(&e, &file)?,
            }
        }
    }

    /// CSV files of arbitrary numbers (NaN, inf, 1e308, negative, huge
    /// timestamps) under every gap and outlier policy: Ok and sound, or a
    /// one-line refusal naming the file.
    fn csv_arbitrary_numbers(
        (text, rows) in measured_csv(),
        gaps in prop_oneof![Just("error"), Just("interpolate"), Just("mask")],
        outliers in prop_oneof![Just("error"), Just("mask")],
        min_duration in prop_oneof![Just(0.0), Just(0.1), Just(2.0)],
    ) {
        let p = scratch("numbers.csv", text.as_bytes());
        let file = p.display().to_string();
        let map = parse_channel_map(
            &format!(
                "experiment = \"experiment\"\n[inputs]\nu_ref = {{ column = \"u_ref\", unit = \"-\" }}\n[outputs]\nx = {{ column = \"x\", unit = \"mm\" }}\np2 = {{ column = \"p2\", unit = \"bar\" }}\n[options]\ngaps = \"{gaps}\"\noutliers = \"{outliers}\"\nmin_duration = {min_duration}\n"
            ),
            "map.toml",
        )
        .unwrap();
        for model in [boom(), bare()] {
            for m in [Some(&map), None] {
                match load_measured(&p, m, &model) {
                    Ok(set) => {
                        sound(&set, rows)?;
                        LOADED.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                    }
                    Err(e) => one_line_naming(&e, &file)?,
                }
            }
        }
    }

    /// Parquet files of arbitrary numbers in the model's column names, an
    /// experiment column of arbitrary text (line breaks included) and an
    /// extra column of an arbitrary name: Ok and sound with one-line
    /// warnings, or a one-line refusal naming the file.
    #[test]
    fn parquet_arbitrary_columns(
        (t, u, x, p) in (1usize..60).prop_flat_map(|n| {
            let col = || proptest::collection::vec(prop_oneof![4 => -1.0..1.0f64, 1 => special()], n);
            (time_column(n, 0.02), col(), col(), col())
        }),
        names in proptest::collection::vec("(?s).{0,4}", 1..3),
        extra in "(?s).{1,6}",
    ) {
        let n = t.len();
        let exp: Vec<&str> = (0..n).map(|i| names[i * names.len() / n].as_str()).collect();
        let extra = if ["t", "experiment", "u_ref", "x", "p2"].contains(&extra.as_str()) { "extra".to_string() } else { extra };
        let cols: Vec<(&str, ArrayRef)> = vec![
            ("t", Arc::new(Float64Array::from(t))),
            ("experiment", Arc::new(StringArray::from(exp))),
            ("u_ref", Arc::new(Float64Array::from(u.clone()))),
            ("x", Arc::new(Float64Array::from(x))),
            ("p2", Arc::new(Float64Array::from(p.iter().map(|v| 1.5e7 + 1e6 * v).collect::<Vec<_>>()))),
            (extra.as_str(), Arc::new(Float64Array::from(u))),
        ];
        let batch = RecordBatch::try_from_iter(cols).unwrap();
        let path = std::env::temp_dir().join(format!("cranesim_prop_{}_columns.parquet", std::process::id()));
        let mut w = parquet::arrow::ArrowWriter::try_new(std::fs::File::create(&path).unwrap(), batch.schema(), None).unwrap();
        w.write(&batch).unwrap();
        w.close().unwrap();
        let file = path.display().to_string();
        for model in [boom(), bare()] {
            match load_measured(&path, None, &model) {
                Ok(set) => {
                    sound(&set, n)?;
                    for w in &set.warnings {
                        prop_assert!(!w.contains('\n') && !w.contains('\r'), "warning not one line: {w:?}");
                    }
                }
                Err(e) => one_line_naming(&e, &file)?,
            }
        }
    }

    /// Arbitrary bytes as a Parquet or CSV file: a one-line refusal (or,
    /// for bytes that happen to be valid, a sound set).
    #[test]
    fn arbitrary_bytes(bytes in proptest::collection::vec(any::<u8>(), 0..600), parquet in any::<bool>()) {
        let mut bytes = bytes;
        if parquet && bytes.len() > 8 {
            // Give the reader a Parquet magic at both ends to get past the first check.
            bytes[..4].copy_from_slice(b"PAR1");
            let n = bytes.len();
            bytes[n - 4..].copy_from_slice(b"PAR1");
        }
        let p = scratch(if parquet { "bytes.parquet" } else { "bytes.csv" }, &bytes);
        let file = p.display().to_string();
        match load_measured(&p, None, &boom()) {
            Ok(set) => sound(&set, bytes.len())?,
            Err(e) => one_line_naming(&e, &file)?,
        }
    }
}

/// The arbitrary-number property reaches accepted files too (a generator
/// that only produced refusals would test little): run it and count.
#[test]
fn csv_arbitrary_numbers_reaches_success() {
    csv_arbitrary_numbers();
    let ok = LOADED.load(std::sync::atomic::Ordering::Relaxed);
    assert!(
        ok >= CASES as usize / 4,
        "only {ok} of {} loads succeeded",
        4 * CASES
    );
}
