//! Morton (Z-curve) ordering of the fluid particles by grid cell, for cache locality of the
//! neighbour loops. The order is a permutation; stable ids travel with the particles.

use crate::Vec3;
use crate::grid::GridGeometry;

/// Spreads the low 21 bits of `v` to every third bit.
fn spread(v: u64) -> u64 {
    let mut x = v & 0x1f_ffff;
    x = (x | x << 32) & 0x1f00000000ffff;
    x = (x | x << 16) & 0x1f0000ff0000ff;
    x = (x | x << 8) & 0x100f00f00f00f00f;
    x = (x | x << 4) & 0x10c30c30c30c30c3;
    (x | x << 2) & 0x1249249249249249
}

/// The Morton code of cell coordinates.
pub fn morton_code(c: [usize; 3]) -> u64 {
    spread(c[0] as u64) | spread(c[1] as u64) << 1 | spread(c[2] as u64) << 2
}

/// The permutation that sorts `points` along the Z curve of their cells (ties keep their
/// current order, so the result is deterministic).
pub fn morton_order(geometry: &GridGeometry, points: &[Vec3]) -> Vec<u32> {
    let mut keyed: Vec<(u64, u32)> = points
        .iter()
        .enumerate()
        .map(|(i, p)| (morton_code(geometry.cell_coords(p)), i as u32))
        .collect();
    keyed.sort_unstable();
    keyed.into_iter().map(|(_, i)| i).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn morton_code_interleaves_bits() {
        assert_eq!(morton_code([1, 0, 0]), 1);
        assert_eq!(morton_code([0, 1, 0]), 2);
        assert_eq!(morton_code([0, 0, 1]), 4);
        assert_eq!(morton_code([3, 3, 3]), 63);
        assert_eq!(morton_code([2, 0, 0]), 8);
    }
}
