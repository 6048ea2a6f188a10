//! One trajectory's time series as a parquet file: columns `time`,
//! `collisions`, the 11 moment sums ([`sim::MomentSums::NAMES`]), the 3
//! virial components and the 3 homogeneity modes; the trajectory's totals
//! ([`sim::TrajectoryStats`]), its index and seed, and a blake3 checksum of all of it as file
//! metadata; reading verifies the checksum (files written before it existed read as
//! [`Checked::Legacy`]). A run with
//! `final_velocities` also stores each trajectory's last velocities (columns `vx`, `vy`), with
//! the same identity and a blake3 checksum of the numbers, verified on reading.

use crate::atomic::write_bytes_atomic;
use crate::table::{TableError, parquet_bytes};
use polars::prelude::*;
use sim::{Homogeneity, MomentSums, Sample, Trajectory, TrajectoryStats};
use std::path::Path;

pub const VIRIAL_COLUMNS: [&str; 3] = ["virial_xx", "virial_xy", "virial_yy"];
pub const HOMOGENEITY_COLUMNS: [&str; 3] = ["density_mode_x", "density_mode_y", "velocity_profile_mode"];

const META_STATS: &str = "usf.stats";
const META_INDEX: &str = "usf.trajectory_index";
const META_SEED: &str = "usf.seed";

/// Identity of a stored trajectory, kept in the file's metadata.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct TrajectoryId {
    pub index: u64,
    pub seed: u64,
}

pub fn trajectory_frame(tr: &Trajectory) -> PolarsResult<DataFrame> {
    let s = &tr.samples;
    let mut cols = vec![
        Column::new("time".into(), s.iter().map(|x| x.time).collect::<Vec<_>>()),
        Column::new("collisions".into(), s.iter().map(|x| x.collisions).collect::<Vec<_>>()),
    ];
    for (k, name) in MomentSums::NAMES.iter().enumerate() {
        cols.push(Column::new((*name).into(), s.iter().map(|x| x.moments.to_array()[k]).collect::<Vec<_>>()));
    }
    for (k, name) in VIRIAL_COLUMNS.iter().enumerate() {
        cols.push(Column::new((*name).into(), s.iter().map(|x| x.virial[k]).collect::<Vec<_>>()));
    }
    let h: [fn(&Homogeneity) -> f64; 3] = [|h| h.density_mode_x, |h| h.density_mode_y, |h| h.velocity_profile_mode];
    for (name, get) in HOMOGENEITY_COLUMNS.iter().zip(h) {
        cols.push(Column::new((*name).into(), s.iter().map(|x| get(&x.homogeneity)).collect::<Vec<_>>()));
    }
    DataFrame::new(s.len(), cols)
}

/// Whether a read trajectory's checksum was verified.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Checked {
    Verified,
    /// Written before trajectories carried a checksum: nothing to verify against.
    Legacy,
}

const META_TRAJECTORY_CHECKSUM: &str = "usf.blake3";

/// blake3 of everything a trajectory file holds: identity, totals and every sample.
fn trajectory_checksum(tr: &Trajectory, id: TrajectoryId, stats_toml: &str) -> String {
    let mut h = blake3::Hasher::new();
    h.update(&id.index.to_le_bytes());
    h.update(&id.seed.to_le_bytes());
    h.update(stats_toml.as_bytes());
    for x in &tr.samples {
        h.update(&x.time.to_le_bytes());
        h.update(&x.collisions.to_le_bytes());
        for v in x.moments.to_array().iter().chain(&x.virial) {
            h.update(&v.to_le_bytes());
        }
        for v in [x.homogeneity.density_mode_x, x.homogeneity.density_mode_y, x.homogeneity.velocity_profile_mode] {
            h.update(&v.to_le_bytes());
        }
    }
    h.finalize().to_hex().to_string()
}

/// Writes the trajectory atomically to `path`.
pub fn write_trajectory(path: &Path, tr: &Trajectory, id: TrajectoryId) -> Result<(), TableError> {
    let perr = |source| TableError::Polars { path: path.to_path_buf(), source };
    let mut df = trajectory_frame(tr).map_err(perr)?;
    let stats = toml::to_string(&tr.stats).map_err(|e| TableError::Schema {
        path: path.to_path_buf(),
        column: META_STATS.into(),
        message: e.to_string(),
    })?;
    let meta = vec![
        (META_TRAJECTORY_CHECKSUM.to_string(), trajectory_checksum(tr, id, &stats)),
        (META_STATS.to_string(), stats),
        (META_INDEX.to_string(), id.index.to_string()),
        (META_SEED.to_string(), id.seed.to_string()),
    ];
    let bytes = parquet_bytes(&mut df, &meta).map_err(perr)?;
    write_bytes_atomic(path, &bytes).map_err(|source| TableError::Io { path: path.to_path_buf(), source })
}

/// A parquet reader and its file's key-value metadata.
type WithMetadata = (ParquetReader<std::fs::File>, Vec<(String, String)>);

/// A parquet reader on `path` and the file's key-value metadata.
fn open_with_metadata(path: &Path) -> Result<WithMetadata, TableError> {
    let f = std::fs::File::open(path).map_err(|source| TableError::Io { path: path.to_path_buf(), source })?;
    let mut reader = ParquetReader::new(f);
    let kv = reader
        .get_metadata()
        .map_err(|source| TableError::Polars { path: path.to_path_buf(), source })?
        .key_value_metadata()
        .clone()
        .unwrap_or_default()
        .into_iter()
        .filter_map(|kv| kv.value.map(|v| (kv.key, v)))
        .collect();
    Ok((reader, kv))
}

/// Reads a trajectory written by [`write_trajectory`], refusing one whose content does not match
/// its checksum.
pub fn read_trajectory(path: &Path) -> Result<(Trajectory, TrajectoryId, Checked), TableError> {
    let perr = |source| TableError::Polars { path: path.to_path_buf(), source };
    let schema_err =
        |column: &str, message: String| TableError::Schema { path: path.to_path_buf(), column: column.to_string(), message };
    let (reader, kv) = open_with_metadata(path)?;
    let get = |k: &str| kv.iter().find(|(key, _)| key == k).map(|(_, v)| v.clone());
    let stats_toml = get(META_STATS).ok_or_else(|| schema_err(META_STATS, "missing".into()))?;
    let stats: TrajectoryStats = toml::from_str(&stats_toml).map_err(|e| schema_err(META_STATS, e.to_string()))?;
    let parse_u64 = |k: &str| -> Result<u64, TableError> {
        get(k)
            .ok_or_else(|| schema_err(k, "missing".into()))?
            .parse()
            .map_err(|e: std::num::ParseIntError| schema_err(k, e.to_string()))
    };
    let id = TrajectoryId { index: parse_u64(META_INDEX)?, seed: parse_u64(META_SEED)? };
    let df = reader.finish().map_err(perr)?;

    let f64_col = |name: &str| -> Result<Vec<f64>, TableError> {
        let c = df.column(name).map_err(perr)?;
        let ca = c.f64().map_err(perr)?;
        finite_values(path, name, ca)
    };
    let time = f64_col("time")?;
    let collisions: Vec<u64> = {
        let c = df.column("collisions").map_err(perr)?;
        c.u64().map_err(perr)?.into_no_null_iter().collect()
    };
    let moments: Vec<Vec<f64>> = MomentSums::NAMES.iter().map(|n| f64_col(n)).collect::<Result<_, _>>()?;
    let virial: Vec<Vec<f64>> = VIRIAL_COLUMNS.iter().map(|n| f64_col(n)).collect::<Result<_, _>>()?;
    let homog: Vec<Vec<f64>> = HOMOGENEITY_COLUMNS.iter().map(|n| f64_col(n)).collect::<Result<_, _>>()?;
    let n = time.len();
    if collisions.len() != n {
        return Err(schema_err("collisions", "length differs from time".into()));
    }
    let samples = (0..n)
        .map(|i| Sample {
            time: time[i],
            collisions: collisions[i],
            moments: MomentSums::from_array(std::array::from_fn(|k| moments[k][i])),
            virial: [virial[0][i], virial[1][i], virial[2][i]],
            homogeneity: Homogeneity {
                density_mode_x: homog[0][i],
                density_mode_y: homog[1][i],
                velocity_profile_mode: homog[2][i],
            },
        })
        .collect();
    let tr = Trajectory { samples, stats };
    let checked = match get(META_TRAJECTORY_CHECKSUM) {
        None => Checked::Legacy,
        Some(c) if c == trajectory_checksum(&tr, id, &stats_toml) => Checked::Verified,
        Some(_) => {
            return Err(schema_err(
                META_TRAJECTORY_CHECKSUM,
                "the trajectory does not match its checksum (a corrupt file)".into(),
            ));
        }
    };
    Ok((tr, id, checked))
}

/// The column's values, refused when one is null or not finite (no trajectory or velocity holds one).
fn finite_values(path: &Path, name: &str, ca: &Float64Chunked) -> Result<Vec<f64>, TableError> {
    let schema_err =
        |column: &str, message: String| TableError::Schema { path: path.to_path_buf(), column: column.to_string(), message };
    if ca.null_count() > 0 {
        return Err(schema_err(name, "contains nulls".into()));
    }
    let v: Vec<f64> = ca.into_no_null_iter().collect();
    match v.iter().position(|x| !x.is_finite()) {
        Some(i) => Err(schema_err(name, format!("row {i} holds {}, not a finite number", v[i]))),
        None => Ok(v),
    }
}

const META_CHECKSUM: &str = "usf.velocities_blake3";

fn velocities_checksum(v: &[[f64; 2]]) -> String {
    let mut h = blake3::Hasher::new();
    for x in v {
        h.update(&x[0].to_le_bytes());
        h.update(&x[1].to_le_bytes());
    }
    h.finalize().to_hex().to_string()
}

/// Writes a trajectory's final peculiar velocities atomically to `path`.
pub fn write_velocities(path: &Path, v: &[[f64; 2]], id: TrajectoryId) -> Result<(), TableError> {
    let perr = |source| TableError::Polars { path: path.to_path_buf(), source };
    let cols = vec![
        Column::new("vx".into(), v.iter().map(|x| x[0]).collect::<Vec<_>>()),
        Column::new("vy".into(), v.iter().map(|x| x[1]).collect::<Vec<_>>()),
    ];
    let mut df = DataFrame::new(v.len(), cols).map_err(perr)?;
    let meta = vec![
        (META_INDEX.to_string(), id.index.to_string()),
        (META_SEED.to_string(), id.seed.to_string()),
        (META_CHECKSUM.to_string(), velocities_checksum(v)),
    ];
    let bytes = parquet_bytes(&mut df, &meta).map_err(perr)?;
    write_bytes_atomic(path, &bytes).map_err(|source| TableError::Io { path: path.to_path_buf(), source })
}

/// Reads velocities written by [`write_velocities`], refusing a file whose identity is not
/// `expected` or whose numbers do not match their checksum.
pub fn read_velocities(path: &Path, expected: TrajectoryId) -> Result<Vec<[f64; 2]>, TableError> {
    let perr = |source| TableError::Polars { path: path.to_path_buf(), source };
    let schema_err =
        |column: &str, message: String| TableError::Schema { path: path.to_path_buf(), column: column.to_string(), message };
    let (reader, kv) = open_with_metadata(path)?;
    let get =
        |k: &str| kv.iter().find(|(key, _)| key == k).map(|(_, v)| v.clone()).ok_or_else(|| schema_err(k, "missing".into()));
    for (k, want) in [(META_INDEX, expected.index), (META_SEED, expected.seed)] {
        let got = get(k)?;
        if got != want.to_string() {
            return Err(schema_err(
                k,
                format!("{got}, but this file should hold trajectory {} (seed {})", expected.index, expected.seed),
            ));
        }
    }
    let checksum = get(META_CHECKSUM)?;
    let df = reader.finish().map_err(perr)?;
    let col = |name: &str| -> Result<Vec<f64>, TableError> {
        let ca = df.column(name).map_err(perr)?.f64().map_err(perr)?.clone();
        finite_values(path, name, &ca)
    };
    let v: Vec<[f64; 2]> = col("vx")?.into_iter().zip(col("vy")?).map(|(x, y)| [x, y]).collect();
    if velocities_checksum(&v) != checksum {
        return Err(schema_err(
            META_CHECKSUM,
            "the velocities do not match their checksum (corrupt file: delete it and rerun simulate)".into(),
        ));
    }
    Ok(v)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn velocities_round_trip_and_refuse_foreign_or_corrupt_files() {
        let d = std::env::temp_dir().join(format!("usf-vel-{}", std::process::id()));
        let p = d.join("vel-00003.parquet");
        let v: Vec<[f64; 2]> = (0..50).map(|i| [0.1 * i as f64 - 2.0, (i as f64).sin()]).collect();
        let id = TrajectoryId { index: 3, seed: 99 };
        write_velocities(&p, &v, id).unwrap();
        assert_eq!(read_velocities(&p, id).unwrap(), v);
        let other = read_velocities(&p, TrajectoryId { index: 4, seed: 99 }).unwrap_err().to_string();
        assert!(other.contains("trajectory 4"), "{other}");
        assert!(read_velocities(&p, TrajectoryId { index: 3, seed: 98 }).is_err());
        // the same file with one number changed: same identity, wrong checksum
        let mut w = v.clone();
        w[10][1] += 1e-9;
        let meta = vec![
            (META_INDEX.to_string(), "3".to_string()),
            (META_SEED.to_string(), "99".to_string()),
            (META_CHECKSUM.to_string(), velocities_checksum(&v)),
        ];
        let mut df = DataFrame::new(
            w.len(),
            vec![
                Column::new("vx".into(), w.iter().map(|x| x[0]).collect::<Vec<_>>()),
                Column::new("vy".into(), w.iter().map(|x| x[1]).collect::<Vec<_>>()),
            ],
        )
        .unwrap();
        std::fs::write(&p, parquet_bytes(&mut df, &meta).unwrap()).unwrap();
        let e = read_velocities(&p, id).unwrap_err().to_string();
        assert!(e.contains("checksum"), "{e}");
        std::fs::remove_dir_all(&d).unwrap();
    }

    fn fake(n: usize) -> Trajectory {
        let samples = (0..n)
            .map(|i| Sample {
                time: i as f64 * 0.5,
                collisions: 10 * i as u64,
                moments: MomentSums::from_velocities([(0.1 * i as f64, -0.3), (1.0 / 3.0, 0.7)]),
                virial: [1.0, -0.25 * i as f64, 2.0],
                homogeneity: Homogeneity { density_mode_x: 0.01, density_mode_y: 0.02, velocity_profile_mode: 0.03 },
            })
            .collect();
        Trajectory {
            samples,
            stats: TrajectoryStats {
                collisions: 12345,
                events: 23456,
                max_overlap: 1e-12,
                total_time: 99.5,
                transient_time: 49.5,
            },
        }
    }

    #[test]
    fn round_trip_is_exact() {
        let d = std::env::temp_dir().join(format!("usf-traj-{}", std::process::id()));
        let p = d.join("traj-00007.parquet");
        let tr = fake(17);
        let id = TrajectoryId { index: 7, seed: u64::MAX - 3 };
        write_trajectory(&p, &tr, id).unwrap();
        let (back, back_id, checked) = read_trajectory(&p).unwrap();
        assert_eq!(back, tr);
        assert_eq!(back_id, id);
        assert_eq!(checked, Checked::Verified);
        // one sample changed behind the checksum's back: refused
        let mut bad = tr.clone();
        bad.samples[5].moments.v2 += 1e-12;
        let mut df = trajectory_frame(&bad).unwrap();
        let stats = toml::to_string(&tr.stats).unwrap();
        let good_sum = trajectory_checksum(&tr, id, &stats);
        let meta = |sum: Option<String>| {
            let mut m = vec![
                (META_STATS.to_string(), stats.clone()),
                (META_INDEX.to_string(), "7".to_string()),
                (META_SEED.to_string(), id.seed.to_string()),
            ];
            m.extend(sum.map(|s| (META_TRAJECTORY_CHECKSUM.to_string(), s)));
            m
        };
        std::fs::write(&p, parquet_bytes(&mut df, &meta(Some(good_sum))).unwrap()).unwrap();
        let e = read_trajectory(&p).unwrap_err().to_string();
        assert!(e.contains("checksum"), "{e}");
        // a file from before checksums: read, and said to be unverified
        std::fs::write(&p, parquet_bytes(&mut df, &meta(None)).unwrap()).unwrap();
        assert_eq!(read_trajectory(&p).unwrap().2, Checked::Legacy);
        std::fs::remove_dir_all(&d).unwrap();
    }
}
