//! Reading trajectory points from CSV rows `t,q_1,...,q_n` (s, rad or m).
//!
//! Comma-separated, fields trimmed; blank lines and lines starting with `#` are skipped; the first
//! remaining line is a header when its first field is not a number (its column count then binds the
//! data rows). Every row has the same number of columns (`1 + n`, `n ≥ 1`, and `n = n_expected` when
//! given), every value is finite, `t` increases strictly, and there are at least two rows. Each error
//! names the 1-based line.

use crate::error::{Error, Result};

/// Parses `text`; `file` names it in errors. Returns (times, points row-major, n).
pub(crate) fn parse(text: &str, file: &str, n_expected: Option<usize>) -> Result<(Vec<f64>, Vec<f64>, usize)> {
    let err = |line: usize, reason: String| Error::TrajectoryCsv { file: file.to_string(), line, reason };
    let mut times: Vec<f64> = Vec::new();
    let mut points: Vec<f64> = Vec::new();
    // column count, the line that fixed it and what that line was
    let mut columns: Option<(usize, usize, &str)> = None;
    let mut seen_content = false;
    let mut last_line = 0;
    let mut first_row_line = 0;
    for (index, raw) in text.lines().enumerate() {
        let line = index + 1;
        last_line = line;
        let content = raw.trim();
        if content.is_empty() || content.starts_with('#') {
            continue;
        }
        let fields: Vec<&str> = content.split(',').map(str::trim).collect();
        let is_header = !seen_content && fields[0].parse::<f64>().is_err();
        seen_content = true;
        if let Some((expected, at, what)) = columns {
            if fields.len() != expected {
                return Err(err(line, format!("{} columns, but {what} (line {at}) has {expected}", fields.len())));
            }
        } else {
            if fields.len() < 2 {
                return Err(err(line, format!("{} column: need `t` and at least one joint position", fields.len())));
            }
            if let Some(n) = n_expected {
                if fields.len() != n + 1 {
                    return Err(err(
                        line,
                        format!("{} columns, expected {} (t and {n} joint positions)", fields.len(), n + 1),
                    ));
                }
            }
            columns = Some((fields.len(), line, if is_header { "the header" } else { "the first row" }));
        }
        if is_header {
            continue;
        }
        if times.is_empty() {
            first_row_line = line;
        }
        let mut row = Vec::with_capacity(fields.len());
        for (col, field) in fields.iter().enumerate() {
            let name = if col == 0 { "t".to_string() } else { format!("q_{col}") };
            let value: f64 = field.parse().map_err(|_| err(line, format!("{name} = `{field}` is not a number")))?;
            if !value.is_finite() {
                return Err(err(line, format!("{name} = {value} is not finite")));
            }
            row.push(value);
        }
        if let Some(&previous) = times.last() {
            if row[0] <= previous {
                return Err(err(
                    line,
                    format!(
                        "t = {} is not greater than the previous row's t = {previous}: t must increase strictly",
                        row[0]
                    ),
                ));
            }
        }
        times.push(row[0]);
        points.extend_from_slice(&row[1..]);
    }
    match times.len() {
        0 => Err(err(last_line.max(1), "no data rows: need at least 2 rows `t,q_1,...,q_n`".into())),
        1 => Err(err(first_row_line, "only one data row: need at least 2".into())),
        _ => {
            let n = points.len() / times.len();
            Ok((times, points, n))
        }
    }
}
