//! Particle frames for ParaView and Blender: legacy VTK (binary POLYDATA with vertices,
//! velocity, density and stable id) and PLY (binary little-endian vertices with the same
//! properties), written atomically, and read back (for snapshots of a run and for tests).

use std::path::{Path, PathBuf};

use pf_core::{Stepper, Vec3};

use pf_schema::{FileError, write_atomic};

use crate::error::{ReportError, Result};

/// One frame of particles, in stable-id order.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Frame {
    /// Positions (m).
    pub positions: Vec<Vec3>,
    /// Velocities (m/s).
    pub velocities: Vec<Vec3>,
    /// Densities (kg/m^3).
    pub densities: Vec<f64>,
}

impl Frame {
    /// The fluid of a simulation, by stable id.
    pub fn of_fluid(sim: &Stepper) -> Self {
        let fluid = sim.fluid();
        let mut densities = vec![0.0; fluid.len()];
        for (slot, &id) in fluid.ids().iter().enumerate() {
            densities[id as usize] = sim.densities().get(slot).copied().unwrap_or(0.0);
        }
        Self {
            positions: fluid.positions_by_id(),
            velocities: fluid.velocities_by_id(),
            densities,
        }
    }

    /// Fixed particles (boundary): zero velocity, no density.
    pub fn of_points(points: &[Vec3]) -> Self {
        Self {
            positions: points.to_vec(),
            velocities: vec![Vec3::zeros(); points.len()],
            densities: vec![0.0; points.len()],
        }
    }
}

/// The file format of frames.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FrameFormat {
    /// Legacy VTK, binary (ParaView).
    Vtk,
    /// PLY, binary little-endian (Blender, ParaView).
    Ply,
}

impl FrameFormat {
    /// The file extension.
    pub fn extension(self) -> &'static str {
        match self {
            FrameFormat::Vtk => "vtk",
            FrameFormat::Ply => "ply",
        }
    }

    /// Writes `frame` to `path`.
    pub fn write(self, path: &Path, frame: &Frame) -> Result<()> {
        let bytes = match self {
            FrameFormat::Vtk => vtk_bytes(frame),
            FrameFormat::Ply => ply_bytes(frame),
        };
        Ok(write_atomic(path, &bytes)?)
    }
}

/// The path of fluid frame `step` in `dir`.
pub fn frame_path(dir: &Path, step: usize, format: FrameFormat) -> PathBuf {
    dir.join(format!("fluid_{step:06}.{}", format.extension()))
}

fn vtk_bytes(f: &Frame) -> Vec<u8> {
    let n = f.positions.len();
    let mut out = format!(
        "# vtk DataFile Version 3.0\npfbench particles\nBINARY\nDATASET POLYDATA\nPOINTS {n} double\n"
    )
    .into_bytes();
    let be = |out: &mut Vec<u8>, v: &Vec3| {
        v.iter()
            .for_each(|c| out.extend_from_slice(&c.to_be_bytes()))
    };
    f.positions.iter().for_each(|p| be(&mut out, p));
    out.extend_from_slice(format!("\nVERTICES {n} {}\n", 2 * n).as_bytes());
    for i in 0..n as i32 {
        out.extend_from_slice(&1i32.to_be_bytes());
        out.extend_from_slice(&i.to_be_bytes());
    }
    out.extend_from_slice(format!("\nPOINT_DATA {n}\nVECTORS velocity double\n").as_bytes());
    f.velocities.iter().for_each(|v| be(&mut out, v));
    out.extend_from_slice(b"\nSCALARS density double 1\nLOOKUP_TABLE default\n");
    f.densities
        .iter()
        .for_each(|d| out.extend_from_slice(&d.to_be_bytes()));
    out.extend_from_slice(b"\nSCALARS id int 1\nLOOKUP_TABLE default\n");
    (0..n as i32).for_each(|i| out.extend_from_slice(&i.to_be_bytes()));
    out.push(b'\n');
    out
}

fn ply_bytes(f: &Frame) -> Vec<u8> {
    let n = f.positions.len();
    let mut out = format!(
        "ply\nformat binary_little_endian 1.0\ncomment pfbench particles\nelement vertex {n}\n\
         property double x\nproperty double y\nproperty double z\n\
         property double vx\nproperty double vy\nproperty double vz\n\
         property double density\nproperty int id\nend_header\n"
    )
    .into_bytes();
    for i in 0..n {
        for c in f.positions[i].iter().chain(f.velocities[i].iter()) {
            out.extend_from_slice(&c.to_le_bytes());
        }
        out.extend_from_slice(&f.densities[i].to_le_bytes());
        out.extend_from_slice(&(i as i32).to_le_bytes());
    }
    out
}

/// Finds `marker` in `bytes` from `from`, returning the index just past its line.
fn after_line(bytes: &[u8], from: usize, marker: &str) -> Option<usize> {
    let at = bytes[from..]
        .windows(marker.len())
        .position(|w| w == marker.as_bytes())?
        + from;
    let end = bytes[at..].iter().position(|&b| b == b'\n')? + at;
    Some(end + 1)
}

fn doubles(bytes: &[u8], at: usize, count: usize, big_endian: bool) -> Option<Vec<f64>> {
    let slice = bytes.get(at..at + 8 * count)?;
    Some(
        slice
            .chunks_exact(8)
            .map(|c| {
                let a: [u8; 8] = c.try_into().unwrap_or_default();
                if big_endian {
                    f64::from_be_bytes(a)
                } else {
                    f64::from_le_bytes(a)
                }
            })
            .collect(),
    )
}

fn vectors(v: Vec<f64>) -> Vec<Vec3> {
    v.chunks_exact(3)
        .map(|c| Vec3::new(c[0], c[1], c[2]))
        .collect()
}

/// Reads a frame written by [`FrameFormat::write`].
pub fn read_frame(path: &Path) -> Result<Frame> {
    let bytes = std::fs::read(path).map_err(|source| FileError::Io {
        path: path.to_path_buf(),
        action: "cannot read the frame",
        source,
    })?;
    let bad = || ReportError::Frame {
        path: path.to_path_buf(),
        why: "not a pfbench frame",
    };
    let count = |key: &str| -> Result<usize> {
        let text = String::from_utf8_lossy(&bytes[..bytes.len().min(1024)]);
        let line = text.lines().find(|l| l.starts_with(key)).ok_or_else(bad)?;
        line.split_whitespace()
            .nth(if key == "POINTS" { 1 } else { 2 })
            .and_then(|s| s.parse().ok())
            .ok_or_else(bad)
    };
    if bytes.starts_with(b"# vtk") {
        let n = count("POINTS")?;
        let p = after_line(&bytes, 0, "POINTS").ok_or_else(bad)?;
        let v = after_line(&bytes, p, "VECTORS velocity").ok_or_else(bad)?;
        let d = after_line(&bytes, v, "LOOKUP_TABLE").ok_or_else(bad)?;
        Ok(Frame {
            positions: vectors(doubles(&bytes, p, 3 * n, true).ok_or_else(bad)?),
            velocities: vectors(doubles(&bytes, v, 3 * n, true).ok_or_else(bad)?),
            densities: doubles(&bytes, d, n, true).ok_or_else(bad)?,
        })
    } else if bytes.starts_with(b"ply") {
        let n = count("element vertex")?;
        let body = after_line(&bytes, 0, "end_header").ok_or_else(bad)?;
        let record = 7 * 8 + 4;
        if bytes.len() < body + n * record {
            return Err(ReportError::Frame {
                path: path.to_path_buf(),
                why: "truncated PLY frame",
            });
        }
        let mut f = Frame::default();
        for i in 0..n {
            let at = body + i * record;
            let v = doubles(&bytes, at, 7, false).ok_or_else(bad)?;
            f.positions.push(Vec3::new(v[0], v[1], v[2]));
            f.velocities.push(Vec3::new(v[3], v[4], v[5]));
            f.densities.push(v[6]);
        }
        Ok(f)
    } else {
        Err(bad())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn vtk_and_ply_frames_read_back_the_same_particles() {
        let frame = Frame {
            positions: (0..50)
                .map(|i| Vec3::new(i as f64 * 0.1, -0.25 * i as f64, 1.0 / (1.0 + i as f64)))
                .collect(),
            velocities: (0..50).map(|i| Vec3::new(0.5, i as f64, -2.0)).collect(),
            densities: (0..50).map(|i| 1000.0 + i as f64).collect(),
        };
        let dir = tempfile::tempdir().unwrap();
        for format in [FrameFormat::Vtk, FrameFormat::Ply] {
            let path = frame_path(dir.path(), 7, format);
            format.write(&path, &frame).unwrap();
            assert_eq!(read_frame(&path).unwrap(), frame, "{format:?}");
        }
        std::fs::write(dir.path().join("junk.vtk"), b"hello").unwrap();
        assert!(read_frame(&dir.path().join("junk.vtk")).is_err());
    }
}
