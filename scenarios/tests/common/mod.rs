//! Helpers shared by the diagnosis tests.

use scenarios::diagnose::Diagnosis;

/// The verdict, the named causes, the excess misfit and the first `top`
/// causes with their fitted parameters, on one line (for failure messages).
pub fn summary(d: &Diagnosis, top: usize) -> String {
    let causes: Vec<String> = d
        .causes
        .iter()
        .take(top)
        .map(|c| {
            let p: Vec<String> = c
                .params
                .iter()
                .map(|p| {
                    format!(
                        "{}={:.4e} [{:.3e},{:.3e}]",
                        p.path, p.value, p.interval.0, p.interval.1
                    )
                })
                .collect();
            format!(
                "{} (share {:.2}, gain/noise {:.2}, sig {}, relevant {}) {}",
                c.name,
                c.heldout_gain,
                c.gain_over_noise,
                c.significant,
                c.relevant,
                p.join(" ")
            )
        })
        .collect();
    format!(
        "verdict ({}): {} | named {:?} | excess {:?} | {}",
        d.verdict_kind.as_str(),
        d.verdict,
        d.named,
        d.excess,
        causes.join(" | ")
    )
}
