//! Obstacles: Poisson-disk sampling, inside tests against analytic shapes, fluid generation
//! around obstacles, OBJ round trips and mesh errors.

use nalgebra::Vector3;
use pf_scenes::mesh::TriangleMesh;
use pf_scenes::procedural::{sphere, unit_box};
use pf_scenes::sampling::poisson_disk;
use pf_scenes::solid::Solid;
use pf_scenes::{SceneError, World, parse};

type Vec3 = Vector3<f64>;

/// Deterministic points in [-1, 1]^3.
fn probes(n: usize) -> Vec<Vec3> {
    let mut rng = pf_core::random::Sequence::new(0x1234_5678_9abc_def1);
    (0..n).map(|_| rng.signed_vec()).collect()
}

#[test]
fn poisson_samples_on_a_unit_sphere_keep_their_distance_and_cover_it() {
    let radius = 0.05;
    let unit = Solid::new(sphere(5).transformed(2.0, [0.0; 3], [0.0; 3]), 0.1);
    let samples = poisson_disk(std::slice::from_ref(&unit), radius, 7);
    let mut closest = f64::INFINITY;
    for (i, a) in samples.iter().enumerate() {
        for b in &samples[i + 1..] {
            closest = closest.min((a - b).norm());
        }
    }
    assert!(closest >= radius, "two samples {closest} apart");
    // Every point of the sphere has a sample within 2 radii: no empty patch.
    let gap = probes(4000)
        .iter()
        .filter(|p| p.norm() > 1e-3)
        .map(|p| p.normalize())
        .map(|q| {
            samples
                .iter()
                .map(|s| (s - q).norm())
                .fold(f64::INFINITY, f64::min)
        })
        .fold(0.0, f64::max);
    assert!(gap < 2.0 * radius, "an empty patch of radius {gap}");
    // And every sample lies on the sphere.
    assert!(samples.iter().all(|s| (s.norm() - 1.0).abs() < 2e-3));
}

#[test]
fn inside_test_agrees_with_analytic_sphere_and_box() {
    let ball = Solid::new(sphere(4).transformed(2.0, [0.0; 3], [0.0; 3]), 0.1);
    let cube = Solid::new(unit_box().transformed(1.2, [0.0; 3], [0.0; 3]), 0.1);
    for p in probes(20_000) {
        let r = p.norm();
        // The icosphere lies between radius cos(edge/2) and 1; skip that thin shell.
        if (r - 1.0).abs() > 2e-3 {
            assert_eq!(ball.inside(&p), r < 1.0, "sphere at {p:?}");
        }
        let m = p.abs().max();
        if (m - 0.6).abs() > 1e-9 {
            assert_eq!(cube.inside(&p), m < 0.6, "box at {p:?}");
        }
    }
}

const SCENE: &str = r#"{
  "name": "obstacle",
  "particle_radius": 0.025,
  "container": { "min": [-0.5, 0, -0.5], "max": [0.5, 1, 0.5] },
  "fluid_blocks": [ { "min": [-0.5, 0, -0.5], "max": [0.5, 0.6, 0.5] } ],
  "obstacles": [ { "mesh": "MESH", "scale": 0.4, "rotate": [0, 30, 0], "translate": [0, 0.25, 0] } ]
}"#;

#[test]
fn a_block_reaching_into_an_obstacle_is_an_error() {
    for mesh in ["sphere", "box", "torus", "statue"] {
        let scene = parse(&SCENE.replace("MESH", mesh), "test.json").unwrap();
        let e = World::build(&scene).unwrap_err().to_string();
        assert!(
            e.contains("fluid_blocks[0]") && e.contains("overlaps obstacles[0]"),
            "{mesh}: {e}"
        );
    }
}

#[test]
fn a_listed_fluid_point_inside_an_obstacle_is_an_error() {
    // The sphere of radius 0.2 (scale 0.4) around (0, 0.25, 0): a point 0.01 from its centre
    // is inside, one 0.5 above it is not.
    let scene_with = |point: &str| {
        SCENE
            .replace("MESH", "sphere")
            .replace("\"max\": [0.5, 0.6, 0.5]", "\"max\": [-0.35, 0.6, -0.35]")
            .replace(
                "\"obstacles\"",
                &format!("\"fluid_points\": [[0.4, 0.9, 0.4], {point}],\n  \"obstacles\""),
            )
    };
    let inside = parse(&scene_with("[0, 0.25, 0.01]"), "test.json").unwrap();
    let e = World::build(&inside).unwrap_err().to_string();
    assert!(
        e.contains("test.json")
            && e.contains("fluid_points[1]")
            && e.contains("inside obstacles[0]"),
        "{e}"
    );
    let outside = parse(&scene_with("[0, 0.75, 0]"), "test.json").unwrap();
    let world = World::build(&outside).unwrap();
    assert!(world.fluid.positions().contains(&Vec3::new(0.0, 0.75, 0.0)));
}

#[test]
fn no_fluid_particle_is_generated_next_to_an_obstacle() {
    // A box [-0.18, 0.22] x [0.05, 0.45] x [-0.2, 0.2] and a block whose last lattice column
    // (x = -0.20) lies 0.02 from its face: that column is not generated.
    let text = SCENE
        .replace("MESH", "box")
        .replace(
            "\"rotate\": [0, 30, 0], \"translate\": [0, 0.25, 0]",
            "\"translate\": [0.02, 0.25, 0]",
        )
        .replace("\"max\": [0.5, 0.6, 0.5]", "\"max\": [-0.13, 0.6, 0.5]");
    let world = World::build(&parse(&text, "test.json").unwrap()).unwrap();
    let obstacle = &world.obstacles[0];
    let block = &parse(&text, "t").unwrap().fluid_blocks[0];
    let lattice = pf_scenes::generate::fill_block(block, 0.025);
    assert!(world.fluid.len() < lattice.len(), "nothing removed");
    for p in world.fluid.positions() {
        assert!(
            !obstacle.inside(p) && !obstacle.near_surface(p, 0.05),
            "fluid at {p:?}"
        );
    }
    // Its boundary samples were added to the container's.
    let plain = World::build(
        &parse(
            &text.replace(
                r#"{ "mesh": "box", "scale": 0.4, "translate": [0.02, 0.25, 0] }"#,
                "",
            ),
            "t",
        )
        .unwrap(),
    )
    .unwrap();
    assert!(plain.obstacles.is_empty());
    assert!(world.boundary.len() > plain.boundary.len());
}

#[test]
fn an_obj_file_gives_the_same_samples_as_the_procedural_mesh() {
    let dir = tempfile::tempdir().unwrap();
    let mesh = sphere(3);
    std::fs::write(dir.path().join("ball.obj"), mesh.to_obj()).unwrap();
    let read = TriangleMesh::read_obj(&dir.path().join("ball.obj")).unwrap();
    assert_eq!(
        (read.vertices.len(), read.triangles.len()),
        (mesh.vertices.len(), mesh.triangles.len())
    );
    let above = |t: String| {
        t.replace(
            "\"min\": [-0.5, 0, -0.5], \"max\": [0.5, 0.6, 0.5]",
            "\"min\": [-0.5, 0.7, -0.5], \"max\": [0.5, 1, 0.5]",
        )
    };
    let text = above(SCENE.replace("MESH", "ball.obj"));
    let scene_file = dir.path().join("scene.json");
    std::fs::write(&scene_file, &text).unwrap();
    let from_obj = World::build(&pf_scenes::load(&scene_file).unwrap()).unwrap();
    let built_in =
        World::build(&parse(&above(SCENE.replace("MESH", "sphere")), "t").unwrap()).unwrap();
    assert_eq!(from_obj.boundary.len(), built_in.boundary.len());
    let worst = from_obj
        .boundary
        .iter()
        .zip(&built_in.boundary)
        .map(|(a, b)| (a - b).norm())
        .fold(0.0, f64::max);
    assert!(worst < 1e-6, "samples differ by {worst}");
    assert_eq!(from_obj.fluid.positions(), built_in.fluid.positions());
}

#[test]
fn unreadable_or_open_meshes_are_clear_errors() {
    let dir = tempfile::tempdir().unwrap();
    let scene_file = dir.path().join("scene.json");
    std::fs::write(&scene_file, SCENE.replace("MESH", "missing.obj")).unwrap();
    let e = World::build(&pf_scenes::load(&scene_file).unwrap()).unwrap_err();
    assert!(
        matches!(e, SceneError::Mesh { .. }) && e.to_string().contains("missing.obj"),
        "{e}"
    );
    // A box with one face missing.
    let mut open = unit_box();
    open.triangles.truncate(10);
    std::fs::write(dir.path().join("open.obj"), open.to_obj()).unwrap();
    std::fs::write(&scene_file, SCENE.replace("MESH", "open.obj")).unwrap();
    let e = World::build(&pf_scenes::load(&scene_file).unwrap()).unwrap_err();
    assert!(
        e.to_string().contains("open.obj") && e.to_string().contains("not closed"),
        "{e}"
    );
}
