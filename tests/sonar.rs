//! The sonar ring as exact cone queries, checked against geometry worked out by hand.

mod support;

use neurofuzzy_nav::robot::sonar::{MAX_RANGE, RING_RADIUS};
use neurofuzzy_nav::sim::{SimConfig, Simulation};

fn sim_with(heading_deg: f64, obstacles: &str, movers: &str, target: &str) -> Simulation {
    let text = format!(
        "World(name: \"sonar\", robot: (position: (0.0, 0.0), heading_deg: {heading_deg:?}), target: {target}, obstacles: [{obstacles}], movers: [{movers}])"
    );
    let world = support::world_from(&text);
    Simulation::new(&world, SimConfig::default()).unwrap()
}

/// Origin of the front sensor (index 4) for heading 0.
const FRONT: (f64, f64) = (RING_RADIUS, 0.0);

#[test]
fn nothing_in_range_reads_max_and_the_robot_never_sees_itself() {
    let sim = sim_with(0.0, "", "", "Fixed((50.0, 50.0))");
    assert_eq!(sim.sense().sonar, [MAX_RANGE; 9]);
}

/// A robot at the origin heading +x with a pole of radius `pole` whose centre is `range` from the
/// front sensor's origin, `off` rad off its axis.
fn front_pole(range: f64, off: f64, pole: f64) -> Simulation {
    let (x, y) = (FRONT.0 + range * off.cos(), FRONT.1 + range * off.sin());
    sim_with(0.0, &format!("Circle(center: ({x:?}, {y:?}), radius: {pole:?})"), "", "Fixed((50.0, 50.0))")
}

#[test]
fn a_thin_pole_anywhere_in_the_cone_is_seen_at_its_true_distance() {
    let pole = 0.01; // 2 cm diameter
    for range in [0.3, 0.8, 1.5, 2.3] {
        // The pole's centre within the cone, keeping the whole pole inside ±12.5°.
        for off_deg in [-11.0, -8.0, -4.0, 0.0, 3.0, 7.5, 11.0] {
            let a = f64::to_radians(off_deg);
            let sim = front_pole(range, a, pole);
            let got = sim.sense().sonar[4];
            let want = range - pole;
            assert!((got - want).abs() < 0.01, "pole at {range} m, {off_deg}°: read {got}, true {want}");
        }
    }
}

#[test]
fn a_pole_just_outside_the_cone_is_not_seen() {
    let (pole, range) = (0.01f64, 1.0f64);
    // Angular radius of the pole seen from the sensor, plus a small margin.
    let off = 12.5f64.to_radians() + (pole / range).asin() + 0.5f64.to_radians();
    for sign in [-1.0, 1.0] {
        let a = sign * off;
        let sim = front_pole(range, a, pole);
        assert_eq!(sim.sense().sonar[4], MAX_RANGE, "pole at {:.2}°", a.to_degrees());
    }
}

#[test]
fn an_oblique_wall_reads_its_nearest_in_cone_point() {
    // A wall whose face is the line x = 1; the robot heads 50°, so the front cone spans
    // 37.5°..62.5° and the wall's perpendicular (0°) lies outside it: the nearest in-cone point is
    // on the cone's right edge, at (1 − o_x) / cos 37.5°.
    let sim = sim_with(50.0, "Rect(center: (1.05, 0.0), size: (0.1, 20.0))", "", "Fixed((-5.0, -5.0))");
    let h = 50f64.to_radians();
    let ox = RING_RADIUS * h.cos();
    let want = (1.0 - ox) / 37.5f64.to_radians().cos();
    let got = sim.sense().sonar[4];
    assert!((got - want).abs() < 1e-4, "read {got}, exact {want}");
    // Sensor index 2 (−40° → 10° in the world) contains the perpendicular: its reading is the
    // perpendicular distance from its own origin.
    let a2 = h - 40f64.to_radians();
    let want2 = 1.0 - RING_RADIUS * a2.cos();
    let got2 = sim.sense().sonar[2];
    assert!((got2 - want2).abs() < 1e-4, "read {got2}, exact {want2}");
}

#[test]
fn groups_are_minima_of_their_three_sensors() {
    // A pole straight ahead-left at 60° from the heading shows up in the left group only.
    let a = 60f64.to_radians();
    let o = (RING_RADIUS * a.cos(), RING_RADIUS * a.sin());
    let (x, y) = (o.0 + 0.8 * a.cos(), o.1 + 0.8 * a.sin());
    let sim =
        sim_with(0.0, &format!("Circle(center: ({x:?}, {y:?}), radius: 0.05)"), "", "Fixed((50.0, 50.0))");
    let s = sim.sense();
    assert!((s.sonar[7] - 0.75).abs() < 0.01, "{:?}", s.sonar);
    assert!((s.groups.left - 0.75).abs() < 0.01);
    assert_eq!((s.groups.front, s.groups.right), (MAX_RANGE, MAX_RANGE));
}

#[test]
fn sonars_see_movers_but_not_the_target() {
    let sim = sim_with(
        0.0,
        "",
        "(shape: Circle(center: (0.0, 0.0), radius: 0.2), motion: Fixed((1.5, 0.0)))",
        "Fixed((0.8, 0.0))",
    );
    let s = sim.sense();
    assert!((s.sonar[4] - (1.5 - 0.2 - RING_RADIUS)).abs() < 0.01, "{:?}", s.sonar);
    assert!((s.target.distance - 0.8).abs() < 1e-6 && s.target.bearing.abs() < 1e-6);
}

#[test]
fn target_bearing_is_counter_clockwise_positive() {
    let sim = sim_with(90.0, "", "", "Fixed((-1.0, 1.0))");
    let t = sim.sense().target;
    assert!((t.bearing - 45f64.to_radians()).abs() < 1e-6, "target ahead-left: {}", t.bearing);
    assert!((t.distance - 2f64.sqrt()).abs() < 1e-6);
}
