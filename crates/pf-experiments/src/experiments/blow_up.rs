//! The speed blow-up test shared by `stability` and `compare` (docs/design.md §5): a run
//! whose fastest particle exceeds `BLOW_UP_FACTOR` times the scene's characteristic speed
//! has blown up, from the first step where it did.

use pf_core::Vec3;
use pf_scenes::Scene;

use pf_schema::StepRow;

/// How many times the characteristic speed a blow-up is.
pub(crate) const BLOW_UP_FACTOR: f64 = 10.0;

/// The scene's characteristic speed: its fastest block plus free fall over its height
/// (the container's, else 1 m); at least 1 m/s.
pub(crate) fn characteristic_speed(scene: &Scene) -> f64 {
    let g = Vec3::from(scene.gravity).norm();
    let height = scene.container.map_or(1.0, |c| c.max[1] - c.min[1]);
    let block = scene
        .fluid_blocks
        .iter()
        .map(|b| Vec3::from(b.velocity).norm())
        .fold(0.0, f64::max);
    (block + (2.0 * g * height).sqrt()).max(1.0)
}

/// The first step faster than `limit` (m/s): its number and speed.
pub(crate) fn first_blow_up(rows: &[StepRow], limit: f64) -> Option<(usize, f64)> {
    rows.iter()
        .find(|r| r.max_speed_m_s > limit)
        .map(|r| (r.step, r.max_speed_m_s))
}
