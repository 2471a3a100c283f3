//! The uniform neighbour grid (DESIGN 2): cells of size `H` over a fixed domain box, and a
//! counting sort of particles by cell. Points outside the domain are clamped into the border
//! cells; clamping is 1-Lipschitz per axis, so two points closer than `H` still land in
//! adjacent cells and no neighbour is lost (escaped particles only cost time).

use crate::{Aabb, Vec3};

/// Cell size and extent of a uniform grid.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GridGeometry {
    origin: Vec3,
    inv_cell: f64,
    dims: [usize; 3],
}

impl GridGeometry {
    /// A grid of cells of size `cell` covering `domain`.
    pub fn new(domain: &Aabb, cell: f64) -> Self {
        let extent = domain.max - domain.min;
        let dims = [0, 1, 2].map(|a| ((extent[a] / cell).floor() as usize + 1).max(1));
        Self {
            origin: domain.min,
            inv_cell: 1.0 / cell,
            dims,
        }
    }

    /// Number of cells along each axis.
    pub fn dims(&self) -> [usize; 3] {
        self.dims
    }

    /// Total number of cells.
    pub fn cell_count(&self) -> usize {
        self.dims.iter().product()
    }

    /// Integer coordinates of the cell holding `p` (clamped into the grid; NaN maps to 0).
    #[inline]
    pub fn cell_coords(&self, p: &Vec3) -> [usize; 3] {
        [0, 1, 2].map(|a| {
            // max() maps NaN and negatives to 0; truncating a non-negative value is floor.
            let c = ((p[a] - self.origin[a]) * self.inv_cell).max(0.0);
            (c as usize).min(self.dims[a] - 1)
        })
    }

    /// Linear index of a cell from its coordinates (x fastest).
    #[inline]
    pub fn linear(&self, c: [usize; 3]) -> usize {
        c[0] + self.dims[0] * (c[1] + self.dims[1] * c[2])
    }

    /// The linear index ranges (x runs) of the 3x3x3 block of cells around cell `c`, clamped
    /// to the grid; calls `f` with each contiguous x run.
    #[inline]
    pub fn for_each_neighbour_run(&self, c: [usize; 3], mut f: impl FnMut(std::ops::Range<usize>)) {
        let lo = |a: usize| c[a].saturating_sub(1);
        let hi = |a: usize| (c[a] + 1).min(self.dims[a] - 1);
        for z in lo(2)..=hi(2) {
            for y in lo(1)..=hi(1) {
                let row = self.linear([0, y, z]);
                f(row + lo(0)..row + hi(0) + 1);
            }
        }
    }
}

/// Particles counting-sorted by cell: the particles of cell `c` are
/// `order[start[c]..start[c + 1]]`, in increasing particle index.
#[derive(Clone, Debug, Default)]
pub struct CellIndex {
    start: Vec<u32>,
    order: Vec<u32>,
    cell_of: Vec<u32>,
    cursor: Vec<u32>,
}

impl CellIndex {
    /// Sorts `points` into the cells of `geometry`, reusing this index's buffers.
    pub fn rebuild(&mut self, geometry: &GridGeometry, points: &[Vec3]) {
        let cells = geometry.cell_count();
        self.start.clear();
        self.start.resize(cells + 1, 0);
        self.cell_of.clear();
        self.cell_of.extend(
            points
                .iter()
                .map(|p| geometry.linear(geometry.cell_coords(p)) as u32),
        );
        for &c in &self.cell_of {
            self.start[c as usize + 1] += 1;
        }
        for c in 0..cells {
            self.start[c + 1] += self.start[c];
        }
        self.order.clear();
        self.order.resize(points.len(), 0);
        self.cursor.clear();
        self.cursor.extend_from_slice(&self.start[..cells]);
        for (i, &c) in self.cell_of.iter().enumerate() {
            let slot = &mut self.cursor[c as usize];
            self.order[*slot as usize] = i as u32;
            *slot += 1;
        }
    }

    /// The particles in a range of cells, in cell order.
    #[inline]
    pub fn particles_in(&self, cells: std::ops::Range<usize>) -> &[u32] {
        &self.order[self.start[cells.start] as usize..self.start[cells.end] as usize]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn outside_points_clamp_into_border_cells() {
        let g = GridGeometry::new(&Aabb::new(Vec3::zeros(), Vec3::repeat(1.0)), 0.25);
        assert_eq!(g.dims(), [5, 5, 5]);
        assert_eq!(g.cell_coords(&Vec3::new(-10.0, 0.3, 99.0)), [0, 1, 4]);
        assert_eq!(g.cell_coords(&Vec3::new(f64::NAN, 0.0, 0.0)), [0, 0, 0]);
    }

    #[test]
    fn counting_sort_groups_by_cell_in_index_order() {
        let g = GridGeometry::new(&Aabb::new(Vec3::zeros(), Vec3::repeat(1.0)), 0.5);
        let pts = [
            Vec3::new(0.9, 0.1, 0.1),
            Vec3::new(0.1, 0.1, 0.1),
            Vec3::new(0.8, 0.2, 0.1),
        ];
        let mut idx = CellIndex::default();
        idx.rebuild(&g, &pts);
        assert_eq!(idx.particles_in(0..1), &[1]);
        assert_eq!(idx.particles_in(1..2), &[0, 2]);
        assert_eq!(idx.particles_in(0..g.cell_count()).len(), 3);
    }
}
