//! Poisson-disk sampling of obstacle surfaces (boundary particles at about `r` spacing):
//! area-weighted random candidates, about ten per final sample, then elimination in candidate
//! order of every candidate closer than the radius to one already kept (a hash grid of cell
//! size `radius` finds the conflicts). Parts of a composite keep only the samples outside the
//! other parts. A fixed seed makes the samples reproducible.

use std::collections::HashMap;

use nalgebra::Vector3;
use pf_core::random::Sequence;

use crate::mesh::TriangleMesh;
use crate::solid::Solid;

type Vec3 = Vector3<f64>;

/// Candidates per expected sample.
const OVERSAMPLING: f64 = 10.0;

/// Area-weighted random points on `mesh`.
fn candidates(mesh: &TriangleMesh, count: usize, rng: &mut Sequence) -> Vec<Vec3> {
    let mut cumulative = Vec::with_capacity(mesh.triangles.len());
    let mut total = 0.0;
    for t in 0..mesh.triangles.len() {
        total += mesh.triangle_area(t);
        cumulative.push(total);
    }
    (0..count)
        .map(|_| {
            let pick = rng.unit() * total;
            let t = cumulative
                .partition_point(|&c| c < pick)
                .min(cumulative.len() - 1);
            let [a, b, c] = mesh.corners(t);
            let (mut u, mut v) = (rng.unit(), rng.unit());
            if u + v > 1.0 {
                (u, v) = (1.0 - u, 1.0 - v);
            }
            a + (b - a) * u + (c - a) * v
        })
        .collect()
}

/// Samples the surfaces of `parts` (the closed parts of one obstacle) with no two samples
/// closer than `radius`.
pub fn poisson_disk(parts: &[Solid], radius: f64, seed: u64) -> Vec<Vec3> {
    let mut rng = Sequence::new(seed);
    // A maximal Poisson-disk set of radius r covers about 1.5 r^2 of surface per sample.
    let mut pool = Vec::new();
    for (k, part) in parts.iter().enumerate() {
        let expected = part.mesh().area() / (1.5 * radius * radius);
        let points = candidates(
            part.mesh(),
            (expected * OVERSAMPLING).ceil() as usize,
            &mut rng,
        );
        let others = |p: &Vec3| parts.iter().enumerate().any(|(l, s)| l != k && s.inside(p));
        pool.extend(points.into_iter().filter(|p| !others(p)));
    }
    let key = |p: &Vec3| [p.x, p.y, p.z].map(|c| (c / radius).floor() as i64);
    let mut grid: HashMap<[i64; 3], Vec<usize>> = HashMap::new();
    let mut kept: Vec<Vec3> = Vec::new();
    for p in pool {
        let c = key(&p);
        let conflict = (-1..=1).any(|dx| {
            (-1..=1).any(|dy| {
                (-1..=1).any(|dz| {
                    // Saturating: a far-away (absurdly placed) obstacle must not overflow.
                    let cell = [
                        c[0].saturating_add(dx),
                        c[1].saturating_add(dy),
                        c[2].saturating_add(dz),
                    ];
                    grid.get(&cell)
                        .is_some_and(|list| list.iter().any(|&i| (kept[i] - p).norm() < radius))
                })
            })
        });
        if !conflict {
            grid.entry(c).or_default().push(kept.len());
            kept.push(p);
        }
    }
    kept
}
