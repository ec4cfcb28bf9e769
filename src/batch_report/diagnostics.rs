//! The solver diagnostics (see [`super::classify`]): energy-ledger
//! residuals, coupling errors and the like, with their histograms and
//! statistics and, under `--by`, their differences, below the
//! engineering results: they say whether to trust a run, not how the
//! designs compare.

use super::html::Page;
use super::Context;

/// Appends the section (nothing when the file has no diagnostic metric).
pub fn section(page: &mut Page, cx: &Context) {
    let metrics = cx.metrics_of_kind(false);
    if metrics.is_empty() {
        return;
    }
    page.section("diagnostics", "Solver diagnostics");
    page.note("Checks of the numerics, not results of the crane: near zero when the integration and the hydraulic–multibody coupling are accurate (the physics guard marks a cycle invalid beyond its tolerance).");
    super::distributions::body(page, cx, &metrics, "diagnostic-figs");
    if cx.is_split() {
        super::differences::tables(page, cx, &metrics);
    }
}
