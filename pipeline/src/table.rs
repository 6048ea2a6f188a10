//! Tidy tables (one observation per row) written as CSV and parquet via
//! polars, atomically, and read back.
//!
//! - theory: `route,alpha,quantity,s,value` (s null for one-time quantities)
//! - reduced: `source,alpha,quantity,s,value,stderr,n_traj`
//! - jackknife replicates of the two-time rows: `source,alpha,quantity,s,group,value`, the
//!   estimate with trajectory `group` left out (parquet only: it has groups x lags rows); the
//!   covariance between the lags of a curve follows from them (`stats::verdict`)
//!
//! In CSV a null is an empty field.

use crate::atomic::FileSet;
use polars::prelude::*;
use std::path::{Path, PathBuf};
use thiserror::Error;

#[derive(Debug, Error)]
pub enum TableError {
    #[error("{path}: {source}")]
    Io {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    #[error("{path}: {source}")]
    Polars {
        path: PathBuf,
        #[source]
        source: PolarsError,
    },
    #[error("{path}: column `{column}`: {message}")]
    Schema { path: PathBuf, column: String, message: String },
    #[error("{path}: unsupported extension (allowed: .csv, .parquet)")]
    Extension { path: PathBuf },
}

/// One row of a theory table.
#[derive(Debug, Clone, PartialEq)]
pub struct TheoryRow {
    pub route: String,
    pub alpha: f64,
    pub quantity: String,
    pub s: Option<f64>,
    pub value: f64,
}

/// One row of a reduced (measured) table.
#[derive(Debug, Clone, PartialEq)]
pub struct ReducedRow {
    pub source: String,
    pub alpha: f64,
    pub quantity: String,
    pub s: Option<f64>,
    pub value: f64,
    pub stderr: Option<f64>,
    pub n_traj: i64,
}

/// One jackknife replicate of a two-time reduced row: the estimate with group `group` left out.
#[derive(Debug, Clone, PartialEq)]
pub struct ReplicateRow {
    pub source: String,
    pub alpha: f64,
    pub quantity: String,
    pub s: f64,
    pub group: i64,
    pub value: f64,
}

pub const REPLICATE_COLUMNS: [&str; 6] = ["source", "alpha", "quantity", "s", "group", "value"];

/// The replicates table next to the reduced table `<stem>.parquet`.
pub fn replicates_path(stem: &Path) -> PathBuf {
    let name = stem.file_name().map(|n| n.to_string_lossy().to_string()).unwrap_or_default();
    stem.with_file_name(format!("{name}.jackknife.parquet"))
}

pub fn write_replicates(rows: &[ReplicateRow], stem: &Path) -> Result<PathBuf, TableError> {
    let mut set = FileSet::new();
    let path = stage_replicates(&mut set, rows, stem)?;
    commit(set, &path)?;
    Ok(path)
}

/// Stages the replicates table of `stem` in `set`.
pub fn stage_replicates(set: &mut FileSet, rows: &[ReplicateRow], stem: &Path) -> Result<PathBuf, TableError> {
    let path = replicates_path(stem);
    let perr = |source| TableError::Polars { path: path.clone(), source };
    let mut df = DataFrame::new(
        rows.len(),
        vec![
            col("source", rows.iter().map(|r| r.source.as_str()).collect::<Vec<_>>()),
            col("alpha", rows.iter().map(|r| r.alpha).collect::<Vec<_>>()),
            col("quantity", rows.iter().map(|r| r.quantity.as_str()).collect::<Vec<_>>()),
            col("s", rows.iter().map(|r| r.s).collect::<Vec<_>>()),
            col("group", rows.iter().map(|r| r.group).collect::<Vec<_>>()),
            col("value", rows.iter().map(|r| r.value).collect::<Vec<_>>()),
        ],
    )
    .map_err(perr)?;
    let bytes = parquet_bytes(&mut df, &[]).map_err(perr)?;
    set.add(&path, &bytes).map_err(|source| TableError::Io { path: path.clone(), source })?;
    Ok(path)
}

/// Renames a staged set into place (`path` names it in an error).
pub fn commit(set: FileSet, path: &Path) -> Result<Vec<PathBuf>, TableError> {
    set.commit().map_err(|source| TableError::Io { path: path.to_path_buf(), source })
}

pub fn read_replicates(path: &Path) -> Result<Vec<ReplicateRow>, TableError> {
    let schema = Schema::from_iter([
        Field::new("source".into(), DataType::String),
        Field::new("alpha".into(), DataType::Float64),
        Field::new("quantity".into(), DataType::String),
        Field::new("s".into(), DataType::Float64),
        Field::new("group".into(), DataType::Int64),
        Field::new("value".into(), DataType::Float64),
    ]);
    let df = read_frame(path, schema)?;
    check_columns(path, &df, &REPLICATE_COLUMNS)?;
    let (source, alpha, quantity, s, value) = (
        strs(path, &df, "source")?,
        f64s(path, &df, "alpha")?,
        strs(path, &df, "quantity")?,
        f64s(path, &df, "s")?,
        f64s(path, &df, "value")?,
    );
    let group = i64s(path, &df, "group")?;
    (0..df.height())
        .map(|i| {
            Ok(ReplicateRow {
                source: required(path, "source", i, source[i].clone())?,
                alpha: required(path, "alpha", i, alpha[i])?,
                quantity: required(path, "quantity", i, quantity[i].clone())?,
                s: required(path, "s", i, s[i])?,
                group: required(path, "group", i, group[i])?,
                value: required(path, "value", i, value[i])?,
            })
        })
        .collect()
}

pub const THEORY_COLUMNS: [&str; 5] = ["route", "alpha", "quantity", "s", "value"];
pub const REDUCED_COLUMNS: [&str; 7] = ["source", "alpha", "quantity", "s", "value", "stderr", "n_traj"];

fn col<T, P: ?Sized>(name: &str, values: T) -> Column
where
    Series: NamedFrom<T, P>,
{
    Column::new(name.into(), values)
}

pub fn theory_frame(rows: &[TheoryRow]) -> PolarsResult<DataFrame> {
    DataFrame::new(
        rows.len(),
        vec![
            col("route", rows.iter().map(|r| r.route.as_str()).collect::<Vec<_>>()),
            col("alpha", rows.iter().map(|r| r.alpha).collect::<Vec<_>>()),
            col("quantity", rows.iter().map(|r| r.quantity.as_str()).collect::<Vec<_>>()),
            col("s", rows.iter().map(|r| r.s).collect::<Vec<_>>()),
            col("value", rows.iter().map(|r| r.value).collect::<Vec<_>>()),
        ],
    )
}

pub fn reduced_frame(rows: &[ReducedRow]) -> PolarsResult<DataFrame> {
    DataFrame::new(
        rows.len(),
        vec![
            col("source", rows.iter().map(|r| r.source.as_str()).collect::<Vec<_>>()),
            col("alpha", rows.iter().map(|r| r.alpha).collect::<Vec<_>>()),
            col("quantity", rows.iter().map(|r| r.quantity.as_str()).collect::<Vec<_>>()),
            col("s", rows.iter().map(|r| r.s).collect::<Vec<_>>()),
            col("value", rows.iter().map(|r| r.value).collect::<Vec<_>>()),
            col("stderr", rows.iter().map(|r| r.stderr).collect::<Vec<_>>()),
            col("n_traj", rows.iter().map(|r| r.n_traj).collect::<Vec<_>>()),
        ],
    )
}

fn theory_schema() -> Schema {
    Schema::from_iter([
        Field::new("route".into(), DataType::String),
        Field::new("alpha".into(), DataType::Float64),
        Field::new("quantity".into(), DataType::String),
        Field::new("s".into(), DataType::Float64),
        Field::new("value".into(), DataType::Float64),
    ])
}

fn reduced_schema() -> Schema {
    Schema::from_iter([
        Field::new("source".into(), DataType::String),
        Field::new("alpha".into(), DataType::Float64),
        Field::new("quantity".into(), DataType::String),
        Field::new("s".into(), DataType::Float64),
        Field::new("value".into(), DataType::Float64),
        Field::new("stderr".into(), DataType::Float64),
        Field::new("n_traj".into(), DataType::Int64),
    ])
}

/// CSV bytes of a frame (header, nulls as empty fields, shortest
/// round-trip float formatting).
pub fn csv_bytes(df: &mut DataFrame) -> PolarsResult<Vec<u8>> {
    let mut buf = Vec::new();
    CsvWriter::new(&mut buf).include_header(true).n_threads(1).finish(df)?;
    Ok(buf)
}

/// Parquet bytes of a frame, with optional file-level key/value metadata.
pub fn parquet_bytes(df: &mut DataFrame, metadata: &[(String, String)]) -> PolarsResult<Vec<u8>> {
    let mut buf = Vec::new();
    let kv = (!metadata.is_empty()).then(|| KeyValueMetadata::from_static(metadata.to_vec()));
    ParquetWriter::new(&mut buf).set_parallel(false).with_key_value_metadata(kv).finish(df)?;
    Ok(buf)
}

/// Stages `<stem>.csv` and `<stem>.parquet` in `set`. Both are serialised in memory first, so a
/// serialisation error stages nothing.
pub fn stage_csv_and_parquet(set: &mut FileSet, df: &mut DataFrame, stem: &Path) -> Result<[PathBuf; 2], TableError> {
    let csv_path = stem.with_extension("csv");
    let pq_path = stem.with_extension("parquet");
    let csv = csv_bytes(df).map_err(|source| TableError::Polars { path: csv_path.clone(), source })?;
    let pq = parquet_bytes(df, &[]).map_err(|source| TableError::Polars { path: pq_path.clone(), source })?;
    set.add(&pq_path, &pq).map_err(|source| TableError::Io { path: pq_path.clone(), source })?;
    set.add(&csv_path, &csv).map_err(|source| TableError::Io { path: csv_path.clone(), source })?;
    Ok([csv_path, pq_path])
}

/// Writes a theory table as `<stem>.{csv,parquet}`, both or neither ([`FileSet`]).
pub fn write_theory(rows: &[TheoryRow], stem: &Path) -> Result<[PathBuf; 2], TableError> {
    let mut set = FileSet::new();
    let paths = stage_theory(&mut set, rows, stem)?;
    commit(set, stem)?;
    Ok(paths)
}

pub fn stage_theory(set: &mut FileSet, rows: &[TheoryRow], stem: &Path) -> Result<[PathBuf; 2], TableError> {
    let mut df = theory_frame(rows).map_err(|source| TableError::Polars { path: stem.to_path_buf(), source })?;
    stage_csv_and_parquet(set, &mut df, stem)
}

/// Writes a reduced table as `<stem>.{csv,parquet}`, both or neither ([`FileSet`]).
pub fn write_reduced(rows: &[ReducedRow], stem: &Path) -> Result<[PathBuf; 2], TableError> {
    let mut set = FileSet::new();
    let paths = stage_reduced(&mut set, rows, stem)?;
    commit(set, stem)?;
    Ok(paths)
}

pub fn stage_reduced(set: &mut FileSet, rows: &[ReducedRow], stem: &Path) -> Result<[PathBuf; 2], TableError> {
    let mut df = reduced_frame(rows).map_err(|source| TableError::Polars { path: stem.to_path_buf(), source })?;
    stage_csv_and_parquet(set, &mut df, stem)
}

/// Reads a `.csv` (with the table's schema imposed) or `.parquet` file.
pub fn read_frame(path: &Path, schema: Schema) -> Result<DataFrame, TableError> {
    let perr = |source| TableError::Polars { path: path.to_path_buf(), source };
    match path.extension().and_then(|e| e.to_str()) {
        Some("parquet") => {
            let f = std::fs::File::open(path).map_err(|source| TableError::Io { path: path.to_path_buf(), source })?;
            ParquetReader::new(f).finish().map_err(perr)
        }
        Some("csv") => CsvReadOptions::default()
            .with_has_header(true)
            .with_schema(Some(Arc::new(schema)))
            .try_into_reader_with_file_path(Some(path.to_path_buf()))
            .and_then(|r| r.finish())
            .map_err(perr),
        _ => Err(TableError::Extension { path: path.to_path_buf() }),
    }
}

fn check_columns(path: &Path, df: &DataFrame, expected: &[&str]) -> Result<(), TableError> {
    let names: Vec<String> = df.get_column_names().iter().map(|s| s.to_string()).collect();
    if names != expected {
        return Err(TableError::Schema {
            path: path.to_path_buf(),
            column: names.join(","),
            message: format!("expected columns {}", expected.join(",")),
        });
    }
    Ok(())
}

fn f64s(path: &Path, df: &DataFrame, name: &str) -> Result<Vec<Option<f64>>, TableError> {
    let c = df.column(name).map_err(|source| TableError::Polars { path: path.to_path_buf(), source })?;
    let c = c.cast(&DataType::Float64).map_err(|source| TableError::Polars { path: path.to_path_buf(), source })?;
    let ca = c.f64().map_err(|source| TableError::Polars { path: path.to_path_buf(), source })?;
    Ok(ca.iter().collect())
}

fn i64s(path: &Path, df: &DataFrame, name: &str) -> Result<Vec<Option<i64>>, TableError> {
    let perr = |source| TableError::Polars { path: path.to_path_buf(), source };
    let c = df.column(name).map_err(perr)?.cast(&DataType::Int64).map_err(perr)?;
    Ok(c.i64().map_err(perr)?.iter().collect())
}

fn strs(path: &Path, df: &DataFrame, name: &str) -> Result<Vec<Option<String>>, TableError> {
    let c = df.column(name).map_err(|source| TableError::Polars { path: path.to_path_buf(), source })?;
    let ca = c.str().map_err(|source| TableError::Polars { path: path.to_path_buf(), source })?;
    Ok(ca.iter().map(|o| o.map(str::to_string)).collect())
}

fn required<T>(path: &Path, column: &str, row: usize, v: Option<T>) -> Result<T, TableError> {
    v.ok_or_else(|| TableError::Schema {
        path: path.to_path_buf(),
        column: column.to_string(),
        message: format!("null in row {row}"),
    })
}

pub fn read_theory(path: &Path) -> Result<Vec<TheoryRow>, TableError> {
    let df = read_frame(path, theory_schema())?;
    check_columns(path, &df, &THEORY_COLUMNS)?;
    let (route, alpha, quantity, s, value) = (
        strs(path, &df, "route")?,
        f64s(path, &df, "alpha")?,
        strs(path, &df, "quantity")?,
        f64s(path, &df, "s")?,
        f64s(path, &df, "value")?,
    );
    (0..df.height())
        .map(|i| {
            Ok(TheoryRow {
                route: required(path, "route", i, route[i].clone())?,
                alpha: required(path, "alpha", i, alpha[i])?,
                quantity: required(path, "quantity", i, quantity[i].clone())?,
                s: s[i],
                value: required(path, "value", i, value[i])?,
            })
        })
        .collect()
}

pub fn read_reduced(path: &Path) -> Result<Vec<ReducedRow>, TableError> {
    let df = read_frame(path, reduced_schema())?;
    check_columns(path, &df, &REDUCED_COLUMNS)?;
    let (source, alpha, quantity, s, value, stderr) = (
        strs(path, &df, "source")?,
        f64s(path, &df, "alpha")?,
        strs(path, &df, "quantity")?,
        f64s(path, &df, "s")?,
        f64s(path, &df, "value")?,
        f64s(path, &df, "stderr")?,
    );
    let n_traj = i64s(path, &df, "n_traj")?;
    (0..df.height())
        .map(|i| {
            Ok(ReducedRow {
                source: required(path, "source", i, source[i].clone())?,
                alpha: required(path, "alpha", i, alpha[i])?,
                quantity: required(path, "quantity", i, quantity[i].clone())?,
                s: s[i],
                value: required(path, "value", i, value[i])?,
                stderr: stderr[i],
                n_traj: required(path, "n_traj", i, n_traj[i])?,
            })
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scratch(name: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!("usf-table-{}-{name}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        d
    }

    #[test]
    fn theory_round_trip_csv_and_parquet() {
        let rows = vec![
            TheoryRow { route: "paper".into(), alpha: 0.9, quantity: "B22_0".into(), s: None, value: 1.0 + 1.0 / 3.0 },
            TheoryRow { route: "exact".into(), alpha: 0.8, quantity: "B22_s".into(), s: Some(0.25), value: -1e-17 },
        ];
        let d = scratch("theory");
        let [csv, pq] = write_theory(&rows, &d.join("t")).unwrap();
        assert_eq!(read_theory(&pq).unwrap(), rows);
        // CSV must round-trip floats exactly too (shortest representation).
        assert_eq!(read_theory(&csv).unwrap(), rows);
        let text = std::fs::read_to_string(&csv).unwrap();
        assert!(text.starts_with("route,alpha,quantity,s,value\n"), "{text}");
        assert!(text.contains("paper,0.9,B22_0,,"), "one-time s must be empty: {text}");
        std::fs::remove_dir_all(&d).unwrap();
    }

    #[test]
    fn reduced_round_trip() {
        let rows = vec![
            ReducedRow {
                source: "md".into(),
                alpha: 0.7,
                quantity: "B33_s_norm".into(),
                s: Some(1.5),
                value: 0.123456789012345,
                stderr: Some(0.01),
                n_traj: 300,
            },
            ReducedRow {
                source: "md".into(),
                alpha: 0.7,
                quantity: "n_unstable".into(),
                s: None,
                value: 2.0,
                stderr: None,
                n_traj: 302,
            },
        ];
        let d = scratch("reduced");
        let [csv, pq] = write_reduced(&rows, &d.join("r")).unwrap();
        assert_eq!(read_reduced(&pq).unwrap(), rows);
        assert_eq!(read_reduced(&csv).unwrap(), rows);
        std::fs::remove_dir_all(&d).unwrap();
    }

    #[test]
    fn replicates_round_trip_next_to_the_reduced_table() {
        let rows: Vec<ReplicateRow> = (0..3)
            .map(|g| ReplicateRow {
                source: "md".into(),
                alpha: 0.8,
                quantity: "B22_s_norm".into(),
                s: 0.1 * g as f64,
                group: g,
                value: 1.0 / (g as f64 + 3.0),
            })
            .collect();
        let d = scratch("replicates");
        let p = write_replicates(&rows, &d.join("fig5")).unwrap();
        assert_eq!(p, d.join("fig5.jackknife.parquet"));
        assert_eq!(read_replicates(&p).unwrap(), rows);
        std::fs::remove_dir_all(&d).unwrap();
    }

    #[test]
    fn wrong_columns_are_rejected() {
        let d = scratch("wrong");
        std::fs::create_dir_all(&d).unwrap();
        let p = d.join("bad.csv");
        std::fs::write(&p, "route,alpha,quantity,value\npaper,0.5,B22_0,1\n").unwrap();
        assert!(read_theory(&p).is_err());
        std::fs::remove_dir_all(&d).unwrap();
    }
}
