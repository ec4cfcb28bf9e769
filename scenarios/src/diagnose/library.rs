//! The library of causes one diagnosis fits: the model's causes, with the
//! user's tolerances (`--tolerance`), and a known setting of every
//! experiment turned into a common deviation from its known values.

use super::evaluate::{self, Evaluator};
use super::DiagnoseOptions;
use engine::identify::cause::{Cause, Tolerance};
use engine::sim::Model;

/// The causes with every parameter that is a known setting of all
/// experiments turned into a common deviation from the known values
/// (issue 11 item 3): a factor (no effect 1; bounds and tolerance divided
/// by the nominal value) or, for a known 0, an offset.
pub(crate) fn as_deviations(mut causes: Vec<Cause>, ev: &Evaluator) -> Vec<Cause> {
    for p in causes.iter_mut().flat_map(|c| c.params.iter_mut()) {
        if ev.deviation(p.path) == Some(evaluate::Deviation::Scale) {
            let n = p.no_effect;
            p.lo /= n;
            p.hi /= n;
            p.start /= n;
            p.no_effect = 1.0;
            p.tolerance = match p.tolerance {
                Tolerance::Relative(f) => Tolerance::Absolute(f),
                Tolerance::Absolute(a) => Tolerance::Absolute(a / n.abs()),
            };
        } else if ev.deviation(p.path) == Some(evaluate::Deviation::Offset) {
            let n = p.no_effect;
            p.lo -= n;
            p.hi -= n;
            p.start -= n;
            p.no_effect = 0.0;
            p.log = false; // an offset may be negative
        }
    }
    causes
}

/// Refuses a tolerance whose path no cause of `model` frees, an
/// `offset.CHANNEL` naming no output channel of the model, and a path
/// given twice, naming the paths that are allowed.
pub fn check_tolerance_paths(model: &dyn Model, tolerances: &[(String, Tolerance)]) -> Result<(), String> {
    let all = model.causes();
    let channels: Vec<&str> = model.replay_channels().outputs.iter().map(|c| c.name).collect();
    for (k, (path, _)) in tolerances.iter().enumerate() {
        if tolerances[..k].iter().any(|(p, _)| p == path) {
            return Err(format!("--tolerance {path}: given twice; give each path once"));
        }
        if let Some(channel) = path.strip_prefix("offset.") {
            if !channels.contains(&channel) {
                return Err(format!(
                    "--tolerance {path}: `{channel}` is not an output channel of `{}`; sensor accuracies apply to offset.{}",
                    model.name(),
                    channels.join(", offset.")
                ));
            }
            continue;
        }
        if !all.iter().any(|c| c.params.iter().any(|p| p.path == path)) {
            let known: Vec<&str> = all.iter().flat_map(|c| c.params.iter().map(|p| p.path)).collect();
            return Err(format!(
                "--tolerance {path}: no cause of `{}` frees this parameter; tolerances apply to {} (and offset.CHANNEL for a sensor's accuracy)",
                model.name(),
                known.join(", ")
            ));
        }
    }
    Ok(())
}

/// The causes of `model` (those of `opts.only`) with `opts.tolerances`
/// applied; a tolerance for a path no cause frees (nor `offset.CHANNEL`)
/// is refused, naming the paths that have one.
pub(crate) fn with_tolerances(model: &dyn Model, opts: &DiagnoseOptions) -> Result<Vec<Cause>, String> {
    let mut causes: Vec<Cause> = model
        .causes()
        .into_iter()
        .filter(|c| opts.only.as_ref().is_none_or(|o| o.iter().any(|n| n == c.name)))
        .collect();
    if causes.is_empty() {
        return Err(format!(
            "model `{}` has no causes to fit (or none matched)",
            model.name()
        ));
    }
    check_tolerance_paths(model, &opts.tolerances)?;
    for (path, tol) in &opts.tolerances {
        if path.starts_with("offset.") {
            continue;
        }
        for p in causes
            .iter_mut()
            .flat_map(|c| c.params.iter_mut())
            .filter(|p| p.path == path)
        {
            p.tolerance = *tol;
        }
    }
    Ok(causes)
}
