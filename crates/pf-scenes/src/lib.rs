//! pf-scenes: the JSON scene format of docs/design.md §4 (serde, unknown keys rejected, every default
//! in [`format`](mod@format)), validation with field paths, and particle generation (fluid
//! blocks on a lattice, the box container sampled as Akinci boundary particles).

pub mod error;
pub mod format;
pub mod generate;
pub mod mesh;
pub mod procedural;
pub mod sampling;
pub mod solid;
pub mod start_fluid;
pub mod validate;
pub mod wall_standoff;
pub mod world;

pub use error::SceneError;
pub use format::Scene;
pub use start_fluid::{StartFluid, start_fluid};
pub use world::World;

use std::path::Path;

/// Parses and validates a scene from JSON text; `origin` names the source in errors.
pub fn parse(text: &str, origin: &str) -> Result<Scene, SceneError> {
    let mut de = serde_json::Deserializer::from_str(text);
    let mut scene: Scene = serde_path_to_error::deserialize(&mut de).map_err(|e| {
        let path = e.path().to_string();
        SceneError::from_json(origin, &path, e.into_inner())
    })?;
    de.end().map_err(|e| SceneError::from_json(origin, "", e))?;
    validate::validate(&scene).map_err(|invalid| invalid.in_scene(origin))?;
    scene.origin = origin.to_string();
    Ok(scene)
}

/// Reads, parses and validates a scene file.
pub fn load(path: &Path) -> Result<Scene, SceneError> {
    let origin = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|io| SceneError::Read {
        origin: origin.clone(),
        io,
    })?;
    let mut scene = parse(&text, &origin)?;
    scene.base_dir = path.parent().map(Path::to_path_buf);
    Ok(scene)
}
