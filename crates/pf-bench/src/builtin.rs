//! Built-in scenes, so that `pfbench run` works without a scene file.

use anyhow::Result;
use pf_scenes::Scene;

/// The scene `pfbench run` uses when none is given (about 5,000 fluid particles).
pub const DEFAULT_SCENE: &str = include_str!("../../../bench-scenes/dam_break_small.json");

/// Parses the built-in small dam break.
pub fn default_scene() -> Result<Scene> {
    Ok(pf_scenes::parse(
        DEFAULT_SCENE,
        "<built-in dam_break_small>",
    )?)
}
