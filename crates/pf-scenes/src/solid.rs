//! Point queries on closed meshes: inside by ray parity (a ray along +x, against the
//! triangles binned by their yz extent), and "is the surface within a distance" by exact
//! point-triangle distances against the triangles binned in 3D.

use nalgebra::Vector3;
use pf_core::{Aabb, Region};

use crate::mesh::TriangleMesh;

type Vec3 = Vector3<f64>;

/// Uniform bins of triangle indices over a box.
#[derive(Clone, Debug)]
struct Bins<const D: usize> {
    origin: [f64; D],
    cell: f64,
    dims: [usize; D],
    start: Vec<u32>,
    items: Vec<u32>,
}

impl<const D: usize> Bins<D> {
    /// Bins each item's box `[lo, hi]` (projected to D axes) in cells of size `cell`.
    fn new(lo: [f64; D], hi: [f64; D], cell: f64, boxes: &[([f64; D], [f64; D])]) -> Self {
        let dims =
            std::array::from_fn(|a| (((hi[a] - lo[a]) / cell).floor() as usize + 1).clamp(1, 4096));
        let mut bins = Self {
            origin: lo,
            cell,
            dims,
            start: Vec::new(),
            items: Vec::new(),
        };
        let count = dims.iter().product::<usize>();
        let mut lists: Vec<Vec<u32>> = vec![Vec::new(); count];
        for (k, (a, b)) in boxes.iter().enumerate() {
            let (c0, c1) = (bins.coords(a), bins.coords(b));
            bins.for_each_cell(c0, c1, |c| lists[c].push(k as u32));
        }
        bins.start.push(0);
        for l in &lists {
            bins.items.extend_from_slice(l);
            bins.start.push(bins.items.len() as u32);
        }
        bins
    }

    fn coords(&self, p: &[f64; D]) -> [usize; D] {
        std::array::from_fn(|a| {
            (((p[a] - self.origin[a]) / self.cell).max(0.0) as usize).min(self.dims[a] - 1)
        })
    }

    fn for_each_cell(&self, lo: [usize; D], hi: [usize; D], mut f: impl FnMut(usize)) {
        let mut c = lo;
        loop {
            let mut linear = 0;
            for a in (0..D).rev() {
                linear = linear * self.dims[a] + c[a];
            }
            f(linear);
            let mut a = 0;
            loop {
                if a == D {
                    return;
                }
                if c[a] < hi[a] {
                    c[a] += 1;
                    break;
                }
                c[a] = lo[a];
                a += 1;
            }
        }
    }

    fn cell_items(&self, linear: usize) -> &[u32] {
        &self.items[self.start[linear] as usize..self.start[linear + 1] as usize]
    }
}

/// A closed mesh prepared for inside and distance queries.
#[derive(Clone, Debug)]
pub struct Solid {
    mesh: TriangleMesh,
    bounds: Aabb,
    yz: Bins<2>,
    xyz: Bins<3>,
    /// A tiny offset of the parity ray off lattice-aligned edges and vertices.
    nudge: [f64; 2],
}

impl Solid {
    /// Prepares `mesh` (which must be closed) for queries at distances about `scale`.
    pub fn new(mesh: TriangleMesh, scale: f64) -> Self {
        let bounds = mesh
            .bounds()
            .unwrap_or(Aabb::new(Vec3::zeros(), Vec3::zeros()));
        let boxes3: Vec<([f64; 3], [f64; 3])> = (0..mesh.triangles.len())
            .map(|t| {
                let b = Aabb::around(&mesh.corners(t)).expect("three corners");
                (b.min.into(), b.max.into())
            })
            .collect();
        let boxes2: Vec<([f64; 2], [f64; 2])> = boxes3
            .iter()
            .map(|(a, b)| ([a[1], a[2]], [b[1], b[2]]))
            .collect();
        let size = (bounds.max - bounds.min).max().max(scale);
        let yz = Bins::new(
            [bounds.min.y, bounds.min.z],
            [bounds.max.y, bounds.max.z],
            (size / 64.0).max(scale * 0.5),
            &boxes2,
        );
        let xyz = Bins::new(
            bounds.min.into(),
            bounds.max.into(),
            scale.max(size / 128.0),
            &boxes3,
        );
        Self {
            mesh,
            bounds,
            yz,
            xyz,
            nudge: [size * 1.234_567e-9, size * 7.654_321e-10],
        }
    }

    /// The mesh.
    pub fn mesh(&self) -> &TriangleMesh {
        &self.mesh
    }

    /// Whether `p` lies inside (odd number of crossings of a +x ray).
    pub fn inside(&self, p: &Vec3) -> bool {
        if !self.bounds.contains(p) {
            return false;
        }
        let (y, z) = (p.y + self.nudge[0], p.z + self.nudge[1]);
        let cell = self.yz.coords(&[y, z]);
        let mut crossings = 0;
        for &t in self.yz.cell_items(cell[0] + self.yz.dims[0] * cell[1]) {
            let [a, b, c] = self.mesh.corners(t as usize);
            // Barycentric coordinates of (y, z) in the yz projection.
            let det = (b.y - a.y) * (c.z - a.z) - (c.y - a.y) * (b.z - a.z);
            if det == 0.0 {
                continue;
            }
            let u = ((y - a.y) * (c.z - a.z) - (c.y - a.y) * (z - a.z)) / det;
            let v = ((b.y - a.y) * (z - a.z) - (y - a.y) * (b.z - a.z)) / det;
            if u < 0.0 || v < 0.0 || u + v > 1.0 {
                continue;
            }
            let x = a.x + u * (b.x - a.x) + v * (c.x - a.x);
            if x > p.x {
                crossings += 1;
            }
        }
        crossings % 2 == 1
    }

    /// The point of the surface closest to `p` (over every triangle: the query is for the
    /// rare particle a step carried inside).
    pub fn closest_point(&self, p: &Vec3) -> Vec3 {
        (0..self.mesh.triangles.len())
            .map(|t| {
                let [a, b, c] = self.mesh.corners(t);
                closest_on_triangle(p, &a, &b, &c)
            })
            .min_by(|q, r| (q - p).norm_squared().total_cmp(&(r - p).norm_squared()))
            .unwrap_or(*p)
    }

    /// Whether some point of the surface lies within `distance` of `p`.
    pub fn near_surface(&self, p: &Vec3, distance: f64) -> bool {
        if !self.bounds.expanded(distance).contains(p) {
            return false;
        }
        let lo: [f64; 3] = (p - Vec3::repeat(distance)).into();
        let hi: [f64; 3] = (p + Vec3::repeat(distance)).into();
        let mut found = false;
        self.xyz
            .for_each_cell(self.xyz.coords(&lo), self.xyz.coords(&hi), |cell| {
                if !found {
                    found = self.xyz.cell_items(cell).iter().any(|&t| {
                        let [a, b, c] = self.mesh.corners(t as usize);
                        (closest_on_triangle(p, &a, &b, &c) - p).norm() < distance
                    });
                }
            });
        found
    }
}

/// Several closed solids whose union is an obstacle (pf-core's inside test at run time).
#[derive(Clone, Debug)]
pub struct Obstacle {
    /// The parts.
    pub parts: Vec<Solid>,
}

impl Obstacle {
    /// Whether `p` is inside any part.
    pub fn inside(&self, p: &Vec3) -> bool {
        self.parts.iter().any(|s| s.inside(p))
    }

    /// Whether `p` is within `distance` of any part's surface.
    pub fn near_surface(&self, p: &Vec3, distance: f64) -> bool {
        self.parts.iter().any(|s| s.near_surface(p, distance))
    }
}

impl Region for Obstacle {
    fn contains(&self, p: &Vec3) -> bool {
        self.inside(p)
    }

    /// The closest point of the union's surface: of every part's closest point, the nearest
    /// that no other part contains (overlapping parts, as the statue's, hide some of each
    /// other's surface); the nearest of all if every one is hidden.
    fn closest_surface_point(&self, p: &Vec3) -> Vec3 {
        let distance = |q: &Vec3| (q - p).norm_squared();
        let nearest = |a: Vec3, b: Vec3| if distance(&b) < distance(&a) { b } else { a };
        let candidates = || {
            self.parts
                .iter()
                .enumerate()
                .map(|(k, s)| (k, s.closest_point(p)))
        };
        let exposed = candidates()
            .filter(|(k, q)| {
                self.parts
                    .iter()
                    .enumerate()
                    .all(|(j, s)| j == *k || !s.inside(q))
            })
            .map(|(_, q)| q)
            .reduce(nearest);
        exposed
            .or_else(|| candidates().map(|(_, q)| q).reduce(nearest))
            .unwrap_or(*p)
    }
}

/// The closest point to `p` on triangle `abc` (Ericson, Real-Time Collision Detection 5.1.5).
pub fn closest_on_triangle(p: &Vec3, a: &Vec3, b: &Vec3, c: &Vec3) -> Vec3 {
    let (ab, ac, ap) = (b - a, c - a, p - a);
    let (d1, d2) = (ab.dot(&ap), ac.dot(&ap));
    if d1 <= 0.0 && d2 <= 0.0 {
        return *a;
    }
    let bp = p - b;
    let (d3, d4) = (ab.dot(&bp), ac.dot(&bp));
    if d3 >= 0.0 && d4 <= d3 {
        return *b;
    }
    let vc = d1 * d4 - d3 * d2;
    if vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0 {
        return a + ab * (d1 / (d1 - d3));
    }
    let cp = p - c;
    let (d5, d6) = (ab.dot(&cp), ac.dot(&cp));
    if d6 >= 0.0 && d5 <= d6 {
        return *c;
    }
    let vb = d5 * d2 - d1 * d6;
    if vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0 {
        return a + ac * (d2 / (d2 - d6));
    }
    let va = d3 * d6 - d5 * d4;
    if va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0 {
        return b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)));
    }
    let denom = 1.0 / (va + vb + vc);
    a + ab * (vb * denom) + ac * (vc * denom)
}
