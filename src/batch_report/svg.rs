//! Inline SVG charts for the HTML report: a frame with 1-2-5 ticks and
//! labels, and points, lines and bars in data coordinates. Written here
//! rather than with plotters because a report holds thousands of points:
//! drawn as one path of zero-length round-capped segments per colour they
//! take ~12 bytes each, against ~80 for a `<circle>` element.

use std::fmt::Write;

/// Categorical colours (Tableau 10, then two more), for groups.
pub const PALETTE: [&str; 12] = [
    "#4e79a7", "#f28e2b", "#e15759", "#76b7b2", "#59a14f", "#edc948", "#b07aa1", "#ff9da7", "#9c755f",
    "#bab0ac", "#1b9e77", "#7570b3",
];

/// The colour of group `k`.
pub fn group_colour(k: usize) -> &'static str {
    PALETTE[k % PALETTE.len()]
}

/// Viridis at `t` in 0..=1 (five anchors of matplotlib's map, linearly
/// interpolated): a continuous scale readable in grey and by most
/// colour-blind readers.
pub fn viridis(t: f64) -> String {
    const A: [(f64, f64, f64); 5] = [
        (68.0, 1.0, 84.0),
        (59.0, 82.0, 139.0),
        (33.0, 145.0, 140.0),
        (94.0, 201.0, 98.0),
        (253.0, 231.0, 37.0),
    ];
    let t = if t.is_finite() { t.clamp(0.0, 1.0) } else { 0.0 };
    let s = t * 4.0;
    let k = (s.floor() as usize).min(3);
    let w = s - k as f64;
    let c = |i: usize| -> u8 {
        let (a, b) = (
            [A[k].0, A[k].1, A[k].2][i],
            [A[k + 1].0, A[k + 1].1, A[k + 1].2][i],
        );
        (a + (b - a) * w).round() as u8
    };
    format!("#{:02x}{:02x}{:02x}", c(0), c(1), c(2))
}

/// Tick positions on [lo, hi]: multiples of 1, 2 or 5 × 10^k, about
/// `target` of them.
pub fn nice_ticks(lo: f64, hi: f64, target: usize) -> Vec<f64> {
    if !(lo.is_finite() && hi.is_finite()) || hi <= lo {
        return vec![lo];
    }
    let raw = (hi - lo) / target.max(1) as f64;
    let mag = 10f64.powf(raw.log10().floor());
    let step = [1.0, 2.0, 5.0, 10.0]
        .iter()
        .map(|m| m * mag)
        .find(|s| *s >= raw)
        .unwrap_or(10.0 * mag);
    let first = (lo / step).ceil() as i64;
    let last = (hi / step).floor() as i64;
    (first..=last).map(|i| i as f64 * step).collect()
}

/// A tick label: as few digits as the tick step needs.
fn tick_label(v: f64, step: f64) -> String {
    let decimals = (-step.log10().floor()).max(0.0) as usize;
    let a = v.abs();
    if a != 0.0 && !(1e-3..1e6).contains(&a) {
        format!("{v:.1e}")
    } else {
        format!("{v:.decimals$}")
    }
}

/// Escapes `&`, `<`, `>` and `"` for SVG and HTML text and attributes.
pub fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// [lo, hi] of the finite values of the slices, widened by 4 % (a
/// constant gets ±0.5 or ±5 %).
pub fn range_of<'a>(values: impl IntoIterator<Item = &'a [f64]>) -> (f64, f64) {
    let (lo, hi) = values
        .into_iter()
        .flat_map(|v| v.iter())
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
            (a.min(v), b.max(v))
        });
    if !lo.is_finite() {
        return (0.0, 1.0);
    }
    if hi - lo <= 1e-12 * lo.abs().max(hi.abs()) {
        let pad = if lo == 0.0 { 0.5 } else { 0.05 * lo.abs() };
        return (lo - pad, hi + pad);
    }
    let pad = 0.04 * (hi - lo);
    (lo - pad, hi + pad)
}

/// A chart: the plot area inside margins, data ranges, and the SVG text.
pub struct Chart {
    w: f64,
    h: f64,
    left: f64,
    top: f64,
    right: f64,
    bottom: f64,
    x: (f64, f64),
    y: (f64, f64),
    svg: String,
    /// Whether the y axis has numeric ticks (not for a chart of rows).
    y_ticks: bool,
}

impl Chart {
    /// A `w` × `h` px chart of data ranges `x` and `y`, with its frame,
    /// grid, ticks, axis labels and `title` drawn.
    pub fn new(
        w: f64,
        h: f64,
        x: (f64, f64),
        y: (f64, f64),
        title: &str,
        xlabel: &str,
        ylabel: &str,
    ) -> Chart {
        Chart::framed(w, h, x, y, title, xlabel, ylabel, 58.0, true)
    }

    /// A chart of rows (y = row index, no y ticks) with a left margin of
    /// `left` px for the row labels.
    pub fn rows(w: f64, h: f64, x: (f64, f64), rows: usize, xlabel: &str, left: f64) -> Chart {
        Chart::framed(w, h, x, (0.0, rows as f64), "", xlabel, "", left, false)
    }

    #[allow(clippy::too_many_arguments)]
    fn framed(
        w: f64,
        h: f64,
        x: (f64, f64),
        y: (f64, f64),
        title: &str,
        xlabel: &str,
        ylabel: &str,
        left: f64,
        y_ticks: bool,
    ) -> Chart {
        let mut c = Chart {
            w,
            h,
            left,
            y_ticks,
            top: if title.is_empty() { 8.0 } else { 24.0 },
            right: 10.0,
            bottom: 40.0,
            x,
            y,
            svg: String::new(),
        };
        let _ = write!(
            c.svg,
            r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" viewBox="0 0 {w} {h}" font-family="sans-serif" font-size="11"><rect width="{w}" height="{h}" fill="white"/>"#
        );
        if !title.is_empty() {
            let _ = write!(
                c.svg,
                r#"<text x="{}" y="15" text-anchor="middle" font-size="12" font-weight="bold">{}</text>"#,
                w / 2.0,
                escape(title)
            );
        }
        c.axes(xlabel, ylabel);
        c
    }

    /// Pixel x of data `x`.
    pub fn px(&self, x: f64) -> f64 {
        self.left + (x - self.x.0) / (self.x.1 - self.x.0) * (self.w - self.left - self.right)
    }

    /// Pixel y of data `y`.
    pub fn py(&self, y: f64) -> f64 {
        self.h - self.bottom - (y - self.y.0) / (self.y.1 - self.y.0) * (self.h - self.top - self.bottom)
    }

    fn axes(&mut self, xlabel: &str, ylabel: &str) {
        let (x0, x1, y0, y1) = (self.left, self.w - self.right, self.h - self.bottom, self.top);
        let xt = nice_ticks(self.x.0, self.x.1, ((x1 - x0) / 55.0).max(2.0) as usize);
        let yt = if self.y_ticks {
            nice_ticks(self.y.0, self.y.1, ((y0 - y1) / 28.0).max(2.0) as usize)
        } else {
            Vec::new()
        };
        let step = |t: &[f64]| if t.len() > 1 { t[1] - t[0] } else { 1.0 };
        let (sx, sy) = (step(&xt), step(&yt));
        let mut s = String::new();
        for &t in &xt {
            let p = self.px(t);
            let _ = write!(
                s,
                r##"<line x1="{p:.1}" y1="{y1}" x2="{p:.1}" y2="{y0}" stroke="#e4e4e4"/><text x="{p:.1}" y="{}" text-anchor="middle">{}</text>"##,
                y0 + 13.0,
                tick_label(t, sx)
            );
        }
        for &t in &yt {
            let p = self.py(t);
            let _ = write!(
                s,
                r##"<line x1="{x0}" y1="{p:.1}" x2="{x1}" y2="{p:.1}" stroke="#e4e4e4"/><text x="{}" y="{:.1}" text-anchor="end">{}</text>"##,
                x0 - 4.0,
                p + 4.0,
                tick_label(t, sy)
            );
        }
        let _ = write!(
            s,
            r##"<rect x="{x0}" y="{y1}" width="{}" height="{}" fill="none" stroke="#888"/><text x="{}" y="{}" text-anchor="middle">{}</text><text transform="translate(12 {}) rotate(-90)" text-anchor="middle">{}</text>"##,
            x1 - x0,
            y0 - y1,
            (x0 + x1) / 2.0,
            self.h - 6.0,
            escape(xlabel),
            (y0 + y1) / 2.0,
            escape(ylabel)
        );
        self.svg.push_str(&s);
    }

    /// Points (x_i, y_i) with finite coordinates as dots of `colour`.
    pub fn points(&mut self, x: &[f64], y: &[f64], colour: &str, size: f64) {
        let mut d = String::new();
        for (a, b) in x.iter().zip(y) {
            if a.is_finite() && b.is_finite() {
                let _ = write!(d, "M{:.1} {:.1}h0", self.px(*a), self.py(*b));
            }
        }
        if !d.is_empty() {
            let _ = write!(
                self.svg,
                r#"<path d="{d}" stroke="{colour}" stroke-width="{size}" stroke-linecap="round" stroke-opacity="0.75"/>"#
            );
        }
    }

    /// A line through (x_i, y_i), broken where a value is not finite.
    pub fn line(&mut self, x: &[f64], y: &[f64], colour: &str, width: f64) {
        let mut d = String::new();
        let mut pen_down = false;
        for (a, b) in x.iter().zip(y) {
            if a.is_finite() && b.is_finite() {
                let _ = write!(
                    d,
                    "{}{:.1} {:.1}",
                    if pen_down { "L" } else { "M" },
                    self.px(*a),
                    self.py(*b)
                );
                pen_down = true;
            } else {
                pen_down = false;
            }
        }
        if !d.is_empty() {
            let _ = write!(
                self.svg,
                r#"<path d="{d}" fill="none" stroke="{colour}" stroke-width="{width}" stroke-linejoin="round"/>"#
            );
        }
    }

    /// A histogram outline: bins [edges_k, edges_k+1] of heights `h`,
    /// filled with `fill` opacity (0: outline only).
    pub fn steps(&mut self, edges: &[f64], h: &[f64], colour: &str, fill: f64) {
        let mut d = format!("M{:.1} {:.1}", self.px(edges[0]), self.py(0.0));
        for (k, v) in h.iter().enumerate() {
            let _ = write!(d, "V{:.1}H{:.1}", self.py(*v), self.px(edges[k + 1]));
        }
        let _ = write!(d, "V{:.1}", self.py(0.0));
        let _ = write!(
            self.svg,
            r#"<path d="{d}" fill="{colour}" fill-opacity="{fill}" stroke="{colour}" stroke-width="1.5"/>"#
        );
    }

    /// A horizontal interval [lo, hi] at y with a dot at `mid`.
    pub fn interval(&mut self, lo: f64, mid: f64, hi: f64, y: f64, colour: &str) {
        let (a, b, m, p) = (self.px(lo), self.px(hi), self.px(mid), self.py(y));
        let _ = write!(
            self.svg,
            r#"<path d="M{a:.1} {p:.1}H{b:.1}M{a:.1} {:.1}v6M{b:.1} {:.1}v6" stroke="{colour}" stroke-width="1.5"/><circle cx="{m:.1}" cy="{p:.1}" r="3.5" fill="{colour}"/>"#,
            p - 3.0,
            p - 3.0
        );
    }

    /// A horizontal bar from data x = 0 to `value` at row centre y, `height`
    /// px tall.
    pub fn hbar(&mut self, value: f64, y: f64, height: f64, colour: &str) {
        let (a, b) = (self.px(0.0), self.px(value));
        let _ = write!(
            self.svg,
            r#"<rect x="{:.1}" y="{:.1}" width="{:.1}" height="{height}" fill="{colour}"/>"#,
            a.min(b),
            self.py(y) - height / 2.0,
            (b - a).abs()
        );
    }

    /// A vertical reference line at data x.
    pub fn vline(&mut self, x: f64, colour: &str) {
        let p = self.px(x);
        let _ = write!(
            self.svg,
            r#"<line x1="{p:.1}" y1="{}" x2="{p:.1}" y2="{}" stroke="{colour}" stroke-dasharray="4 3"/>"#,
            self.top,
            self.h - self.bottom
        );
    }

    /// Text at pixel position (x, y).
    pub fn text(&mut self, x: f64, y: f64, anchor: &str, s: &str) {
        let _ = write!(
            self.svg,
            r#"<text x="{x:.1}" y="{y:.1}" text-anchor="{anchor}">{}</text>"#,
            escape(s)
        );
    }

    /// The finished `<svg>` element.
    pub fn finish(mut self) -> String {
        self.svg.push_str("</svg>");
        self.svg
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ticks_are_one_two_five_multiples_inside_the_range() {
        assert_eq!(nice_ticks(0.0, 10.0, 5), vec![0.0, 2.0, 4.0, 6.0, 8.0, 10.0]);
        let t = nice_ticks(1480.0, 5020.0, 4);
        assert_eq!(t, vec![2000.0, 3000.0, 4000.0, 5000.0]);
        // Span 0.044 / 4 = 0.011: the next 1-2-5 step is 0.02.
        let t = nice_ticks(-0.013, 0.031, 4);
        assert_eq!(t, vec![0.0, 0.02]);
        let t = nice_ticks(-0.013, 0.031, 5);
        assert!(t.iter().all(|v| (-0.013..=0.031).contains(v)));
        assert!((t[1] - t[0] - 0.01).abs() < 1e-15, "{t:?}");
    }

    #[test]
    fn data_corners_map_to_the_plot_area() {
        let c = Chart::new(300.0, 200.0, (0.0, 10.0), (-1.0, 1.0), "", "x", "y");
        assert_eq!(c.px(0.0), 58.0);
        assert_eq!(c.px(10.0), 290.0);
        assert_eq!(c.py(-1.0), 160.0);
        assert_eq!(c.py(1.0), 8.0);
    }

    #[test]
    fn text_is_escaped_and_ranges_of_constants_are_not_empty() {
        assert_eq!(escape("<a & \"b\">"), "&lt;a &amp; &quot;b&quot;&gt;");
        let (lo, hi) = range_of([&[3.0, 3.0][..]]);
        assert!(lo < 3.0 && hi > 3.0);
        assert_eq!(range_of([&[f64::NAN][..]]), (0.0, 1.0));
        assert_eq!(viridis(0.0), "#440154");
        assert_eq!(viridis(1.0), "#fde725");
    }
}
