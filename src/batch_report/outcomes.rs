//! Status counts per group, and the reasons of the cycles that did not
//! finish: messages that differ only in their numbers (a time, a cycle)
//! count as one reason, shown with an example and the first cycles.

use super::html::{table, Cell, Page};
use super::Context;
use scenarios::analysis::summary::STATUS_ORDER;

/// Cycles listed per reason.
const CYCLES_SHOWN: usize = 8;

/// `m` with every run of digits (and a decimal point or exponent inside
/// one) replaced by `#`: the reason without its numbers.
fn reason_key(m: &str) -> String {
    let mut out = String::with_capacity(m.len());
    let mut in_number = false;
    for c in m.chars() {
        let numeric = c.is_ascii_digit() || (in_number && matches!(c, '.' | 'e' | 'E' | '-' | '+'));
        if numeric {
            if !in_number {
                out.push('#');
            }
        } else {
            out.push(c);
        }
        in_number = numeric;
    }
    out
}

/// Appends the section.
pub fn section(page: &mut Page, cx: &Context) {
    let f = cx.file;
    page.section("status", "Outcomes");
    let mut statuses: Vec<&str> = STATUS_ORDER
        .iter()
        .copied()
        .filter(|s| f.status.iter().any(|x| x == s))
        .collect();
    for s in &f.status {
        if !statuses.contains(&s.as_str()) {
            statuses.push(s);
        }
    }
    let mut header = vec!["group", "rows"];
    header.extend(&statuses);
    let rows = cx
        .split
        .groups
        .iter()
        .map(|g| {
            let mut r = vec![Cell::text(&g.label), Cell::num(g.rows.len().to_string())];
            for s in &statuses {
                let n = g.rows.iter().filter(|&&i| f.status[i] == *s).count();
                let pct = 100.0 * n as f64 / g.rows.len().max(1) as f64;
                r.push(Cell::num(format!("{n} ({pct:.1} %)")));
            }
            r
        })
        .collect();
    page.push(&table(&header, rows));

    // Reasons of the rows that are not ok, per group.
    let mut reasons: Vec<Vec<Cell>> = Vec::new();
    for g in &cx.split.groups {
        let mut by_key: Vec<(String, &str, String, Vec<u64>)> = Vec::new();
        for &i in &g.rows {
            if f.status[i] == "ok" {
                continue;
            }
            let msg = f.message[i].as_deref().unwrap_or("(no message)");
            let key = format!("{}\u{0}{}", f.status[i], reason_key(msg));
            match by_key.iter_mut().find(|e| e.0 == key) {
                Some(e) => e.3.push(f.cycle[i]),
                None => by_key.push((key, &f.status[i], msg.to_string(), vec![f.cycle[i]])),
            }
        }
        by_key.sort_by_key(|e| std::cmp::Reverse(e.3.len()));
        for (_, status, example, cycles) in by_key {
            let mut shown: Vec<String> = cycles.iter().take(CYCLES_SHOWN).map(u64::to_string).collect();
            if cycles.len() > CYCLES_SHOWN {
                shown.push("…".into());
            }
            reasons.push(vec![
                Cell::text(&g.label),
                Cell::text(status),
                Cell::num(cycles.len().to_string()),
                Cell::text(&example),
                Cell::text(&shown.join(", ")),
            ]);
        }
    }
    if reasons.is_empty() {
        page.note("Every cycle finished ok.");
    } else {
        page.push("<h3>Why cycles did not finish</h3>\n");
        page.note(
            "Messages that differ only in their numbers count as one reason; the example is the first.",
        );
        page.push(&table(
            &["group", "status", "cycles", "reason (example)", "cycle indices"],
            reasons,
        ));
    }
}

#[cfg(test)]
mod tests {
    use super::reason_key;

    #[test]
    fn reasons_differing_only_in_numbers_share_a_key() {
        assert_eq!(
            reason_key("diverged at t = 3.21 s (p2 = 1.2e9 Pa)"),
            reason_key("diverged at t = 10.5 s (p2 = 7e8 Pa)")
        );
        assert_ne!(
            reason_key("diverged at t = 3 s"),
            reason_key("timeout after 30 s")
        );
        // Digits inside a name stay distinct from the text around them.
        assert_eq!(reason_key("p2 out of range"), "p# out of range");
    }
}
