//! Plain-text tables for the terminal: columns padded to their widest cell
//! (the first left-aligned, the rest right-aligned), numbers to four
//! significant digits.

/// `v` to four significant digits: fixed notation between 1e-3 and 1e6,
/// scientific outside, `-` for NaN (no value).
pub fn num(v: f64) -> String {
    if v.is_nan() {
        return "-".into();
    }
    if v == 0.0 {
        return "0".into();
    }
    let a = v.abs();
    if !(1e-3..1e6).contains(&a) {
        return format!("{v:.3e}");
    }
    let decimals = (3 - a.log10().floor() as i32).max(0) as usize;
    format!("{v:.decimals$}")
}

/// Renders `header` and `rows` as aligned lines, indented by `indent` spaces.
pub fn render(header: &[String], rows: &[Vec<String>], indent: usize) -> String {
    let mut width: Vec<usize> = header.iter().map(|h| h.chars().count()).collect();
    for r in rows {
        for (w, c) in width.iter_mut().zip(r) {
            *w = (*w).max(c.chars().count());
        }
    }
    let line = |cells: &[String]| {
        let mut s = " ".repeat(indent);
        for (k, (c, w)) in cells.iter().zip(&width).enumerate() {
            let pad = w - c.chars().count();
            if k == 0 {
                s.push_str(c);
                s.push_str(&" ".repeat(pad));
            } else {
                s.push_str("  ");
                s.push_str(&" ".repeat(pad));
                s.push_str(c);
            }
        }
        s.trim_end().to_string() + "\n"
    };
    let mut out = line(header);
    for r in rows {
        out.push_str(&line(r));
    }
    out
}

/// `items` as owned strings (for headers).
pub fn strings(items: &[&str]) -> Vec<String> {
    items.iter().map(|s| s.to_string()).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_keep_four_significant_digits() {
        assert_eq!(num(1234.567), "1235");
        assert_eq!(num(0.012345), "0.01235");
        assert_eq!(num(3.0), "3.000");
        assert_eq!(num(1.5e7), "1.500e7");
        assert_eq!(num(f64::NAN), "-");
        assert_eq!(num(0.0), "0");
    }
}
