//! Tables built from rows by serde: the columns are the row type's field names in declaration
//! order, the column types its field types. No experiment writes a column list by hand, and none
//! reads one back by hand either: [`read`] turns an [`Artifact`]'s table back into its row type
//! (the writer and the reader share the type, so a renamed field is a compile error on both
//! sides, or a load error naming the file and the field, never an empty column).

use fif_report::Table;
use fif_report::table::Values;
use serde::de::{self, DeserializeOwned, IntoDeserializer, Visitor};
use serde::{Deserializer, Serialize};

use super::HarnessError;
use super::cells::{Cell, cells};
use crate::layout::{Artifact, Layout};

/// The rows of the artifact `a` under `layout` (its Parquet file: the stored column types), as
/// the row type that wrote them. A missing file, a missing field or a value of another type is
/// an error naming the file.
pub fn read<R: DeserializeOwned>(layout: &Layout, a: &Artifact<R>) -> Result<Vec<R>, HarnessError> {
    let path = layout.artifact(a).with_extension("parquet");
    let bad = |why: String| HarnessError::Table(format!("{}: {why}", path.display()));
    let t = Table::read_parquet(&path).map_err(|e| bad(e.to_string()))?;
    rows(&t).map_err(|e| bad(e.to_string()))
}

/// As [`read`], or `None` when the artifact was not written (its experiment has not run there).
pub fn read_if_written<R: DeserializeOwned>(
    layout: &Layout,
    a: &Artifact<R>,
) -> Result<Option<Vec<R>>, HarnessError> {
    if layout.artifact(a).with_extension("parquet").exists() {
        read(layout, a).map(Some)
    } else {
        Ok(None)
    }
}

/// The rows of `t` as `R` (the inverse of [`table`]): each row's cells by column name.
pub fn rows<R: DeserializeOwned>(t: &Table) -> Result<Vec<R>, HarnessError> {
    let columns = t
        .columns()
        .map_err(|e| HarnessError::Table(e.to_string()))?;
    (0..t.height())
        .map(|i| {
            let record = columns.iter().map(|(name, v)| {
                let cell = match v {
                    Values::Str(x) => Cell::Str(x[i].clone()),
                    Values::F64(x) => Cell::F64(x[i]),
                    Values::U64(x) => Cell::U64(x[i]),
                    Values::I64(x) => Cell::I64(x[i]),
                    Values::Bool(x) => Cell::Bool(x[i]),
                };
                (name.as_str(), CellDe(cell))
            });
            R::deserialize(de::value::MapDeserializer::new(record))
                .map_err(|e| HarnessError::Table(format!("row {}: {e}", i + 1)))
        })
        .collect()
}

impl de::Error for HarnessError {
    fn custom<T: std::fmt::Display>(msg: T) -> Self {
        HarnessError::Table(msg.to_string())
    }
}

/// One cell as a serde value (unit enum variants from their text).
struct CellDe(Cell);

impl<'de> IntoDeserializer<'de, HarnessError> for CellDe {
    type Deserializer = Self;
    fn into_deserializer(self) -> Self {
        self
    }
}

impl<'de> Deserializer<'de> for CellDe {
    type Error = HarnessError;
    fn deserialize_any<V: Visitor<'de>>(self, v: V) -> Result<V::Value, HarnessError> {
        match self.0 {
            Cell::Str(s) => v.visit_string(s),
            Cell::F64(x) => v.visit_f64(x),
            Cell::U64(x) => v.visit_u64(x),
            Cell::I64(x) => v.visit_i64(x),
            Cell::Bool(x) => v.visit_bool(x),
        }
    }
    fn deserialize_enum<V: Visitor<'de>>(
        self,
        name: &'static str,
        variants: &'static [&'static str],
        v: V,
    ) -> Result<V::Value, HarnessError> {
        match self.0 {
            Cell::Str(s) => s.into_deserializer().deserialize_enum(name, variants, v),
            other => Err(HarnessError::Table(format!(
                "{other:?} is not a variant of {name}"
            ))),
        }
    }
    serde::forward_to_deserialize_any! {
        bool i8 i16 i32 i64 i128 u8 u16 u32 u64 u128 f32 f64 char str string bytes byte_buf
        option unit unit_struct newtype_struct seq tuple tuple_struct map struct identifier
        ignored_any
    }
}

/// The table of `rows` (one record each). Every row must have the same fields with the same
/// types; an empty slice is an error (it has no columns to name).
pub fn table<R: Serialize>(rows: &[R]) -> Result<Table, HarnessError> {
    of_records(rows.iter().map(cells))
}

/// The table of `(case id, rows)` pairs: every row with a first column `case_id` naming its
/// case (a row type with a field of that name is refused).
pub fn tagged_table<'a, R: Serialize + 'a>(
    cases: impl Iterator<Item = (&'a str, &'a [R])>,
) -> Result<Table, HarnessError> {
    of_records(cases.flat_map(|(id, rows)| {
        rows.iter().map(move |r| {
            let mut record = vec![(CASE_ID, Cell::Str(id.to_string()))];
            for (name, cell) in cells(r)? {
                if name == CASE_ID {
                    return Err(HarnessError::Table(format!(
                        "a row field is named `{CASE_ID}`, the column that names the case"
                    )));
                }
                record.push((name, cell));
            }
            Ok(record)
        })
    }))
}

/// The column of [`tagged_table`] that names the case.
pub const CASE_ID: &str = "case_id";

type Record = Vec<(&'static str, Cell)>;

fn of_records(
    mut records: impl Iterator<Item = Result<Record, HarnessError>>,
) -> Result<Table, HarnessError> {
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
    fn tagged_rows_name_their_case_in_the_first_column() {
        let row = |map: &str, n| Row {
            map: map.into(),
            median_pct: 1.0,
            n,
            exact: true,
        };
        let a = [row("PC", 1), row("PC", 2)];
        let b = [row("G-I-70", 3)];
        let cases = [("c1", &a[..]), ("c2", &b[..])];
        let t = tagged_table(cases.iter().map(|(id, r)| (*id, *r))).unwrap();
        assert_eq!(t.str_column(CASE_ID).unwrap(), ["c1", "c1", "c2"]);
        assert_eq!(t.f64_column("n").unwrap(), [1.0, 2.0, 3.0]);
        #[derive(Serialize)]
        struct Clash {
            case_id: u64,
        }
        let clash = [Clash { case_id: 1 }];
        assert!(tagged_table(std::iter::once(("c", &clash[..]))).is_err());
    }

    #[derive(Debug, Serialize, serde::Deserialize, PartialEq, Clone, Copy)]
    #[serde(rename_all = "kebab-case")]
    enum Kind {
        PaperLike,
        Dense,
    }

    #[derive(Debug, Serialize, serde::Deserialize, PartialEq)]
    struct Typed {
        kind: Kind,
        seed: u64,
        value: f64,
        ok: bool,
        name: String,
    }

    #[test]
    fn rows_read_back_are_the_rows_written_through_parquet() {
        let rows = vec![
            Typed {
                kind: Kind::PaperLike,
                seed: u64::MAX - 1,
                value: f64::NAN,
                ok: true,
                name: "r2-a20".into(),
            },
            Typed {
                kind: Kind::Dense,
                seed: 3,
                value: 0.1 + 0.2,
                ok: false,
                name: "".into(),
            },
        ];
        let dir = crate::testdir::TestDir::new("typed-rows");
        let layout = Layout::under(dir.path());
        const A: Artifact<Typed> = Artifact::new("typed", "rows");
        let mut t = table(&rows).unwrap();
        t.write(&layout.results("typed"), "rows").unwrap();
        let back = read(&layout, &A).unwrap();
        assert_eq!(back[1], rows[1]);
        assert_eq!(
            back[0].seed,
            u64::MAX - 1,
            "a u64 seed is not read through f64"
        );
        assert!(back[0].value.is_nan() && back[0].kind == Kind::PaperLike);
        // A field the table lacks is an error naming the file and the field.
        #[derive(Debug, serde::Deserialize)]
        #[allow(dead_code)]
        struct Renamed {
            seed_no: u64,
        }
        const B: Artifact<Renamed> = Artifact::new("typed", "rows");
        let e = read(&layout, &B).unwrap_err().to_string();
        assert!(e.contains("rows.parquet") && e.contains("seed_no"), "{e}");
        // A value of another type is an error too.
        #[derive(Debug, serde::Deserialize)]
        #[allow(dead_code)]
        struct WrongType {
            name: f64,
        }
        const C: Artifact<WrongType> = Artifact::new("typed", "rows");
        assert!(read(&layout, &C).is_err());
    }

    #[test]
    fn rows_that_are_not_flat_records_are_refused() {
        assert!(table::<Row>(&[]).is_err());
        assert!(table(&[Nested { inner: vec![1.0] }]).is_err());
        assert!(table(&[1.0_f64]).is_err());
    }
}
