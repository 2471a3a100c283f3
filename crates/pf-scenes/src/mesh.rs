//! Closed triangle meshes for obstacles: transforms, area, closedness, OBJ reading (tobj) and
//! writing.

use std::collections::HashMap;
use std::path::Path;

use nalgebra::{Rotation3, Vector3};
use pf_core::Aabb;

type Vec3 = Vector3<f64>;

/// A triangle mesh (counter-clockwise triangles seen from outside).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct TriangleMesh {
    /// Vertex positions.
    pub vertices: Vec<Vec3>,
    /// Vertex indices of each triangle.
    pub triangles: Vec<[u32; 3]>,
}

impl TriangleMesh {
    /// The three corners of triangle `t`.
    pub fn corners(&self, t: usize) -> [Vec3; 3] {
        self.triangles[t].map(|i| self.vertices[i as usize])
    }

    /// Area of triangle `t`.
    pub fn triangle_area(&self, t: usize) -> f64 {
        let [a, b, c] = self.corners(t);
        0.5 * (b - a).cross(&(c - a)).norm()
    }

    /// Total surface area.
    pub fn area(&self) -> f64 {
        (0..self.triangles.len())
            .map(|t| self.triangle_area(t))
            .sum()
    }

    /// The bounding box (None for an empty mesh).
    pub fn bounds(&self) -> Option<Aabb> {
        Aabb::around(&self.vertices)
    }

    /// The mesh scaled by `scale`, rotated by `rotate_deg` (degrees about x, then y, then z)
    /// and moved by `translate`.
    pub fn transformed(&self, scale: f64, rotate_deg: [f64; 3], translate: [f64; 3]) -> Self {
        let [rx, ry, rz] = rotate_deg.map(f64::to_radians);
        let rotation = Rotation3::from_axis_angle(&Vector3::z_axis(), rz)
            * Rotation3::from_axis_angle(&Vector3::y_axis(), ry)
            * Rotation3::from_axis_angle(&Vector3::x_axis(), rx);
        let t = Vec3::from(translate);
        Self {
            vertices: self
                .vertices
                .iter()
                .map(|v| rotation * (v * scale) + t)
                .collect(),
            triangles: self.triangles.clone(),
        }
    }

    /// Checks that the mesh is closed and consistently oriented: every directed edge appears
    /// once and its reverse once.
    pub fn check_closed(&self) -> Result<(), String> {
        if self.triangles.is_empty() {
            return Err("the mesh has no triangles".into());
        }
        let mut edges: HashMap<(u32, u32), u32> = HashMap::new();
        for tri in &self.triangles {
            for k in 0..3 {
                *edges.entry((tri[k], tri[(k + 1) % 3])).or_default() += 1;
            }
        }
        for (&(a, b), &count) in &edges {
            let back = edges.get(&(b, a)).copied().unwrap_or(0);
            if count != 1 || back != 1 {
                return Err(format!(
                    "the mesh is not closed: edge {a}-{b} is used {count} time(s) one way and {back} the other"
                ));
            }
        }
        Ok(())
    }

    /// Reads every model of an OBJ file as one mesh (faces triangulated, vertices merged).
    pub fn read_obj(path: &Path) -> Result<Self, String> {
        let options = tobj::LoadOptions {
            triangulate: true,
            single_index: true,
            ..Default::default()
        };
        let (models, _) = tobj::load_obj(path, &options).map_err(|e| e.to_string())?;
        let mut mesh = Self::default();
        for model in models {
            let m = &model.mesh;
            let base = mesh.vertices.len() as u32;
            mesh.vertices.extend(
                m.positions
                    .chunks_exact(3)
                    .map(|p| Vec3::new(p[0] as f64, p[1] as f64, p[2] as f64)),
            );
            mesh.triangles.extend(
                m.indices
                    .chunks_exact(3)
                    .map(|t| [base + t[0], base + t[1], base + t[2]]),
            );
        }
        Ok(mesh.welded())
    }

    /// The mesh with coincident vertices merged (OBJ files often repeat them per face).
    pub fn welded(&self) -> Self {
        let mut index: HashMap<[u64; 3], u32> = HashMap::new();
        let mut vertices = Vec::new();
        let remap: Vec<u32> = self
            .vertices
            .iter()
            .map(|v| {
                let key = [v.x, v.y, v.z].map(|c| (c + 0.0).to_bits());
                *index.entry(key).or_insert_with(|| {
                    vertices.push(*v);
                    vertices.len() as u32 - 1
                })
            })
            .collect();
        Self {
            vertices,
            triangles: self
                .triangles
                .iter()
                .map(|t| t.map(|i| remap[i as usize]))
                .collect(),
        }
    }

    /// The mesh as OBJ text.
    pub fn to_obj(&self) -> String {
        let mut out = String::new();
        for v in &self.vertices {
            out.push_str(&format!("v {:?} {:?} {:?}\n", v.x, v.y, v.z));
        }
        for t in &self.triangles {
            out.push_str(&format!("f {} {} {}\n", t[0] + 1, t[1] + 1, t[2] + 1));
        }
        out
    }
}
