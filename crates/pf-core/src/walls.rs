//! Container walls that hold (docs/design.md §2.9): a fluid particle that ends a step
//! outside the container box is put back on the wall plane it crossed, and the part of its
//! velocity that points into that wall is removed. The boundary particles still give the
//! wall its pressure; this only stops a particle that one step carried through them.

use rayon::prelude::*;

use crate::Vec3;
use crate::particles::Aabb;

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
