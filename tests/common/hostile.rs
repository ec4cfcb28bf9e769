//! The hostile-input harness (issue 7): runs the real binary on malformed or
//! extreme input and classifies what happened.
//!
//! Every case expects either a clean error (non-zero exit, stderr one
//! `error: ...` line, possibly followed by `warning:`/hint lines, containing
//! the words that name the cause) or a legitimate success. The binary runs
//! under an address-space limit (so an allocation proportional to a user
//! number aborts instead of swapping) and a wall-time limit (a hang).
//! Outcomes other than the expected one are counted per kind: panic, abort,
//! hang, wrong (an error that does not name the cause, or a success whose
//! check fails) and silent (accepted what should be refused).

#![allow(dead_code)]

use std::io::Read;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// Address-space limit of the binary under test [KiB]: 6 GiB, far above
/// what any legitimate case needs (< 200 MB), far below the machine's 24 GB.
pub const MEMORY_LIMIT_KIB: u64 = 6 * 1024 * 1024;

/// What a case should do.
#[derive(Clone, Debug)]
pub enum Expect {
    /// Fail cleanly; stderr must contain every one of these (case-insensitive).
    Error(Vec<&'static str>),
    /// Succeed; then this check (on stdout, stderr) must hold.
    Ok(fn(&str, &str) -> Result<(), String>),
}

/// One hostile input.
pub struct Case {
    /// Short label for the table.
    pub name: String,
    /// Arguments of `cranesim` (after the binary).
    pub args: Vec<String>,
    /// What it should do.
    pub expect: Expect,
    /// Wall-time limit [s].
    pub timeout: f64,
}

impl Case {
    /// A case expecting a clean error naming `words`.
    pub fn error(name: impl Into<String>, args: &[&str], words: &[&'static str]) -> Case {
        Case {
            name: name.into(),
            args: args.iter().map(|s| s.to_string()).collect(),
            expect: Expect::Error(words.to_vec()),
            timeout: 120.0,
        }
    }

    /// A case expecting success with `check`.
    pub fn ok(name: impl Into<String>, args: &[&str], check: fn(&str, &str) -> Result<(), String>) -> Case {
        Case {
            name: name.into(),
            args: args.iter().map(|s| s.to_string()).collect(),
            expect: Expect::Ok(check),
            timeout: 300.0,
        }
    }
}

/// How a case ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Outcome {
    /// As expected: a clean error naming the cause, or a checked success.
    Clean,
    /// A Rust panic message on stderr.
    Panic,
    /// Killed by a signal (abort on allocation failure, stack overflow, ...).
    Abort,
    /// Did not finish within the time limit.
    Hang,
    /// An error that does not name the cause, or a success whose check fails.
    Wrong,
    /// Accepted an input that should have been refused.
    Silent,
}

/// The result of one case.
pub struct Verdict {
    pub name: String,
    pub outcome: Outcome,
    pub detail: String,
}

/// Runs `cranesim args` in `dir` under the limits; (exit code or None if
/// killed by a signal or timed out, stdout, stderr, timed out).
pub fn run_limited(args: &[String], dir: &Path, timeout: f64) -> (Option<i32>, String, String, bool) {
    let bin = env!("CARGO_BIN_EXE_cranesim");
    let mut cmd = Command::new("sh");
    cmd.arg("-c")
        .arg(format!("ulimit -v {MEMORY_LIMIT_KIB}; exec \"$0\" \"$@\""))
        .arg(bin)
        .args(args)
        .current_dir(dir)
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped());
    let mut child = cmd.spawn().expect("sh runs");
    let mut out = child.stdout.take().expect("piped");
    let mut err = child.stderr.take().expect("piped");
    let t_out = std::thread::spawn(move || {
        let mut s = String::new();
        out.read_to_string(&mut s).ok();
        s
    });
    let t_err = std::thread::spawn(move || {
        let mut s = String::new();
        err.read_to_string(&mut s).ok();
        s
    });
    let start = Instant::now();
    let mut timed_out = false;
    let status = loop {
        if let Some(s) = child.try_wait().expect("wait") {
            break s;
        }
        if start.elapsed() > Duration::from_secs_f64(timeout) {
            child.kill().ok();
            timed_out = true;
            break child.wait().expect("wait");
        }
        std::thread::sleep(Duration::from_millis(20));
    };
    let stdout = t_out.join().unwrap_or_default();
    let stderr = t_err.join().unwrap_or_default();
    (status.code(), stdout, stderr, timed_out)
}

/// Runs one case in `dir` and classifies it.
pub fn classify(case: &Case, dir: &Path) -> Verdict {
    let (code, stdout, stderr, timed_out) = run_limited(&case.args, dir, case.timeout);
    let (outcome, detail) = if timed_out {
        (Outcome::Hang, format!("no exit within {} s", case.timeout))
    } else if stderr.contains("panicked") {
        (Outcome::Panic, first_lines(&stderr))
    } else if code.is_none() || stderr.contains("memory allocation of") {
        (Outcome::Abort, format!("killed by a signal: {}", first_lines(&stderr)))
    } else {
        match (&case.expect, code) {
            (Expect::Error(_), Some(0)) => (Outcome::Silent, format!("exit 0: {}", first_lines(&stdout))),
            (Expect::Error(words), Some(_)) => {
                let lower = stderr.to_lowercase();
                let missing: Vec<&&str> = words.iter().filter(|w| !lower.contains(&w.to_lowercase())).collect();
                let error_lines = stderr.lines().filter(|l| l.starts_with("error")).count();
                if missing.is_empty() && error_lines == 1 {
                    (Outcome::Clean, first_lines(&stderr))
                } else {
                    (
                        Outcome::Wrong,
                        format!("missing {missing:?} ({error_lines} error lines): {}", first_lines(&stderr)),
                    )
                }
            }
            (Expect::Ok(check), Some(0)) => match check(&stdout, &stderr) {
                Ok(()) => (Outcome::Clean, "ok".into()),
                Err(e) => (Outcome::Wrong, e),
            },
            (Expect::Ok(_), Some(c)) => (Outcome::Wrong, format!("exit {c}: {}", first_lines(&stderr))),
            (_, None) => unreachable!("handled above"),
        }
    };
    Verdict {
        name: case.name.clone(),
        outcome,
        detail,
    }
}

fn first_lines(s: &str) -> String {
    s.lines()
        .filter(|l| !l.trim().is_empty())
        .take(2)
        .collect::<Vec<_>>()
        .join(" | ")
        .chars()
        .take(300)
        .collect()
}

/// Runs `cases` (each in a fresh subdirectory of `root` prepared by
/// `prepare`), prints the table row of `group` and every case that was
/// not clean, and panics unless all are clean.
pub fn run_group(group: &str, root: &Path, cases: &[Case], prepare: &dyn Fn(&Path)) {
    let mut verdicts = Vec::new();
    for (i, case) in cases.iter().enumerate() {
        let dir = root.join(format!("case-{i:03}"));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).expect("scratch dir");
        prepare(&dir);
        let v = classify(case, &dir);
        println!("[{group}] {:<48} {:?}: {}", v.name, v.outcome, v.detail);
        verdicts.push(v);
    }
    let count = |o: Outcome| verdicts.iter().filter(|v| v.outcome == o).count();
    println!(
        "HOSTILE | {group} | {} tried | {} clean | {} panic | {} abort | {} hang | {} wrong | {} silent",
        verdicts.len(),
        count(Outcome::Clean),
        count(Outcome::Panic),
        count(Outcome::Abort),
        count(Outcome::Hang),
        count(Outcome::Wrong),
        count(Outcome::Silent)
    );
    let bad: Vec<String> = verdicts
        .iter()
        .filter(|v| v.outcome != Outcome::Clean)
        .map(|v| format!("{}: {:?}: {}", v.name, v.outcome, v.detail))
        .collect();
    assert!(bad.is_empty(), "[{group}] not clean:\n{}", bad.join("\n"));
}

/// A fresh scratch directory for one test.
pub fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("cranesim-hostile-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).expect("scratch dir");
    d
}
