//! A metric a cycle cannot give (issue 32: tracking errors in open loop, a
//! frequency without ringing) is null with its reason, never NaN under
//! `ok`: in the results file (`undefined_metrics`), in `simulate --json`
//! (`undefined_metrics`) and in `simulate`'s table.

mod common;

use arrow_array::Array;
use common::{cranesim, table};

/// Two knuckle cycles, open and closed loop, on a short sequence: the open
/// one's tracking metrics are null (not NaN) with "open loop" as the
/// reason, the closed one's are values; both rows are ok and name the
/// vessel metrics a fixed base cannot give.
#[test]
fn a_metric_without_a_value_is_null_with_its_reason() {
    let d = std::env::temp_dir().join(format!("cranesim-undefined-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    let scenario = d.join("loops.toml");
    std::fs::write(
        &scenario,
        r#"name = "loops"
model = "knuckle"
cycles = 2
seed = 1

[set]
"cycle.start_time" = 0.5
"cycle.extend_time" = 2.0
"cycle.hold_time" = 1.0
"cycle.retract_time" = 2.0
"cycle.rest_time" = 0.5

[vary."control.mode"]
dist = "grid"
values = [0.0, 1.0]
"#,
    )
    .unwrap();
    let out = d.join("r.parquet");
    let o = cranesim(&[
        "run",
        scenario.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--quiet",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let t = table(&out);
    let col = |name: &str| {
        t.column_by_name(name)
            .unwrap_or_else(|| panic!("no column {name}"))
            .clone()
    };
    let status = col("status");
    let status = status
        .as_any()
        .downcast_ref::<arrow_array::StringArray>()
        .unwrap();
    let mode = col("control.mode");
    let mode = mode.as_any().downcast_ref::<arrow_array::Float64Array>().unwrap();
    let tracking = col("tracking_error_rms");
    let tracking = tracking
        .as_any()
        .downcast_ref::<arrow_array::Float64Array>()
        .unwrap();
    let why = col("undefined_metrics");
    let why = why.as_any().downcast_ref::<arrow_array::StringArray>().unwrap();
    for i in 0..t.num_rows() {
        assert_eq!(status.value(i), "ok");
        let reasons = why.value(i);
        assert!(reasons.contains("base_work: fixed base"), "{reasons}");
        if mode.value(i) < 0.5 {
            assert!(
                tracking.is_null(i),
                "open loop: tracking_error_rms must be null, not {}",
                tracking.value(i)
            );
            assert!(reasons.contains("tracking_error_rms: open loop"), "{reasons}");
        } else {
            assert!(tracking.is_valid(i) && tracking.value(i).is_finite());
            assert!(!reasons.contains("tracking_error_rms"), "{reasons}");
        }
    }
    // No metric column holds a NaN anywhere.
    for f in t.schema().fields() {
        if let Some(a) = t
            .column_by_name(f.name())
            .unwrap()
            .as_any()
            .downcast_ref::<arrow_array::Float64Array>()
        {
            assert!(a.iter().flatten().all(|v| !v.is_nan()), "NaN in {}", f.name());
        }
    }

    let o = cranesim(&[
        "simulate",
        "knuckle",
        "--set",
        "control.mode=0",
        "--set",
        "cycle.extend_time=2",
        "--json",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let json: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert!(json["tracking_error_rms"].is_null());
    let reason = json["undefined_metrics"]["tracking_error_rms"].as_str().unwrap();
    assert!(reason.starts_with("open loop"), "{reason}");
    assert!(json["undefined_metrics"].get("supply_energy").is_none());
    let _ = std::fs::remove_dir_all(&d);
}
