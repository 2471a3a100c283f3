//! Container walls hold with real boundary particles (docs/design.md §2.9): fluid fired at
//! a wall at 20-40 m/s, or thrown into a corner, at fixed 2 ms steps, never leaves the box
//! with the default walls, and fluid fired at a closed obstacle never ends a step inside it;
//! with `"walls": "pass"` the same throws leak, so the tests can fail.

use pf_scenes::World;
use pf_solvers::from_spec;

/// A 1 x 0.6 x 0.3 m box (r = 0.025) with a block thrown at `velocity`.
fn thrown(velocity: [f64; 3], walls: &str) -> pf_scenes::Scene {
    let text = format!(
        r#"{{
          "name": "thrown", "particle_radius": 0.025, "walls": "{walls}",
          "container": {{ "min": [0, 0, 0], "max": [1, 0.6, 0.3] }},
          "fluid_blocks": [ {{ "min": [0.3, 0.15, 0.0], "max": [0.65, 0.45, 0.3],
                               "velocity": {velocity:?} }} ],
          "time_step": {{ "fixed": 0.002 }}
        }}"#
    );
    pf_scenes::parse(&text, "thrown").unwrap()
}

/// The most particles outside the box in any of `steps` steps, and the walls' contacts.
fn escapes(scene: &pf_scenes::Scene, steps: usize) -> (usize, usize) {
    let mut sim = World::build(scene).unwrap().into_stepper().unwrap();
    let mut solver = from_spec("chebyshev").unwrap();
    let (mut escaped, mut contacts) = (0, 0);
    for _ in 0..steps {
        let r = sim.step(&mut solver).unwrap();
        escaped = escaped.max(r.escaped);
        contacts += r.wall_contacts;
    }
    (escaped, contacts)
}

#[test]
fn a_jet_at_20_to_40_m_per_s_stays_in_the_box() {
    for speed in [20.0, 30.0, 40.0] {
        let (escaped, contacts) = escapes(&thrown([speed, 8.0, 0.0], "collide"), 120);
        assert_eq!(escaped, 0, "{speed} m/s");
        assert!(contacts > 0, "{speed} m/s: the walls were reached");
    }
    let (escaped, _) = escapes(&thrown([40.0, 8.0, 0.0], "pass"), 120);
    assert!(
        escaped > 0,
        "the boundary particles alone do not hold a 40 m/s jet"
    );
}

#[test]
fn a_block_thrown_into_a_corner_stays_in_the_box() {
    let (escaped, contacts) = escapes(&thrown([25.0, -15.0, 20.0], "collide"), 120);
    assert_eq!(escaped, 0);
    assert!(contacts > 0);
}

/// A 1.6 x 0.6 x 0.3 m box with a 0.2 m cube obstacle clear of its walls at x = 1.0-1.2, and
/// a block fired at it along x at `speed`.
fn fired_at_an_obstacle(speed: f64, walls: &str) -> pf_scenes::Scene {
    let text = format!(
        r#"{{
          "name": "obstacle", "particle_radius": 0.025, "walls": "{walls}",
          "container": {{ "min": [0, 0, 0], "max": [1.6, 0.6, 0.3] }},
          "fluid_blocks": [ {{ "min": [0.1, 0.1, 0.0], "max": [0.45, 0.45, 0.3],
                               "velocity": [{speed}, 2.0, 0.0] }} ],
          "obstacles": [ {{ "mesh": "box", "scale": 0.2, "translate": [1.1, 0.25, 0.15] }} ],
          "time_step": {{ "fixed": 0.002 }}
        }}"#
    );
    pf_scenes::parse(&text, "obstacle").unwrap()
}

#[test]
fn a_jet_fired_at_a_closed_obstacle_never_ends_a_step_inside_it() {
    for speed in [20.0, 30.0, 40.0] {
        let (inside, contacts) = escapes(&fired_at_an_obstacle(speed, "collide"), 80);
        assert_eq!(inside, 0, "{speed} m/s");
        assert!(
            contacts > 0,
            "{speed} m/s: the obstacle or the walls were reached"
        );
    }
    let (inside, _) = escapes(&fired_at_an_obstacle(40.0, "pass"), 80);
    assert!(
        inside > 0,
        "the boundary particles alone do not stop a 40 m/s jet"
    );
}
