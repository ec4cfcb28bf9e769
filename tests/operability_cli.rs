//! `cranesim operability` (issue 10 item 9) on a real batch: the map's cells
//! hold every ok cycle once, its operable share is the share of rows within
//! the limit, and on a metric the physics ties to one parameter (the boom's
//! hold pressure is the load over the piston area, paper III) the map over
//! that parameter goes from all operable to none; bad requests are refused
//! in one line naming what is wrong.

mod common;

use common::cranesim;
use scenarios::analysis::results_file::ResultsFile;

fn batch(dir: &std::path::Path) -> std::path::PathBuf {
    let out = dir.join("br.parquet");
    let o = cranesim(&[
        "run",
        "boom-robustness",
        "--cycles",
        "40",
        "--out",
        out.to_str().unwrap(),
        "--quiet",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    out
}

#[test]
fn the_map_counts_every_cycle_and_follows_the_load() {
    let dir = std::env::temp_dir().join(format!("cranesim-operability-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let results = batch(&dir);
    let r = ResultsFile::read(&results).unwrap();
    let ok: Vec<usize> = (0..r.status.len()).filter(|&i| r.status[i] == "ok").collect();
    let p2 = &r.metrics.iter().find(|c| c.name == "p2_hold").unwrap().values;
    let mut sorted: Vec<f64> = ok.iter().map(|&i| p2[i]).collect();
    sorted.sort_by(f64::total_cmp);
    let limit = sorted[sorted.len() / 2];
    // The map of p2_hold over load and CBV pilot ratio, written to `out`.
    let map_to = |out: &std::path::Path| -> serde_json::Value {
        let o = cranesim(&[
            "operability",
            results.to_str().unwrap(),
            "--metric",
            "p2_hold",
            "--limit",
            &limit.to_string(),
            "--x",
            "geometry.mass",
            "--y",
            "cbv.psi",
            "--bins",
            "4x3",
            "--out",
            out.to_str().unwrap(),
            "--json",
        ]);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        serde_json::from_slice(&o.stdout).unwrap()
    };
    let svg = dir.join("map.svg");
    let m = map_to(&svg);
    assert_eq!(m["cycles"].as_u64().unwrap() as usize, ok.len());
    let cells = m["cells"].as_array().unwrap();
    assert_eq!(cells.len(), 12);
    let total: u64 = cells.iter().map(|c| c["count"].as_u64().unwrap()).sum();
    assert_eq!(total as usize, ok.len(), "every ok cycle in one cell");
    let within = ok.iter().filter(|&&i| p2[i] <= limit).count() as f64 / ok.len() as f64;
    assert!((m["operable"].as_f64().unwrap() - within).abs() < 1e-12);
    // The lightest quarter of loads holds below the median pressure, the
    // heaviest above it: all operable against none.
    let share = |column: usize| {
        let (mut n, mut okay) = (0.0, 0.0);
        for c in cells.iter().skip(column).step_by(4) {
            let k = c["count"].as_f64().unwrap();
            n += k;
            okay += k * c["operable"].as_f64().unwrap_or(0.0);
        }
        okay / n
    };
    assert_eq!(share(0), 1.0, "lightest loads");
    assert_eq!(share(3), 0.0, "heaviest loads");
    let text = std::fs::read_to_string(&svg).unwrap();
    assert!(
        text.starts_with("<svg") && text.contains("p2_hold"),
        "the SVG map"
    );
    assert_eq!(m["svg"], m["image"]);

    // The same map as a PNG.
    let png = dir.join("map.png");
    let p = map_to(&png);
    assert_eq!(p["cells"], m["cells"], "the PNG maps the same cells");
    assert!(p["svg"].is_null() && p["image"].as_str().unwrap().ends_with("map.png"));
    assert_png_map(&png);

    for (args, needle) in [
        (
            vec!["--metric", "no_such_metric", "--limit", "1"],
            "no column `no_such_metric`",
        ),
        (vec!["--metric", "p2_hold", "--limit", "NaN"], "--limit"),
        (
            vec!["--metric", "p2_hold", "--limit", "1", "--bins", "0x3"],
            "--bins",
        ),
        (
            vec!["--metric", "p2_hold", "--limit", "1", "--where", "cbv.psi"],
            "--where",
        ),
        (
            vec!["--metric", "p2_hold", "--limit", "1", "--where", "cbv.psi=99"],
            "no ok cycle",
        ),
        (
            vec!["--metric", "p2_hold", "--limit", "1", "--out", "map.jpg"],
            "*.svg or *.png",
        ),
    ] {
        let mut a = vec![
            "operability",
            results.to_str().unwrap(),
            "--x",
            "geometry.mass",
            "--y",
            "cbv.psi",
        ];
        a.extend(args);
        let o = cranesim(&a);
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(
            !o.status.success() && err.contains(needle) && err.trim().lines().count() == 1,
            "{a:?}: {err}"
        );
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// The PNG map (issue 10 item 9, "PNG/SVG") is an 820 x 640 image whose
/// pixels carry the drawing: the fill of a cell where every cycle is
/// operable, (100, 195, 100) (`operability::draw_on`'s shade at share 1;
/// the lightest loads' column is such a cell), the cycles' green and red
/// dots, and dark pixels of text in the caption band: the embedded font
/// rasterised (with no font there would be no text, or no image at all).
fn assert_png_map(path: &std::path::Path) {
    let decoder = png::Decoder::new(std::io::BufReader::new(std::fs::File::open(path).unwrap()));
    let mut reader = decoder.read_info().unwrap();
    let mut buf = vec![0; reader.output_buffer_size()];
    let info = reader.next_frame(&mut buf).unwrap();
    assert_eq!((info.width, info.height), (820, 640));
    assert_eq!(info.color_type, png::ColorType::Rgb);
    let px: Vec<[u8; 3]> = buf[..info.buffer_size()]
        .chunks_exact(3)
        .map(|c| [c[0], c[1], c[2]])
        .collect();
    let count = |rgb: [u8; 3]| px.iter().filter(|&&p| p == rgb).count();
    assert!(count([100, 195, 100]) > 1000, "fully operable cells filled");
    assert!(
        count([20, 110, 40]) > 10 && count([200, 30, 30]) > 10,
        "green and red dots"
    );
    let caption_text = px[..820 * 40]
        .iter()
        .filter(|p| p.iter().all(|&c| c < 100))
        .count();
    assert!(
        caption_text > 100,
        "{caption_text} dark pixels in the caption band"
    );
}
