//! Neighbour search (docs/design.md §2.6): compact CSR lists of the fluid neighbours (self excluded) and
//! the boundary neighbours of every fluid particle within the support `H`, built from the
//! counting-sorted grids. The boundary is sorted into its grid once per scene, the fluid at
//! every step. Each list is sorted by index, so the result does not depend on the thread
//! count.

use rayon::prelude::*;

use crate::grid::{CellIndex, GridGeometry};
use crate::morton::cell_ranks;
use crate::particles::permute;
use crate::setup::{SetupError, TooManyPairs};
use crate::{Aabb, Vec3};

/// The most cells a neighbour grid may have (about 20 bytes each while it is built): a
/// larger domain is refused with [`SetupError::GridTooLarge`].
pub const MAX_GRID_CELLS: usize = 1 << 25;

/// Particles per parallel work item of the searches.
const CHUNK: usize = 512;

/// A compressed-sparse-row adjacency: the neighbours of `i` are
/// `indices[offsets[i]..offsets[i + 1]]`.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Csr {
    /// Row starts, one more than rows.
    pub(crate) offsets: Vec<u32>,
    /// Neighbour indices, each row sorted ascending.
    pub(crate) indices: Vec<u32>,
}

impl Csr {
    /// Row starts, one more than rows.
    pub fn offsets(&self) -> &[u32] {
        &self.offsets
    }

    /// Neighbour indices of every row, each row sorted ascending.
    pub fn indices(&self) -> &[u32] {
        &self.indices
    }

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
}

/// The neighbourhoods of one time step: fluid-fluid (symmetric, with the mirror of every
/// edge) and fluid-boundary.
#[derive(Clone, Debug, Default)]
pub struct Neighbours {
    /// Fluid neighbours of each fluid particle, self excluded.
    pub(crate) fluid: Csr,
    /// For the edge `e` from `i` to `j`, the index of the edge from `j` back to `i`.
    pub(crate) mirror: Vec<u32>,
    /// Boundary neighbours of each fluid particle.
    pub(crate) boundary: Csr,
}

impl Neighbours {
    /// Fluid neighbours of each fluid particle, self excluded (symmetric).
    pub fn fluid(&self) -> &Csr {
        &self.fluid
    }

    /// For the fluid edge `e` from `i` to `j`, the index of the edge from `j` back to `i`.
    pub fn mirror(&self) -> &[u32] {
        &self.mirror
    }

    /// Boundary neighbours of each fluid particle.
    pub fn boundary(&self) -> &Csr {
        &self.boundary
    }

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

/// The rows of one chunk of fluid particles, kept between searches so that a warm search
/// does not allocate.
#[derive(Clone, Debug, Default)]
struct ChunkRows {
    fluid_counts: Vec<u32>,
    fluid: Vec<u32>,
    boundary_counts: Vec<u32>,
    boundary: Vec<u32>,
}

impl ChunkRows {
    /// The fluid rows: counts and indices.
    fn fluid_rows(&self) -> (&Vec<u32>, &Vec<u32>) {
        (&self.fluid_counts, &self.fluid)
    }

    /// The boundary rows: counts and indices.
    fn boundary_rows(&self) -> (&Vec<u32>, &Vec<u32>) {
        (&self.boundary_counts, &self.boundary)
    }
}

/// Up to 27 slot ranges of the cells around a point, ascending, adjacent ones merged.
#[derive(Clone, Copy)]
struct Runs {
    runs: [(u32, u32); 27],
    len: usize,
}

impl Runs {
    /// No runs.
    const EMPTY: Self = Self {
        runs: [(0, 0); 27],
        len: 0,
    };

    /// The non-empty slot ranges of the cells of ranks `ranks` in `cells`.
    fn of(cells: &CellIndex, ranks: &mut [u32]) -> Self {
        ranks.sort_unstable();
        let mut out = Self::EMPTY;
        for &r in ranks.iter() {
            let slots = cells.slots(r);
            if slots.is_empty() {
                continue;
            }
            match out.len {
                n if n > 0 && out.runs[n - 1].1 == slots.start => out.runs[n - 1].1 = slots.end,
                n => {
                    out.runs[n] = (slots.start, slots.end);
                    out.len += 1;
                }
            }
        }
        out
    }

    fn iter(&self) -> impl Iterator<Item = std::ops::Range<usize>> + '_ {
        self.runs[..self.len]
            .iter()
            .map(|&(a, b)| a as usize..b as usize)
    }
}

/// The grid-based neighbour search of one scene: a fixed domain and cell size `H`, cells
/// ranked along the Morton curve, the boundary sorted into it once and the fluid at every
/// step. Both particle sets must be kept in the sorted order this search gives
/// ([`NeighbourSearch::sort_fluid`], [`NeighbourSearch::sort_boundary`]): the points of a
/// cell are then contiguous, the 27 cells around a particle are a few contiguous runs of
/// memory read in increasing order, and every list comes out sorted without a sort.
#[derive(Clone, Debug)]
pub struct NeighbourSearch {
    domain: Aabb,
    geometry: GridGeometry,
    radius: f64,
    ranks: Vec<u32>,
    fluid_cells: CellIndex,
    boundary_cells: CellIndex,
    order: Vec<u32>,
    chunks: Vec<ChunkRows>,
    cursor: Vec<u32>,
}

impl NeighbourSearch {
    /// A search of radius `radius` (the kernel support H) over `domain`, with no boundary;
    /// refuses a radius that is not positive and finite, and a grid of more than
    /// [`MAX_GRID_CELLS`] cells.
    pub fn new(domain: &Aabb, radius: f64) -> Result<Self, SetupError> {
        if !(radius.is_finite() && radius > 0.0) {
            return Err(SetupError::Radius { radius });
        }
        let cells = GridGeometry::cells_needed(domain, radius);
        if cells > MAX_GRID_CELLS as f64 {
            return Err(SetupError::GridTooLarge {
                min: domain.min.into(),
                max: domain.max.into(),
                cell: radius,
                cells,
                limit: MAX_GRID_CELLS,
            });
        }
        let geometry = GridGeometry::new(domain, radius);
        let ranks = cell_ranks(&geometry);
        let mut search = Self {
            domain: *domain,
            geometry,
            radius,
            ranks,
            fluid_cells: CellIndex::default(),
            boundary_cells: CellIndex::default(),
            order: Vec::new(),
            chunks: Vec::new(),
            cursor: Vec::new(),
        };
        search.sort_boundary(&[]);
        Ok(search)
    }

    /// The box the grid covers (points outside are clamped into its border cells).
    pub fn domain(&self) -> &Aabb {
        &self.domain
    }

    /// Sorts the fluid by cell: returns `order`, where slot `k` of the sorted fluid takes the
    /// particle at `order[k]`. The next [`NeighbourSearch::search`] needs the fluid in that
    /// order.
    pub fn sort_fluid(&mut self, fluid: &[Vec3]) -> &[u32] {
        self.fluid_cells
            .sort(&self.geometry, &self.ranks, fluid, &mut self.order);
        &self.order
    }

    /// Sorts the boundary by cell, as [`NeighbourSearch::sort_fluid`] does the fluid; every
    /// later search needs the boundary in that order.
    pub fn sort_boundary(&mut self, boundary: &[Vec3]) -> &[u32] {
        self.boundary_cells
            .sort(&self.geometry, &self.ranks, boundary, &mut self.order);
        &self.order
    }

    /// The slot runs of the cells around `p` in `cells`.
    #[inline]
    fn runs(&self, cells: &CellIndex, p: &Vec3) -> Runs {
        let mut ranks = [0u32; 27];
        let mut n = 0;
        self.geometry
            .for_each_neighbour_cell(self.geometry.cell_coords(p), |c| {
                ranks[n] = self.ranks[c];
                n += 1;
            });
        Runs::of(cells, &mut ranks[..n])
    }

    /// Calls `f` with each run of sorted boundary slots in the cells around `p`: every
    /// boundary particle within `H` of `p` is in one of them.
    pub fn for_each_boundary_run(&self, p: &Vec3, f: impl FnMut(std::ops::Range<usize>)) {
        self.runs(&self.boundary_cells, p).iter().for_each(f);
    }

    /// Finds all fluid and boundary neighbours of every fluid particle, the fluid at `fluid`
    /// (sorted by the last [`NeighbourSearch::sort_fluid`]) and the boundary at `boundary`
    /// (sorted by [`NeighbourSearch::sort_boundary`]).
    pub fn search(
        &mut self,
        fluid: &[Vec3],
        boundary: &[Vec3],
        out: &mut Neighbours,
    ) -> Result<(), TooManyPairs> {
        let n = fluid.len();
        self.chunks
            .resize_with(n.div_ceil(CHUNK), ChunkRows::default);
        let r2 = self.radius * self.radius;
        let mut chunks = std::mem::take(&mut self.chunks);
        let this = &*self;
        chunks.par_iter_mut().enumerate().for_each(|(c, rows)| {
            let ChunkRows {
                fluid_counts: fc,
                fluid: fl,
                boundary_counts: bc,
                boundary: bl,
            } = rows;
            for v in [&mut *fc, &mut *fl, &mut *bc, &mut *bl] {
                v.clear();
            }
            let mut cell = usize::MAX;
            let (mut fluid_runs, mut boundary_runs) = (Runs::EMPTY, Runs::EMPTY);
            for i in c * CHUNK..((c + 1) * CHUNK).min(n) {
                let xi = fluid[i];
                // Sorted particles of one cell follow each other: their runs are shared.
                let here = this.geometry.linear(this.geometry.cell_coords(&xi));
                if here != cell {
                    cell = here;
                    fluid_runs = this.runs(&this.fluid_cells, &xi);
                    boundary_runs = this.runs(&this.boundary_cells, &xi);
                }
                fc.push(push_within(fl, fluid, &fluid_runs, &xi, r2, i));
                bc.push(push_within(
                    bl,
                    boundary,
                    &boundary_runs,
                    &xi,
                    r2,
                    usize::MAX,
                ));
            }
        });
        let (fluid_rows, boundary_rows) = (ChunkRows::fluid_rows, ChunkRows::boundary_rows);
        // Both checked before either list is written, so a refusal leaves `out` as it was.
        let fits = checked_pairs(&chunks, fluid_rows).and(checked_pairs(&chunks, boundary_rows));
        if fits.is_ok() {
            concatenate(&chunks, fluid_rows, &mut out.fluid);
            concatenate(&chunks, boundary_rows, &mut out.boundary);
        }
        self.chunks = chunks;
        fits?;
        out.compute_mirror(&mut self.cursor);
        Ok(())
    }
}

/// Appends to `list` the slots `j != skip` of `runs` whose point lies closer than
/// `sqrt(r2)` to `p`, in slot order; returns how many. Branch-free: every candidate is
/// written and the end only advances for a hit (a hit is a coin toss for the predictor).
#[inline]
fn push_within(
    list: &mut Vec<u32>,
    points: &[Vec3],
    runs: &Runs,
    p: &Vec3,
    r2: f64,
    skip: usize,
) -> u32 {
    let before = list.len();
    let candidates: usize = runs.iter().map(|r| r.len()).sum();
    list.resize(before + candidates, 0);
    let mut end = before;
    for run in runs.iter() {
        for (j, q) in (run.start..).zip(&points[run]) {
            list[end] = j as u32;
            end += usize::from((q - p).norm_squared() < r2 && j != skip);
        }
    }
    list.truncate(end);
    (end - before) as u32
}

/// The pairs of the chunks' rows (picked by `rows`), refused when u32 offsets cannot index
/// them.
fn checked_pairs(
    chunks: &[ChunkRows],
    rows: impl Fn(&ChunkRows) -> (&Vec<u32>, &Vec<u32>),
) -> Result<u64, TooManyPairs> {
    let pairs: u64 = chunks
        .iter()
        .flat_map(|c| rows(c).0.iter())
        .map(|&n| u64::from(n))
        .sum();
    if pairs > u64::from(u32::MAX) {
        return Err(TooManyPairs {
            pairs,
            limit: u64::from(u32::MAX),
        });
    }
    Ok(pairs)
}

/// Joins the rows of the chunks (counts and indices, picked by `rows`) into `out`, copying
/// the indices in parallel; the pairs must fit u32 offsets ([`checked_pairs`]).
fn concatenate(
    chunks: &[ChunkRows],
    rows: impl Fn(&ChunkRows) -> (&Vec<u32>, &Vec<u32>) + Sync,
    out: &mut Csr,
) {
    out.offsets.clear();
    out.offsets.push(0);
    for chunk in chunks {
        for &count in rows(chunk).0 {
            let last = *out.offsets.last().unwrap_or(&0);
            out.offsets.push(last + count);
        }
    }
    let total = *out.offsets.last().unwrap_or(&0) as usize;
    out.indices.resize(total, 0);
    let mut parts = Vec::with_capacity(chunks.len());
    let mut rest = out.indices.as_mut_slice();
    for chunk in chunks {
        let (part, tail) = rest.split_at_mut(rows(chunk).1.len());
        parts.push((part, rows(chunk).1));
        rest = tail;
    }
    parts
        .into_par_iter()
        .for_each(|(part, src)| part.copy_from_slice(src));
}

/// Sorts `fluid` and `boundary` into a search over `domain` with radius `radius` and finds
/// their neighbourhoods; returns the search, the lists and the fluid's order (slot `k` took
/// the particle at `order[k]`), or why the search cannot be set up.
pub fn sorted_neighbours(
    domain: &Aabb,
    radius: f64,
    fluid: &mut Vec<Vec3>,
    boundary: &mut Vec<Vec3>,
) -> Result<(NeighbourSearch, Neighbours, Vec<u32>), SetupError> {
    let mut search = NeighbourSearch::new(domain, radius)?;
    let mut scratch = Vec::new();
    permute(boundary, search.sort_boundary(boundary), &mut scratch);
    let order = search.sort_fluid(fluid).to_vec();
    permute(fluid, &order, &mut scratch);
    let mut nb = Neighbours::default();
    search.search(fluid, boundary, &mut nb)?;
    Ok((search, nb, order))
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
        let (mut sorted_fluid, mut sorted_boundary) = (fluid.to_vec(), boundary.to_vec());
        let (mut search, mut nb, order) =
            sorted_neighbours(&domain, r, &mut sorted_fluid, &mut sorted_boundary).unwrap();
        let (fluid, boundary) = (&sorted_fluid, &sorted_boundary);
        let mut seen = order.clone();
        seen.sort_unstable();
        assert!(seen.iter().enumerate().all(|(k, &i)| k == i as usize));
        assert_eq!(rows(&nb.fluid), brute_force(fluid, fluid, r, true));
        assert_eq!(rows(&nb.boundary), brute_force(fluid, boundary, r, false));
        // A second search of the same points reuses the buffers and gives the same lists.
        let again = nb.clone();
        search.sort_fluid(fluid);
        search.search(fluid, boundary, &mut nb).unwrap();
        assert_eq!(
            (nb.fluid.clone(), nb.boundary.clone()),
            (again.fluid, again.boundary)
        );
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
    }

    #[test]
    fn more_pairs_than_u32_offsets_index_are_refused() {
        let rows = |counts: Vec<u32>| ChunkRows {
            fluid_counts: counts,
            ..ChunkRows::default()
        };
        let chunks = [rows(vec![u32::MAX - 1]), rows(vec![1, 1])];
        let refused = checked_pairs(&chunks, |r| (&r.fluid_counts, &r.fluid));
        assert_eq!(
            refused,
            Err(TooManyPairs {
                pairs: u64::from(u32::MAX) + 1,
                limit: u64::from(u32::MAX)
            })
        );
    }
}
