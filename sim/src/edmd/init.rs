//! Initial state: random non-overlapping positions and a Maxwellian of
//! peculiar velocities with zero total momentum.

use super::cells::CellGrid;
use super::geometry::Particle;
use crate::SimError;
use rand::RngExt;

/// Random sequential addition with a cell grid for the overlap test; above
/// what RSA can reach in `max_attempts`, disks go on randomly chosen sites of a
/// square lattice with random displacements that keep them apart (the
/// dynamics then randomises them). Fails only when even the lattice is too
/// tight.
pub fn place<R: rand::Rng>(n: usize, l: f64, rng: &mut R) -> Result<Vec<(f64, f64)>, SimError> {
    let density = n as f64 / (l * l);
    let err = |attempts| SimError::Placement { n, density, packing: crate::params::packing_fraction(density), attempts };
    let max_attempts = 200 * n as u64 + 10_000;
    if let Some(p) = rsa(n, l, rng, max_attempts) {
        return Ok(p);
    }
    let m = (n as f64).sqrt().ceil() as usize;
    let s = l / m as f64;
    if s < 1.0 + 1e-9 {
        return Err(err(max_attempts));
    }
    let mut sites: Vec<usize> = (0..m * m).collect();
    // partial Fisher-Yates: the first n sites are a uniform random subset
    for k in 0..n {
        let j = k + rng.random_range(0..(m * m - k));
        sites.swap(k, j);
    }
    let slack = 0.5 * (s - 1.0) * (1.0 - 1e-9);
    Ok(sites[..n]
        .iter()
        .map(|&k| {
            let (cx, cy) = ((k % m) as f64, (k / m) as f64);
            let dx: f64 = (rng.random::<f64>() * 2.0 - 1.0) * slack;
            let dy: f64 = (rng.random::<f64>() * 2.0 - 1.0) * slack;
            ((cx + 0.5) * s + dx, (cy + 0.5) * s + dy)
        })
        .collect())
}

fn rsa<R: rand::Rng>(n: usize, l: f64, rng: &mut R, max_attempts: u64) -> Option<Vec<(f64, f64)>> {
    let mut grid = CellGrid::new(l, 1.0, n, ())?; // >= 4 cells: 3x3 stencil is exact
    let mut pos: Vec<(f64, f64)> = Vec::with_capacity(n);
    let mut attempts = 0u64;
    let half = 0.5 * l;
    while pos.len() < n {
        attempts += 1;
        if attempts > max_attempts {
            return None;
        }
        let x = rng.random::<f64>() * l;
        let y = rng.random::<f64>() * l;
        let c = grid.locate(x, y);
        let (cx, cy) = grid.coords(c);
        let mut ok = true;
        'scan: for dy in -1..=1 {
            for dx in -1..=1 {
                let cc = grid.index(CellGrid::shift(cx, dx, grid.nx), CellGrid::shift(cy, dy, grid.ny));
                let mut hit = false;
                grid.for_each_in(cc, |k| {
                    let (mut ex, mut ey) = (x - pos[k].0, y - pos[k].1);
                    if ex > half {
                        ex -= l
                    } else if ex < -half {
                        ex += l
                    }
                    if ey > half {
                        ey -= l
                    } else if ey < -half {
                        ey += l
                    }
                    if ex * ex + ey * ey < 1.0 + 1e-9 {
                        hit = true;
                    }
                });
                if hit {
                    ok = false;
                    break 'scan;
                }
            }
        }
        if ok {
            grid.insert(pos.len(), c);
            pos.push((x, y));
        }
    }
    Some(pos)
}

/// Particles at t = 0 (strain 0, so the sheared frame is the lab frame).
pub fn particles(pos: &[(f64, f64)], vel: &[[f64; 2]]) -> Vec<Particle> {
    pos.iter().zip(vel).map(|(&(x, y), v)| Particle { xi: x, eta: y, vx: v[0], vy: v[1], t: 0.0 }).collect()
}
