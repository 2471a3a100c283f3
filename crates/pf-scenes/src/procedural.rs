//! Built-in obstacle meshes generated in code, each about one unit across and centred at the
//! origin: `sphere` (radius 0.5), `box` (the unit cube), `torus` (in the xz plane, outer
//! radius 0.5, tube radius 0.15), and `statue`, a composite of closed parts (pedestal, body,
//! head, ears and a tail ring) standing on y = -0.5, about the size of the paper's squirrel
//! in its box once scaled.

use std::collections::HashMap;

use nalgebra::Vector3;

use crate::mesh::TriangleMesh;

type Vec3 = Vector3<f64>;

/// The names of the built-in meshes.
pub const NAMES: &[&str] = &["sphere", "box", "torus", "statue"];

/// The closed parts of a built-in mesh, or None for an unknown name.
pub fn parts(name: &str) -> Option<Vec<TriangleMesh>> {
    Some(match name {
        "sphere" => vec![sphere(3)],
        "box" => vec![unit_box()],
        "torus" => vec![torus(0.35, 0.15, 48, 24)],
        "statue" => statue(),
        _ => return None,
    })
}

/// An icosphere of radius 0.5 with `subdivisions` levels (20 * 4^s triangles).
pub fn sphere(subdivisions: usize) -> TriangleMesh {
    let t = (1.0 + 5f64.sqrt()) / 2.0;
    let mut vertices: Vec<Vec3> = [
        [-1.0, t, 0.0],
        [1.0, t, 0.0],
        [-1.0, -t, 0.0],
        [1.0, -t, 0.0],
        [0.0, -1.0, t],
        [0.0, 1.0, t],
        [0.0, -1.0, -t],
        [0.0, 1.0, -t],
        [t, 0.0, -1.0],
        [t, 0.0, 1.0],
        [-t, 0.0, -1.0],
        [-t, 0.0, 1.0],
    ]
    .iter()
    .map(|v| Vec3::from(*v).normalize() * 0.5)
    .collect();
    let mut triangles: Vec<[u32; 3]> = vec![
        [0, 11, 5],
        [0, 5, 1],
        [0, 1, 7],
        [0, 7, 10],
        [0, 10, 11],
        [1, 5, 9],
        [5, 11, 4],
        [11, 10, 2],
        [10, 7, 6],
        [7, 1, 8],
        [3, 9, 4],
        [3, 4, 2],
        [3, 2, 6],
        [3, 6, 8],
        [3, 8, 9],
        [4, 9, 5],
        [2, 4, 11],
        [6, 2, 10],
        [8, 6, 7],
        [9, 8, 1],
    ];
    for _ in 0..subdivisions {
        let mut midpoint: HashMap<(u32, u32), u32> = HashMap::new();
        let mut mid = |a: u32, b: u32, vertices: &mut Vec<Vec3>| -> u32 {
            *midpoint.entry((a.min(b), a.max(b))).or_insert_with(|| {
                let m = (vertices[a as usize] + vertices[b as usize]).normalize() * 0.5;
                vertices.push(m);
                vertices.len() as u32 - 1
            })
        };
        let mut next = Vec::with_capacity(triangles.len() * 4);
        for [a, b, c] in triangles {
            let (ab, bc, ca) = (
                mid(a, b, &mut vertices),
                mid(b, c, &mut vertices),
                mid(c, a, &mut vertices),
            );
            next.extend([[a, ab, ca], [b, bc, ab], [c, ca, bc], [ab, bc, ca]]);
        }
        triangles = next;
    }
    TriangleMesh {
        vertices,
        triangles,
    }
}

/// The unit cube [-0.5, 0.5]^3.
pub fn unit_box() -> TriangleMesh {
    let vertices = (0..8)
        .map(|i| {
            Vec3::new((i & 1) as f64, ((i >> 1) & 1) as f64, ((i >> 2) & 1) as f64)
                - Vec3::repeat(0.5)
        })
        .collect();
    let triangles = vec![
        [0, 2, 3],
        [0, 3, 1], // z = -0.5
        [4, 5, 7],
        [4, 7, 6], // z = +0.5
        [0, 1, 5],
        [0, 5, 4], // y = -0.5
        [2, 6, 7],
        [2, 7, 3], // y = +0.5
        [0, 4, 6],
        [0, 6, 2], // x = -0.5
        [1, 3, 7],
        [1, 7, 5], // x = +0.5
    ];
    TriangleMesh {
        vertices,
        triangles,
    }
}

/// A torus around the y axis with tube centre radius `major` and tube radius `minor`.
pub fn torus(major: f64, minor: f64, segments: u32, sides: u32) -> TriangleMesh {
    let mut vertices = Vec::new();
    for i in 0..segments {
        let u = i as f64 / segments as f64 * std::f64::consts::TAU;
        for j in 0..sides {
            let v = j as f64 / sides as f64 * std::f64::consts::TAU;
            let r = major + minor * v.cos();
            vertices.push(Vec3::new(r * u.cos(), minor * v.sin(), r * u.sin()));
        }
    }
    let index = |i: u32, j: u32| (i % segments) * sides + j % sides;
    let mut triangles = Vec::new();
    for i in 0..segments {
        for j in 0..sides {
            let (a, b, c, d) = (
                index(i, j),
                index(i + 1, j),
                index(i + 1, j + 1),
                index(i, j + 1),
            );
            triangles.push([a, c, b]);
            triangles.push([a, d, c]);
        }
    }
    TriangleMesh {
        vertices,
        triangles,
    }
}

/// The composite statue: closed, possibly overlapping parts (their union is the solid).
pub fn statue() -> Vec<TriangleMesh> {
    let part = |mesh: TriangleMesh, scale: f64, at: [f64; 3]| mesh.transformed(scale, [0.0; 3], at);
    let pedestal = {
        let cube = unit_box();
        TriangleMesh {
            vertices: cube
                .vertices
                .iter()
                .map(|v| v.component_mul(&Vec3::new(0.7, 0.2, 0.7)) + Vec3::new(0.0, -0.4, 0.0))
                .collect(),
            triangles: cube.triangles,
        }
    };
    vec![
        pedestal,
        part(sphere(3), 0.55, [0.0, -0.05, 0.0]),
        part(sphere(3), 0.32, [0.0, 0.3, 0.05]),
        part(sphere(2), 0.1, [-0.08, 0.46, 0.05]),
        part(sphere(2), 0.1, [0.08, 0.46, 0.05]),
        torus(0.17, 0.06, 32, 12).transformed(1.0, [90.0, 0.0, 0.0], [0.0, 0.05, -0.3]),
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn built_in_meshes_are_closed() {
        for name in NAMES {
            for (k, part) in parts(name).unwrap().iter().enumerate() {
                part.check_closed()
                    .unwrap_or_else(|e| panic!("{name} part {k}: {e}"));
            }
        }
    }

    #[test]
    fn sphere_area_approaches_the_analytic_one() {
        let exact = std::f64::consts::PI; // 4 pi 0.5^2
        let area = sphere(4).area();
        assert!((area - exact).abs() / exact < 0.01, "{area}");
    }
}
