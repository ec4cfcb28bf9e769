//! Reading a measured file (Parquet or CSV) into named columns.

use arrow_array::cast::AsArray;
use arrow_array::types::*;
use arrow_array::Array;
use arrow_schema::DataType;
use std::path::Path;

/// The values of one column.
#[derive(Clone, Debug)]
pub(crate) enum ColumnData {
    /// Numbers; missing cells (null, empty, NaN, inf) are NaN.
    Num(Vec<f64>),
    /// Integers (Parquet integer columns); `None` = null.
    Int(Vec<Option<i64>>),
    /// Text; `None` = null / empty cell.
    Text(Vec<Option<String>>),
    /// A type this reader does not convert (kept so that unmapped columns do no harm).
    Unsupported,
}

#[derive(Clone, Debug)]
pub(crate) struct Column {
    pub name: String,
    pub data: ColumnData,
    /// The file's type of the column, for messages (`Utf8`, `text`, ...).
    pub type_name: String,
}

/// A file read into columns of equal length.
#[derive(Clone, Debug)]
pub(crate) struct Table {
    pub columns: Vec<Column>,
    pub nrows: usize,
    /// CSV: the 1-based file line of each data row.
    pub lines: Option<Vec<usize>>,
}

impl Table {
    /// `row 12` (1-based data row) or, for CSV, `row 12 (line 15)`.
    pub fn row_label(&self, row: usize) -> String {
        match &self.lines {
            Some(l) => format!("row {} (line {})", row + 1, l[row]),
            None => format!("row {}", row + 1),
        }
    }

    pub fn column_names(&self) -> Vec<String> {
        self.columns.iter().map(|c| c.name.clone()).collect()
    }

    pub fn column(&self, name: &str) -> Option<&Column> {
        self.columns.iter().find(|c| c.name == name)
    }

    /// Column `name` as numbers (NaN = missing), or why it is not numeric.
    pub fn numeric(&self, name: &str, what: &str) -> Result<Vec<f64>, String> {
        let c = self.column(name).expect("column presence checked");
        match &c.data {
            ColumnData::Num(v) => Ok(v.clone()),
            ColumnData::Int(v) => Ok(v.iter().map(|x| x.map_or(f64::NAN, |x| x as f64)).collect()),
            ColumnData::Unsupported => Err(format!(
                "column `{name}` ({what}) is of type {}, which is not supported; store it as float (time in s or ms as numbers, not timestamps)",
                c.type_name
            )),
            ColumnData::Text(v) => {
                let bad = v
                    .iter()
                    .enumerate()
                    .find(|(_, s)| s.as_deref().is_some_and(|s| parse_number(s, true).is_none()));
                Err(match (bad, &self.lines) {
                    (Some((i, s)), Some(_)) => format!(
                        "column `{name}` ({what}) must hold numbers, but {} has `{}`; only plain numbers (e.g. 1.5e5) or empty cells are allowed, and units belong in the channel map",
                        self.row_label(i),
                        s.as_deref().unwrap_or("")
                    ),
                    _ => format!(
                        "column `{name}` ({what}) is of type {} but must hold numbers (float or integer)",
                        c.type_name
                    ),
                })
            }
        }
    }

    /// Column `name` as experiment keys (text; integers without a decimal point).
    pub fn keys(&self, name: &str) -> Result<Vec<Option<String>>, String> {
        let c = self.column(name).expect("column presence checked");
        Ok(match &c.data {
            ColumnData::Unsupported => {
                return Err(format!(
                    "experiment column `{name}` is of type {}; it must hold text or integers",
                    c.type_name
                ))
            }
            ColumnData::Text(v) => v.clone(),
            ColumnData::Int(v) => v.iter().map(|x| x.map(|x| x.to_string())).collect(),
            ColumnData::Num(v) => v
                .iter()
                .map(|x| {
                    if !x.is_finite() {
                        None
                    } else if x.fract() == 0.0 && x.abs() < 1e15 {
                        Some(format!("{}", *x as i64))
                    } else {
                        Some(format!("{x}"))
                    }
                })
                .collect(),
        })
    }
}

/// Missing-value spellings accepted in CSV cells (besides empty).
fn is_missing_token(s: &str) -> bool {
    matches!(s, "" | "NA" | "N/A" | "na" | "n/a" | "null" | "NULL" | "None")
}

/// A CSV cell as a number: `Some(NaN)` for a missing cell, `None` if it is
/// not a number. With `decimal_comma`, `1,5` is read as 1.5 (semicolon files).
pub(crate) fn parse_number(s: &str, decimal_comma: bool) -> Option<f64> {
    let s = s.trim();
    if is_missing_token(s) {
        return Some(f64::NAN);
    }
    let v = match s.parse::<f64>() {
        Ok(v) => v,
        Err(_) if decimal_comma && s.matches(',').count() == 1 && !s.contains('.') => {
            s.replace(',', ".").parse().ok()?
        }
        Err(_) => return None,
    };
    Some(if v.is_finite() { v } else { f64::NAN })
}

/// Splits one CSV line at `delim`, honouring double quotes.
fn split_line(line: &str, delim: char) -> Vec<String> {
    let mut out = Vec::new();
    let mut cur = String::new();
    let mut quoted = false;
    let mut chars = line.chars().peekable();
    while let Some(c) = chars.next() {
        match c {
            '"' if quoted && chars.peek() == Some(&'"') => {
                cur.push('"');
                chars.next();
            }
            '"' => quoted = !quoted,
            c if c == delim && !quoted => out.push(std::mem::take(&mut cur).trim().to_string()),
            c => cur.push(c),
        }
    }
    out.push(cur.trim().to_string());
    out
}

/// Parses CSV text: comma or semicolon separated (taken from the header),
/// a header row, `#` comment lines and blank lines skipped.
pub(crate) fn parse_csv(text: &str, file: &str) -> Result<Table, String> {
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let mut rows = text
        .lines()
        .enumerate()
        .map(|(i, l)| (i + 1, l.trim_end_matches('\r')))
        .filter(|(_, l)| !l.trim().is_empty() && !l.trim_start().starts_with('#'));
    let Some((hline, header)) = rows.next() else {
        return Err(format!(
            "{file}: CSV file has no header row (only blank or `#` comment lines)"
        ));
    };
    let delim = if header.contains(';') { ';' } else { ',' };
    let names = split_line(header, delim);
    for (i, n) in names.iter().enumerate() {
        if n.is_empty() {
            return Err(format!(
                "{file}: line {hline}: header field {} is empty; every column needs a name (separator `{delim}`)",
                i + 1
            ));
        }
        if names[..i].contains(n) {
            return Err(format!(
                "{file}: line {hline}: column `{n}` appears twice in the header"
            ));
        }
    }
    let mut cells: Vec<Vec<String>> = vec![Vec::new(); names.len()];
    let mut lines = Vec::new();
    for (ln, l) in rows {
        let f = split_line(l, delim);
        if f.len() != names.len() {
            return Err(format!(
                "{file}: line {ln}: {} fields, but the header (line {hline}) has {} columns (separator `{delim}`)",
                f.len(),
                names.len()
            ));
        }
        for (c, v) in cells.iter_mut().zip(f) {
            c.push(v);
        }
        lines.push(ln);
    }
    let columns = names
        .into_iter()
        .zip(cells)
        .map(|(name, v)| {
            let nums: Option<Vec<f64>> = v.iter().map(|s| parse_number(s, delim == ';')).collect();
            match nums {
                Some(n) => Column {
                    name,
                    data: ColumnData::Num(n),
                    type_name: "number".into(),
                },
                None => Column {
                    name,
                    data: ColumnData::Text(
                        v.into_iter()
                            .map(|s| (!is_missing_token(&s)).then_some(s))
                            .collect(),
                    ),
                    type_name: "text".into(),
                },
            }
        })
        .collect();
    Ok(Table {
        columns,
        nrows: lines.len(),
        lines: Some(lines),
    })
}

fn type_name(t: &DataType) -> String {
    format!("{t}")
}

/// Appends the values of one Arrow array to `data` (created on first use).
fn append(data: &mut Option<ColumnData>, a: &dyn Array) {
    macro_rules! num {
        ($t:ty) => {{
            let p = a.as_primitive::<$t>();
            let v = p.iter().map(|x| x.map_or(f64::NAN, |x| x as f64)).map(|x| {
                if x.is_finite() {
                    x
                } else {
                    f64::NAN
                }
            });
            match data.get_or_insert_with(|| ColumnData::Num(Vec::new())) {
                ColumnData::Num(d) => d.extend(v),
                _ => unreachable!(),
            }
        }};
    }
    macro_rules! int {
        ($t:ty) => {{
            let p = a.as_primitive::<$t>();
            let v = p.iter().map(|x| x.map(|x| x as i64));
            match data.get_or_insert_with(|| ColumnData::Int(Vec::new())) {
                ColumnData::Int(d) => d.extend(v),
                _ => unreachable!(),
            }
        }};
    }
    fn text<'a>(data: &mut Option<ColumnData>, v: impl Iterator<Item = Option<&'a str>>) {
        match data.get_or_insert_with(|| ColumnData::Text(Vec::new())) {
            ColumnData::Text(d) => d.extend(v.map(|s| s.map(str::to_string))),
            _ => unreachable!(),
        }
    }
    match a.data_type() {
        DataType::Float64 => num!(Float64Type),
        DataType::Float32 => num!(Float32Type),
        DataType::Int8 => int!(Int8Type),
        DataType::Int16 => int!(Int16Type),
        DataType::Int32 => int!(Int32Type),
        DataType::Int64 => int!(Int64Type),
        DataType::UInt8 => int!(UInt8Type),
        DataType::UInt16 => int!(UInt16Type),
        DataType::UInt32 => int!(UInt32Type),
        DataType::UInt64 => int!(UInt64Type),
        DataType::Utf8 => text(data, a.as_string::<i32>().iter()),
        DataType::LargeUtf8 => text(data, a.as_string::<i64>().iter()),
        DataType::Utf8View => text(data, a.as_string_view().iter()),
        DataType::Dictionary(_, _) => {
            let d = a.as_any_dictionary();
            let keys = d.normalized_keys();
            let values = d.values();
            let mut one = None;
            append(&mut one, values.as_ref());
            let nulls = a.logical_nulls();
            let valid = |i: usize| nulls.as_ref().is_none_or(|n| n.is_valid(i));
            match (
                one,
                data.get_or_insert_with(|| match values.data_type() {
                    DataType::Float64 | DataType::Float32 => ColumnData::Num(Vec::new()),
                    DataType::Utf8 | DataType::LargeUtf8 | DataType::Utf8View => ColumnData::Text(Vec::new()),
                    _ => ColumnData::Int(Vec::new()),
                }),
            ) {
                (Some(ColumnData::Text(v)), ColumnData::Text(d)) => d.extend(
                    keys.iter()
                        .enumerate()
                        .map(|(i, &k)| if valid(i) { v[k].clone() } else { None }),
                ),
                (Some(ColumnData::Int(v)), ColumnData::Int(d)) => d.extend(
                    keys.iter()
                        .enumerate()
                        .map(|(i, &k)| if valid(i) { v[k] } else { None }),
                ),
                (Some(ColumnData::Num(v)), ColumnData::Num(d)) => d.extend(
                    keys.iter()
                        .enumerate()
                        .map(|(i, &k)| if valid(i) { v[k] } else { f64::NAN }),
                ),
                _ => *data = Some(ColumnData::Unsupported),
            }
        }
        // Keep the column (it may be unmapped); complain only if it is used.
        _ => *data = Some(ColumnData::Unsupported),
    }
}

/// Reads a Parquet file into columns.
pub(crate) fn read_parquet(path: &Path, file: &str) -> Result<Table, String> {
    use parquet::arrow::arrow_reader::ParquetRecordBatchReaderBuilder;
    let f = std::fs::File::open(path).map_err(|e| format!("{file}: cannot open: {e}"))?;
    let builder = ParquetRecordBatchReaderBuilder::try_new(f)
        .map_err(|e| format!("{file}: not a readable Parquet file: {e}"))?;
    let schema = builder.schema().clone();
    let reader = builder
        .build()
        .map_err(|e| format!("{file}: cannot read Parquet data: {e}"))?;
    let mut data: Vec<Option<ColumnData>> = vec![None; schema.fields().len()];
    let mut nrows = 0;
    for batch in reader {
        let batch =
            batch.map_err(|e| format!("{file}: cannot read Parquet data (row {}): {e}", nrows + 1))?;
        for (d, col) in data.iter_mut().zip(batch.columns()) {
            append(d, col.as_ref());
        }
        nrows += batch.num_rows();
    }
    let columns = schema
        .fields()
        .iter()
        .zip(data)
        .map(|(f, d)| {
            let supported = matches!(
                f.data_type(),
                DataType::Float64
                    | DataType::Float32
                    | DataType::Int8
                    | DataType::Int16
                    | DataType::Int32
                    | DataType::Int64
                    | DataType::UInt8
                    | DataType::UInt16
                    | DataType::UInt32
                    | DataType::UInt64
                    | DataType::Utf8
                    | DataType::LargeUtf8
                    | DataType::Utf8View
                    | DataType::Dictionary(_, _)
            );
            let data = d.unwrap_or_else(|| match f.data_type() {
                DataType::Float64 | DataType::Float32 => ColumnData::Num(Vec::new()),
                DataType::Utf8 | DataType::LargeUtf8 | DataType::Utf8View => ColumnData::Text(Vec::new()),
                _ if supported => ColumnData::Int(Vec::new()),
                _ => ColumnData::Unsupported,
            });
            let tn = type_name(f.data_type());
            Column {
                name: f.name().clone(),
                data,
                type_name: tn,
            }
        })
        .collect();
    Ok(Table {
        columns,
        nrows,
        lines: None,
    })
}
