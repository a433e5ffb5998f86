//! The robot on its wheel joints, measured on the simulated body.

mod support;

use neurofuzzy_nav::robot::WheelCommand;
use neurofuzzy_nav::robot::{MAX_WHEEL_SPEED, WHEEL_BASE};
use neurofuzzy_nav::sim::{
    ControlContext, DriverPlugin, HitCategory, Plugin, RobotMotion, SimConfig, Simulation,
};
use neurofuzzy_nav::world::World;

fn open_world(extra: &str) -> World {
    let text = format!(
        "World(name: \"open\", robot: (position: (0.0, 0.0), heading_deg: 0.0), target: Fixed((100.0, 100.0)), obstacles: [{extra}], time_limit: 60.0)"
    );
    support::world_from(&text)
}

fn drive(world: &World, left: f64, right: f64, seconds: f64) -> (Simulation, Vec<(f64, f64, f64)>) {
    let mut sim =
        Simulation::new(world, SimConfig { time_limit: Some(seconds), ..SimConfig::default() }).unwrap();
    let mut plugin = move |ctx: &mut ControlContext| *ctx.command = WheelCommand { left, right };
    let mut samples = Vec::new();
    while sim.step(&mut [&mut plugin as &mut dyn Plugin]) {
        let o = sim.odometry();
        samples.push((sim.time(), o.left, o.right));
    }
    (sim, samples)
}

#[test]
fn full_speed_converges_to_the_bound_and_never_exceeds_it() {
    let (sim, samples) = drive(&open_world(""), 0.15, 0.15, 10.0);
    let max = samples.iter().map(|s| s.1.max(s.2)).fold(0.0, f64::max);
    assert!(max <= MAX_WHEEL_SPEED * 1.005, "peak wheel speed {max}");
    let after_1s: Vec<_> = samples.iter().filter(|s| s.0 > 1.0).collect();
    for s in &after_1s {
        assert!((s.1 - 0.15).abs() < 0.15 * 0.005 && (s.2 - 0.15).abs() < 0.15 * 0.005, "{s:?}");
    }
    // Travelled ≈ 0.15 m/s × (10 s − the short acceleration phase), straight along +x.
    let r = sim.robot();
    assert!(r.position.x > 1.45 && r.position.x < 1.5, "{:?}", r.position);
    assert!(r.position.y.abs() < 1e-3 && r.heading.abs() < 1e-3);
}

#[test]
fn larger_commands_are_clamped() {
    let (_, samples) = drive(&open_world(""), 1.0, 5.0, 5.0);
    let max = samples.iter().map(|s| s.1.abs().max(s.2.abs())).fold(0.0, f64::max);
    assert!(max <= MAX_WHEEL_SPEED * 1.005, "peak wheel speed {max}");
    let (_, samples) = drive(&open_world(""), -3.0, -3.0, 5.0);
    let last = samples.last().unwrap();
    assert!((last.1 + 0.15).abs() < 1e-3 && (last.2 + 0.15).abs() < 1e-3, "reverse is clamped too: {last:?}");
}

#[test]
fn spin_in_place_matches_differential_drive_kinematics() {
    let (sim, _) = drive(&open_world(""), -0.1, 0.1, 5.0);
    let expected = (0.1 - -0.1) / WHEEL_BASE;
    let r = sim.robot();
    assert!((r.yaw_rate - expected).abs() < expected * 0.01, "yaw rate {} vs {expected}", r.yaw_rate);
    assert!(r.position.norm() < 0.01, "stays in place: {:?}", r.position);
}

#[test]
fn arc_radius_matches_differential_drive_kinematics() {
    let (vl, vr) = (0.05, 0.15);
    let world = open_world("");
    let mut sim =
        Simulation::new(&world, SimConfig { time_limit: Some(20.0), ..SimConfig::default() }).unwrap();
    let mut plugin = move |ctx: &mut ControlContext| *ctx.command = WheelCommand { left: vl, right: vr };
    let omega = (vr - vl) / WHEEL_BASE;
    let v = (vl + vr) / 2.0;
    let radius = v / omega;
    let mut centres = Vec::new();
    // The heading unwrapped step by step: how far the body has turned in all.
    let (mut turned, mut last_heading) = (0.0, sim.robot().heading);
    while sim.step(&mut [&mut plugin as &mut dyn Plugin]) {
        let heading = sim.robot().heading;
        let mut d = heading - last_heading;
        d -= std::f64::consts::TAU * (d / std::f64::consts::TAU).round();
        (turned, last_heading) = (turned + d, heading);
        if sim.time() < 2.0 {
            continue; // past the acceleration transient
        }
        let r = sim.robot();
        assert!((r.yaw_rate - omega).abs() < omega * 0.01, "yaw rate {} vs {omega}", r.yaw_rate);
        let speed = r.velocity.norm();
        assert!((speed - v).abs() < v * 0.01, "speed {speed} vs {v}");
        // Centre of curvature: a radius to the left of the heading.
        let (s, c) = r.heading.sin_cos();
        centres.push((r.position.x - radius * s, r.position.y + radius * c));
    }
    // One fixed centre, i.e. the centre drives a circle of radius v/ω (within 1 %).
    let (cx, cy) = centres[0];
    for (x, y) in &centres {
        assert!((x - cx).hypot(y - cy) < radius * 0.01, "centre drifted to ({x}, {y}) from ({cx}, {cy})");
    }
    // It went round more than once.
    // It went round more than once, at the commanded rate: ω over the 20 s, less the short
    // acceleration from standstill.
    assert!(turned > std::f64::consts::TAU, "turned {turned} rad");
    assert!(
        (turned - omega * 20.0).abs() < omega * 20.0 * 0.02,
        "turned {turned} rad, expected about {}",
        omega * 20.0
    );
}

#[test]
fn driving_into_a_wall_stops_with_a_contact_and_no_tunnelling() {
    for speed in [0.03, 0.08, 0.15] {
        let world = open_world("Rect(center: (1.0, 0.0), size: (0.05, 2.0))");
        let (sim, _) = drive(&world, speed, speed, 40.0);
        let outcome = sim.outcome().unwrap();
        assert!(outcome.collisions >= 1, "speed {speed}: no contact reported");
        assert!(outcome.contacts[0].with == neurofuzzy_nav::sim::ContactWith::Obstacle(0));
        let x = sim.robot().position.x;
        // The wall's near face is at 0.975; the robot's front is x + 0.125.
        assert!(x + 0.125 < 0.975 + 0.01 && x > 0.8, "speed {speed}: robot centre at {x}");
        assert!(sim.robot().velocity.norm() < 0.01, "speed {speed}: still moving");
    }
}

#[test]
fn the_same_world_gives_the_same_trajectory_bit_for_bit() {
    let world = open_world("Circle(center: (1.5, 0.3), radius: 0.2)");
    let run = || {
        let mut sim =
            Simulation::new(&world, SimConfig { time_limit: Some(20.0), ..SimConfig::default() }).unwrap();
        let mut plugin = |ctx: &mut ControlContext| {
            let late = ctx.sim.time() + 1e-9 >= 5.0;
            *ctx.command = if late {
                WheelCommand { left: 0.1, right: 0.15 }
            } else {
                WheelCommand { left: 0.15, right: 0.12 }
            };
        };
        let mut poses = Vec::new();
        while sim.step(&mut [&mut plugin]) {
            let r = sim.robot();
            poses.push((r.position.x.to_bits(), r.position.y.to_bits(), r.heading.to_bits()));
        }
        poses
    };
    assert_eq!(run(), run());
}

#[test]
fn odometer_reads_the_body_not_the_command() {
    // Pushing against a wall the command stays at 0.15 m/s but the measured speed drops to 0.
    let world = open_world("Rect(center: (0.5, 0.0), size: (0.05, 2.0))");
    let (sim, _) = drive(&world, 0.15, 0.15, 10.0);
    assert_eq!(sim.command().left, 0.15);
    assert!(sim.odometry().speed().abs() < 0.01, "{:?}", sim.odometry());
}

/// The episode's minimum clearance is the minimum of the exact clearance over every physics
/// step, bit for bit, although the simulation skips the query where it cannot be a new minimum.
#[test]
fn the_minimum_clearance_is_the_minimum_over_every_step() {
    use neurofuzzy_nav::fuzzy::Controller;
    use neurofuzzy_nav::nav::{Navigator, NavigatorConfig};
    for name in ["moving_obstacles", "complex_static"] {
        let world = support::world(name);
        let mut sim = Simulation::new(&world, SimConfig::default()).unwrap();
        let mut nav = Navigator::new(Controller::default(), NavigatorConfig::default());
        let mut min = sim.clearance();
        let mut steps = 0;
        while sim.step(&mut [&mut DriverPlugin(&mut nav) as &mut dyn Plugin]) {
            min = min.min(sim.clearance());
            steps += 1;
        }
        min = min.min(sim.clearance());
        let o = sim.outcome().expect("finished");
        assert!(o.reached && steps > 3000 && min < 1.0, "{name}: {steps} steps, nearest {min} m");
        assert_eq!(o.min_clearance_m.to_bits(), min.to_bits(), "{name}: {} vs {min}", o.min_clearance_m);
    }
}

/// The target's kinematic body is where its motion puts it after every step, whether it moves
/// (Fig 14's target on a line) or stands still (a standing target's body is never touched).
#[test]
fn the_target_body_follows_its_motion_every_step() {
    use neurofuzzy_nav::fuzzy::Controller;
    use neurofuzzy_nav::nav::{Navigator, NavigatorConfig};
    for (name, moves) in [("target_line", true), ("u_trap", false)] {
        let world = support::world(name);
        let start = world.target.position(0.0);
        let mut sim =
            Simulation::new(&world, SimConfig { time_limit: Some(60.0), ..SimConfig::default() }).unwrap();
        let mut nav = Navigator::new(Controller::default(), NavigatorConfig::default());
        let mut steps = 0;
        while sim.step(&mut [&mut DriverPlugin(&mut nav) as &mut dyn Plugin]) {
            let (at, want) = (sim.target_position(), world.target.position(sim.time()));
            assert!(at.distance(want) < 1e-5, "{name} at {} s: {at:?} vs {want:?}", sim.time());
            steps += 1;
        }
        let moved = sim.target_position().distance(start);
        assert!(steps >= 5999 && (moved > 1.0) == moves, "{name}: {steps} steps, target moved {moved} m");
    }
}

/// The wheel joints' axes are set to the heading predicted for the middle of each step; with a
/// tolerance they are left alone while the wheel targets hold and that heading stays within it of
/// the one they were set to. The axes never lag more, and the episode ends as without it, within a
/// small difference.
#[test]
fn the_wheel_axes_follow_the_heading_within_their_tolerance() {
    use neurofuzzy_nav::fuzzy::Controller;
    use neurofuzzy_nav::nav::{Navigator, NavigatorConfig};
    let world = support::world("complex_static");
    let wrapped = |a: f64| a.sin().atan2(a.cos());
    let run = |tolerance: f64| {
        let config = SimConfig { wheel_axes_tolerance: tolerance, ..SimConfig::default() };
        let mut sim = Simulation::new(&world, config).unwrap();
        let mut nav = Navigator::new(Controller::default(), NavigatorConfig::default());
        let axes = |sim: &Simulation| -> Vec<f64> {
            sim.physics()
                .impulse_joints
                .iter()
                .map(|(_, j)| j.data.local_frame1.rotation.angle() as f64)
                .collect()
        };
        let (mut anchorings, mut steps, mut largest_lag) = (0, 0, 0.0_f64);
        let mut anchored = axes(&sim);
        loop {
            // The heading predicted for the middle of the coming step, as the drive predicts it.
            let before = sim.robot();
            let mid = before.heading + before.yaw_rate * sim.config().physics_dt / 2.0;
            if !sim.step(&mut [&mut DriverPlugin(&mut nav) as &mut dyn Plugin]) {
                break;
            }
            let now = axes(&sim);
            assert_eq!(now.len(), 2);
            anchorings += usize::from(now != anchored);
            steps += 1;
            for a in &now {
                largest_lag = largest_lag.max(wrapped(a - mid).abs());
            }
            anchored = now;
        }
        (sim.outcome().cloned().expect("finished"), anchorings, steps, largest_lag)
    };
    let (exact, exact_anchorings, exact_steps, exact_lag) = run(0.0);
    let (lazy, lazy_anchorings, lazy_steps, lazy_lag) = run(1e-3);
    assert!(exact.reached && lazy.reached, "{exact:?}\n{lazy:?}");
    assert!(exact_anchorings * 100 >= exact_steps * 99, "{exact_anchorings} of {exact_steps} steps");
    assert!(exact_lag < 1e-6, "{exact_lag} rad");
    assert!(lazy_anchorings * 2 < lazy_steps, "{lazy_anchorings} of {lazy_steps} steps");
    assert!(lazy_lag > 5e-4 && lazy_lag < 1e-3 + 1e-6, "{lazy_lag} rad");
    assert!((lazy.time_s - exact.time_s).abs() < 1.0, "{} vs {} s", lazy.time_s, exact.time_s);
    let path = (lazy.path_length_m / exact.path_length_m - 1.0).abs();
    assert!(path < 0.01, "path {} vs {} m", lazy.path_length_m, exact.path_length_m);
    assert_eq!((exact.collisions, lazy.collisions), (0, 0));
}

#[test]
fn a_negative_wheel_axes_tolerance_is_refused() {
    let world = open_world("");
    for bad in [-1e-3, f64::NAN, f64::INFINITY] {
        let config = SimConfig { wheel_axes_tolerance: bad, ..SimConfig::default() };
        let err = Simulation::new(&world, config).err().expect("refused");
        assert!(err.to_string().contains("wheel axes' tolerance"), "{err}");
    }
}

/// A mover driven into the standing robot: from behind it is an unseen hit, from ahead (slower
/// than the robot's top speed) a hit while standing; and a standing robot's commands never
/// change or reverse. Measured on the simulated world.
#[test]
fn a_movers_hit_is_described_from_the_simulated_world() {
    let hit_from = |from_x: f64, speed: f64| {
        let text = format!(
            "World(name: \"hit\", robot: (position: (0.0, 0.0), heading_deg: 0.0), target: Fixed((100.0, 100.0)), \
             movers: [(shape: Circle(center: (0.0, 0.0), radius: 0.25), motion: Path(points: [({from_x}, 0.0), (0.0, 0.0)], speed: {speed}))], \
             time_limit: 120.0)"
        );
        let world = support::world_from(&text);
        let mut sim =
            Simulation::new(&world, SimConfig { stop_at_contact: true, ..SimConfig::default() }).unwrap();
        let mut stand = |ctx: &mut ControlContext| *ctx.command = WheelCommand::default();
        let o = sim.run(&mut [&mut stand as &mut dyn Plugin]);
        assert_eq!(o.collisions, 1, "{}", o.summary());
        assert_eq!((o.command_change_mps, o.reversals_per_min), (0.0, 0.0));
        o.contacts[0].mover.expect("a mover's hit is described")
    };
    let behind = hit_from(-3.0, 0.1);
    assert!(behind.bearing_deg.abs() > 175.0 && behind.bearing_before_deg.abs() > 175.0, "{behind:?}");
    assert!((behind.mover_speed - 0.1).abs() < 1e-9);
    assert_eq!(behind.category(), HitCategory::Unseen);
    let ahead = hit_from(3.0, 0.1);
    assert!(ahead.bearing_deg.abs() < 5.0, "{ahead:?}");
    assert_eq!(ahead.category(), HitCategory::While(RobotMotion::Standing));
    assert_eq!(hit_from(3.0, 0.3).category(), HitCategory::Faster);
}

/// A caller that decides each period's command itself between `sense_period` and
/// `advance_period` (the Python environment) runs the episode a driver plugin runs, bit for
/// bit, noise draws included.
#[test]
fn a_period_commanded_from_outside_is_the_driver_plugins() {
    use neurofuzzy_nav::controllers::{self, Choice};
    use neurofuzzy_nav::robot::noise::NoiseModel;
    use neurofuzzy_nav::robot::{Driver, RobotContext};
    use neurofuzzy_nav::ron_file::RonFile;
    use neurofuzzy_nav::telemetry::Telemetry;

    let world =
        World::load(std::path::Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/worlds/u_trap.ron"))).unwrap();
    let config = SimConfig { noise: Some(NoiseModel::typical()), seed: 5, ..SimConfig::default() };
    let mut driver = controllers::build(&Choice::paper()).unwrap();
    let mut sim = Simulation::new(&world, config.clone()).unwrap();
    let expected = sim.run(&mut [&mut DriverPlugin(driver.as_mut()) as &mut dyn Plugin]);

    let mut driver = controllers::build(&Choice::paper()).unwrap();
    let mut sim = Simulation::new(&world, config).unwrap();
    let mut telemetry = Telemetry::default();
    loop {
        let sensors = *sim.sense_period();
        assert_eq!(sim.sense_period(), &sensors, "read once per period");
        let mut command = sim.command();
        let mut stop = false;
        telemetry.clear();
        driver.on_control(&mut RobotContext {
            sensors: &sensors,
            sonar_noise: &sim.sensor_model().sonar,
            time: sim.time(),
            control_period: sim.control_dt(),
            command: &mut command,
            telemetry: &mut telemetry,
            stop: &mut stop,
        });
        if !sim.advance_period(command, &mut []) {
            break;
        }
        assert_eq!(sim.step_count() % sim.steps_per_control(), 0);
    }
    assert_eq!(sim.outcome(), Some(&expected));
}
