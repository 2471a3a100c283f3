//! Particle sets: the fluid (positions, velocities and a stable id per particle, stored as
//! tight vectors) and the fixed Akinci boundary (positions and `psi`, docs/design.md §2.3).

use rayon::prelude::*;

use crate::Vec3;
use crate::setup::SetupError;

/// An axis-aligned box.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Aabb {
    /// The lower corner.
    pub min: Vec3,
    /// The upper corner.
    pub max: Vec3,
}

impl Aabb {
    /// The box spanned by two corners.
    pub fn new(min: Vec3, max: Vec3) -> Self {
        Self { min, max }
    }

    /// The smallest box holding every point, or `None` for no points.
    pub fn around(points: &[Vec3]) -> Option<Self> {
        let first = *points.first()?;
        let point = Self::new(first, first);
        Some(
            points
                .par_iter()
                .fold(|| point, |b, p| Self::new(b.min.inf(p), b.max.sup(p)))
                .reduce(|| point, |a, b| a.union(&b)),
        )
    }

    /// Whether `other` lies inside or on this box.
    pub fn holds(&self, other: &Self) -> bool {
        self.contains(&other.min) && self.contains(&other.max)
    }

    /// The smallest box holding both boxes.
    pub fn union(&self, other: &Self) -> Self {
        Self::new(self.min.inf(&other.min), self.max.sup(&other.max))
    }

    /// The box grown by `margin` on every side.
    pub fn expanded(&self, margin: f64) -> Self {
        let m = Vec3::repeat(margin);
        Self::new(self.min - m, self.max + m)
    }

    /// Whether `p` lies inside or on the box (false for NaN).
    pub fn contains(&self, p: &Vec3) -> bool {
        (0..3).all(|a| p[a] >= self.min[a] && p[a] <= self.max[a])
    }
}

/// The fluid particles, in their current memory order (sorted by grid cell, see
/// `neighbours`); `id` maps each slot to the particle's stable id, the index it had when the
/// scene was built.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Fluid {
    /// Positions.
    pub(crate) x: Vec<Vec3>,
    /// Velocities.
    pub(crate) v: Vec<Vec3>,
    /// Stable particle id of each slot.
    pub(crate) id: Vec<u32>,
}

impl Fluid {
    /// Particles at `x` with velocities `v`, ids in the given order; refuses different
    /// lengths.
    pub fn new(x: Vec<Vec3>, v: Vec<Vec3>) -> Result<Self, SetupError> {
        if x.len() != v.len() {
            return Err(SetupError::FluidLengths {
                positions: x.len(),
                velocities: v.len(),
            });
        }
        let id = (0..x.len() as u32).collect();
        Ok(Self { x, v, id })
    }

    /// Particles at `x` with velocities `v` whose slots hold the stable ids `id` (a saved
    /// state's memory order); refuses different lengths and ids that are not each of
    /// `0..n` once.
    pub fn with_ids(x: Vec<Vec3>, v: Vec<Vec3>, id: Vec<u32>) -> Result<Self, SetupError> {
        let mut fluid = Self::new(x, v)?;
        let mut seen = vec![false; fluid.len()];
        for &k in &id {
            match seen.get_mut(k as usize) {
                Some(s) if !*s => *s = true,
                _ => {
                    return Err(SetupError::State {
                        what: format!("fluid ids are not each of 0..{} once", fluid.len()),
                    });
                }
            }
        }
        if id.len() != fluid.len() {
            return Err(SetupError::State {
                what: format!("{} fluid ids for {} particles", id.len(), fluid.len()),
            });
        }
        fluid.id = id;
        Ok(fluid)
    }

    /// Positions, in memory order.
    pub fn positions(&self) -> &[Vec3] {
        &self.x
    }

    /// Velocities, in memory order.
    pub fn velocities(&self) -> &[Vec3] {
        &self.v
    }

    /// The stable id of each memory slot.
    pub fn ids(&self) -> &[u32] {
        &self.id
    }

    /// Number of fluid particles.
    pub fn len(&self) -> usize {
        self.x.len()
    }

    /// Whether there are no fluid particles.
    pub fn is_empty(&self) -> bool {
        self.x.is_empty()
    }

    /// Positions indexed by stable id (what every output uses).
    pub fn positions_by_id(&self) -> Vec<Vec3> {
        self.by_id(&self.x)
    }

    /// Velocities indexed by stable id.
    pub fn velocities_by_id(&self) -> Vec<Vec3> {
        self.by_id(&self.v)
    }

    fn by_id(&self, values: &[Vec3]) -> Vec<Vec3> {
        let mut out = vec![Vec3::zeros(); values.len()];
        for (slot, &id) in self.id.iter().enumerate() {
            out[id as usize] = values[slot];
        }
        out
    }

    /// Reorders every array by `order` (slot `k` takes the particle at `order[k]`), with
    /// `vectors` and `ids` as scratch.
    pub(crate) fn permute(&mut self, order: &[u32], vectors: &mut Vec<Vec3>, ids: &mut Vec<u32>) {
        permute(&mut self.x, order, vectors);
        permute(&mut self.v, order, vectors);
        permute(&mut self.id, order, ids);
    }
}

/// Reorders `values` by `order` (slot `k` takes `values[order[k]]`), gathering into `scratch`
/// and swapping, so that warm buffers are reused.
pub(crate) fn permute<T: Copy + Send + Sync>(
    values: &mut Vec<T>,
    order: &[u32],
    scratch: &mut Vec<T>,
) {
    debug_assert_eq!(values.len(), order.len());
    scratch.clear();
    scratch.par_extend(order.par_iter().map(|&i| values[i as usize]));
    std::mem::swap(values, scratch);
}

/// Fixed boundary particles with their Akinci weights `psi_b = rho0 / sum_b' W_bb'` (docs/design.md §2.3).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Boundary {
    /// Positions.
    pub(crate) x: Vec<Vec3>,
    /// Akinci `psi` (a mass-like weight in kg).
    pub(crate) psi: Vec<f64>,
}

impl Boundary {
    /// Boundary particles at `x` with their weights `psi` (a saved state, in grid order);
    /// refuses a weight count other than one per particle.
    pub fn new(x: Vec<Vec3>, psi: Vec<f64>) -> Result<Self, SetupError> {
        if x.len() != psi.len() {
            return Err(SetupError::State {
                what: format!("{} boundary weights for {} particles", psi.len(), x.len()),
            });
        }
        Ok(Self { x, psi })
    }

    /// Positions, in the order of their grid cells.
    pub fn positions(&self) -> &[Vec3] {
        &self.x
    }

    /// Akinci `psi` of each boundary particle (a mass-like weight in kg).
    pub fn psi(&self) -> &[f64] {
        &self.psi
    }

    /// Number of boundary particles.
    pub fn len(&self) -> usize {
        self.x.len()
    }

    /// Whether there are no boundary particles.
    pub fn is_empty(&self) -> bool {
        self.x.is_empty()
    }
}

/// A solid region the fluid must stay out of (an obstacle); fluid particles inside one count
/// as escaped, and colliding walls put them back on its surface (docs/design.md §2.9).
pub trait Region: Send + Sync + std::fmt::Debug {
    /// Whether `p` lies inside the region.
    fn contains(&self, p: &Vec3) -> bool;

    /// The point of the region's surface closest to `p`.
    fn closest_surface_point(&self, p: &Vec3) -> Vec3;
}
