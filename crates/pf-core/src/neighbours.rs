//! Neighbour search (docs/design.md §2.6): compact CSR lists of the fluid neighbours (self excluded) and
//! the boundary neighbours of every fluid particle within the support `H`, built from the
//! counting-sorted grids. The boundary is sorted into its grid once per scene, the fluid at
//! every step. Each list is sorted by index, so the result does not depend on the thread
//! count.

use std::sync::atomic::{AtomicU64, Ordering};

use rayon::prelude::*;

use crate::buffers::resize_near;
use crate::grid::{CellIndex, GridGeometry};
use crate::morton::cell_ranks;
use crate::particles::permute;
use crate::setup::{SetupError, TooManyPairs};
use crate::{Aabb, Vec3};

/// The most cells a neighbour grid may have (about 20 bytes each while it is built): a
/// larger domain is refused with [`SetupError::GridTooLarge`].
pub const MAX_GRID_CELLS: usize = 1 << 25;

/// The next generation a search gives its lists (0 is none's).
static GENERATIONS: AtomicU64 = AtomicU64::new(1);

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
    /// Which search made the lists: lists of different searches never share it (0: none).
    pub(crate) generation: u64,
    /// Candidate pairs whose distance the search computed (fluid upper rows and boundary).
    pub(crate) tested: u64,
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

    /// Which search made the lists: lists of different searches never share it (0: none);
    /// a clone keeps it.
    pub fn generation(&self) -> u64 {
        self.generation
    }

    /// Candidate pairs whose distance the search that made the lists computed: the fluid's
    /// upper rows (each pair once) and the boundary's (docs/design.md §2.6).
    pub fn pairs_tested(&self) -> u64 {
        self.tested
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

    /// Builds the symmetric fluid lists and `mirror` from the chunks' upper rows (the
    /// neighbours `j > i` of each `i`, ascending): row `i` is its lower part, the `j < i`
    /// whose upper row holds `i`, followed by its upper row. One ordered pass counts the lower
    /// parts, a second visits the upper edges `(j, i)` with `j` ascending, so each lower part
    /// comes out sorted and both edges of a pair learn each other's place (docs/design.md §2.6).
    fn assemble_fluid(&mut self, chunks: &[Rows], cursor: &mut Vec<u32>) {
        let rows: usize = chunks.iter().map(|c| c.counts.len()).sum();
        cursor.clear();
        cursor.resize(rows, 0);
        for &i in chunks.iter().flat_map(|c| &c.indices) {
            cursor[i as usize] += 1;
        }
        let Self { fluid, mirror, .. } = self;
        fluid.offsets.clear();
        fluid.offsets.push(0);
        let uppers = chunks.iter().flat_map(|c| &c.counts);
        let mut total = 0;
        for (lower, &upper) in cursor.iter_mut().zip(uppers) {
            // From here on cursor[i] is the next free slot of row i's lower part.
            (*lower, total) = (total, total + *lower + upper);
            fluid.offsets.push(total);
        }
        resize_near(&mut fluid.indices, total as usize, 0);
        resize_near(mirror, total as usize, 0);
        let upper_rows = chunks
            .iter()
            .flat_map(|c| row_slices(&c.counts, &c.indices));
        for (j, row) in upper_rows.enumerate() {
            let start = fluid.offsets[j + 1] as usize - row.len();
            for (up, &i) in (start..).zip(row) {
                let low = cursor[i as usize] as usize;
                cursor[i as usize] += 1;
                (fluid.indices[low], fluid.indices[up]) = (j as u32, i);
                (mirror[low], mirror[up]) = (up as u32, low as u32);
            }
        }
    }
}

/// The rows of `counts` and the concatenated `indices`, one slice per row.
fn row_slices<'a>(counts: &'a [u32], indices: &'a [u32]) -> impl Iterator<Item = &'a [u32]> {
    let mut rest = indices;
    counts.iter().map(move |&n| {
        let (row, tail) = rest.split_at(n as usize);
        rest = tail;
        row
    })
}

/// The rows of one chunk of fluid particles, counts and concatenated indices, kept between
/// searches so that a warm search does not allocate.
#[derive(Clone, Debug, Default)]
struct Rows {
    counts: Vec<u32>,
    indices: Vec<u32>,
    /// Candidates whose distance was computed.
    tested: u64,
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
    fluid_rows: Vec<Rows>,
    boundary_rows: Vec<Rows>,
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
            fluid_rows: Vec::new(),
            boundary_rows: Vec::new(),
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
    /// (sorted by [`NeighbourSearch::sort_boundary`]). The fluid is searched for the upper
    /// rows only; their ordered assembly into symmetric lists runs beside the boundary
    /// search. A refusal leaves `out` empty.
    pub fn search(
        &mut self,
        fluid: &[Vec3],
        boundary: &[Vec3],
        out: &mut Neighbours,
    ) -> Result<(), TooManyPairs> {
        let mut fluid_rows = std::mem::take(&mut self.fluid_rows);
        let mut boundary_rows = std::mem::take(&mut self.boundary_rows);
        let mut cursor = std::mem::take(&mut self.cursor);
        self.scan(fluid, &self.fluid_cells, fluid, true, &mut fluid_rows);
        let this = &*self;
        let fits = checked_pairs(&fluid_rows, 2).and_then(|()| {
            let ((), boundary_fits) = rayon::join(
                || out.assemble_fluid(&fluid_rows, &mut cursor),
                || {
                    let (cells, rows) = (&this.boundary_cells, &mut boundary_rows);
                    this.scan(fluid, cells, boundary, false, rows);
                    checked_pairs(rows, 1)
                },
            );
            boundary_fits
        });
        match fits {
            Ok(()) => {
                concatenate(&boundary_rows, &mut out.boundary);
                out.generation = GENERATIONS.fetch_add(1, Ordering::Relaxed);
                let chunks = fluid_rows.iter().chain(&boundary_rows);
                out.tested = chunks.map(|c| c.tested).sum();
            }
            Err(_) => *out = Neighbours::default(),
        }
        (self.fluid_rows, self.boundary_rows, self.cursor) = (fluid_rows, boundary_rows, cursor);
        fits
    }

    /// The rows, per chunk of `CHUNK` fluid particles in parallel, of the slots of `points`
    /// (sorted into `cells`) within `H` of each fluid particle `i`; with `upper`, only the
    /// slots after `i` (the fluid's upper rows).
    fn scan(
        &self,
        fluid: &[Vec3],
        cells: &CellIndex,
        points: &[Vec3],
        upper: bool,
        rows: &mut Vec<Rows>,
    ) {
        let n = fluid.len();
        rows.resize_with(n.div_ceil(CHUNK), Rows::default);
        let r2 = self.radius * self.radius;
        let chunks = rows.par_iter_mut().zip(fluid.par_chunks(CHUNK));
        chunks.enumerate().for_each(|(c, (rows, chunk))| {
            rows.counts.clear();
            rows.indices.clear();
            rows.tested = 0;
            let (mut cell, mut runs) = (usize::MAX, Runs::EMPTY);
            for (i, &xi) in (c * CHUNK..).zip(chunk) {
                // Sorted particles of one cell follow each other: their runs are shared.
                let here = self.geometry.linear(self.geometry.cell_coords(&xi));
                if here != cell {
                    (cell, runs) = (here, self.runs(cells, &xi));
                }
                let from = if upper { i + 1 } else { 0 };
                let (found, tested) = push_within(&mut rows.indices, points, &runs, &xi, r2, from);
                rows.counts.push(found);
                rows.tested += tested;
            }
        });
    }
}

/// Appends to `list` the slots `j >= from` of `runs` whose point lies closer than
/// `sqrt(r2)` to `p`, in slot order; returns how many, and how many candidates it tested.
/// Branch-free: every candidate is
/// written and the end only advances for a hit (a hit is a coin toss for the predictor).
#[inline]
fn push_within(
    list: &mut Vec<u32>,
    points: &[Vec3],
    runs: &Runs,
    p: &Vec3,
    r2: f64,
    from: usize,
) -> (u32, u64) {
    let before = list.len();
    let tails = || runs.iter().map(|r| r.start.max(from).min(r.end)..r.end);
    let candidates: usize = tails().map(|r| r.len()).sum();
    resize_near(list, before + candidates, 0);
    let mut end = before;
    for run in tails() {
        for (j, q) in (run.start..).zip(&points[run]) {
            list[end] = j as u32;
            end += usize::from((q - p).norm_squared() < r2);
        }
    }
    list.truncate(end);
    ((end - before) as u32, candidates as u64)
}

/// Refuses the chunks' rows when the pairs they make, each stored one standing for `copies`
/// (2 for the upper fluid rows), are more than u32 offsets index.
fn checked_pairs(chunks: &[Rows], copies: u64) -> Result<(), TooManyPairs> {
    let stored: u64 = chunks
        .iter()
        .flat_map(|c| &c.counts)
        .map(|&n| u64::from(n))
        .sum();
    let pairs = stored * copies;
    if pairs > u64::from(u32::MAX) {
        return Err(TooManyPairs {
            pairs,
            limit: u64::from(u32::MAX),
        });
    }
    Ok(())
}

/// Joins the rows of the chunks into `out`, copying the indices in parallel; the pairs must
/// fit u32 offsets ([`checked_pairs`]).
fn concatenate(chunks: &[Rows], out: &mut Csr) {
    out.offsets.clear();
    out.offsets.push(0);
    for &count in chunks.iter().flat_map(|c| &c.counts) {
        let last = *out.offsets.last().unwrap_or(&0);
        out.offsets.push(last + count);
    }
    let total = *out.offsets.last().unwrap_or(&0) as usize;
    resize_near(&mut out.indices, total, 0);
    let mut parts = Vec::with_capacity(chunks.len());
    let mut rest = out.indices.as_mut_slice();
    for chunk in chunks {
        let (part, tail) = rest.split_at_mut(chunk.indices.len());
        parts.push((part, &chunk.indices));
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
        // Tested: every later fluid slot and every boundary point in the 27 cells around.
        let cell = |p: &Vec3| search.geometry.cell_coords(p);
        let near = |a: &Vec3, b: &Vec3| (0..3).all(|k| cell(a)[k].abs_diff(cell(b)[k]) <= 1);
        let later = |i: usize| fluid[i + 1..].iter().filter(|q| near(&fluid[i], q)).count();
        let walls = |p: &Vec3| boundary.iter().filter(|q| near(p, q)).count();
        let tested =
            (0..fluid.len()).map(later).sum::<usize>() + fluid.iter().map(walls).sum::<usize>();
        assert_eq!(nb.pairs_tested(), tested as u64);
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
        let rows = |counts: Vec<u32>| Rows {
            counts,
            ..Rows::default()
        };
        let chunks = [rows(vec![u32::MAX - 1]), rows(vec![1, 1])];
        assert_eq!(
            checked_pairs(&chunks, 1),
            Err(TooManyPairs {
                pairs: u64::from(u32::MAX) + 1,
                limit: u64::from(u32::MAX)
            })
        );
        // Upper rows stand for twice their pairs.
        let half = [rows(vec![u32::MAX / 2]), rows(vec![1])];
        assert!(checked_pairs(&half, 1).is_ok());
        assert_eq!(
            checked_pairs(&half, 2).map_err(|e| e.pairs),
            Err(u64::from(u32::MAX) + 1)
        );
    }
}
