//! Result tables as polars data frames.

use std::io::Cursor;
use std::path::Path;

use polars::prelude::*;

use crate::{ReportError, Result};

/// A result table: named columns of equal length.
#[derive(Debug, Clone)]
pub struct Table {
    /// The data.
    pub df: DataFrame,
}

/// One column's values.
#[derive(Debug, Clone)]
pub enum Values {
    /// Text.
    Str(Vec<String>),
    /// Numbers.
    F64(Vec<f64>),
    /// Counts.
    U64(Vec<u64>),
    /// Signed integers.
    I64(Vec<i64>),
    /// Flags.
    Bool(Vec<bool>),
}

impl Table {
    /// A table from `(name, values)` columns; errors when the lengths differ.
    pub fn new(columns: Vec<(&str, Values)>) -> Result<Self> {
        let cols: Vec<Column> = columns
            .into_iter()
            .map(|(name, v)| match v {
                Values::Str(s) => Column::new(name.into(), s),
                Values::F64(x) => Column::new(name.into(), x),
                Values::U64(x) => Column::new(name.into(), x),
                Values::I64(x) => Column::new(name.into(), x),
                Values::Bool(x) => Column::new(name.into(), x),
            })
            .collect();
        let df = DataFrame::new_infer_height(cols).map_err(|e| ReportError::Table {
            path: "<new table>".into(),
            why: e.to_string(),
        })?;
        Ok(Self { df })
    }

    /// Rows.
    pub fn height(&self) -> usize {
        self.df.height()
    }

    /// Writes `dir/stem.csv` and `dir/stem.parquet`, each atomically.
    pub fn write(&mut self, dir: &Path, stem: &str) -> Result<()> {
        self.write_parquet(dir, stem)?;
        let csv_path = dir.join(format!("{stem}.csv"));
        let mut buf = Vec::new();
        CsvWriter::new(&mut buf)
            .include_header(true)
            .finish(&mut self.df)
            .map_err(|e| ReportError::Table {
                path: csv_path.display().to_string(),
                why: e.to_string(),
            })?;
        write_atomic(&csv_path, &buf)
    }

    /// Writes `dir/stem.parquet` only, atomically (a table too large to be read as text).
    pub fn write_parquet(&mut self, dir: &Path, stem: &str) -> Result<()> {
        std::fs::create_dir_all(dir).map_err(|e| ReportError::Io {
            path: dir.display().to_string(),
            why: e.to_string(),
        })?;
        let pq_path = dir.join(format!("{stem}.parquet"));
        let mut cur = Cursor::new(Vec::new());
        ParquetWriter::new(&mut cur)
            .finish(&mut self.df)
            .map_err(|e| ReportError::Table {
                path: pq_path.display().to_string(),
                why: e.to_string(),
            })?;
        write_atomic(&pq_path, cur.get_ref())
    }

    /// Reads a CSV written by [`Table::write`].
    /// A file that does not end with a line break was cut short (every table this crate
    /// writes ends with one) and is refused, so a row cut in half is never read as a row.
    pub fn read_csv(path: &Path) -> Result<Self> {
        let p = path.display().to_string();
        let bytes = std::fs::read(path).map_err(|e| ReportError::Io {
            path: p.clone(),
            why: e.to_string(),
        })?;
        if bytes.last().is_some_and(|&b| b != b'\n') {
            return Err(ReportError::Table {
                path: p,
                why: "cut short: the last line has no line break (an interrupted write?)".into(),
            });
        }
        let df = CsvReadOptions::default()
            .with_has_header(true)
            .try_into_reader_with_file_path(Some(path.to_path_buf()))
            .and_then(|r| r.finish())
            .map_err(|e| ReportError::Table {
                path: p,
                why: e.to_string(),
            })?;
        Ok(Self { df })
    }

    /// Reads a Parquet file written by [`Table::write`].
    pub fn read_parquet(path: &Path) -> Result<Self> {
        let p = path.display().to_string();
        let f = std::fs::File::open(path).map_err(|e| ReportError::Io {
            path: p.clone(),
            why: e.to_string(),
        })?;
        let df = ParquetReader::new(f)
            .finish()
            .map_err(|e| ReportError::Table {
                path: p,
                why: e.to_string(),
            })?;
        Ok(Self { df })
    }

    /// The f64 values of a column.
    pub fn f64_column(&self, name: &str) -> Result<Vec<f64>> {
        let err = |why: String| ReportError::Table {
            path: format!("column {name}"),
            why,
        };
        let c = self.df.column(name).map_err(|e| err(e.to_string()))?;
        let c = c.cast(&DataType::Float64).map_err(|e| err(e.to_string()))?;
        Ok(c.f64()
            .map_err(|e| err(e.to_string()))?
            .iter()
            .map(|v| v.unwrap_or(f64::NAN))
            .collect())
    }

    /// The text values of a column (numbers and booleans as they print: `3`, `true`).
    pub fn str_column(&self, name: &str) -> Result<Vec<String>> {
        let err = |why: String| ReportError::Table {
            path: format!("column {name}"),
            why,
        };
        let c = self.df.column(name).map_err(|e| err(e.to_string()))?;
        let c = c.cast(&DataType::String).map_err(|e| err(e.to_string()))?;
        Ok(c.str()
            .map_err(|e| err(e.to_string()))?
            .iter()
            .map(|v| v.unwrap_or("").to_string())
            .collect())
    }

    /// Every column with its values in their stored type (the inverse of [`Table::new`]):
    /// floats as [`Values::F64`] (a null as NaN), unsigned and signed integers, booleans and text
    /// as theirs. A null in a column of another type, or a type outside these, is an error naming
    /// the column.
    pub fn columns(&self) -> Result<Vec<(String, Values)>> {
        self.df
            .columns()
            .iter()
            .map(|c| {
                let name = c.name().to_string();
                let err = |why: String| ReportError::Table {
                    path: format!("column {name}"),
                    why,
                };
                let s = c.as_materialized_series();
                let nulls = || err(format!("{} null values", s.null_count()));
                let values = match s.dtype() {
                    DataType::Float64 | DataType::Float32 => {
                        let f = s.cast(&DataType::Float64).map_err(|e| err(e.to_string()))?;
                        Values::F64(
                            f.f64()
                                .map_err(|e| err(e.to_string()))?
                                .iter()
                                .map(|v| v.unwrap_or(f64::NAN))
                                .collect(),
                        )
                    }
                    _ if s.null_count() > 0 => return Err(nulls()),
                    DataType::UInt64 | DataType::UInt32 | DataType::UInt16 | DataType::UInt8 => {
                        let u = s.cast(&DataType::UInt64).map_err(|e| err(e.to_string()))?;
                        Values::U64(
                            u.u64()
                                .map_err(|e| err(e.to_string()))?
                                .iter()
                                .map(|v| v.unwrap_or(0))
                                .collect(),
                        )
                    }
                    DataType::Int64 | DataType::Int32 | DataType::Int16 | DataType::Int8 => {
                        let i = s.cast(&DataType::Int64).map_err(|e| err(e.to_string()))?;
                        Values::I64(
                            i.i64()
                                .map_err(|e| err(e.to_string()))?
                                .iter()
                                .map(|v| v.unwrap_or(0))
                                .collect(),
                        )
                    }
                    DataType::Boolean => Values::Bool(
                        s.bool()
                            .map_err(|e| err(e.to_string()))?
                            .iter()
                            .map(|v| v.unwrap_or(false))
                            .collect(),
                    ),
                    DataType::String => Values::Str(
                        s.str()
                            .map_err(|e| err(e.to_string()))?
                            .iter()
                            .map(|v| v.unwrap_or("").to_string())
                            .collect(),
                    ),
                    other => return Err(err(format!("type {other} is not a table type"))),
                };
                Ok((name, values))
            })
            .collect()
    }

    /// GitHub Markdown, numbers with `digits` significant decimals.
    pub fn to_markdown(&self, digits: usize) -> String {
        let cols = self.df.columns();
        let mut s = String::new();
        s.push('|');
        for c in cols {
            s.push_str(&format!(" {} |", c.name()));
        }
        s.push_str("\n|");
        for _ in cols {
            s.push_str("---|");
        }
        s.push('\n');
        for r in 0..self.df.height() {
            s.push('|');
            for c in cols {
                let cell = match c.get(r) {
                    Ok(AnyValue::Float64(v)) => format_number(v, digits),
                    Ok(AnyValue::Float32(v)) => format_number(v as f64, digits),
                    Ok(AnyValue::String(v)) => v.to_string(),
                    Ok(AnyValue::StringOwned(v)) => v.to_string(),
                    Ok(v) => v.to_string(),
                    Err(_) => String::new(),
                };
                s.push_str(&format!(" {cell} |"));
            }
            s.push('\n');
        }
        s
    }
}

/// A number for a table: fixed with `digits` decimals, scientific outside [1e-3, 1e6).
pub fn format_number(v: f64, digits: usize) -> String {
    if !v.is_finite() {
        return "-".into();
    }
    let a = v.abs();
    if a != 0.0 && !(1e-3..1e6).contains(&a) {
        format!("{v:.digits$e}")
    } else {
        format!("{v:.digits$}")
    }
}

/// Atomic write (temp file + rename) through the core's helper, of a file whose name the tool
/// made up (a table or `run.json` in a results folder): a symlink there is replaced, not followed.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    fif_core::io::write_atomic_own(path, bytes).map_err(|e| ReportError::Io {
        path: path.display().to_string(),
        why: e.to_string(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Issue 29, cause 10: a summary cut mid-row was read (its last row short, with nulls) and
    /// rendered on the results page.
    #[test]
    fn a_csv_cut_mid_row_is_refused() {
        let dir = std::env::temp_dir().join(format!("fif-report-cut-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let mut t = Table::new(vec![
            ("map", Values::Str(vec!["a".into(), "b".into()])),
            ("v", Values::F64(vec![540.732168485491, 2.0])),
        ])
        .unwrap();
        t.write(&dir, "s").unwrap();
        let path = dir.join("s.csv");
        assert_eq!(Table::read_csv(&path).unwrap().height(), 2);
        let text = std::fs::read_to_string(&path).unwrap();
        std::fs::write(&path, &text[..text.len() - 4]).unwrap();
        let e = Table::read_csv(&path).err().unwrap().to_string();
        assert!(e.contains("s.csv") && e.contains("cut short"), "{e}");
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn csv_and_parquet_round_trip_and_markdown_comes_from_the_data() {
        let dir = std::env::temp_dir().join(format!("fif-report-table-{}", std::process::id()));
        let mut t = Table::new(vec![
            ("map", Values::Str(vec!["G-I-70".into(), "Q-I-0.5".into()])),
            ("median_pct", Values::F64(vec![9.49, 64.26])),
            ("n", Values::U64(vec![200, 200])),
        ])
        .unwrap();
        t.write(&dir, "summary").unwrap();
        let back = Table::read_csv(&dir.join("summary.csv")).unwrap();
        assert_eq!(back.f64_column("median_pct").unwrap(), vec![9.49, 64.26]);
        assert_eq!(back.str_column("map").unwrap(), vec!["G-I-70", "Q-I-0.5"]);
        let pq = Table::read_parquet(&dir.join("summary.parquet")).unwrap();
        assert_eq!(pq.f64_column("n").unwrap(), vec![200.0, 200.0]);
        let md = t.to_markdown(2);
        assert!(md.contains("| G-I-70 | 9.49 | 200 |"), "{md}");
        assert!(
            Table::new(vec![
                ("a", Values::F64(vec![1.0])),
                ("b", Values::F64(vec![]))
            ])
            .is_err()
        );
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
