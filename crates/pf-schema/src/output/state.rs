//! A saved start state (`*.state`, docs/design.md §2.12): everything the next step reads, bit
//! for bit, with the scene it belongs to, in one little-endian binary file:
//!
//! `PFSTATE1`, then the scene's JSON (u64 length, UTF-8), the time (f64), the steps done
//! (u64), the grid's domain (6 f64), the fluid (u64 count; ids u32; positions and velocities
//! 3 f64 each) and the boundary (u64 count; positions 3 f64; psi f64).

use std::path::Path;

use pf_core::{Aabb, Boundary, Fluid, StartState, Vec3};
use sha2::{Digest, Sha256};

use super::error::FileError;
use super::files::write_atomic;

type Result<T, E = FileError> = std::result::Result<T, E>;

const MAGIC: &[u8; 8] = b"PFSTATE1";

/// A start state with the scene (JSON text, every default resolved) it continues.
#[derive(Clone, Debug, PartialEq)]
pub struct SavedState {
    /// The scene, as `pf_scenes::parse` reads it.
    pub scene: String,
    /// The state.
    pub state: StartState,
}

/// Writes `saved` to `path` atomically; returns the file's SHA-256 (hex).
pub fn write_state(path: &Path, saved: &SavedState) -> Result<String> {
    let s = &saved.state;
    let mut out = Vec::with_capacity(64 + saved.scene.len() + 60 * s.fluid.len());
    out.extend_from_slice(MAGIC);
    out.extend_from_slice(&(saved.scene.len() as u64).to_le_bytes());
    out.extend_from_slice(saved.scene.as_bytes());
    out.extend_from_slice(&s.time.to_le_bytes());
    out.extend_from_slice(&(s.steps as u64).to_le_bytes());
    push_vectors(&mut out, &[s.domain.min, s.domain.max]);
    out.extend_from_slice(&(s.fluid.len() as u64).to_le_bytes());
    s.fluid
        .ids()
        .iter()
        .for_each(|id| out.extend_from_slice(&id.to_le_bytes()));
    push_vectors(&mut out, s.fluid.positions());
    push_vectors(&mut out, s.fluid.velocities());
    out.extend_from_slice(&(s.boundary.len() as u64).to_le_bytes());
    push_vectors(&mut out, s.boundary.positions());
    s.boundary
        .psi()
        .iter()
        .for_each(|p| out.extend_from_slice(&p.to_le_bytes()));
    write_atomic(path, &out)?;
    Ok(sha256_hex(&out))
}

/// Reads a state written by [`write_state`]; also returns the file's SHA-256 (hex).
pub fn read_state(path: &Path) -> Result<(SavedState, String)> {
    let bytes = std::fs::read(path).map_err(FileError::io(path, "cannot read"))?;
    let hash = sha256_hex(&bytes);
    let mut r = Reader {
        bytes: &bytes,
        at: 0,
    };
    let bad = |why: String| FileError::invalid(path, why);
    let scene = r.header().map_err(bad)?;
    let state = r.state().map_err(bad)?;
    if r.at != bytes.len() {
        return Err(bad(format!("{} bytes after the state", bytes.len() - r.at)));
    }
    Ok((SavedState { scene, state }, hash))
}

/// Reads only the scene of a state file (its header), without the particles.
pub fn read_state_scene(path: &Path) -> Result<String> {
    use std::io::Read;
    let mut file = std::fs::File::open(path).map_err(FileError::io(path, "cannot open"))?;
    let mut head = [0u8; 16];
    file.read_exact(&mut head)
        .map_err(FileError::io(path, "cannot read the header of"))?;
    let mut r = Reader {
        bytes: &head,
        at: 0,
    };
    let length = r
        .magic_and_length()
        .map_err(|w| FileError::invalid(path, w))?;
    let mut text = vec![0u8; length];
    file.read_exact(&mut text)
        .map_err(FileError::io(path, "cannot read the scene of"))?;
    String::from_utf8(text).map_err(|_| FileError::invalid(path, "the scene is not UTF-8"))
}

/// The SHA-256 of `bytes`, in lower-case hex.
pub fn sha256_hex(bytes: &[u8]) -> String {
    Sha256::digest(bytes)
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect()
}

fn push_vectors(out: &mut Vec<u8>, values: &[Vec3]) {
    for v in values {
        for c in v.iter() {
            out.extend_from_slice(&c.to_le_bytes());
        }
    }
}

/// A cursor over a state file's bytes; each read names what is missing.
struct Reader<'a> {
    bytes: &'a [u8],
    at: usize,
}

impl Reader<'_> {
    fn take(&mut self, n: usize, what: &str) -> Result<&[u8], String> {
        let end = self.at.checked_add(n).filter(|&e| e <= self.bytes.len());
        let Some(end) = end else {
            return Err(format!("cut short in {what} (byte {})", self.at));
        };
        let slice = &self.bytes[self.at..end];
        self.at = end;
        Ok(slice)
    }

    fn u64(&mut self, what: &str) -> Result<u64, String> {
        let b = self.take(8, what)?;
        Ok(u64::from_le_bytes(b.try_into().unwrap_or_default()))
    }

    fn f64(&mut self, what: &str) -> Result<f64, String> {
        Ok(f64::from_bits(self.u64(what)?))
    }

    /// A count of items of `size` bytes that the rest of the file can hold.
    fn count(&mut self, size: usize, what: &str) -> Result<usize, String> {
        let n = self.u64(what)?;
        let room = (self.bytes.len() - self.at) / size;
        usize::try_from(n)
            .ok()
            .filter(|&n| n <= room)
            .ok_or_else(|| format!("{what}: {n} is more than the file holds"))
    }

    fn vectors(&mut self, n: usize, what: &str) -> Result<Vec<Vec3>, String> {
        let b = self.take(24 * n, what)?;
        let value = |c: &[u8]| f64::from_le_bytes(c.try_into().unwrap_or_default());
        Ok(b.chunks_exact(24)
            .map(|c| Vec3::new(value(&c[..8]), value(&c[8..16]), value(&c[16..])))
            .collect())
    }

    fn magic_and_length(&mut self) -> Result<usize, String> {
        if self.take(8, "the magic")? != MAGIC {
            return Err("not a pfbench state file (no PFSTATE1 header)".into());
        }
        let n = self.u64("the scene's length")?;
        usize::try_from(n).map_err(|_| format!("a scene of {n} bytes"))
    }

    fn header(&mut self) -> Result<String, String> {
        let length = self.magic_and_length()?;
        let text = self.take(length, "the scene")?.to_vec();
        String::from_utf8(text).map_err(|_| "the scene is not UTF-8".into())
    }

    fn state(&mut self) -> Result<StartState, String> {
        let time = self.f64("the time")?;
        let steps = self.u64("the steps")? as usize;
        let corners = self.vectors(2, "the domain")?;
        let n = self.count(52, "the fluid count")?;
        let ids = self.take(4 * n, "the ids")?;
        let ids = ids
            .chunks_exact(4)
            .map(|c| u32::from_le_bytes(c.try_into().unwrap_or_default()))
            .collect();
        let x = self.vectors(n, "the fluid positions")?;
        let v = self.vectors(n, "the fluid velocities")?;
        let fluid = Fluid::with_ids(x, v, ids).map_err(|e| e.to_string())?;
        let m = self.count(32, "the boundary count")?;
        let bx = self.vectors(m, "the boundary positions")?;
        let psi = (0..m)
            .map(|_| self.f64("the boundary psi"))
            .collect::<Result<_, _>>()?;
        let boundary = Boundary::new(bx, psi).map_err(|e| e.to_string())?;
        Ok(StartState {
            fluid,
            boundary,
            domain: Aabb::new(corners[0], corners[1]),
            time,
            steps,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn saved() -> SavedState {
        let x = vec![Vec3::new(0.1, 0.2, 0.3), Vec3::new(-1.0, 2.5, 1e-300)];
        let v = vec![
            Vec3::new(1.0, -2.0, 0.5),
            Vec3::new(0.0, f64::MIN_POSITIVE, 3.0),
        ];
        SavedState {
            scene: r#"{"name": "tiny"}"#.into(),
            state: StartState {
                fluid: Fluid::with_ids(x, v, vec![1, 0]).unwrap(),
                boundary: Boundary::new(vec![Vec3::new(0.0, -0.1, 0.0)], vec![812.5]).unwrap(),
                domain: Aabb::new(Vec3::new(-2.0, -1.0, -1.0), Vec3::new(2.0, 3.0, 2.0)),
                time: 0.123_456_789,
                steps: 42,
            },
        }
    }

    #[test]
    fn a_state_reads_back_bit_for_bit_with_its_hash() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("a.state");
        let hash = write_state(&path, &saved()).unwrap();
        let (back, read_hash) = read_state(&path).unwrap();
        assert_eq!(back, saved());
        assert_eq!((hash.len(), &hash), (64, &read_hash));
        assert_eq!(read_state_scene(&path).unwrap(), saved().scene);
    }

    #[test]
    fn a_cut_or_foreign_file_is_an_error_naming_it() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("a.state");
        write_state(&path, &saved()).unwrap();
        let bytes = std::fs::read(&path).unwrap();
        std::fs::write(&path, &bytes[..bytes.len() - 5]).unwrap();
        let e = read_state(&path).unwrap_err().to_string();
        assert!(
            e.contains("a.state") && e.contains("more than the file holds"),
            "{e}"
        );
        std::fs::write(&path, &bytes[..20]).unwrap();
        let e = read_state(&path).unwrap_err().to_string();
        assert!(e.contains("cut short in the scene"), "{e}");
        std::fs::write(&path, b"{\"json\": true}").unwrap();
        let e = read_state(&path).unwrap_err().to_string();
        assert!(e.contains("not a pfbench state file"), "{e}");
    }
}
