//! Tables built from rows by serde: the columns are the row type's field names in declaration
//! order, the column types its field types. No experiment writes a column list by hand.

use fif_report::Table;
use fif_report::table::Values;
use serde::Serialize;

use super::HarnessError;
use super::cells::{Cell, cells};

/// The table of `rows` (one record each). Every row must have the same fields with the same
/// types; an empty slice is an error (it has no columns to name).
pub fn table<R: Serialize>(rows: &[R]) -> Result<Table, HarnessError> {
    let mut records = rows.iter().map(cells);
    let first = records
        .next()
        .ok_or_else(|| HarnessError::Table("no rows to make a table of".into()))??;
    let mut columns: Vec<(&'static str, Values)> = first
        .into_iter()
        .map(|(name, cell)| (name, column_of(cell)))
        .collect();
    for (r, record) in records.enumerate() {
        let record = record?;
        if record.len() != columns.len() {
            return Err(HarnessError::Table(format!(
                "row {}: {} fields, the first row has {}",
                r + 1,
                record.len(),
                columns.len()
            )));
        }
        for ((name, values), (field, cell)) in columns.iter_mut().zip(record) {
            if *name != field || !push(values, cell) {
                return Err(HarnessError::Table(format!(
                    "row {}: field `{field}` does not match column `{name}` of the first row",
                    r + 1
                )));
            }
        }
    }
    Table::new(columns).map_err(|e| HarnessError::Table(e.to_string()))
}

fn column_of(cell: Cell) -> Values {
    match cell {
        Cell::Str(v) => Values::Str(vec![v]),
        Cell::F64(v) => Values::F64(vec![v]),
        Cell::U64(v) => Values::U64(vec![v]),
        Cell::I64(v) => Values::I64(vec![v]),
        Cell::Bool(v) => Values::Bool(vec![v]),
    }
}

/// Appends `cell` to `values`; false when the types differ.
fn push(values: &mut Values, cell: Cell) -> bool {
    match (values, cell) {
        (Values::Str(c), Cell::Str(v)) => c.push(v),
        (Values::F64(c), Cell::F64(v)) => c.push(v),
        (Values::U64(c), Cell::U64(v)) => c.push(v),
        (Values::I64(c), Cell::I64(v)) => c.push(v),
        (Values::Bool(c), Cell::Bool(v)) => c.push(v),
        _ => return false,
    }
    true
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Serialize)]
    struct Row {
        map: String,
        median_pct: f64,
        n: u64,
        exact: bool,
    }

    #[derive(Serialize)]
    struct Nested {
        inner: Vec<f64>,
    }

    #[test]
    fn the_columns_are_the_serde_field_names_in_order_with_their_types() {
        let rows = [
            Row {
                map: "G-I-70".into(),
                median_pct: 9.49,
                n: 200,
                exact: false,
            },
            Row {
                map: "Q-I-0.5".into(),
                median_pct: f64::NAN,
                n: 50,
                exact: true,
            },
        ];
        let t = table(&rows).unwrap();
        let names: Vec<String> =
            t.df.get_column_names()
                .into_iter()
                .map(|n| n.to_string())
                .collect();
        assert_eq!(names, ["map", "median_pct", "n", "exact"]);
        assert_eq!(t.str_column("map").unwrap(), ["G-I-70", "Q-I-0.5"]);
        let med = t.f64_column("median_pct").unwrap();
        assert_eq!(med[0], 9.49);
        assert!(med[1].is_nan());
        assert_eq!(t.f64_column("n").unwrap(), [200.0, 50.0]);
    }

    #[test]
    fn rows_that_are_not_flat_records_are_refused() {
        assert!(table::<Row>(&[]).is_err());
        assert!(table(&[Nested { inner: vec![1.0] }]).is_err());
        assert!(table(&[1.0_f64]).is_err());
    }
}
