//! World files: the documented form parses, and every kind of bad file gets an error that names
//! the file, the line and the column.

use neurofuzzy_nav::ron_file::RonFile;
use neurofuzzy_nav::world::{Motion, Obstacle, Repeat, World};

const SAMPLE: &str = r#"World(
    name: "u_trap",
    robot: (position: (3.0, 10.0), heading_deg: 0.0),
    target: Fixed((17.0, 10.0)),
    obstacles: [
        Circle(center: (6.0, 4.0), radius: 0.5),
        Rect(center: (10.0, 10.0), size: (0.3, 6.0), angle_deg: 0.0),
        Polygon(points: [(1.0, 1.0), (2.0, 1.0), (1.5, 2.0)]),
        Polyline(points: [(8.0, 7.0), (12.0, 7.0), (12.0, 13.0), (8.0, 13.0)], thickness: 0.2),
    ],
    movers: [
        (shape: Circle(center: (0.0, 0.0), radius: 0.3),
         motion: Path(points: [(5.0, 2.0), (5.0, 8.0)], speed: 0.1, repeat: PingPong)),
    ],
    time_limit: 900.0,
    reach_radius: 0.2,
)
"#;

fn err(text: &str) -> neurofuzzy_nav::ron_file::FileError {
    World::from_ron(text, "bad.ron".as_ref()).unwrap_err()
}

#[test]
fn the_documented_form_parses() {
    let w = World::from_ron(SAMPLE, "u_trap.ron".as_ref()).unwrap();
    assert_eq!(w.name, "u_trap");
    assert_eq!(w.obstacles.len(), 4);
    assert!(matches!(w.obstacles[3], Obstacle::Polyline { thickness, .. } if thickness == 0.2));
    assert!(
        matches!(&w.movers[0].motion, Motion::Path { repeat: Repeat::PingPong, speed, .. } if *speed == 0.1)
    );
    assert_eq!((w.time_limit, w.reach_radius), (900.0, 0.2));
    // Defaults for everything not written.
    let minimal = World::from_ron(
        "World(name: \"m\", robot: (position: (0.0, 0.0)), target: Fixed((1.0, 1.0)))",
        "m.ron".as_ref(),
    )
    .unwrap();
    assert_eq!((minimal.time_limit, minimal.reach_radius, minimal.obstacles.len()), (900.0, 0.2, 0));
    // And it survives a round trip.
    let back = World::from_ron(&w.to_ron().unwrap(), "again.ron".as_ref()).unwrap();
    assert_eq!(back, w);
}

#[test]
fn syntax_errors_name_file_line_and_column() {
    let e = err(&SAMPLE.replace("radius: 0.5)", "radius: 0.5"));
    assert_eq!(e.path.to_str(), Some("bad.ron"));
    assert!(e.line >= 6, "{e}");
    assert!(e.to_string().starts_with("bad.ron:"), "{e}");
}

#[test]
fn unknown_fields_are_rejected_where_they_are() {
    let e = err(&SAMPLE.replace("reach_radius: 0.2", "reach_radios: 0.2"));
    assert_eq!(e.line, 16, "{e}");
    assert!(e.message.contains("reach_radios"), "{e}");
}

#[test]
fn a_negative_radius_is_rejected_on_its_line() {
    let e = err(&SAMPLE.replace("radius: 0.5", "radius: -0.5"));
    assert_eq!(e.line, 6, "{e}");
    assert!(e.message.contains("greater than 0") && e.message.contains("-0.5"), "{e}");
}

#[test]
fn non_finite_numbers_are_rejected() {
    let e = err(&SAMPLE.replace("(6.0, 4.0)", "(NaN, 4.0)"));
    assert_eq!(e.line, 6, "{e}");
    assert!(e.message.contains("finite"), "{e}");
    let e = err(&SAMPLE.replace("time_limit: 900.0", "time_limit: inf"));
    assert_eq!(e.line, 15, "{e}");
}

#[test]
fn a_path_needs_two_points() {
    let e = err(&SAMPLE.replace("[(5.0, 2.0), (5.0, 8.0)]", "[(5.0, 2.0)]"));
    assert_eq!(e.line, 13, "{e}");
    assert!(e.message.contains("at least 2 points"), "{e}");
}

#[test]
fn a_robot_inside_an_obstacle_is_rejected_at_the_robot() {
    let e = err(&SAMPLE.replace("position: (3.0, 10.0)", "position: (6.2, 4.0)"));
    assert_eq!((e.line, e.column), (3, 5), "{e}");
    assert!(e.message.contains("robot starts inside obstacle 0 (Circle)"), "{e}");
}

#[test]
fn a_target_inside_an_obstacle_is_rejected_at_the_target() {
    let e = err(&SAMPLE.replace("Fixed((17.0, 10.0))", "Fixed((10.0, 11.0))"));
    assert_eq!((e.line, e.column), (4, 5), "{e}");
    assert!(e.message.contains("target is inside obstacle 1 (Rect)"), "{e}");
}

#[test]
fn polygons_non_convex_are_decomposed_and_self_intersecting_rejected() {
    let l_shape = SAMPLE.replace(
        "[(1.0, 1.0), (2.0, 1.0), (1.5, 2.0)]",
        "[(0.0, 0.0), (2.0, 0.0), (2.0, 1.0), (1.0, 1.0), (1.0, 2.0), (0.0, 2.0)]",
    );
    assert!(World::from_ron(&l_shape, "l.ron".as_ref()).is_ok());
    let bow = SAMPLE
        .replace("[(1.0, 1.0), (2.0, 1.0), (1.5, 2.0)]", "[(0.0, 0.0), (1.0, 1.0), (1.0, 0.0), (0.0, 1.0)]");
    let e = err(&bow);
    assert_eq!((e.line, e.column), (8, 9), "{e}");
    assert!(e.message.contains("obstacle 2 (Polygon)") && e.message.contains("not a simple polygon"), "{e}");
}

#[test]
fn a_missing_file_is_an_error_not_a_panic() {
    let e = World::load("does/not/exist.ron".as_ref()).unwrap_err();
    assert!(e.message.contains("cannot read"), "{e}");
}

#[test]
fn nfnav_check_validates_and_describes() {
    let dir = tempfile::tempdir().unwrap();
    let good = dir.path().join("good.ron");
    std::fs::write(&good, SAMPLE).unwrap();
    let out =
        std::process::Command::new(env!("CARGO_BIN_EXE_nfnav")).arg("check").arg(&good).output().unwrap();
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(text.contains("u_trap") && text.contains("4 obstacles") && text.contains("1 mover"), "{text}");
    let bad = dir.path().join("bad.ron");
    std::fs::write(&bad, SAMPLE.replace("radius: 0.5", "radius: -0.5")).unwrap();
    let out =
        std::process::Command::new(env!("CARGO_BIN_EXE_nfnav")).arg("check").arg(&bad).output().unwrap();
    assert!(!out.status.success());
    let err = String::from_utf8(out.stderr).unwrap();
    assert!(err.contains("bad.ron:6:") && err.contains("greater than 0"), "{err}");
}

#[test]
fn a_world_built_in_code_is_checked_like_a_parsed_one() {
    use neurofuzzy_nav::geometry::Point;
    use neurofuzzy_nav::sim::{SimConfig, SimError, Simulation};
    use neurofuzzy_nav::world::{Place, WorldError};
    let good = World::from_ron(SAMPLE, "u_trap.ron".as_ref()).unwrap();
    // An empty path (the parser would have said "at least 2 points"): an error, not a panic.
    let mut w = good.clone();
    w.movers[0].motion = Motion::Path { points: vec![], speed: 0.1, repeat: Repeat::Loop };
    let e = w.validate().unwrap_err();
    assert!(matches!(e, WorldError::BadValue { place: Place::Mover(0), field: "points", .. }), "{e}");
    assert!(matches!(Simulation::new(&w, SimConfig::default()), Err(SimError::World(_))));
    // Non-finite and non-positive values.
    let mut w = good.clone();
    w.obstacles[0] = Obstacle::Circle { center: Point::new(f64::NAN, 1.0), radius: 1.0 };
    assert!(
        w.validate().unwrap_err().to_string().starts_with("obstacle 0: center: expected a finite number")
    );
    let mut w = good.clone();
    w.reach_radius = 0.0;
    assert!(matches!(w.validate(), Err(WorldError::BadValue { place: Place::ReachRadius, .. })));
    let mut w = good;
    w.target = Motion::Circle { center: Point::new(5.0, 5.0), radius: -1.0, speed: 0.1, start_deg: 0.0 };
    assert!(w.validate().unwrap_err().to_string().contains("target: radius"));
}
