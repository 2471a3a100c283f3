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

/// The walls that hold a step's fluid: the container box (if any) and the obstacles.
pub struct Holders<'a> {
    /// The container.
    pub container: Option<&'a Aabb>,
    /// The obstacles.
    pub obstacles: &'a [Arc<dyn Region>],
    /// How far outside an obstacle's surface a particle is put (m).
    pub clearance: f64,
}

impl Holders<'_> {
    /// Puts every particle that ended the step outside the container or inside an obstacle
    /// back (eq. 2.18a, then 2.18b, then 2.18a again for one an obstacle pushed out of the
    /// box) and removes its velocity into what it crossed; returns how many it moved, each
    /// once. A NaN coordinate is left as it is.
    pub fn hold(&self, x: &mut [Vec3], v: &mut [Vec3]) -> usize {
        x.par_iter_mut()
            .zip(v.par_iter_mut())
            .map(|(x, v)| {
                let walls = self.container.is_some_and(|b| put_back(b, x, v));
                let obstacle = self.push_out(x, v);
                let again = obstacle && self.container.is_some_and(|b| put_back(b, x, v));
                usize::from(walls || obstacle || again)
            })
            .sum()
    }

    /// One particle inside an obstacle: put `clearance` outside the closest point `q` of
    /// its surface, along `n = (q - x)/|q - x|`, and `v -= min(v . n, 0) n`; whether it was
    /// inside.
    fn push_out(&self, x: &mut Vec3, v: &mut Vec3) -> bool {
        let Some(o) = self.obstacles.iter().find(|o| o.contains(x)) else {
            return false;
        };
        let q = o.closest_surface_point(x);
        let out = (q - *x).try_normalize(0.0).unwrap_or_else(Vec3::zeros);
        *x = q + out * self.clearance;
        let into = v.dot(&out).min(0.0);
        *v -= out * into;
        true
    }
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
        let holders = Holders {
            container: Some(&b),
            obstacles: &[],
            clearance: 0.0,
        };
        assert_eq!(holders.hold(&mut x, &mut v), 1);
        assert_eq!(x[0], Vec3::new(1.0, 0.5, 0.0));
        assert_eq!(v[0], Vec3::new(0.0, 2.0, 0.0));
        assert!(b.contains(&x[0]), "the wall plane is inside");
        assert_eq!(
            (x[1], v[1]),
            (Vec3::new(0.5, 0.5, 0.5), Vec3::new(3.0, 2.0, -1.0))
        );
        assert!(x[2].x.is_nan(), "a NaN is left for the step's NaN test");
    }

    /// A ball of radius 1 at the origin.
    #[derive(Debug)]
    struct Ball;

    impl Region for Ball {
        fn contains(&self, p: &Vec3) -> bool {
            p.norm() < 1.0
        }
        fn closest_surface_point(&self, p: &Vec3) -> Vec3 {
            p / p.norm()
        }
    }

    #[test]
    fn a_particle_inside_an_obstacle_is_put_just_outside_and_loses_its_inward_speed() {
        let obstacles: Vec<Arc<dyn Region>> = vec![Arc::new(Ball)];
        let b = Aabb::new(Vec3::repeat(-5.0), Vec3::repeat(5.0));
        let holders = Holders {
            container: Some(&b),
            obstacles: &obstacles,
            clearance: 1e-6,
        };
        let mut x = vec![Vec3::new(0.5, 0.0, 0.0), Vec3::new(2.0, 0.0, 0.0)];
        let mut v = vec![Vec3::new(-3.0, 1.0, 0.0), Vec3::new(-3.0, 1.0, 0.0)];
        assert_eq!(holders.hold(&mut x, &mut v), 1);
        assert!(
            (x[0] - Vec3::new(1.0 + 1e-6, 0.0, 0.0)).norm() < 1e-12,
            "{:?}",
            x[0]
        );
        assert!(!Ball.contains(&x[0]));
        assert_eq!(
            v[0],
            Vec3::new(0.0, 1.0, 0.0),
            "the tangential motion stays"
        );
        assert_eq!(
            (x[1], v[1]),
            (Vec3::new(2.0, 0.0, 0.0), Vec3::new(-3.0, 1.0, 0.0))
        );
    }
}
