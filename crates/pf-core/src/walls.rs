//! Container walls and obstacles that hold (docs/design.md §2.9): a fluid particle that
//! ends a step outside the container box is put back on the wall plane it crossed, one that
//! ends it inside an obstacle just outside the obstacle's closest surface point, and the
//! part of its velocity that points into that wall or surface is removed. The boundary
//! particles still give them their pressure; this only stops a particle that one step
//! carried through them.

use std::sync::Arc;

use rayon::prelude::*;

use crate::Vec3;
use crate::particles::{Aabb, Region};

/// How far outside an obstacle's surface, in units of the particle spacing `d`, a particle
/// the step carried into it is put back: off the surface, so that the inside test is clear.
pub const OBSTACLE_CLEARANCE: f64 = 1e-6;

/// What the container's walls do to fluid that crosses them in a step.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Walls {
    /// Put back on the wall, the velocity into it removed (the default).
    #[default]
    Collide,
    /// Held by the boundary particles alone: a particle may leave (counted as escaped).
    Pass,
}

/// Puts every particle outside `container` back on the box and removes its velocity into
/// the walls it crossed; returns how many were outside. A NaN coordinate is left as it is.
pub fn collide(container: &Aabb, x: &mut [Vec3], v: &mut [Vec3]) -> usize {
    x.par_iter_mut()
        .zip(v.par_iter_mut())
        .map(|(x, v)| usize::from(put_back(container, x, v)))
        .sum()
}

/// Puts every particle inside an obstacle back just outside its closest surface point
/// (`clearance` m off it, along the direction from the particle to that point) and removes
/// its velocity into the surface (docs/design.md eq. 2.18b); returns how many were inside.
pub fn push_out(
    obstacles: &[Arc<dyn Region>],
    clearance: f64,
    x: &mut [Vec3],
    v: &mut [Vec3],
) -> usize {
    if obstacles.is_empty() {
        return 0;
    }
    x.par_iter_mut()
        .zip(v.par_iter_mut())
        .map(|(x, v)| {
            let Some(o) = obstacles.iter().find(|o| o.contains(x)) else {
                return 0;
            };
            let q = o.closest_surface_point(x);
            let out = (q - *x).try_normalize(0.0).unwrap_or_else(Vec3::zeros);
            *x = q + out * clearance;
            let into = v.dot(&out).min(0.0);
            *v -= out * into;
            1
        })
        .sum()
}

/// One particle: each coordinate beyond the box clamped to its wall, the velocity's
/// outward component on that axis set to 0; whether any was beyond.
fn put_back(b: &Aabb, x: &mut Vec3, v: &mut Vec3) -> bool {
    let mut outside = false;
    for a in 0..3 {
        if x[a] < b.min[a] {
            x[a] = b.min[a];
            v[a] = v[a].max(0.0);
            outside = true;
        } else if x[a] > b.max[a] {
            x[a] = b.max[a];
            v[a] = v[a].min(0.0);
            outside = true;
        }
    }
    outside
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_particle_beyond_a_corner_is_put_on_it_and_keeps_its_inward_and_tangential_motion() {
        let b = Aabb::new(Vec3::zeros(), Vec3::new(1.0, 1.0, 1.0));
        let mut x = vec![
            Vec3::new(1.2, 0.5, -0.1),
            Vec3::new(0.5, 0.5, 0.5),
            Vec3::new(f64::NAN, 0.5, 0.5),
        ];
        let mut v = vec![
            Vec3::new(3.0, 2.0, -1.0),
            Vec3::new(3.0, 2.0, -1.0),
            Vec3::new(1.0, 1.0, 1.0),
        ];
        assert_eq!(collide(&b, &mut x, &mut v), 1);
        assert_eq!(x[0], Vec3::new(1.0, 0.5, 0.0));
        assert_eq!(v[0], Vec3::new(0.0, 2.0, 0.0));
        assert!(b.contains(&x[0]), "the wall plane is inside");
        assert_eq!(
            (x[1], v[1]),
            (Vec3::new(0.5, 0.5, 0.5), Vec3::new(3.0, 2.0, -1.0))
        );
        assert!(x[2].x.is_nan(), "a NaN is left for the step's NaN test");
    }
}
