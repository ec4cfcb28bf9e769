//! `--by COLUMN`: the rows of a results file split by the values of one
//! column (`model`, `status`, or a parameter column such as `cbv.psi`), and
//! the difference of each group's metric mean from the first group's.
//!
//! Pairing: within one results file the same cycle index means the same
//! draws (seed, cycle) only for the models of a paired scenario (`models =
//! [..]`, common random numbers). So the groups are paired when every
//! group holds each of the same cycle indices exactly once (true of
//! `--by model` on a paired run, never of a split by a sampled parameter,
//! where each cycle falls in one group); the difference is then taken cycle
//! by cycle (paired t), otherwise between independent samples (Welch).

use super::compare::{paired, welch, Difference, Method};
use super::results_file::ResultsFile;
use std::collections::BTreeMap;

/// Most groups a split may have (beyond that the figures are unreadable;
/// a continuous parameter is refused instead of giving one group per row).
pub const MAX_GROUPS: usize = 12;

/// One group of rows.
#[derive(Clone, Debug, PartialEq)]
pub struct Group {
    /// The column's value, as shown (`cbv.psi = 2.25`).
    pub label: String,
    /// Row indices, in file order.
    pub rows: Vec<usize>,
}

/// The rows split by a column.
#[derive(Clone, Debug, PartialEq)]
pub struct Split {
    /// The column split by (None: one group of every row).
    pub column: Option<String>,
    /// The groups: text values in first-seen order, numbers ascending.
    pub groups: Vec<Group>,
    /// Whether the groups are paired by cycle (see the module doc).
    pub paired: bool,
}

/// Shortest text that reads back as `v` (no trailing zeros).
fn number_label(v: f64) -> String {
    if v.is_nan() {
        "null".into()
    } else {
        format!("{v}")
    }
}

impl Split {
    /// Every row as one group.
    pub fn whole(file: &ResultsFile) -> Split {
        Split {
            column: None,
            groups: vec![Group {
                label: "all rows".into(),
                rows: (0..file.status.len()).collect(),
            }],
            paired: false,
        }
    }

    /// The rows of `file` split by `column`. Errors: an unknown column
    /// (listing the ones that can split), or more than [`MAX_GROUPS`]
    /// distinct values.
    pub fn by(file: &ResultsFile, column: &str) -> Result<Split, String> {
        let n = file.status.len();
        let groups: Vec<Group> = match column {
            "model" | "status" => {
                let values = if column == "model" {
                    &file.model
                } else {
                    &file.status
                };
                let mut order: Vec<String> = Vec::new();
                let mut rows: BTreeMap<&str, Vec<usize>> = BTreeMap::new();
                for (i, v) in values.iter().enumerate() {
                    if !order.contains(v) {
                        order.push(v.clone());
                    }
                    rows.entry(v).or_default().push(i);
                }
                order
                    .iter()
                    .map(|v| Group {
                        label: format!("{column} = {v}"),
                        rows: rows[v.as_str()].clone(),
                    })
                    .collect()
            }
            _ => {
                let col = file
                    .parameters
                    .iter()
                    .chain(&file.fixed)
                    .chain(&file.metrics)
                    .find(|c| c.name == column)
                    .ok_or_else(|| {
                        // Only the columns a split accepts (at most
                        // MAX_GROUPS values), nearest first if one is close.
                        let names: Vec<String> = ["model", "status"]
                            .into_iter()
                            .map(String::from)
                            .chain(
                                file.parameters
                                    .iter()
                                    .chain(&file.fixed)
                                    .filter(|c| distinct(&c.values).len() <= MAX_GROUPS)
                                    .map(|c| c.name.clone()),
                            )
                            .collect();
                        let hint = engine::params::nearest(column, &names)
                            .map(|n| format!("did you mean `{n}`? "))
                            .unwrap_or_default();
                        format!(
                            "--by {column}: no such column in {}; {hint}it can split by {}",
                            file.path.display(),
                            names.join(", ")
                        )
                    })?;
                let values = distinct(&col.values);
                if values.len() > MAX_GROUPS {
                    return Err(format!(
                        "--by {column}: {} distinct values; a split takes a column of at most {MAX_GROUPS} values (a choice or grid parameter, or `model`)",
                        values.len()
                    ));
                }
                values
                    .iter()
                    .map(|v| Group {
                        label: format!("{column} = {}", number_label(*v)),
                        rows: (0..n)
                            .filter(|&i| {
                                let x = col.values[i];
                                x.to_bits() == v.to_bits() || (x.is_nan() && v.is_nan())
                            })
                            .collect(),
                    })
                    .collect()
            }
        };
        let paired = groups.len() > 1 && {
            let cycles = |g: &Group| {
                let mut c: Vec<u64> = g.rows.iter().map(|&i| file.cycle[i]).collect();
                c.sort_unstable();
                c
            };
            let first = cycles(&groups[0]);
            first.windows(2).all(|w| w[0] != w[1]) && groups[1..].iter().all(|g| cycles(g) == first)
        };
        Ok(Split {
            column: Some(column.to_string()),
            groups,
            paired,
        })
    }

    /// How the groups' differences are estimated.
    pub fn method(&self) -> Method {
        if self.paired {
            Method::Paired
        } else {
            Method::Welch
        }
    }

    /// Mean of `values` in group `g` minus that in the first group, over
    /// the ok rows with a finite value (paired: over the cycles where both
    /// are). None for the first group itself, or with too few values.
    pub fn difference(&self, file: &ResultsFile, values: &[f64], g: usize) -> Option<Difference> {
        if g == 0 || g >= self.groups.len() {
            return None;
        }
        let ok = |i: usize| file.status[i] == "ok" && values[i].is_finite();
        let (reference, group) = (&self.groups[0], &self.groups[g]);
        let d = if self.paired {
            let by_cycle: BTreeMap<u64, usize> = reference.rows.iter().map(|&i| (file.cycle[i], i)).collect();
            let diffs: Vec<f64> = group
                .rows
                .iter()
                .filter_map(|&i| by_cycle.get(&file.cycle[i]).map(|&r| (r, i)))
                .filter(|&(r, i)| ok(r) && ok(i))
                .map(|(r, i)| values[i] - values[r])
                .collect();
            paired(&diffs)
        } else {
            let pick = |rows: &[usize]| -> Vec<f64> {
                rows.iter().filter(|&&i| ok(i)).map(|&i| values[i]).collect()
            };
            welch(&pick(&reference.rows), &pick(&group.rows))
        };
        d.estimate.is_finite().then_some(d)
    }
}

/// The distinct values of `values`, sorted (NaN counted once).
fn distinct(values: &[f64]) -> Vec<f64> {
    let mut v = values.to_vec();
    v.sort_by(f64::total_cmp);
    v.dedup_by(|a, b| a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan()));
    v
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analysis::results_file::NumericColumn;

    fn file(models: &[&str], cycles: &[u64], psi: &[f64], y: &[f64]) -> ResultsFile {
        let col = |name: &str, v: &[f64]| NumericColumn {
            name: name.into(),
            unit: String::new(),
            values: v.to_vec(),
        };
        ResultsFile {
            path: "t.parquet".into(),
            metadata: Default::default(),
            cycle: cycles.to_vec(),
            model: models.iter().map(|m| m.to_string()).collect(),
            status: vec!["ok".into(); cycles.len()],
            message: vec![None; cycles.len()],
            parameters: vec![col("cbv.psi", psi)],
            fixed: vec![],
            metrics: vec![col("e", y)],
        }
    }

    /// Two models on the same cycles are paired: the difference is the
    /// mean of the per-cycle differences (here exactly 1 with no spread,
    /// though the cycles themselves vary widely).
    #[test]
    fn models_on_the_same_cycles_are_paired() {
        let f = file(
            &["a", "b", "a", "b", "a", "b"],
            &[0, 0, 1, 1, 2, 2],
            &[1.0; 6],
            &[10.0, 11.0, 50.0, 51.0, 90.0, 91.0],
        );
        let s = Split::by(&f, "model").unwrap();
        assert!(s.paired);
        assert_eq!(s.groups[1].label, "model = b");
        let d = s.difference(&f, &f.metrics[0].values, 1).unwrap();
        assert_eq!((d.estimate, d.low, d.high, d.n), (1.0, 1.0, 1.0, 3));
    }

    /// A split by a sampled parameter puts each cycle in one group: not
    /// paired; groups in ascending order; too many values refused.
    #[test]
    fn a_parameter_split_is_unpaired_and_bounded() {
        let f = file(
            &["a"; 4],
            &[0, 1, 2, 3],
            &[3.0, 1.0, 3.0, 1.0],
            &[1.0, 2.0, 3.0, 4.0],
        );
        let s = Split::by(&f, "cbv.psi").unwrap();
        assert!(!s.paired);
        assert_eq!(s.groups[0].label, "cbv.psi = 1");
        assert_eq!(s.groups[0].rows, vec![1, 3]);
        assert_eq!(s.method(), Method::Welch);
        let many: Vec<f64> = (0..13).map(f64::from).collect();
        let g = file(&["a"; 13], &(0..13).collect::<Vec<_>>(), &many, &many);
        assert!(Split::by(&g, "cbv.psi")
            .unwrap_err()
            .contains("13 distinct values"));
        // An unknown column: the list offers only columns a split takes
        // (cbv.psi with 2 values, not with 13), the nearest one named.
        assert!(Split::by(&f, "nope")
            .unwrap_err()
            .ends_with("model, status, cbv.psi"));
        let e = Split::by(&g, "nope").unwrap_err();
        assert!(e.ends_with("it can split by model, status"), "{e}");
        let e = Split::by(&f, "cbv.psii").unwrap_err();
        assert!(e.contains("did you mean `cbv.psi`?"), "{e}");
    }
}
