//! What a run shows of its particles: frames (VTK, PLY) and pictures (PNG, GIF).

pub mod frames;
pub mod picture;
