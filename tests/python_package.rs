//! The Python package (issue 14 item 5) against this build's binary:
//! `python/tests/test_cranesim.py` (pytest) compares `cranesim.simulate`,
//! `run`, `merge`, the parameter listings and the error messages with the
//! command line's, and checks that the GIL is released while simulating;
//! `python/tests/test_dask.py` runs `examples/dask/run_shards.py` on a real
//! Dask scheduler with two workers on localhost, one of them killed inside a
//! shard, and compares the merged table with the single-machine run.
//! Needs `pip install ./python pytest "dask[distributed]"` (`scripts/test`
//! does it).

use std::process::Command;

fn python() -> String {
    std::env::var("PYTHON").unwrap_or_else(|_| "python3".into())
}

#[test]
fn python_package_and_dask_driver_give_the_command_line_tables() {
    let root = env!("CARGO_MANIFEST_DIR");
    let check = Command::new(python())
        .args(["-c", "import cranesim, pytest, pyarrow, distributed"])
        .output();
    assert!(
        check.as_ref().is_ok_and(|o| o.status.success()),
        "the Python package is not installed: pip install ./python pytest \"dask[distributed]\" ({})",
        check
            .map(|o| String::from_utf8_lossy(&o.stderr).into_owned())
            .unwrap_or_default()
    );
    let o = Command::new(python())
        .args(["-m", "pytest", "-q", "-p", "no:cacheprovider"])
        .arg(format!("{root}/python/tests"))
        .env("CRANESIM_BIN", env!("CARGO_BIN_EXE_cranesim"))
        .output()
        .unwrap();
    assert!(
        o.status.success(),
        "{}\n{}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    );
}
