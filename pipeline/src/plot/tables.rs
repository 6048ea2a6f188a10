//! The two tidy inputs of `plot`, read with polars from CSV or parquet.
//!
//! theory:  `route,alpha,quantity,s,value`                   (s empty for one-time quantities)
//! reduced: `source,alpha,quantity,s,value,stderr,n_traj`

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use polars::prelude::*;

use super::PlotError;

#[derive(Debug, Clone, PartialEq)]
pub struct TheoryRow {
    pub route: String,
    pub alpha: f64,
    pub quantity: String,
    pub s: Option<f64>,
    pub value: f64,
}

#[derive(Debug, Clone, PartialEq)]
pub struct ReducedRow {
    pub source: String,
    pub alpha: f64,
    pub quantity: String,
    pub s: Option<f64>,
    pub value: f64,
    pub stderr: f64,
    pub n_traj: i64,
}

/// All rows of both tables, deduplicated (several files may carry the same row).
#[derive(Debug, Clone, Default)]
pub struct Tables {
    pub theory: Vec<TheoryRow>,
    pub reduced: Vec<ReducedRow>,
    /// The files read, in reading order, for the caption.
    pub files: Vec<PathBuf>,
}

/// Two alphas (or two s) name the same grid point: they come from the same decimal in a config,
/// possibly through different arithmetic in another stage.
pub fn same(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-9 * a.abs().max(b.abs()).max(1.0)
}

impl Tables {
    /// Reads the theory and reduced inputs. Each path is a file (`.csv` or `.parquet`) or a
    /// directory, of which every `.parquet` file is read, and every `.csv` without a `.parquet`
    /// sibling of the same stem (the stages write both with the same content).
    pub fn read(theory: &[PathBuf], reduced: &[PathBuf]) -> Result<Self, PlotError> {
        let mut t = Tables::default();
        let mut th = BTreeMap::new();
        for f in expand(theory)? {
            for r in read_theory_file(&f)? {
                let key = (r.route.clone(), r.quantity.clone(), r.alpha.to_bits(), r.s.map(f64::to_bits));
                if let Some(old) = th.insert(key, (r.clone(), f.clone()))
                    && old.0.value.to_bits() != r.value.to_bits()
                {
                    return Err(conflict(&f, &old.1, &format!("{r:?}"), old.0.value, r.value));
                }
            }
            t.files.push(f);
        }
        let mut re = BTreeMap::new();
        for f in expand(reduced)? {
            for r in read_reduced_file(&f)? {
                let key = (r.source.clone(), r.quantity.clone(), r.alpha.to_bits(), r.s.map(f64::to_bits));
                if let Some(old) = re.insert(key, (r.clone(), f.clone()))
                    && old.0 != r
                {
                    return Err(conflict(&f, &old.1, &format!("{r:?}"), old.0.value, r.value));
                }
            }
            t.files.push(f);
        }
        t.theory = th.into_values().map(|(r, _)| r).collect();
        t.reduced = re.into_values().map(|(r, _)| r).collect();
        Ok(t)
    }
}

fn conflict(f: &Path, g: &Path, row: &str, a: f64, b: f64) -> PlotError {
    PlotError::Table { path: f.to_path_buf(), msg: format!("row {row} has value {b} here but {a} in {}", g.display()) }
}

fn expand(paths: &[PathBuf]) -> Result<Vec<PathBuf>, PlotError> {
    let mut out = Vec::new();
    for p in paths {
        if p.is_dir() {
            let mut files: Vec<PathBuf> = std::fs::read_dir(p)
                .map_err(|e| PlotError::io(p, e))?
                .filter_map(|e| e.ok().map(|e| e.path()))
                .filter(|f| f.is_file())
                .collect();
            files.sort();
            for f in &files {
                match f.extension().and_then(|e| e.to_str()) {
                    Some("parquet") => out.push(f.clone()),
                    Some("csv") if !f.with_extension("parquet").exists() => out.push(f.clone()),
                    _ => {}
                }
            }
        } else if p.is_file() {
            out.push(p.clone());
        } else {
            return Err(PlotError::Table { path: p.clone(), msg: "no such file or directory".into() });
        }
    }
    Ok(out)
}

fn read_frame(path: &Path) -> Result<DataFrame, PlotError> {
    let err = |e: PolarsError| PlotError::Table { path: path.to_path_buf(), msg: e.to_string() };
    match path.extension().and_then(|e| e.to_str()) {
        Some("parquet") => {
            let f = std::fs::File::open(path).map_err(|e| PlotError::io(path, e))?;
            ParquetReader::new(f).finish().map_err(err)
        }
        Some("csv") => CsvReadOptions::default()
            .with_has_header(true)
            .try_into_reader_with_file_path(Some(path.to_path_buf()))
            .and_then(|r| r.finish())
            .map_err(err),
        _ => Err(PlotError::Table { path: path.to_path_buf(), msg: "expected a .csv or .parquet file".into() }),
    }
}

struct Cols<'a> {
    df: &'a DataFrame,
    path: &'a Path,
}

impl Cols<'_> {
    fn err(&self, col: &str, msg: impl std::fmt::Display) -> PlotError {
        PlotError::Table { path: self.path.to_path_buf(), msg: format!("column {col}: {msg}") }
    }
    fn strs(&self, name: &str) -> Result<Vec<String>, PlotError> {
        let c = self.df.column(name).map_err(|e| self.err(name, e))?;
        let c = c.cast(&DataType::String).map_err(|e| self.err(name, e))?;
        let ca = c.str().map_err(|e| self.err(name, e))?;
        ca.iter()
            .enumerate()
            .map(|(i, v)| v.map(str::to_string).ok_or_else(|| self.err(name, format!("row {i} is empty"))))
            .collect()
    }
    fn opt_f64(&self, name: &str) -> Result<Vec<Option<f64>>, PlotError> {
        let c = self.df.column(name).map_err(|e| self.err(name, e))?;
        let c = c.strict_cast(&DataType::Float64).map_err(|e| self.err(name, e))?;
        Ok(c.f64().map_err(|e| self.err(name, e))?.iter().collect())
    }
    fn f64s(&self, name: &str) -> Result<Vec<f64>, PlotError> {
        self.opt_f64(name)?
            .into_iter()
            .enumerate()
            .map(|(i, v)| v.ok_or_else(|| self.err(name, format!("row {i} is empty"))))
            .collect()
    }
    fn i64s(&self, name: &str) -> Result<Vec<i64>, PlotError> {
        let c = self.df.column(name).map_err(|e| self.err(name, e))?;
        let c = c.strict_cast(&DataType::Int64).map_err(|e| self.err(name, e))?;
        let ca = c.i64().map_err(|e| self.err(name, e))?;
        ca.iter().enumerate().map(|(i, v)| v.ok_or_else(|| self.err(name, format!("row {i} is empty")))).collect()
    }
}

pub fn read_theory_file(path: &Path) -> Result<Vec<TheoryRow>, PlotError> {
    let df = read_frame(path)?;
    let c = Cols { df: &df, path };
    let (route, alpha, quantity, s, value) =
        (c.strs("route")?, c.f64s("alpha")?, c.strs("quantity")?, c.opt_f64("s")?, c.f64s("value")?);
    Ok((0..df.height())
        .map(|i| TheoryRow { route: route[i].clone(), alpha: alpha[i], quantity: quantity[i].clone(), s: s[i], value: value[i] })
        .collect())
}

pub fn read_reduced_file(path: &Path) -> Result<Vec<ReducedRow>, PlotError> {
    let df = read_frame(path)?;
    let c = Cols { df: &df, path };
    let (source, alpha, quantity, s) = (c.strs("source")?, c.f64s("alpha")?, c.strs("quantity")?, c.opt_f64("s")?);
    let (value, stderr, n_traj) = (c.f64s("value")?, c.opt_f64("stderr")?, c.i64s("n_traj")?);
    Ok((0..df.height())
        .map(|i| ReducedRow {
            source: source[i].clone(),
            alpha: alpha[i],
            quantity: quantity[i].clone(),
            s: s[i],
            value: value[i],
            stderr: stderr[i].unwrap_or(f64::NAN),
            n_traj: n_traj[i],
        })
        .collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_csv_with_empty_s_and_dedups_across_files() {
        let dir = std::env::temp_dir().join(format!("usf-plot-tables-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let a = dir.join("a.csv");
        let b = dir.join("b.csv");
        let body = "route,alpha,quantity,s,value\npaper,0.9,B22_0,,1.25\npaper,0.9,B22_s_norm,0.5,0.75\n";
        std::fs::write(&a, body).unwrap();
        std::fs::write(&b, body).unwrap();
        let red = dir.join("r.csv");
        std::fs::write(&red, "source,alpha,quantity,s,value,stderr,n_traj\nmd,0.9,B22_0,,1.3,0.02,300\n").unwrap();
        let t = Tables::read(&[dir.join("a.csv"), b.clone()], std::slice::from_ref(&red)).unwrap();
        assert_eq!(t.theory.len(), 2);
        assert_eq!(t.theory.iter().find(|r| r.s.is_none()).unwrap().value, 1.25);
        assert_eq!(t.reduced[0].n_traj, 300);
        assert_eq!(t.reduced[0].stderr, 0.02);

        std::fs::write(&b, body.replace("1.25", "1.26")).unwrap();
        let e = Tables::read(&[a, b], &[red]).unwrap_err().to_string();
        assert!(e.contains("1.26") && e.contains("1.25"), "{e}");
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
