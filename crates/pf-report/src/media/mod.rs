//! What a run shows of its particles: frames (VTK, PLY) and pictures (PNG, GIF).

pub(crate) mod frames;
pub(crate) mod picture;
