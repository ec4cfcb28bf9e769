//! A real browser for the HTML report tests: headless Chromium (the Debian
//! package `chromium`, installed by `scripts/test`) loads a page, logs its
//! console to stderr, takes a screenshot and dumps the DOM it built.

use std::path::{Path, PathBuf};
use std::process::Command;

/// What Chromium made of a page.
pub struct Rendered {
    /// Console messages (errors, warnings, logs) the page produced.
    pub console: Vec<String>,
    /// The screenshot.
    pub png: PathBuf,
    /// The DOM after loading.
    pub dom: String,
}

/// The Chromium binary; panics with how to install it.
pub fn chromium() -> String {
    for name in ["chromium", "chromium-browser", "google-chrome"] {
        let found = Command::new("sh")
            .args(["-c", &format!("command -v {name}")])
            .output()
            .is_ok_and(|o| o.status.success());
        if found {
            return name.to_string();
        }
    }
    panic!("no Chromium found: run ./scripts/test (it installs the Debian package `chromium`) or `apt-get install chromium`");
}

/// Loads `html` in headless Chromium (a `width` × `height` window, a fresh
/// profile under `dir`): console messages, screenshot, DOM.
pub fn render(html: &Path, dir: &Path, width: u32, height: u32) -> Rendered {
    let url = format!("file://{}", std::fs::canonicalize(html).unwrap().display());
    let png = dir.join(format!("{}.png", html.file_stem().unwrap().to_string_lossy()));
    let common = |profile: &str| -> Vec<String> {
        vec![
            "--headless".into(),
            "--no-sandbox".into(),
            "--disable-gpu".into(),
            "--hide-scrollbars".into(),
            "--no-first-run".into(),
            format!("--user-data-dir={}", dir.join(profile).display()),
        ]
    };
    let mut shot = common("profile-shot");
    shot.extend([
        "--enable-logging=stderr".into(),
        "--v=0".into(),
        format!("--window-size={width},{height}"),
        format!("--screenshot={}", png.display()),
        url.clone(),
    ]);
    let o = Command::new(chromium())
        .args(&shot)
        .output()
        .expect("chromium runs");
    let log = String::from_utf8_lossy(&o.stderr).to_string();
    assert!(png.exists(), "chromium wrote no screenshot:\n{log}");
    let console = log
        .lines()
        .filter(|l| l.contains(":CONSOLE") || l.contains("Uncaught"))
        .map(str::to_string)
        .collect();
    let mut dump = common("profile-dom");
    dump.extend(["--dump-dom".into(), url]);
    let o = Command::new(chromium())
        .args(&dump)
        .output()
        .expect("chromium runs");
    Rendered {
        console,
        png,
        dom: String::from_utf8_lossy(&o.stdout).to_string(),
    }
}

/// Fraction of the screenshot's pixels that are not white, and how many
/// distinct colours it has (Pillow, which matplotlib brings).
pub fn ink(png: &Path) -> (f64, usize) {
    let script = "import sys\nfrom PIL import Image\nim = Image.open(sys.argv[1]).convert('RGB')\npx = list(im.getdata())\nink = sum(1 for p in px if p != (255, 255, 255))\nprint(ink / len(px), len(set(px)))";
    let o = Command::new("python3")
        .args(["-c", script, png.to_str().unwrap()])
        .output()
        .expect("python3 runs");
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let out = String::from_utf8_lossy(&o.stdout).to_string();
    let mut it = out.split_whitespace();
    (
        it.next().unwrap().parse().unwrap(),
        it.next().unwrap().parse().unwrap(),
    )
}
