//! Landmark CSV (`x,y,z`) and pose CSV (`tx,ty,tz,qw,qx,qy,qz`) files, with errors that name the
//! file, the line and the field. Extra columns are ignored and column order is free, but a header
//! must not name a column twice and every row must have exactly as many cells as the header (so a
//! decimal-comma file, `2,311,2,734` under `x,y,z`, is refused instead of misread). Coordinates
//! must pass [`fif_core::limits::check_coordinate`] (finite, within 1000 km).

use std::fmt::Write as _;
use std::path::Path;

use fif_core::{FifError, Point3, Pose, Vector3};

/// A file that could not be read or written.
#[derive(Debug, thiserror::Error)]
pub enum FileError {
    /// The OS said no.
    #[error("{path}: {why}")]
    Io {
        /// The file.
        path: String,
        /// Why.
        why: String,
    },
    /// The header lacks a column.
    #[error("{path}: header has no column '{column}' (expected {expected})")]
    MissingColumn {
        /// The file.
        path: String,
        /// The missing column.
        column: String,
        /// The expected header.
        expected: String,
    },
    /// A cell is bad.
    #[error("{path}: line {line} (row {row}), field '{field}': {why} (value '{value}')")]
    BadCell {
        /// The file.
        path: String,
        /// 1-based line number.
        line: usize,
        /// 0-based data row.
        row: usize,
        /// The column name.
        field: String,
        /// The cell text.
        value: String,
        /// What is wrong.
        why: String,
    },
    /// The header names a column twice.
    #[error("{path}: header names column '{column}' twice")]
    DuplicateColumn {
        /// The file.
        path: String,
        /// The repeated column.
        column: String,
    },
    /// A row has another number of cells than the header.
    #[error(
        "{path}: line {line} (row {row}) has {cells} cells but the header has {columns} (a decimal comma, a missing or an extra cell?)"
    )]
    CellCount {
        /// The file.
        path: String,
        /// 1-based line number.
        line: usize,
        /// 0-based data row.
        row: usize,
        /// Cells in the row.
        cells: usize,
        /// Columns in the header.
        columns: usize,
    },
    /// A row is bad as a whole.
    #[error("{path}: line {line} (row {row}): {source}")]
    BadRow {
        /// The file.
        path: String,
        /// 1-based line number.
        line: usize,
        /// 0-based data row.
        row: usize,
        /// The core's complaint.
        source: FifError,
    },
    /// No data rows.
    #[error("{path}: {what} file has no data rows")]
    Empty {
        /// The file.
        path: String,
        /// landmark or pose.
        what: String,
    },
}

/// The whole text of `path`, allocated fallibly (a file larger than memory is an error).
fn read_text(path: &Path) -> Result<String, FileError> {
    use std::io::Read;
    let io = |why: String| FileError::Io {
        path: path.display().to_string(),
        why,
    };
    let mut f = std::fs::File::open(path).map_err(|e| io(e.to_string()))?;
    let len = f.metadata().map(|m| m.len()).unwrap_or(0);
    let mut text = String::new();
    text.try_reserve_exact(usize::try_from(len).unwrap_or(usize::MAX))
        .map_err(|_| io(format!("file of {len} bytes does not fit in memory")))?;
    f.read_to_string(&mut text).map_err(|e| io(e.to_string()))?;
    Ok(text)
}

/// Reads a CSV of numbers with the given columns; returns one array per row. `coordinate[k]`
/// marks the columns that are positions (bounded by `MAX_COORDINATE`).
fn read_table<const N: usize>(
    path: &Path,
    columns: [&str; N],
    coordinate: [bool; N],
    what: &str,
) -> Result<Vec<(usize, [f64; N])>, FileError> {
    let p = path.display().to_string();
    let text = read_text(path)?;
    let mut lines = text
        .lines()
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty());
    let expected = columns.join(",");
    let (_, header) = lines.next().ok_or_else(|| FileError::Empty {
        path: p.clone(),
        what: what.into(),
    })?;
    let names: Vec<&str> = header
        .split(',')
        .map(|s| s.trim().trim_start_matches('\u{feff}'))
        .collect();
    for (k, n) in names.iter().enumerate() {
        if names[..k].contains(n) {
            return Err(FileError::DuplicateColumn {
                path: p.clone(),
                column: (*n).into(),
            });
        }
    }
    let mut idx = [0usize; N];
    for (k, c) in columns.iter().enumerate() {
        idx[k] = names
            .iter()
            .position(|n| n == c)
            .ok_or_else(|| FileError::MissingColumn {
                path: p.clone(),
                column: (*c).into(),
                expected: expected.clone(),
            })?;
    }
    let mut out = Vec::new();
    for (row, (ln, line)) in lines.enumerate() {
        let cells: Vec<&str> = line.split(',').map(str::trim).collect();
        if cells.len() != names.len() {
            return Err(FileError::CellCount {
                path: p.clone(),
                line: ln + 1,
                row,
                cells: cells.len(),
                columns: names.len(),
            });
        }
        let mut vals = [0.0; N];
        for k in 0..N {
            let bad = |value: &str, why: &str| FileError::BadCell {
                path: p.clone(),
                line: ln + 1,
                row,
                field: columns[k].into(),
                value: value.into(),
                why: why.into(),
            };
            let cell = cells.get(idx[k]).ok_or_else(|| bad("", "missing cell"))?;
            let v: f64 = cell.parse().map_err(|_| bad(cell, "not a number"))?;
            if !v.is_finite() {
                return Err(bad(cell, "not finite"));
            }
            if coordinate[k] && v.abs() > fif_core::limits::MAX_COORDINATE {
                return Err(bad(
                    cell,
                    &format!(
                        "|coordinate| must be <= {:e} m",
                        fif_core::limits::MAX_COORDINATE
                    ),
                ));
            }
            vals[k] = v;
        }
        out.push((ln + 1, vals));
    }
    if out.is_empty() {
        return Err(FileError::Empty {
            path: p,
            what: what.into(),
        });
    }
    Ok(out)
}

/// Reads a landmark CSV with header `x,y,z`. An empty file is an error.
pub fn read_landmarks(path: &Path) -> Result<Vec<Point3>, FileError> {
    Ok(read_table(path, ["x", "y", "z"], [true; 3], "landmark")?
        .into_iter()
        .map(|(_, v)| Point3::new(v[0], v[1], v[2]))
        .collect())
}

/// Reads a landmark CSV with columns `x,y,z,view_x,view_y,view_z` (the COLMAP mapping's
/// export: position and unit average view direction, landmark towards cameras). View
/// directions are normalised; a zero one is an error naming the row.
pub fn read_landmarks_with_views(path: &Path) -> Result<(Vec<Point3>, Vec<Vector3>), FileError> {
    let p = path.display().to_string();
    let rows = read_table(
        path,
        ["x", "y", "z", "view_x", "view_y", "view_z"],
        [true, true, true, false, false, false],
        "landmark",
    )?;
    let mut points = Vec::with_capacity(rows.len());
    let mut views = Vec::with_capacity(rows.len());
    for (row, (line, v)) in rows.into_iter().enumerate() {
        let d = Vector3::new(v[3], v[4], v[5]);
        let n = d.norm();
        if n.is_nan() || n <= 1e-12 {
            return Err(FileError::BadCell {
                path: p,
                line,
                row,
                field: "view_x".into(),
                value: format!("({}, {}, {})", v[3], v[4], v[5]),
                why: "view direction is zero".into(),
            });
        }
        points.push(Point3::new(v[0], v[1], v[2]));
        views.push(d / n);
    }
    Ok((points, views))
}

/// Writes a landmark CSV with view directions (atomically), full precision.
pub fn write_landmarks_with_views(
    path: &Path,
    landmarks: &[Point3],
    views: &[Vector3],
) -> Result<(), FileError> {
    let mut s = String::from("x,y,z,view_x,view_y,view_z\n");
    for (p, v) in landmarks.iter().zip(views) {
        let _ = writeln!(s, "{},{},{},{},{},{}", p.x, p.y, p.z, v.x, v.y, v.z);
    }
    write(path, &s)
}

/// Reads a pose CSV with header `tx,ty,tz,qw,qx,qy,qz` (Hamilton quaternion of `R_wc`),
/// applying the core's quaternion policy (norm within 1e-6 of 1, then normalised).
pub fn read_poses(path: &Path) -> Result<Vec<Pose>, FileError> {
    let p = path.display().to_string();
    read_table(
        path,
        ["tx", "ty", "tz", "qw", "qx", "qy", "qz"],
        [true, true, true, false, false, false, false],
        "pose",
    )?
    .into_iter()
    .enumerate()
    .map(|(row, (line, v))| {
        Pose::from_quaternion([v[0], v[1], v[2]], [v[3], v[4], v[5], v[6]]).map_err(|source| {
            FileError::BadRow {
                path: p.clone(),
                line,
                row,
                source,
            }
        })
    })
    .collect()
}

fn write(path: &Path, text: &str) -> Result<(), FileError> {
    fif_core::io::write_atomic(path, text.as_bytes()).map_err(|e| FileError::Io {
        path: path.display().to_string(),
        why: e.to_string(),
    })
}

/// Writes a landmark CSV (atomically), full precision.
pub fn write_landmarks(path: &Path, landmarks: &[Point3]) -> Result<(), FileError> {
    write(path, &landmarks_csv(landmarks))
}

/// The text of a landmark CSV (`x,y,z`), full precision.
pub fn landmarks_csv(landmarks: &[Point3]) -> String {
    let mut s = String::from("x,y,z\n");
    for p in landmarks {
        let _ = writeln!(s, "{},{},{}", p.x, p.y, p.z);
    }
    s
}

/// Writes a pose CSV (atomically), full precision.
pub fn write_poses(path: &Path, poses: &[Pose]) -> Result<(), FileError> {
    write(path, &poses_csv(poses))
}

/// The text of a pose CSV (`tx,ty,tz,qw,qx,qy,qz`), full precision.
pub fn poses_csv(poses: &[Pose]) -> String {
    let mut s = String::from("tx,ty,tz,qw,qx,qy,qz\n");
    for p in poses {
        let q = p.quaternion();
        let t = p.translation;
        let _ = writeln!(
            s,
            "{},{},{},{},{},{},{}",
            t.x, t.y, t.z, q[0], q[1], q[2], q[3]
        );
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tmp(name: &str, text: &str) -> std::path::PathBuf {
        let dir = std::env::temp_dir().join(format!("fif-sim-files-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let p = dir.join(name);
        std::fs::write(&p, text).unwrap();
        p
    }

    #[test]
    fn round_trip_is_exact() {
        let lm = crate::paper_landmarks(1);
        let poses = crate::random_poses(20, [-1.0; 3], [1.0; 3], 2);
        let (a, b) = (tmp("lm.csv", ""), tmp("poses.csv", ""));
        write_landmarks(&a, &lm).unwrap();
        write_poses(&b, &poses).unwrap();
        assert_eq!(read_landmarks(&a).unwrap(), lm);
        for (p, q) in read_poses(&b).unwrap().iter().zip(&poses) {
            assert!((p.rotation.matrix() - q.rotation.matrix()).norm() < 1e-15);
            assert_eq!(p.translation, q.translation);
        }
    }

    #[test]
    fn errors_name_file_line_and_field() {
        let e = read_landmarks(&tmp("a.csv", "x,y\n1,2\n"))
            .unwrap_err()
            .to_string();
        assert!(e.contains("a.csv") && e.contains("'z'"), "{e}");
        let e = read_landmarks(&tmp("b.csv", "x,y,z\n1,2,3\n1,oops,3\n"))
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("b.csv") && e.contains("line 3") && e.contains("'y'") && e.contains("oops"),
            "{e}"
        );
        let e = read_landmarks(&tmp("c.csv", "x,y,z\n1,NaN,3\n"))
            .unwrap_err()
            .to_string();
        assert!(e.contains("not finite"), "{e}");
        let e = read_landmarks(&tmp("d.csv", "x,y,z\n"))
            .unwrap_err()
            .to_string();
        assert!(e.contains("no data rows"), "{e}");
        let e = read_poses(&tmp(
            "e.csv",
            "tx,ty,tz,qw,qx,qy,qz\n0,0,0,1,0,0,0\n0,0,0,0.9,0,0,0\n",
        ))
        .unwrap_err()
        .to_string();
        assert!(
            e.contains("e.csv") && e.contains("line 3") && e.contains("norm"),
            "{e}"
        );
    }

    #[test]
    fn regression_csv_cell_count_and_duplicate_columns() {
        // A decimal-comma file under x,y,z was read as x=2, y=311 (issue 10, cause 6).
        let e = read_landmarks(&tmp("dc.csv", "x,y,z\n2,311,2,734,1,5\n"))
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("dc.csv") && e.contains("6 cells") && e.contains("header has 3"),
            "{e}"
        );
        let e = read_landmarks(&tmp("four.csv", "x,y,z\n1,2,3,4\n"))
            .unwrap_err()
            .to_string();
        assert!(e.contains("line 2") && e.contains("4 cells"), "{e}");
        let e = read_landmarks(&tmp("dup.csv", "x,x,y,z\n1,2,3,4\n"))
            .unwrap_err()
            .to_string();
        assert!(e.contains("dup.csv") && e.contains("'x' twice"), "{e}");
        // Extra columns and free order stay accepted.
        let lm = read_landmarks(&tmp("extra.csv", "id,z,y,x\n7,3,2,1\n")).unwrap();
        assert_eq!(lm, vec![Point3::new(1.0, 2.0, 3.0)]);
    }

    #[test]
    fn regression_csv_coordinates_beyond_the_bound_are_refused() {
        let e = read_landmarks(&tmp("far.csv", "x,y,z\n1e200,0,0\n"))
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("far.csv") && e.contains("'x'") && e.contains("1e200"),
            "{e}"
        );
        let e = read_poses(&tmp("farp.csv", "tx,ty,tz,qw,qx,qy,qz\n0,-2e6,0,1,0,0,0\n"))
            .unwrap_err()
            .to_string();
        assert!(e.contains("'ty'"), "{e}");
    }
}
