//! The report page: one self-contained HTML file (inline CSS and SVG, no
//! script, no external resource): a headline first (`<header
//! id="headline">`, the title and the findings), sections with a table of
//! contents, and tables.

use super::svg::escape;
use std::fmt::Write;

/// Page style: readable widths, figures in a wrapping grid, compact tables.
const STYLE: &str = "body{font-family:system-ui,sans-serif;margin:0 auto;max-width:1400px;padding:0 18px 40px;color:#222}\
h1{font-size:1.5em}h2{border-bottom:1px solid #ccc;padding-top:10px}h3{font-size:1.05em;margin:14px 0 4px}\
table{border-collapse:collapse;margin:6px 0 12px;font-size:13px}th,td{border:1px solid #ddd;padding:3px 7px;text-align:right}\
th{background:#f4f4f4}td.l,th.l{text-align:left}.figs{display:flex;flex-wrap:wrap;gap:8px}figure{margin:0 0 8px;display:table}\
figcaption{display:table-caption;caption-side:bottom;font-size:12px;color:#555}pre{background:#f7f7f7;padding:8px;overflow-x:auto;font-size:12px}\
.note{color:#555;font-size:13px}.swatch{display:inline-block;width:12px;height:12px;margin-right:5px;vertical-align:middle}\
nav a{margin-right:12px}\
header#headline{background:#f6f8fa;border:1px solid #d0d7de;border-radius:6px;padding:4px 16px 10px;margin:10px 0 12px}\
header#headline h1{margin:8px 0}.counts{display:flex;flex-wrap:wrap;gap:8px;align-items:center;font-size:15px}\
.badge{padding:4px 10px;border-radius:4px;color:#fff;background:#616161}.badge.ok{background:#2e7d32}.badge.failed{background:#c62828}\
.badge.invalid{background:#b26a00}.of{color:#555}.cols{display:flex;flex-wrap:wrap;column-gap:28px;row-gap:0}.cols h3{margin-top:10px}\
ol.influences{margin:4px 0;padding-left:22px;font-size:14px}.warn{color:#c62828;font-weight:bold}";

/// A page being assembled.
pub struct Page {
    title: String,
    headline: String,
    toc: Vec<(String, String)>,
    body: String,
}

impl Page {
    /// An empty page with `title`.
    pub fn new(title: &str) -> Page {
        Page {
            title: title.to_string(),
            headline: String::new(),
            toc: Vec::new(),
            body: String::new(),
        }
    }

    /// Starts section `heading` (anchor `id`, listed in the contents).
    pub fn section(&mut self, id: &str, heading: &str) {
        self.toc.push((id.to_string(), heading.to_string()));
        let _ = writeln!(self.body, "<h2 id=\"{id}\">{}</h2>", escape(heading));
    }

    /// Sets the headline's HTML (already escaped), shown under the title
    /// before the contents and every section.
    pub fn headline(&mut self, html: &str) {
        self.headline = html.to_string();
    }

    /// Appends raw HTML (already escaped).
    pub fn push(&mut self, html: &str) {
        self.body.push_str(html);
    }

    /// Appends a paragraph of plain text.
    pub fn note(&mut self, text: &str) {
        let _ = writeln!(self.body, "<p class=\"note\">{}</p>", escape(text));
    }

    /// The whole document.
    pub fn finish(self) -> String {
        let mut nav = String::new();
        for (id, h) in &self.toc {
            let _ = write!(nav, "<a href=\"#{id}\">{}</a>", escape(h));
        }
        format!(
            "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>{}</title><style>{STYLE}</style></head>\n<body><header id=\"headline\"><h1>{}</h1>\n{}</header><nav>{nav}</nav>\n{}</body></html>\n",
            escape(&self.title),
            escape(&self.title),
            self.headline,
            self.body
        )
    }
}

/// A table cell: HTML content and whether it is text (left-aligned) and
/// an optional inline style (e.g. a background colour).
pub struct Cell {
    html: String,
    text: bool,
    style: Option<String>,
}

impl Cell {
    /// A left-aligned text cell (escaped).
    pub fn text(s: &str) -> Cell {
        Cell {
            html: escape(s),
            text: true,
            style: None,
        }
    }

    /// A right-aligned cell of a number already formatted.
    pub fn num(s: String) -> Cell {
        Cell {
            html: escape(&s),
            text: false,
            style: None,
        }
    }

    /// A cell of raw HTML.
    pub fn html(s: String) -> Cell {
        Cell {
            html: s,
            text: true,
            style: None,
        }
    }

    /// The cell with an inline style.
    pub fn styled(mut self, style: String) -> Cell {
        self.style = Some(style);
        self
    }
}

/// An HTML table of `header` and `rows`.
pub fn table(header: &[&str], rows: Vec<Vec<Cell>>) -> String {
    let mut s = String::from("<table><tr>");
    for (k, h) in header.iter().enumerate() {
        let class = if k == 0 { " class=\"l\"" } else { "" };
        let _ = write!(s, "<th{class}>{}</th>", escape(h));
    }
    s.push_str("</tr>\n");
    for row in rows {
        s.push_str("<tr>");
        for c in row {
            let class = if c.text { " class=\"l\"" } else { "" };
            let style = c.style.map(|st| format!(" style=\"{st}\"")).unwrap_or_default();
            let _ = write!(s, "<td{class}{style}>{}</td>", c.html);
        }
        s.push_str("</tr>\n");
    }
    s.push_str("</table>\n");
    s
}

/// A figure: an SVG element and its caption.
pub fn figure(svg: &str, caption: &str) -> String {
    format!(
        "<figure>{svg}<figcaption>{}</figcaption></figure>\n",
        escape(caption)
    )
}

/// A number to four significant digits (`-` for NaN), as the terminal tables.
pub fn fmt(v: f64) -> String {
    crate::text_table::num(v)
}
