//! The font every plot's text is laid out and drawn with: DejaVu Sans,
//! embedded in the binary (crate `dejavu`) and registered once per process
//! with plotters' ab_glyph backend as "sans-serif", the family every plot
//! names. Embedded because a PNG map rasterises its text and a fresh
//! machine (CI, a cluster node) may have no system fonts; the SVGs' label
//! extents use the same metrics.

use std::sync::Once;

/// Registers the embedded font (idempotent, thread-safe). Every function
/// that draws with plotters calls it first: plotters' ab_glyph backend
/// refuses to lay out text in a family nobody registered.
pub fn register() {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        // The bytes are a font file compiled in, not input: a failure here
        // is a broken build, which `the_embedded_font_is_registered` catches.
        plotters::style::register_font(
            "sans-serif",
            plotters::style::FontStyle::Normal,
            dejavu::sans::regular(),
        )
        .unwrap_or_else(|_| panic!("the embedded DejaVu Sans does not parse"));
    });
}

#[cfg(test)]
mod tests {
    use plotters::style::{FontDesc, FontFamily, FontStyle};

    /// After registration, text in "sans-serif" has a layout whose width
    /// grows with the text (an unregistered family is an error).
    #[test]
    fn the_embedded_font_is_registered() {
        super::register();
        let font = FontDesc::new(FontFamily::SansSerif, 12.0, FontStyle::Normal);
        let short = font.box_size("Hs").expect("laid out");
        let long = font.box_size("Hs [m] and Tp [s]").expect("laid out");
        assert!(short.0 > 5 && long.0 > 4 * short.0, "{short:?} {long:?}");
    }
}
