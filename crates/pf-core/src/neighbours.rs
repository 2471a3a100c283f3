//! Neighbour search (DESIGN 2): compact CSR lists of the fluid neighbours (self excluded) and
//! the boundary neighbours of every fluid particle within the support `H`, built from the
//! counting-sorted grids. The boundary grid is built once per scene. Each list is sorted by
//! index, so the result does not depend on the thread count.

use rayon::prelude::*;

use crate::grid::{CellIndex, GridGeometry};
use crate::{Aabb, Vec3};

/// Particles per parallel work item of the searches.
const CHUNK: usize = 512;

/// A compressed-sparse-row adjacency: the neighbours of `i` are
/// `indices[offsets[i]..offsets[i + 1]]`.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Csr {
    /// Row starts, one more than rows.
    pub offsets: Vec<u32>,
    /// Neighbour indices, each row sorted ascending.
    pub indices: Vec<u32>,
}

impl Csr {
    /// Number of rows.
    pub fn rows(&self) -> usize {
        self.offsets.len().saturating_sub(1)
    }

    /// Number of stored pairs.
    pub fn edges(&self) -> usize {
        self.indices.len()
    }

    /// Edge range of row `i`.
    #[inline]
    pub fn range(&self, i: usize) -> std::ops::Range<usize> {
        self.offsets[i] as usize..self.offsets[i + 1] as usize
    }

    /// Neighbours of row `i`.
    #[inline]
    pub fn row(&self, i: usize) -> &[u32] {
        &self.indices[self.range(i)]
    }

    /// Number of neighbours of row `i`.
    #[inline]
    pub fn count(&self, i: usize) -> usize {
        (self.offsets[i + 1] - self.offsets[i]) as usize
    }

    /// Builds the rows in parallel chunks from a per-row producer that appends to a buffer.
    fn build(&mut self, rows: usize, fill: impl Fn(usize, &mut Vec<u32>) + Sync) {
        let chunks: Vec<(Vec<u32>, Vec<u32>)> = (0..rows.div_ceil(CHUNK))
            .into_par_iter()
            .map(|c| {
                let mut counts = Vec::with_capacity(CHUNK);
                let mut indices = Vec::with_capacity(CHUNK * 48);
                for i in c * CHUNK..((c + 1) * CHUNK).min(rows) {
                    let before = indices.len();
                    fill(i, &mut indices);
                    indices[before..].sort_unstable();
                    counts.push((indices.len() - before) as u32);
                }
                (counts, indices)
            })
            .collect();
        self.offsets.clear();
        self.offsets.push(0);
        self.indices.clear();
        for (counts, indices) in &chunks {
            for &n in counts {
                let last = *self.offsets.last().unwrap_or(&0);
                self.offsets.push(last + n);
            }
            self.indices.extend_from_slice(indices);
        }
    }
}

/// The neighbourhoods of one time step: fluid-fluid (symmetric, with the mirror of every
/// edge) and fluid-boundary.
#[derive(Clone, Debug, Default)]
pub struct Neighbours {
    /// Fluid neighbours of each fluid particle, self excluded.
    pub fluid: Csr,
    /// For the edge `e` from `i` to `j`, the index of the edge from `j` back to `i`.
    pub mirror: Vec<u32>,
    /// Boundary neighbours of each fluid particle.
    pub boundary: Csr,
}

impl Neighbours {
    /// Number of fluid particles the lists are for.
    pub fn len(&self) -> usize {
        self.fluid.rows()
    }

    /// Whether there are no fluid particles.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// `n_j = 1 + |N_j|`, the number of constraints that contain particle j.
    #[inline]
    pub fn constraints_of(&self, j: usize) -> usize {
        1 + self.fluid.count(j)
    }

    /// Fills `mirror` by one ordered pass over the rows: the lists are symmetric and sorted,
    /// so when row i is visited, i's place in row j is the number of earlier rows that held j.
    fn compute_mirror(&mut self, cursor: &mut Vec<u32>) {
        let fluid = &self.fluid;
        cursor.clear();
        cursor.resize(fluid.rows(), 0);
        self.mirror.clear();
        self.mirror.extend(fluid.indices.iter().map(|&j| {
            let j = j as usize;
            let back = fluid.offsets[j] + cursor[j];
            cursor[j] += 1;
            back
        }));
        debug_assert!(
            (0..fluid.rows()).all(|i| fluid
                .range(i)
                .all(|e| fluid.indices[self.mirror[e] as usize] as usize == i)),
            "asymmetric neighbour lists"
        );
    }
}

/// The grid-based neighbour search of one scene: fixed domain and cell size, the boundary
/// sorted once, the fluid sorted again at every search.
#[derive(Clone, Debug)]
pub struct NeighbourSearch {
    geometry: GridGeometry,
    radius: f64,
    fluid_cells: CellIndex,
    boundary_cells: CellIndex,
    cursor: Vec<u32>,
}

impl NeighbourSearch {
    /// A search of radius `radius` (the kernel support H) over `domain`; sorts the boundary.
    pub fn new(domain: &Aabb, radius: f64, boundary: &[Vec3]) -> Self {
        let geometry = GridGeometry::new(domain, radius);
        let mut boundary_cells = CellIndex::default();
        boundary_cells.rebuild(&geometry, boundary);
        Self {
            geometry,
            radius,
            fluid_cells: CellIndex::default(),
            boundary_cells,
            cursor: Vec::new(),
        }
    }

    /// The grid geometry (cell size H).
    pub fn geometry(&self) -> &GridGeometry {
        &self.geometry
    }

    /// Finds all fluid and boundary neighbours of every fluid particle at `fluid`.
    pub fn search(&mut self, fluid: &[Vec3], boundary: &[Vec3], out: &mut Neighbours) {
        self.fluid_cells.rebuild(&self.geometry, fluid);
        let r2 = self.radius * self.radius;
        let (geometry, fluid_cells, boundary_cells) =
            (&self.geometry, &self.fluid_cells, &self.boundary_cells);
        out.fluid.build(fluid.len(), |i, list| {
            let xi = fluid[i];
            geometry.for_each_neighbour_run(geometry.cell_coords(&xi), |cells| {
                for &j in fluid_cells.particles_in(cells) {
                    if j as usize != i && (fluid[j as usize] - xi).norm_squared() < r2 {
                        list.push(j);
                    }
                }
            });
        });
        out.boundary.build(fluid.len(), |i, list| {
            let xi = fluid[i];
            geometry.for_each_neighbour_run(geometry.cell_coords(&xi), |cells| {
                for &b in boundary_cells.particles_in(cells) {
                    if (boundary[b as usize] - xi).norm_squared() < r2 {
                        list.push(b);
                    }
                }
            });
        });
        out.compute_mirror(&mut self.cursor);
    }
}

/// Neighbours of every point of `points` among `others` within `radius` (excluding `i` itself
/// when `others` is `points`), on the grid: used for the boundary's own `psi` sums.
pub fn neighbours_within(points: &[Vec3], radius: f64) -> Csr {
    let mut csr = Csr::default();
    let Some(domain) = Aabb::around(points) else {
        csr.offsets.push(0);
        return csr;
    };
    let geometry = GridGeometry::new(&domain, radius);
    let mut cells = CellIndex::default();
    cells.rebuild(&geometry, points);
    let r2 = radius * radius;
    csr.build(points.len(), |i, list| {
        let xi = points[i];
        geometry.for_each_neighbour_run(geometry.cell_coords(&xi), |run| {
            for &j in cells.particles_in(run) {
                if j as usize != i && (points[j as usize] - xi).norm_squared() < r2 {
                    list.push(j);
                }
            }
        });
    });
    csr
}

#[cfg(test)]
mod tests {
    use super::*;

    fn brute_force(a: &[Vec3], b: &[Vec3], r: f64, same: bool) -> Vec<Vec<u32>> {
        a.iter()
            .enumerate()
            .map(|(i, xi)| {
                (0..b.len() as u32)
                    .filter(|&j| {
                        !(same && j as usize == i) && (b[j as usize] - xi).norm_squared() < r * r
                    })
                    .collect()
            })
            .collect()
    }

    fn rows(csr: &Csr) -> Vec<Vec<u32>> {
        (0..csr.rows()).map(|i| csr.row(i).to_vec()).collect()
    }

    fn random_points(n: usize, seed: u64, scale: f64) -> Vec<Vec3> {
        let mut rng = crate::random::Sequence::new(seed);
        (0..n)
            .map(|_| Vec3::new(rng.unit(), rng.unit(), rng.unit()) * scale)
            .collect()
    }

    fn check(fluid: &[Vec3], boundary: &[Vec3], r: f64) {
        let domain = Aabb::new(Vec3::repeat(-0.2), Vec3::repeat(1.2));
        let mut search = NeighbourSearch::new(&domain, r, boundary);
        let mut nb = Neighbours::default();
        search.search(fluid, boundary, &mut nb);
        assert_eq!(rows(&nb.fluid), brute_force(fluid, fluid, r, true));
        assert_eq!(rows(&nb.boundary), brute_force(fluid, boundary, r, false));
        for i in 0..nb.len() {
            for e in nb.fluid.range(i) {
                let back = nb.mirror[e] as usize;
                assert_eq!(nb.fluid.indices[back] as usize, i);
            }
        }
    }

    #[test]
    fn neighbours_match_brute_force_on_random_points() {
        check(
            &random_points(700, 7, 1.0),
            &random_points(300, 9, 1.0),
            0.1,
        );
    }

    #[test]
    fn neighbours_match_brute_force_on_clustered_points() {
        let mut pts = random_points(400, 3, 0.05);
        pts.extend(
            random_points(400, 5, 0.02)
                .iter()
                .map(|p| p + Vec3::repeat(0.5)),
        );
        check(&pts, &random_points(200, 11, 0.1), 0.1);
    }

    #[test]
    fn neighbours_match_brute_force_on_cell_boundaries() {
        // Points exactly on cell faces, at distances of exactly and just under the radius,
        // and points outside the domain (clamped into border cells).
        let r = 0.1;
        let mut pts = Vec::new();
        for i in 0..6 {
            for j in 0..6 {
                pts.push(Vec3::new(i as f64 * 0.1 - 0.2, j as f64 * 0.1 - 0.2, 0.1));
                pts.push(Vec3::new(
                    i as f64 * 0.1 - 0.2 + 0.0999999,
                    j as f64 * 0.1 - 0.2,
                    0.1,
                ));
            }
        }
        pts.push(Vec3::new(-5.0, 0.0, 0.0));
        pts.push(Vec3::new(-5.05, 0.0, 0.0));
        pts.push(Vec3::new(7.0, 7.0, 7.0));
        check(&pts, &pts[..10], r);
    }

    #[test]
    fn neighbours_of_one_particle_and_of_none() {
        check(&[Vec3::repeat(0.5)], &[Vec3::repeat(0.55)], 0.1);
        check(&[], &[Vec3::repeat(0.55)], 0.1);
        check(&[], &[], 0.1);
        assert_eq!(neighbours_within(&[], 0.1).rows(), 0);
    }

    #[test]
    fn neighbours_within_matches_brute_force() {
        let pts = random_points(500, 13, 1.0);
        assert_eq!(
            rows(&neighbours_within(&pts, 0.12)),
            brute_force(&pts, &pts, 0.12, true)
        );
    }
}
