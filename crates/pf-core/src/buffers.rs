//! Buffers kept from step to step whose length follows the neighbour count: grown to their
//! length plus an eighth, not doubled as `Vec::resize` would, so that a list that grows by a
//! few percent from one step to the next does not reserve twice its size. The pages beyond
//! the length are never touched, so this saves address space (which an address-space limit
//! counts), not resident memory (docs/design.md §6).

/// The headroom a growing buffer gets: an eighth of its new length.
const HEADROOM: usize = 8;

/// Resizes `buffer` to `len` (new entries `value`); when its capacity is too small, grows it
/// to `len + len / 8` exactly.
#[inline]
pub(crate) fn resize_near<T: Clone>(buffer: &mut Vec<T>, len: usize, value: T) {
    if len > buffer.capacity() {
        buffer.reserve_exact(len + len / HEADROOM - buffer.len());
    }
    buffer.resize(len, value);
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_growing_buffer_keeps_an_eighth_of_headroom_not_its_double() {
        let mut v: Vec<u32> = Vec::new();
        resize_near(&mut v, 1000, 7);
        assert_eq!((v.len(), v.capacity()), (1000, 1125));
        resize_near(&mut v, 1100, 0);
        assert_eq!((v.len(), v.capacity()), (1100, 1125));
        resize_near(&mut v, 1200, 0);
        assert_eq!((v.len(), v.capacity()), (1200, 1350));
        assert_eq!((v[0], v[999], v[1000]), (7, 7, 0));
        resize_near(&mut v, 10, 0);
        assert_eq!((v.len(), v.capacity()), (10, 1350));
    }
}
