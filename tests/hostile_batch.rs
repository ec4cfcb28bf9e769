//! Hostile input against `run` and `simulate` (issue 7): scenario files,
//! command lines, output paths, part directories and signals, each case
//! through the real binary under memory and time limits (see
//! `common/hostile.rs`). Every example of the issue is one of these cases.
//! `cargo test --release --test hostile_batch -- --nocapture` prints the
//! `HOSTILE | group | ...` table rows quoted in docs/hostile-input.md.

mod common;

use common::hostile::*;
use std::path::Path;
use std::process::Command;
use std::time::{Duration, Instant};

/// The short test scenario (6 s cycles).
fn short_text() -> String {
    std::fs::read_to_string(format!("{}/tests/data/short.toml", env!("CARGO_MANIFEST_DIR"))).unwrap()
}

/// A minimal valid scenario with `extra` appended.
fn scenario(extra: &str) -> String {
    format!("name = \"h\"\nmodel = \"boom\"\ncycles = 2\nseed = 1\n[set]\n\"cycle.move_time\" = 1.0\n\"cycle.hold_time\" = 0.1\n\"cycle.rest_time\" = 0.1\n\"cycle.start_time\" = 0.1\n\"cycle.ramp_time\" = 0.2\n{extra}")
}

fn ok_done(stdout: &str, _: &str) -> Result<(), String> {
    stdout
        .contains("done:")
        .then_some(())
        .ok_or_else(|| format!("no summary: {stdout}"))
}

/// The minimal scenario with its `model = "boom"` line replaced by `line`.
fn with_models(line: &str) -> String {
    scenario("").replace("model = \"boom\"", line)
}

fn run_case(name: &str, toml: &str, words: &[&'static str]) -> Case {
    Case::error(name, &["run", "s.toml", "--quiet", "--out", "r.parquet"], words).file("s.toml", toml)
}

#[test]
fn hostile_scenario_files() {
    let root = scratch("scenario");
    let grid_axis =
        |p: &str| format!("[vary.\"{p}\"]\ndist = \"grid\"\nmin = 0.1\nmax = 0.2\nsteps = 1000000\n");
    let huge_grid = [
        "cylinder.friction.fs",
        "geometry.mass",
        "cylinder.friction.viscous",
        "cbv.psi",
    ]
    .iter()
    .map(|p| grid_axis(p).replace("min = 0.1\nmax = 0.2", "min = 1.0\nmax = 1.05"))
    .collect::<String>();
    let cases = vec![
        run_case(
            "grid product past 2^64",
            &scenario(&huge_grid).replace("cycles = 2\n", ""),
            &["multiply past", "maximum"],
        ),
        run_case(
            "grid steps 1e10",
            &scenario("[vary.\"cbv.psi\"]\ndist = \"grid\"\nmin = 1.0\nmax = 2.0\nsteps = 10000000000\n"),
            &["steps", "maximum"],
        ),
        run_case(
            "wall_time_budget 1e19",
            &scenario("").replace("seed = 1\n", "seed = 1\nwall_time_budget = 1e19\n"),
            &["wall_time_budget"],
        ),
        run_case(
            "wall_time_budget 1e20",
            &scenario("").replace("seed = 1\n", "seed = 1\nwall_time_budget = 1e20\n"),
            &["wall_time_budget"],
        ),
        run_case(
            "wall_time_budget inf",
            &scenario("").replace("seed = 1\n", "seed = 1\nwall_time_budget = inf\n"),
            &["wall_time_budget"],
        ),
        run_case(
            "wall_time_budget nan",
            &scenario("").replace("seed = 1\n", "seed = 1\nwall_time_budget = nan\n"),
            &["wall_time_budget"],
        ),
        run_case(
            "wall_time_budget -1",
            &scenario("").replace("seed = 1\n", "seed = 1\nwall_time_budget = -1.0\n"),
            &["wall_time_budget"],
        ),
        run_case(
            "cycles 1e12 (float)",
            &scenario("").replace("cycles = 2", "cycles = 1e12"),
            &["cycles"],
        ),
        run_case(
            "cycles 10^12 needs --shard",
            &scenario("").replace("cycles = 2", "cycles = 1000000000000"),
            &["--shard", "maximum"],
        ),
        run_case(
            "cycles 2^53 + 1",
            &scenario("").replace("cycles = 2", "cycles = 9007199254740993"),
            &["maximum"],
        ),
        run_case(
            "cycles 0",
            &scenario("").replace("cycles = 2", "cycles = 0"),
            &["cycles", "at least 1"],
        ),
        run_case(
            "cycles -5",
            &scenario("").replace("cycles = 2", "cycles = -5"),
            &["cycles"],
        ),
        run_case(
            "seed -1",
            &scenario("").replace("seed = 1", "seed = -1"),
            &["seed"],
        ),
        run_case(
            "seed 2^64",
            &scenario("").replace("seed = 1", "seed = 18446744073709551616"),
            &["seed"],
        ),
        run_case(
            "weights all zero",
            &scenario("[vary.\"cbv.psi\"]\ndist = \"choice\"\nvalues = [1.0, 2.0]\nweights = [0.0, 0.0]\n"),
            &["weights"],
        ),
        run_case(
            "weights negative",
            &scenario("[vary.\"cbv.psi\"]\ndist = \"choice\"\nvalues = [1.0, 2.0]\nweights = [1.0, -1.0]\n"),
            &["weights"],
        ),
        run_case(
            "weights nan",
            &scenario("[vary.\"cbv.psi\"]\ndist = \"choice\"\nvalues = [1.0, 2.0]\nweights = [nan, 1.0]\n"),
            &["weights"],
        ),
        run_case(
            "weights inf",
            &scenario("[vary.\"cbv.psi\"]\ndist = \"choice\"\nvalues = [1.0, 2.0]\nweights = [inf, 1.0]\n"),
            &["weights"],
        ),
        run_case(
            "weights length",
            &scenario("[vary.\"cbv.psi\"]\ndist = \"choice\"\nvalues = [1.0, 2.0]\nweights = [1.0]\n"),
            &["weights", "entries"],
        ),
        run_case(
            "choice empty",
            &scenario("[vary.\"cbv.psi\"]\ndist = \"choice\"\nvalues = []\n"),
            &["values", "empty"],
        ),
        run_case(
            "choice value out of range",
            &scenario("[vary.\"cbv.psi\"]\ndist = \"choice\"\nvalues = [1.0, 11.0]\n"),
            &["cbv.psi", "range"],
        ),
        run_case(
            "uniform min > max",
            &scenario("[vary.\"cbv.psi\"]\ndist = \"uniform\"\nmin = 3.0\nmax = 2.0\n"),
            &["min", "max"],
        ),
        run_case(
            "uniform bounds 1e308",
            &scenario("[vary.\"cbv.psi\"]\ndist = \"uniform\"\nmin = -1e308\nmax = 1e308\n"),
            &["cbv.psi", "range"],
        ),
        run_case(
            "normal sd negative",
            &scenario("[vary.\"cbv.psi\"]\ndist = \"normal\"\nmean = 3.0\nsd = -1.0\n"),
            &["sd"],
        ),
        run_case(
            "normal sd inf",
            &scenario("[vary.\"cbv.psi\"]\ndist = \"normal\"\nmean = 3.0\nsd = inf\n"),
            &["sd"],
        ),
        run_case(
            "normal far outside its range",
            &scenario("[vary.\"cbv.psi\"]\ndist = \"normal\"\nmean = 1e300\nsd = 1.0\n"),
            &["truncation"],
        ),
        run_case(
            "lognormal median 0",
            &scenario("[vary.\"cbv.psi\"]\ndist = \"lognormal\"\nmedian = 0.0\nsigma = 0.1\n"),
            &["median"],
        ),
        run_case(
            "triangular mode outside",
            &scenario("[vary.\"cbv.psi\"]\ndist = \"triangular\"\nmin = 1.0\nmode = 9.0\nmax = 2.0\n"),
            &["mode"],
        ),
        run_case(
            "grid without values",
            &scenario("[vary.\"cbv.psi\"]\ndist = \"grid\"\n"),
            &["grid"],
        ),
        run_case(
            "grid steps 0",
            &scenario("[vary.\"cbv.psi\"]\ndist = \"grid\"\nmin = 1.0\nmax = 2.0\nsteps = 0\n"),
            &["steps"],
        ),
        run_case(
            "unknown distribution",
            &scenario("[vary.\"cbv.psi\"]\ndist = \"cauchy\"\n"),
            &["cauchy"],
        ),
        run_case(
            "unknown key",
            &scenario("").replace("seed = 1\n", "seed = 1\ncylces = 3\n"),
            &["cylces"],
        ),
        run_case(
            "unknown parameter",
            &scenario("[vary.\"cbv.psy\"]\ndist = \"fixed\"\nvalue = 3.0\n"),
            &["cbv.psy", "did you mean"],
        ),
        run_case("set nan", &scenario("\"cbv.psi\" = nan\n"), &["cbv.psi"]),
        run_case(
            "set out of range",
            &scenario("\"cbv.psi\" = 11.0\n"),
            &["cbv.psi", "range"],
        ),
        run_case(
            "set and vary the same path",
            &scenario("\"cbv.psi\" = 2.0\n[vary.\"cbv.psi\"]\ndist = \"fixed\"\nvalue = 3.0\n"),
            &["both"],
        ),
        run_case(
            "unknown model",
            &scenario("").replace("model = \"boom\"", "model = \"crane9\""),
            &["model", "crane9"],
        ),
        run_case(
            "missing name",
            &scenario("").replace("name = \"h\"\n", ""),
            &["name"],
        ),
        run_case(
            "unknown metric",
            &scenario("").replace("seed = 1\n", "seed = 1\nmetrics = [\"supply_energi\"]\n"),
            &["supply_energi"],
        ),
        run_case(
            "timeseries interval 0",
            &scenario("[timeseries]\ninterval = 0.0\n"),
            &["interval"],
        ),
        run_case(
            "timeseries unknown channel",
            &scenario("[timeseries]\nchannels = [\"p9\"]\n"),
            &["p9"],
        ),
        // Paired multi-model scenarios and presets (issue 8).
        run_case("models = []", &with_models("models = []"), &["models", "empty"]),
        run_case(
            "models lists boom twice",
            &with_models("models = [\"boom\", \"boom\"]"),
            &["models", "boom", "twice"],
        ),
        run_case(
            "models names an unknown model",
            &with_models("models = [\"boom\", \"nosuch\"]"),
            &["models", "nosuch", "known models"],
        ),
        run_case(
            "both model and models",
            &with_models("model = \"boom\"\nmodels = [\"boom\"]"),
            &["both", "model", "models"],
        ),
        run_case("neither model nor models", &with_models(""), &["model", "models"]),
        run_case(
            "models is a string",
            &with_models("models = \"boom\""),
            &["models", "sequence"],
        ),
        run_case(
            "unknown preset",
            &scenario("").replace("seed = 1\n", "seed = 1\npreset = \"nosuch\"\n"),
            &["preset", "nosuch", "boom", "no presets"],
        ),
        run_case(
            "preset is a number",
            &scenario("").replace("seed = 1\n", "seed = 1\npreset = 3\n"),
            &["preset"],
        ),
        Case::ok(
            "models = [\"boom\"] runs like model = \"boom\"",
            &["run", "s.toml", "--quiet", "--out", "r.parquet"],
            ok_done,
        )
        .file("s.toml", with_models("models = [\"boom\"]")),
        run_case("TOML syntax error", "name = \"h\nmodel = boom\n", &["s.toml:"]),
        run_case("empty file", "", &["name"]),
        Case::error("binary garbage", &["run", "s.toml", "--quiet"], &["s.toml"])
            .file("s.toml", [0u8, 159, 146, 150, 255, 0, 1, 2]),
        Case::ok(
            "weights 1e308 each are accepted",
            &["run", "s.toml", "--quiet", "--sample-only", "--out", "r.parquet"],
            ok_done,
        )
        .file(
            "s.toml",
            scenario(
                "[vary.\"cbv.psi\"]\ndist = \"choice\"\nvalues = [1.0, 2.0]\nweights = [1e308, 1e308]\n",
            ),
        ),
        Case::ok(
            "metrics = [] keeps none",
            &["run", "s.toml", "--quiet", "--out", "r.parquet"],
            ok_done,
        )
        .file(
            "s.toml",
            scenario("").replace("seed = 1\n", "seed = 1\nmetrics = []\n"),
        ),
    ];
    run_group("scenario", &root, &cases, &|_| {});
}

#[test]
fn hostile_command_lines() {
    let root = scratch("cli");
    let s = ["run", "s.toml", "--quiet", "--out", "r.parquet"];
    let with = |extra: &[&'static str]| -> Vec<&'static str> { s.iter().chain(extra).copied().collect() };
    let text = scenario("");
    let cases: Vec<Case> = vec![
        Case::error(
            "--jobs 100000",
            &with(&["--jobs", "100000"]),
            &["--jobs", "at most"],
        ),
        Case::error("--jobs 0", &with(&["--jobs", "0"]), &["--jobs"]),
        Case::error("--jobs -1", &with(&["--jobs", "-1"]), &["--jobs"]),
        Case::error("--cycles 0", &with(&["--cycles", "0"]), &["--cycles"]),
        Case::error(
            "--cycles 2^63 --shard 2/2",
            &with(&["--cycles", "9223372036854775808", "--shard", "2/2"]),
            &["--cycles", "maximum"],
        ),
        Case::error(
            "--cycles 2^64",
            &with(&["--cycles", "18446744073709551616"]),
            &["--cycles"],
        ),
        Case::error(
            "--cycles 2e8 needs --shard",
            &with(&["--cycles", "200000000"]),
            &["--shard"],
        ),
        Case::error("--cycles 1e3 (float)", &with(&["--cycles", "1e3"]), &["--cycles"]),
        Case::error("--shard 0/0", &with(&["--shard", "0/0"]), &["--shard"]),
        Case::error("--shard 3/2", &with(&["--shard", "3/2"]), &["--shard"]),
        Case::error("--shard 1/2/3", &with(&["--shard", "1/2/3"]), &["--shard"]),
        Case::error("--shard -1/2", &with(&["--shard", "-1/2"]), &["--shard"]),
        Case::error(
            "--shard 1/99999999999999999999",
            &with(&["--shard", "1/99999999999999999999"]),
            &["--shard"],
        ),
        Case::error(
            "--shard more shards than cycles",
            &with(&["--shard", "1/3"]),
            &["--shard", "empty"],
        ),
        Case::error("--seed -1", &with(&["--seed", "-1"]), &["--seed"]),
        Case::error(
            "--set out of range",
            &with(&["--set", "cbv.psi=11"]),
            &["cbv.psi", "range"],
        ),
        Case::error(
            "--set unknown path",
            &with(&["--set", "nosuch.path=1"]),
            &["nosuch.path"],
        ),
        Case::error("--set without value", &with(&["--set", "cbv.psi"]), &["cbv.psi"]),
        Case::error("--set not a number", &with(&["--set", "cbv.psi=abc"]), &["abc"]),
        Case::error("--set nan", &with(&["--set", "cbv.psi=nan"]), &["cbv.psi"]),
        Case::error("--set empty path", &with(&["--set", "=1"]), &["set"]),
        Case::error(
            "no such scenario",
            &["run", "nosuch.toml", "--quiet"],
            &["nosuch.toml"],
        ),
        Case::error(
            "scenario is a directory",
            &["run", ".", "--quiet"],
            &["no built-in scenario or file"],
        ),
        Case::error("unknown subcommand", &["runn"], &["runn"]),
        Case::error("simulate unknown model", &["simulate", "boon"], &["boon"]),
        Case::error("params unknown model", &["params", "boon"], &["boon"]),
        Case::error(
            "simulate --record-interval 0",
            &["simulate", "boom", "--record-interval", "0", "--out", "t.parquet"],
            &["--record-interval"],
        ),
        Case::error(
            "simulate --record-interval nan",
            &[
                "simulate",
                "boom",
                "--record-interval",
                "nan",
                "--out",
                "t.parquet",
            ],
            &["--record-interval"],
        ),
        Case::error(
            "simulate recording past its memory bound",
            &[
                "simulate",
                "boom",
                "--set",
                "cycle.hold_time=1000",
                "--set",
                "cycle.rest_time=1000",
                "--set",
                "numerics.dt=0.00001",
                "--set",
                "numerics.substeps=1",
                "--record-interval",
                "0.000001",
                "--out",
                "t.parquet",
            ],
            &["recording would exceed"],
        ),
        Case::error(
            "simulate --set out of range",
            &["simulate", "boom", "--set", "cbv.psi=11"],
            &["cbv.psi", "range"],
        ),
        Case::error(
            "run --preset unknown",
            &with(&["--preset", "nosuch"]),
            &["preset", "nosuch", "no presets"],
        ),
        Case::error(
            "run --preset empty",
            &with(&["--preset", ""]),
            &["preset", "no presets"],
        ),
        Case::error(
            "simulate --preset unknown",
            &["simulate", "boom", "--preset", "nosuch"],
            &["preset", "nosuch", "boom"],
        ),
        Case::error("run --preset without a name", &with(&["--preset"]), &["--preset"]),
        // Harvester cranes (issue 8): inputs the parameter ranges allow but
        // the crane cannot do.
        Case::error(
            "c2 tip path outside the work space",
            &["simulate", "c2", "--set", "cycle.end_x=12"],
            &["work space", "cycle.end_x"],
        ),
        Case::error(
            "c22 ramp longer than half the move",
            &["simulate", "c22", "--set", "cycle.ramp_time=5"],
            &["cycle.ramp_time", "cycle.move_time"],
        ),
        Case::error(
            "c22 unknown preset",
            &["simulate", "c22", "--preset", "nosuch"],
            &["preset", "nosuch", "thesis"],
        ),
        Case::error(
            "c2 chain too stiff for the step",
            &[
                "simulate",
                "c2",
                "--set",
                "chain.stiffness=1e9",
                "--set",
                "numerics.dt=5e-3",
            ],
            &["diverged", "numerics.max_pressure"],
        ),
        // cranesim merge (issue 14): inputs that are not shards of one run.
        Case::error(
            "merge a shard that does not exist",
            &["merge", "m.parquet", "nosuch.parquet"],
            &["nosuch.parquet", "cannot open"],
        ),
        Case::error(
            "merge a file that is not Parquet",
            &["merge", "m.parquet", "s.toml"],
            &["s.toml", "not a readable Parquet file"],
        ),
        Case::error(
            "merge into a CSV name",
            &["merge", "m.csv", "s.toml"],
            &["m.csv", ".parquet"],
        ),
        Case::error("merge without shards", &["merge", "m.parquet"], &["SHARDS"]),
        Case::error(
            "--shard auto outside a Slurm array",
            &with(&["--shard", "auto"]),
            &["--shard auto", "SLURM_ARRAY_TASK_ID"],
        ),
        // Knuckle crane (issue 9): the same kind of inputs.
        Case::error(
            "knuckle stroke beyond the cylinder",
            &["simulate", "knuckle", "--set", "cycle.outer_stroke=1.5"],
            &["cycle.outer_stroke", "outer.cylinder.stroke"],
        ),
        Case::error(
            "knuckle start at an end stop",
            &["simulate", "knuckle", "--set", "cycle.inner_stroke=0"],
            &["cycle.inner_stroke", "numerics.dt"],
        ),
        Case::error(
            "knuckle ramp longer than half the retraction",
            &["simulate", "knuckle", "--set", "cycle.ramp_time=20"],
            &["cycle.ramp_time", "cycle.retract_time"],
        ),
        Case::error(
            "knuckle unknown preset",
            &["simulate", "knuckle", "--preset", "stiff"],
            &["preset", "stiff", "calibrated"],
        ),
        Case::ok("--jobs = 4 x cores is allowed", &with(&["--jobs", "2"]), ok_done),
        Case::ok("--shard 2/2 of 2 cycles", &with(&["--shard", "2/2"]), ok_done),
    ]
    .into_iter()
    .map(|c| c.file("s.toml", &text))
    .collect();
    run_group("cli", &root, &cases, &|_| {});
}

#[test]
fn hostile_output_paths() {
    let root = scratch("output");
    // Long enough (5000 cycles, ~20 s on 2 cores) that simulating before
    // checking the output shows as a hang under the 8 s limit.
    let long = ["run", "s.toml", "--quiet", "--cycles", "5000"];
    let with = |extra: &[&'static str]| -> Vec<&'static str> { long.iter().chain(extra).copied().collect() };
    fn make_dir(d: &Path) {
        std::fs::create_dir_all(d.join("existing")).unwrap();
    }
    fn full_disk(d: &Path) {
        // A 64 KiB file system: the first part (75 KB) does not fit.
        std::fs::create_dir_all(d.join("full")).unwrap();
        let ok = Command::new("mount")
            .args(["-t", "tmpfs", "-o", "size=64k", "tmpfs"])
            .arg(d.join("full"))
            .status()
            .is_ok_and(|s| s.success());
        assert!(ok, "the disk-full case needs `mount -t tmpfs` (root)");
    }
    fn parts_is_a_file(d: &Path) {
        std::fs::write(d.join("r.parquet.parts"), "not a directory").unwrap();
    }
    let cases: Vec<Case> = vec![
        Case::error(
            "--out names a directory",
            &with(&["--out", "existing"]),
            &["existing directory"],
        )
        .setup(make_dir),
        Case::error(
            "--out in a missing directory",
            &with(&["--out", "missing/r.parquet"]),
            &["does not exist"],
        ),
        Case::error(
            "--out unwritable",
            &with(&["--out", "/proc/r.parquet"]),
            &["cannot write", "/proc/r.parquet"],
        ),
        Case::error(
            "--timeseries names a directory",
            &with(&["--out", "r.parquet", "--timeseries", "existing"]),
            &["--timeseries", "existing directory"],
        )
        .setup(make_dir),
        Case::error(
            "--timeseries = --out",
            &with(&["--out", "r.parquet", "--timeseries", "r.parquet"]),
            &["different file"],
        ),
        Case::error(
            "--timeseries in a missing directory",
            &with(&["--out", "r.parquet", "--timeseries", "no/t.parquet"]),
            &["--timeseries", "does not exist"],
        ),
        Case::error(
            "OUT.parts is a file",
            &with(&["--out", "r.parquet"]),
            &["not a directory"],
        )
        .setup(parts_is_a_file),
        Case::error(
            "disk full while writing a part",
            &[
                "run",
                "s.toml",
                "--quiet",
                "--cycles",
                "600",
                "--out",
                "full/r.parquet",
            ],
            &["cannot write", "full/r.parquet.parts"],
        )
        .setup(full_disk),
        Case::error(
            "simulate --out names a directory",
            &["simulate", "boom", "--out", "existing"],
            &["existing directory"],
        )
        .setup(make_dir),
        Case::error(
            "simulate --out in a missing directory",
            &["simulate", "boom", "--out", "no/t.parquet"],
            &["does not exist"],
        ),
    ]
    .into_iter()
    .map(|c| c.file("s.toml", short_text()).timeout(8.0))
    .collect();
    let unmount = || {
        for e in std::fs::read_dir(&root).unwrap() {
            let full = e.unwrap().path().join("full");
            if full.exists() {
                let _ = Command::new("umount").arg(&full).status();
            }
        }
    };
    let result = std::panic::catch_unwind(|| run_group("output", &root, &cases, &|_| {}));
    unmount();
    result.unwrap();
}

/// Cycles of the interrupted runs: the first part (256 cycles) is written
/// after ~2 s at `--jobs 1`, and the signal 0.2 s later leaves ~400 cycles
/// to resume (at 1500 the resumes simulated 1200 each, 15 s apiece).
const RUN_CYCLES: &str = "700";

/// Starts `cranesim run s.toml --out r.parquet` with `extra`, and sends
/// `signal` once the first part exists; returns the exit code.
fn interrupt(dir: &Path, extra: &[&str], signal: &str) -> Option<i32> {
    let mut child = Command::new(env!("CARGO_BIN_EXE_cranesim"))
        .args([
            "run",
            "s.toml",
            "--quiet",
            "--cycles",
            RUN_CYCLES,
            "--jobs",
            "1",
            "--out",
            "r.parquet",
        ])
        .args(extra)
        .current_dir(dir)
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap();
    common::signal_after_first_part(child.id(), &dir.join("r.parquet.parts"), 200, signal);
    child.wait().unwrap().code()
}

/// `run` continuing the interrupted run of [`interrupted`] (on every core:
/// `--jobs` is not part of a run's identity).
const RESUME: [&str; 10] = [
    "run",
    "s.toml",
    "--quiet",
    "--cycles",
    RUN_CYCLES,
    "--out",
    "r.parquet",
    "--timeseries",
    "t.parquet",
    "--resume",
];

/// [`RESUME`] with its word `from` replaced by `to`.
fn resume_with(from: &str, to: &'static str) -> Vec<&'static str> {
    RESUME.iter().map(|&a| if a == from { to } else { a }).collect()
}

/// [`RESUME`] without `words`.
fn resume_without(words: &[&str]) -> Vec<&'static str> {
    RESUME.iter().copied().filter(|a| !words.contains(a)).collect()
}

/// An interrupted run in `d` (results and time series), its parts left behind.
fn interrupted(d: &Path) {
    interrupt(d, &["--timeseries", "t.parquet"], "-TERM");
}

#[test]
fn hostile_part_directories() {
    let root = scratch("parts");
    let with =
        |extra: &[&'static str]| -> Vec<&'static str> { RESUME.iter().chain(extra).copied().collect() };
    fn flip_bytes(d: &Path) {
        let p = d.join("r.parquet.parts/part-000000000000.parquet");
        let mut b = std::fs::read(&p).unwrap();
        let mid = b.len() / 2;
        for x in &mut b[mid..mid + 8] {
            *x ^= 0xff;
        }
        std::fs::write(&p, b).unwrap();
    }
    fn foreign_part(d: &Path) {
        let other = d.join("other");
        std::fs::create_dir_all(&other).unwrap();
        std::fs::copy(d.join("s.toml"), other.join("s.toml")).unwrap();
        interrupt(&other, &["--timeseries", "t.parquet", "--seed", "8"], "-TERM");
        let name = "r.parquet.parts/part-000000000000.parquet";
        std::fs::copy(other.join(name), d.join(name)).unwrap();
    }
    fn stray_part(d: &Path) {
        let parts = d.join("r.parquet.parts");
        std::fs::copy(
            parts.join("part-000000000000.parquet"),
            parts.join("part-000000001280.parquet"),
        )
        .unwrap();
    }
    fn stray_file(d: &Path) {
        std::fs::write(d.join("r.parquet.parts/notes.txt"), "mine").unwrap();
    }
    fn no_manifest(d: &Path) {
        std::fs::remove_file(d.join("r.parquet.parts.manifest.json")).unwrap();
    }
    fn bad_manifest(d: &Path) {
        std::fs::write(d.join("r.parquet.parts.manifest.json"), "{\"run_id\": 3").unwrap();
    }
    fn locked(d: &Path) {
        // Another process holds the directory's lock for 30 s.
        Command::new("sh")
            .args(["-c", "flock r.parquet.parts sleep 30 >/dev/null 2>&1 &"])
            .current_dir(d)
            .status()
            .unwrap();
        std::thread::sleep(Duration::from_millis(300));
    }
    let cases: Vec<Case> = vec![
        Case::error(
            "rerun without --resume",
            &resume_without(&["--timeseries", "t.parquet", "--resume"]),
            &["--resume"],
        ),
        Case::error(
            "part with flipped bytes",
            &with(&[]),
            &["corrupted", "part-000000000000.parquet"],
        )
        .setup(flip_bytes),
        Case::error(
            "part from another seed's run",
            &with(&[]),
            &["part-000000000000.parquet"],
        )
        .setup(foreign_part),
        Case::error(
            "stray extra part",
            &with(&[]),
            &["part-000000001280.parquet", "not part of this run"],
        )
        .setup(stray_part),
        Case::error("stray other file", &with(&[]), &["notes.txt"]).setup(stray_file),
        Case::error("manifest missing", &with(&[]), &["manifest"]).setup(no_manifest),
        Case::error("manifest corrupted", &with(&[]), &["corrupted"]).setup(bad_manifest),
        Case::error(
            "--resume with another seed",
            &with(&["--seed", "9"]),
            &["different run", "seed"],
        ),
        Case::error(
            "--resume with another --timeseries path",
            &resume_with("t.parquet", "u.parquet"),
            &["different run", "timeseries"],
        ),
        Case::error(
            "--resume without --timeseries",
            &resume_without(&["--timeseries", "t.parquet"]),
            &["different run", "timeseries"],
        ),
        Case::error(
            "--resume with other cycles",
            &resume_with(RUN_CYCLES, "1600"),
            &["different run", "cycles"],
        ),
        Case::error(
            "another run holds the lock",
            &with(&[]),
            &["another cranesim run"],
        )
        .setup(locked),
    ]
    .into_iter()
    .map(|c| c.file("s.toml", short_text()))
    .collect();
    run_group("parts", &root, &cases, &interrupted);
}

/// The part-directory cases that finish the interrupted run: a test of
/// their own, so that they run beside the refusals above, and on every
/// core (`--jobs` is not part of a run's identity), since each simulates
/// the ~400 cycles left.
#[test]
fn resumed_part_directories_finish() {
    let root = scratch("resumed");
    fn delete_part(d: &Path) {
        std::fs::remove_file(d.join("r.parquet.parts/part-000000000000.parquet")).unwrap();
    }
    fn staged_leftover(d: &Path) {
        std::fs::write(d.join(".r.parquet.parts.staging.parquet.partial"), "half written").unwrap();
    }
    let cases: Vec<Case> = vec![
        Case::ok("a deleted part is simulated again", &RESUME, ok_done).setup(delete_part),
        Case::ok("a staged leftover is removed", &RESUME, ok_done).setup(staged_leftover),
        Case::ok("plain --resume", &RESUME, ok_done),
    ]
    .into_iter()
    .map(|c| c.file("s.toml", short_text()))
    .collect();
    run_group("parts, resumed", &root, &cases, &interrupted);
}

#[test]
fn hostile_signals() {
    let root = scratch("signals");
    std::fs::write(root.join("s.toml"), short_text()).unwrap();
    let mut rows = Vec::new();
    for (signal, code) in [("-INT", 130), ("-TERM", 143)] {
        let d = root.join(signal.trim_start_matches('-'));
        std::fs::create_dir_all(&d).unwrap();
        std::fs::copy(root.join("s.toml"), d.join("s.toml")).unwrap();
        let got = interrupt(&d, &["--timeseries", "t.parquet"], signal);
        rows.push(format!("{signal}: exit {got:?}"));
        assert_eq!(got, Some(code), "{signal} exits with {code}");
        assert!(d.join("r.parquet.parts").is_dir(), "parts kept for --resume");
    }
    // A second signal exits at once, without waiting for the cycles in
    // flight (at dt = 10 us one cycle takes seconds).
    let d = root.join("twice");
    std::fs::create_dir_all(&d).unwrap();
    std::fs::copy(root.join("s.toml"), d.join("s.toml")).unwrap();
    let mut child = Command::new(env!("CARGO_BIN_EXE_cranesim"))
        .args([
            "run",
            "s.toml",
            "--quiet",
            "--cycles",
            "1500",
            "--out",
            "r.parquet",
            "--set",
            "numerics.dt=0.00001",
        ])
        .current_dir(&d)
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap();
    std::thread::sleep(Duration::from_millis(1500));
    for _ in 0..2 {
        common::send_signal(child.id(), "-INT");
        std::thread::sleep(Duration::from_millis(50));
    }
    let t0 = Instant::now();
    let status = child.wait().unwrap();
    assert_eq!(status.code(), Some(130), "second SIGINT exits 130");
    assert!(
        t0.elapsed() < Duration::from_secs(2),
        "second signal exits at once"
    );
    rows.push("second -INT: exit 130 at once".into());
    // Every check above asserts, so reaching here means each case was clean.
    let n = rows.len();
    println!(
        "HOSTILE | signals | {n} tried | {n} clean | 0 panic | 0 abort | 0 hang | 0 wrong | 0 silent ({})",
        rows.join(", ")
    );
}
