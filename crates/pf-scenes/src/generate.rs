//! Particle generation (docs/design.md §4): fluid blocks on a cubic lattice of spacing `2r` (times the
//! block's `spacing`) starting one spacing in from `min`, and the box container's walls sampled regularly at about `r` spacing.

use nalgebra::Vector3;

use crate::format::{BoxSpec, FluidBlock};

type Vec3 = Vector3<f64>;

/// Lattice points per axis of a block: `round(L / s) - 1` with `s = spacing * 2r` (0 when the
/// edge is too short).
pub fn lattice_counts(block: &FluidBlock, r: f64) -> [usize; 3] {
    let s = block.spacing * 2.0 * r;
    [0, 1, 2].map(|a| {
        let cells = ((block.max[a] - block.min[a]) / s).round();
        if cells.is_finite() && cells >= 2.0 {
            cells as usize - 1
        } else {
            0
        }
    })
}

/// The lattice points of a block, x fastest.
pub fn fill_block(block: &FluidBlock, r: f64) -> Vec<Vec3> {
    let [nx, ny, nz] = lattice_counts(block, r);
    let d = block.spacing * 2.0 * r;
    let min = Vec3::from(block.min);
    let mut points = Vec::with_capacity(nx * ny * nz);
    for k in 1..=nz {
        for j in 1..=ny {
            for i in 1..=nx {
                points.push(min + Vec3::new(i as f64, j as f64, k as f64) * d);
            }
        }
    }
    points
}

/// Cells per axis of a block under the `volume` convention: `round(L / s)`, at least 1, with
/// `s = spacing * 2r` (docs/design.md §4).
pub fn volume_cells(block: &FluidBlock, r: f64) -> [usize; 3] {
    let s = block.spacing * 2.0 * r;
    [0, 1, 2].map(|a| (((block.max[a] - block.min[a]) / s).round() as usize).max(1))
}

/// The cells of a block under `volume`: their sizes, which tile it to its faces.
fn cell_sizes(block: &FluidBlock, r: f64) -> Vec3 {
    let n = volume_cells(block, r);
    Vec3::from_fn(|a, _| (block.max[a] - block.min[a]) / n[a] as f64)
}

/// The cell centres of a block under `volume`, x fastest (docs/design.md §4).
pub fn tile_block(block: &FluidBlock, r: f64) -> Vec<Vec3> {
    let [nx, ny, nz] = volume_cells(block, r);
    let size = cell_sizes(block, r);
    let min = Vec3::from(block.min);
    let mut points = Vec::with_capacity(nx * ny * nz);
    for k in 0..nz {
        for j in 0..ny {
            for i in 0..nx {
                let centre = Vec3::new(i as f64, j as f64, k as f64).add_scalar(0.5);
                points.push(min + centre.component_mul(&size));
            }
        }
    }
    points
}

/// The volume each particle of a `volume` scene stands for: the blocks' volume over their
/// cells (m^3, docs/design.md eq. 2.1a); none without blocks.
pub fn volume_per_particle(blocks: &[FluidBlock], r: f64) -> Option<f64> {
    let cells: usize = blocks
        .iter()
        .map(|b| volume_cells(b, r).iter().product::<usize>())
        .sum();
    let volume: f64 = blocks
        .iter()
        .map(|b| (0..3).map(|a| b.max[a] - b.min[a]).product::<f64>())
        .sum();
    (cells > 0).then(|| volume / cells as f64)
}

/// The parts each edge of a box is divided into by its wall sampling: `round(L / r)`, at
/// least 1.
fn wall_divisions(container: &BoxSpec, r: f64) -> [usize; 3] {
    [0, 1, 2].map(|a| (((container.max[a] - container.min[a]) / r).round() as usize).max(1))
}

/// How many points [`sample_box_walls`] gives, without making them: the grid's points less
/// its interior ones.
pub fn box_wall_count(container: &BoxSpec, r: f64) -> usize {
    let [a, b, c] = wall_divisions(container, r);
    let interior = (a - 1).saturating_mul(b - 1).saturating_mul(c - 1);
    (a + 1)
        .saturating_mul(b + 1)
        .saturating_mul(c + 1)
        .saturating_sub(interior)
}

/// Boundary particles on the six walls of a box: a regular grid on its surface whose spacing
/// along each axis is the box edge divided into `round(L / r)` equal parts.
pub fn sample_box_walls(container: &BoxSpec, r: f64) -> Vec<Vec3> {
    let min = Vec3::from(container.min);
    let size = Vec3::from(container.max) - min;
    let n = wall_divisions(container, r);
    let step = Vec3::new(
        size.x / n[0] as f64,
        size.y / n[1] as f64,
        size.z / n[2] as f64,
    );
    let mut points = Vec::new();
    for k in 0..=n[2] {
        for j in 0..=n[1] {
            let on_side = k == 0 || k == n[2] || j == 0 || j == n[1];
            // Inside rows need only their two end points, on the x walls.
            let xs: Vec<usize> = if on_side {
                (0..=n[0]).collect()
            } else {
                vec![0, n[0]]
            };
            for i in xs {
                points.push(min + step.component_mul(&Vec3::new(i as f64, j as f64, k as f64)));
            }
        }
    }
    points
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wall_sampling_covers_the_surface_once() {
        let b = BoxSpec {
            min: [0.0; 3],
            max: [1.0, 0.5, 0.25],
        };
        let pts = sample_box_walls(&b, 0.05);
        // (21 * 11 * 6) lattice points minus the (19 * 9 * 4) interior ones.
        assert_eq!(pts.len(), 21 * 11 * 6 - 19 * 9 * 4);
        assert_eq!(box_wall_count(&b, 0.05), pts.len());
        assert_eq!(box_wall_count(&b, 0.3), sample_box_walls(&b, 0.3).len());
        let mut keys: Vec<[i64; 3]> = pts
            .iter()
            .map(|p| [0, 1, 2].map(|a| (p[a] * 1e6).round() as i64))
            .collect();
        keys.sort();
        keys.dedup();
        assert_eq!(keys.len(), pts.len(), "duplicate wall samples");
        for p in &pts {
            let on_wall = (0..3).any(|a| p[a].abs() < 1e-12 || (p[a] - b.max[a]).abs() < 1e-12);
            assert!(on_wall, "{p:?} is not on a wall");
        }
    }

    #[test]
    fn block_lattice_follows_design() {
        let block = FluidBlock {
            min: [-2.0, 0.0, -0.65],
            max: [-0.45, 2.05, 0.65],
            velocity: [0.0; 3],
            spacing: 1.0,
        };
        assert_eq!(lattice_counts(&block, 0.025), [30, 40, 25]);
        let pts = fill_block(&block, 0.025);
        assert_eq!(pts.len(), 30_000);
        assert!((pts[0] - Vec3::new(-1.95, 0.05, -0.6)).norm() < 1e-12);
        // An over-dense block: spacing 0.8 of 2r, one spacing in from min.
        let dense = FluidBlock {
            spacing: 0.8,
            ..block
        };
        let pts = fill_block(&dense, 0.025);
        assert_eq!(lattice_counts(&dense, 0.025), [38, 50, 31]);
        assert!((pts[1] - pts[0]).norm() - 0.04 < 1e-12);
        assert!((pts[0] - Vec3::new(-1.96, 0.04, -0.61)).norm() < 1e-12);
    }
}
