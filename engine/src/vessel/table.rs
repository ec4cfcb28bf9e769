//! RAO tables read from CSV (issue 10): a vessel's response amplitude
//! operators as a diffraction code (WAMIT, Orcaflex, ...) tabulates them, on a
//! grid of wave frequency and heading.
//!
//! Format: a header row, then one row per (frequency, heading), every
//! combination present once, any order:
//!
//! ```text
//! omega,heading,heave_amp,heave_phase,roll_amp,roll_phase,pitch_amp,pitch_phase
//! 0.2,0,1.0,0,0,0,0.9,90
//! ...
//! ```
//!
//! Units: `omega` rad/s (> 0), `heading` deg (the direction the wave
//! travels to, relative to the bow; any range, taken modulo 360),
//! `heave_amp` m/m, `roll_amp` and `pitch_amp` deg/m, phases deg: the
//! response to `a cos(w t + phi)` at the centre of motion is
//! `a amp cos(w t + phi + phase)`. Signs as `super` (heave up, roll port up,
//! pitch bow down). Between grid points the complex RAO amp e^(j phase) is
//! interpolated bilinearly (in omega, and periodically in heading), so
//! phases never wrap wrongly; outside the frequency range the end values
//! hold (a table should cover the sea's band, 0.5-6 w_p).
//!
//! Errors are one line naming the file, the row and the column.

use std::collections::BTreeMap;

/// The columns, in the order of a written table.
pub const COLUMNS: [&str; 8] = [
    "omega",
    "heading",
    "heave_amp",
    "heave_phase",
    "roll_amp",
    "roll_phase",
    "pitch_amp",
    "pitch_phase",
];

/// A tabulated RAO: complex values per (frequency, heading) and DOF.
#[derive(Clone, Debug, PartialEq)]
pub struct RaoTable {
    /// Frequencies [rad/s], increasing.
    omegas: Vec<f64>,
    /// Headings [rad], increasing in [0, 2 pi).
    headings: Vec<f64>,
    /// values[i][j][dof] = (re, im) in SI (m/m, rad/m), frequency i, heading j.
    values: Vec<Vec<[(f64, f64); 3]>>,
}

impl RaoTable {
    /// Parses CSV `text`; `name` is used in messages (the file's path).
    pub fn parse(name: &str, text: &str) -> Result<Self, String> {
        let mut lines = text.lines().enumerate().filter(|(_, l)| !l.trim().is_empty());
        let (_, header) = lines.next().ok_or_else(|| format!("{name}: empty RAO table"))?;
        let cols: Vec<&str> = header.split(',').map(|c| c.trim()).collect();
        let index: Vec<usize> = COLUMNS
            .iter()
            .map(|want| {
                cols.iter().position(|c| c == want).ok_or_else(|| {
                    format!(
                        "{name}: the header lacks column `{want}` (expected {})",
                        COLUMNS.join(",")
                    )
                })
            })
            .collect::<Result<_, _>>()?;
        let mut grid: BTreeMap<(u64, u64), [(f64, f64); 3]> = BTreeMap::new();
        for (line_no, line) in lines {
            let row = line_no + 1;
            let cells: Vec<&str> = line.split(',').map(|c| c.trim()).collect();
            if cells.len() != cols.len() {
                return Err(format!(
                    "{name}: row {row} has {} cells, the header {}",
                    cells.len(),
                    cols.len()
                ));
            }
            let mut v = [0.0; 8];
            for (k, &ci) in index.iter().enumerate() {
                let x: f64 = cells[ci].parse().map_err(|_| {
                    format!(
                        "{name}: row {row}, column `{}`: `{}` is not a number",
                        COLUMNS[k], cells[ci]
                    )
                })?;
                if !x.is_finite() {
                    return Err(format!(
                        "{name}: row {row}, column `{}`: {x} is not finite",
                        COLUMNS[k]
                    ));
                }
                v[k] = x;
            }
            if v[0] <= 0.0 {
                return Err(format!(
                    "{name}: row {row}, column `omega`: {} rad/s must be > 0",
                    v[0]
                ));
            }
            for (k, amp) in [(2, v[2]), (4, v[4]), (6, v[6])] {
                if amp < 0.0 {
                    return Err(format!(
                        "{name}: row {row}, column `{}`: {amp} must be >= 0 (the sign is in the phase)",
                        COLUMNS[k]
                    ));
                }
            }
            let heading = v[1].to_radians().rem_euclid(2.0 * std::f64::consts::PI);
            let complex = |amp: f64, phase_deg: f64| {
                let p = phase_deg.to_radians();
                (amp * p.cos(), amp * p.sin())
            };
            let deg = 1f64.to_radians();
            let entry = [
                complex(v[2], v[3]),
                complex(v[4] * deg, v[5]),
                complex(v[6] * deg, v[7]),
            ];
            if grid.insert((v[0].to_bits(), heading.to_bits()), entry).is_some() {
                return Err(format!(
                    "{name}: row {row}: omega {} rad/s, heading {} deg appears twice",
                    v[0], v[1]
                ));
            }
        }
        let mut omegas: Vec<f64> = grid.keys().map(|k| f64::from_bits(k.0)).collect();
        omegas.sort_by(f64::total_cmp);
        omegas.dedup();
        let mut headings: Vec<f64> = grid.keys().map(|k| f64::from_bits(k.1)).collect();
        headings.sort_by(f64::total_cmp);
        headings.dedup();
        if omegas.len() < 2 {
            return Err(format!(
                "{name}: an RAO table needs at least two frequencies, found {}",
                omegas.len()
            ));
        }
        let mut values = Vec::with_capacity(omegas.len());
        for &w in &omegas {
            let mut row = Vec::with_capacity(headings.len());
            for &h in &headings {
                let v = grid.get(&(w.to_bits(), h.to_bits())).ok_or_else(|| {
                    format!(
                        "{name}: the grid is incomplete: no row for omega {w} rad/s, heading {} deg",
                        h.to_degrees()
                    )
                })?;
                row.push(*v);
            }
            values.push(row);
        }
        Ok(Self {
            omegas,
            headings,
            values,
        })
    }

    /// Reads and parses the CSV file at `path`.
    pub fn read(path: &std::path::Path) -> Result<Self, String> {
        let text = std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
        Self::parse(&path.display().to_string(), &text)
    }

    /// The RAO of each DOF (heave [m/m], roll and pitch [rad/m]) at `omega`
    /// [rad/s] and `direction` [rad]: (amplitude, phase [rad]).
    pub fn at(&self, omega: f64, direction: f64) -> [(f64, f64); 3] {
        let (i0, i1, wi) = bracket(&self.omegas, omega);
        let d = direction.rem_euclid(2.0 * std::f64::consts::PI);
        let (j0, j1, wj) = bracket_periodic(&self.headings, d);
        let mut out = [(0.0, 0.0); 3];
        for (dof, o) in out.iter_mut().enumerate() {
            let lerp = |a: (f64, f64), b: (f64, f64), w: f64| (a.0 + w * (b.0 - a.0), a.1 + w * (b.1 - a.1));
            let lo = lerp(self.values[i0][j0][dof], self.values[i0][j1][dof], wj);
            let hi = lerp(self.values[i1][j0][dof], self.values[i1][j1][dof], wj);
            let (re, im) = lerp(lo, hi, wi);
            *o = (re.hypot(im), im.atan2(re));
        }
        out
    }
}

/// Indices and weight of `x` between grid points (clamped at the ends).
fn bracket(grid: &[f64], x: f64) -> (usize, usize, f64) {
    let n = grid.len();
    if x <= grid[0] {
        return (0, 0, 0.0);
    }
    if x >= grid[n - 1] {
        return (n - 1, n - 1, 0.0);
    }
    let k = grid.partition_point(|&g| g <= x);
    let (a, b) = (grid[k - 1], grid[k]);
    (k - 1, k, (x - a) / (b - a))
}

/// As [`bracket`] on a periodic grid in [0, 2 pi) (one heading: that one).
fn bracket_periodic(grid: &[f64], x: f64) -> (usize, usize, f64) {
    let n = grid.len();
    if n == 1 {
        return (0, 0, 0.0);
    }
    let tau = 2.0 * std::f64::consts::PI;
    let k = grid.partition_point(|&g| g <= x);
    let (i0, i1) = if k == 0 || k == n { (n - 1, 0) } else { (k - 1, k) };
    let (a, mut b) = (grid[i0], grid[i1]);
    let mut xx = x;
    if b <= a {
        b += tau;
        if xx < a {
            xx += tau;
        }
    }
    (i0, i1, ((xx - a) / (b - a)).clamp(0.0, 1.0))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn table() -> String {
        let mut t =
            String::from("omega,heading,heave_amp,heave_phase,roll_amp,roll_phase,pitch_amp,pitch_phase\n");
        for w in [0.2, 0.6, 1.0] {
            for h in [0.0, 90.0, 180.0, 270.0] {
                t += &format!(
                    "{w},{h},{},{},{},{},{},{}\n",
                    1.0 / (1.0 + w),
                    -10.0 * w,
                    h / 90.0,
                    170.0,
                    2.0 * w,
                    -170.0
                );
            }
        }
        t
    }

    #[test]
    fn reads_and_interpolates() {
        let t = RaoTable::parse("t.csv", &table()).unwrap();
        // On a grid point: the tabulated values (roll deg/m -> rad/m).
        let r = t.at(0.6, 90f64.to_radians());
        assert!((r[0].0 - 1.0 / 1.6).abs() < 1e-12);
        assert!((r[0].1 - (-6f64).to_radians()).abs() < 1e-12);
        assert!((r[1].0 - 1f64.to_radians()).abs() < 1e-12);
        // Between 170 and -170 deg of phase the complex mean has phase 180, not 0.
        let p = t.at(0.6, 45f64.to_radians())[1].1;
        assert!((p.abs() - std::f64::consts::PI).abs() < 0.2, "{p}");
        // Periodic in heading: 315 deg lies between 270 and 360 = 0.
        let a = t.at(1.0, 315f64.to_radians())[0].0;
        assert!((a - 0.5).abs() < 1e-12);
        // Beyond the frequency range the end value holds.
        assert_eq!(t.at(5.0, 0.0), t.at(1.0, 0.0));
    }

    #[test]
    fn malformed_tables_are_refused_naming_row_and_column() {
        let good = table();
        let cases = [
            (
                good.replace("pitch_phase", "pitch_phi"),
                "lacks column `pitch_phase`",
            ),
            (good.replacen("0.2,90,", "0.2,90,x", 1), "row 3"),
            (good.replacen("0.2,90,", "-0.2,90,", 1), "must be > 0"),
            (good.replacen("0.6,0,0.625", "0.6,0,-0.625", 1), "must be >= 0"),
            (good.lines().take(12).collect::<Vec<_>>().join("\n"), "incomplete"),
            (format!("{good}0.2,0,1,0,0,0,0,0\n"), "appears twice"),
            (good.replacen("0.2,0,", "0.2,0,1,", 1), "cells"),
            (String::new(), "empty"),
        ];
        for (text, want) in cases {
            let e = RaoTable::parse("t.csv", &text).unwrap_err();
            assert!(
                e.contains(want) && e.starts_with("t.csv") && !e.contains('\n'),
                "{e}"
            );
        }
    }
}
