//! A case's scene from its source: a scene file, the built-in small dam break (so that
//! `pfbench run` and `pfbench compare` work without a scene file), or the scene a saved
//! start state embeds.

use pf_scenes::Scene;

use crate::error::Result;
use pf_schema::SceneSource;

/// The scene used when none is given (about 5,000 fluid particles).
pub(crate) const DEFAULT_SCENE: &str =
    include_str!("../../../../bench-scenes/dam_break_small.json");

/// Parses the built-in small dam break.
pub(crate) fn default_scene() -> Result<Scene> {
    Ok(pf_scenes::parse(
        DEFAULT_SCENE,
        "<built-in dam_break_small>",
    )?)
}

/// Loads and validates the scene of `source`; also returns its file as reports name it.
pub(crate) fn load(source: &SceneSource) -> Result<(Scene, Option<String>)> {
    match source {
        SceneSource::Builtin => Ok((default_scene()?, None)),
        SceneSource::File(p) => Ok((pf_scenes::load(p)?, Some(p.display().to_string()))),
        SceneSource::State(p) => {
            let origin = p.display().to_string();
            let text = pf_schema::read_state_scene(p)?;
            Ok((pf_scenes::parse(&text, &origin)?, Some(origin)))
        }
    }
}
