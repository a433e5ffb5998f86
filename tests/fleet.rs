//! Several robots in one world: the file format, each robot's physics and sonars, contacts
//! between robots, outcomes, and one-robot worlds unchanged.

mod support;

use neurofuzzy_nav::bench::generate::{self, Kind, Level};
use neurofuzzy_nav::controllers::{self, Choice};
use neurofuzzy_nav::robot::sonar::{ANGLES_DEG, RING_RADIUS};
use neurofuzzy_nav::robot::{ROBOT_RADIUS, WheelCommand};
use neurofuzzy_nav::ron_file::RonFile;
use neurofuzzy_nav::sim::{
    ContactWith, ControlContext, DriverPlugin, FleetPlugin, Plugin, SimConfig, Simulation,
};
use neurofuzzy_nav::world::World;

/// An open walled field with `robots` (RON entries) and `obstacles`.
fn field(robots: &str, obstacles: &str) -> World {
    support::world_from(&format!(
        "World(name: \"field\", robots: [{robots}], obstacles: [Polyline(points: [(-1.0, -3.0), (9.0, -3.0), (9.0, 3.0), (-1.0, 3.0), (-1.0, -3.0)], thickness: 0.2), {obstacles}], time_limit: 300.0)"
    ))
}

fn robust_fleet(world: &World) -> FleetPlugin {
    FleetPlugin(controllers::build_fleet(&Choice::named("robust"), world, ".".as_ref()).unwrap())
}

#[test]
fn two_robots_head_on_in_an_open_field_both_reach_without_contact() {
    let world = field(
        r#"(name: "west", position: (0.0, 0.0), heading_deg: 0.0, target: Fixed((8.0, 0.0))),
           (name: "east", position: (8.0, 0.05), heading_deg: 180.0, target: Fixed((0.0, 0.05)))"#,
        "",
    );
    let mut fleet = robust_fleet(&world);
    let mut sim = Simulation::new(&world, SimConfig::default()).unwrap();
    // The whole episode's closest approach between the two, from the bodies.
    let mut closest = f64::INFINITY;
    let mut watch = |ctx: &mut ControlContext| {
        if ctx.robot == 0 {
            closest = closest.min(ctx.sim.robot_of(0).position.distance(ctx.sim.robot_of(1).position));
        }
    };
    let outcome = sim.run(&mut [&mut fleet as &mut dyn Plugin, &mut watch]);
    let fleet = outcome.fleet.as_ref().expect("a world of two robots has a fleet outcome");
    for r in &fleet.robots {
        assert!(r.outcome.reached, "{}: {}", r.name, r.outcome.summary());
        assert_eq!(r.outcome.collisions, 0, "{}: {:?}", r.name, r.outcome.contacts);
    }
    assert!(outcome.reached && outcome.collisions == 0);
    assert_eq!((fleet.reached, fleet.reached_without_contact), (2, 2));
    // Each ends at its own target, and they never touched (discs 0.25 m across).
    for (i, (x, y)) in [(8.0, 0.0), (0.0, 0.05)].into_iter().enumerate() {
        let p = sim.robot_of(i).position;
        assert!(p.distance(neurofuzzy_nav::geometry::Point::new(x, y)) <= world.reach_radius + 1e-9, "{p}");
    }
    assert!(closest > 2.0 * ROBOT_RADIUS, "closest approach {closest} m");
    let makespan = fleet.makespan_s.unwrap();
    assert_eq!(makespan, fleet.robots.iter().map(|r| r.outcome.time_s).fold(0.0, f64::max));
}

#[test]
fn a_sonar_hears_another_robot_as_it_hears_a_post_of_its_size() {
    let robot_ahead = field(
        r#"(name: "a", position: (0.0, 0.0), heading_deg: 0.0, target: Fixed((8.0, 0.0))),
           (name: "b", position: (1.5, 0.0), heading_deg: 90.0, target: Fixed((1.5, 2.0)))"#,
        "",
    );
    let post_ahead = field(
        r#"(name: "a", position: (0.0, 0.0), heading_deg: 0.0, target: Fixed((8.0, 0.0))),
           (name: "b", position: (7.0, 2.0), heading_deg: 90.0, target: Fixed((7.0, 2.5)))"#,
        "Circle(center: (1.5, 0.0), radius: 0.125)",
    );
    let front = ANGLES_DEG.iter().position(|a| *a == 0.0).unwrap();
    let reading = |w: &World| Simulation::new(w, SimConfig::default()).unwrap().sensors_of(0).sonar;
    let (off_robot, off_post) = (reading(&robot_ahead), reading(&post_ahead));
    // The geometry: from the front sonar (on the ring, 0.1 m ahead of the centre) to the near
    // face of the other robot's disc.
    let expected = 1.5 - ROBOT_RADIUS - RING_RADIUS;
    assert!((off_robot[front] - expected).abs() < 0.01, "read {} m, geometry {expected} m", off_robot[front]);
    for (i, (a, b)) in off_robot.iter().zip(&off_post).enumerate() {
        assert!((a - b).abs() < 1e-6, "sonar {i}: {a} m off the robot, {b} m off the post");
    }
    // And the other way round: robot b, facing +y, hears robot a on its left.
    let b = Simulation::new(&robot_ahead, SimConfig::default()).unwrap().sensors_of(1).sonar;
    let left = ANGLES_DEG.iter().position(|a| *a == 80.0).unwrap();
    assert!(b[left] < 1.5, "robot b's outer left sonar reads {} m", b[left]);
}

#[test]
fn a_forced_contact_between_robots_counts_for_both_naming_each_other() {
    let world = field(
        r#"(name: "alpha", position: (0.0, 0.0), heading_deg: 0.0, target: Fixed((8.0, 2.0))),
           (name: "beta", position: (2.0, 0.0), heading_deg: 180.0, target: Fixed((8.0, -2.0)))"#,
        "",
    );
    let mut sim =
        Simulation::new(&world, SimConfig { time_limit: Some(20.0), ..SimConfig::default() }).unwrap();
    // Both drive straight at each other, blind.
    let mut ram = |ctx: &mut ControlContext| *ctx.command = WheelCommand { left: 0.1, right: 0.1 };
    let outcome = sim.run(&mut [&mut ram as &mut dyn Plugin]);
    let fleet = outcome.fleet.unwrap();
    let (alpha, beta) = (&fleet.robots[0], &fleet.robots[1]);
    assert_eq!((alpha.name.as_str(), beta.name.as_str()), ("alpha", "beta"));
    assert_eq!((alpha.contacts_robot, beta.contacts_robot), (1, 1), "{alpha:?} {beta:?}");
    assert_eq!((alpha.contacts_static, beta.contacts_static), (0, 0));
    let (a, b) = (&alpha.outcome.contacts[0], &beta.outcome.contacts[0]);
    assert_eq!((a.with, a.robot.as_deref()), (ContactWith::Robot(1), Some("beta")));
    assert_eq!((b.with, b.robot.as_deref()), (ContactWith::Robot(0), Some("alpha")));
    assert_eq!(a.time_s, b.time_s, "one contact, seen from both sides");
    // They met half-way, touching: centres one diameter apart.
    let (pa, pb) = (a.robot_position, b.robot_position);
    assert!(
        (pa.0 + pb.0 - 2.0).abs() < 0.02 && (pb.0 - pa.0 - 2.0 * ROBOT_RADIUS).abs() < 0.01,
        "{pa:?} {pb:?}"
    );
    assert_eq!(outcome.collisions, 2, "the episode counts the contact for each robot");
    assert!(!outcome.reached);
}

#[test]
fn world_files_of_several_robots_are_checked_with_line_and_column() {
    let load = |robots: &str| {
        let text = format!("World(\n    name: \"w\",\n    robots: [\n{robots}\n    ],\n)\n");
        World::from_ron(&text, "fleet.ron".as_ref()).map(drop).map_err(|e| e.to_string())
    };
    let a = r#"        (name: "a", position: (0.0, 0.0), target: Fixed((5.0, 0.0))),"#;
    let err =
        load(&format!("{a}\n{}", r#"        (name: "a", position: (2.0, 0.0), target: Fixed((5.0, 1.0))),"#))
            .unwrap_err();
    assert!(err.contains("fleet.ron:5:") && err.contains("name `a` is taken by robot 0"), "{err}");
    let err =
        load(&format!("{a}\n{}", r#"        (name: "b", position: (0.2, 0.0), target: Fixed((5.0, 1.0))),"#))
            .unwrap_err();
    assert!(
        err.contains("fleet.ron:5:") && err.contains("robot 1 (`b`) starts 0.200 m from robot 0 (`a`)"),
        "{err}"
    );
    let err = load(&format!(
        "{a}\n{}",
        r#"        (name: "c", position: (2.0, 0.0), heading_deg: 1e999, target: Fixed((5.0, 1.0))),"#
    ));
    assert!(err.is_err(), "an infinite heading is refused");
    // A robot's start inside an obstacle names the robot.
    let text = "World(name: \"w\", robots: [(name: \"a\", position: (0.0, 0.0), target: Fixed((5.0, 0.0))), (name: \"b\", position: (3.0, 0.0), target: Fixed((5.0, 1.0)))], obstacles: [Circle(center: (3.0, 0.0), radius: 0.5)])";
    let err = World::from_ron(text, "in.ron".as_ref()).unwrap_err().to_string();
    assert!(err.contains("robot 1 (`b`): the robot starts inside obstacle 0"), "{err}");
    // `robot` and `target` beside a `robots` list are one too many.
    let text = "World(name: \"w\", robot: (position: (0.0, 0.0)), target: Fixed((1.0, 1.0)), robots: [(name: \"a\", position: (0.0, 0.0), target: Fixed((5.0, 0.0)))])";
    let err = World::from_ron(text, "both.ron".as_ref()).unwrap_err().to_string();
    assert!(err.contains("both.ron:") && err.contains("leave out `robot` and `target`"), "{err}");
    // A world of several robots writes and reads back the same.
    let w = field(
        r#"(name: "a", position: (0.0, 0.0), target: Fixed((5.0, 0.0)), controller: Some("bug2"))"#,
        "",
    );
    assert_eq!(World::from_ron(&w.to_ron().unwrap(), "again.ron".as_ref()).unwrap(), w);
    assert_eq!((w.robot.position, w.robot_count()), (w.robots[0].position, 1));
}

#[test]
fn each_robot_may_name_its_own_controller() {
    let world = field(
        r#"(name: "a", position: (0.0, 0.0), target: Fixed((5.0, 0.0)), controller: Some("bug2")),
           (name: "b", position: (0.0, 1.5), target: Fixed((5.0, 1.5)))"#,
        "",
    );
    let drivers = controllers::build_fleet(&Choice::named("dwa"), &world, ".".as_ref()).unwrap();
    assert_eq!(drivers.len(), 2);
    let bad = field(
        r#"(name: "a", position: (0.0, 0.0), target: Fixed((5.0, 0.0)), controller: Some("nope"))"#,
        "",
    );
    let err =
        controllers::build_fleet(&Choice::named("paper"), &bad, ".".as_ref()).err().unwrap().to_string();
    assert!(err.contains("robot `a`: no controller `nope`"), "{err}");
}

/// A shipped world or a generated one, as the fixture names it.
#[derive(serde::Deserialize)]
enum Source {
    File(String),
    Generate { kind: String, level: Option<String>, seed: u64, index: u32 },
}

#[derive(serde::Deserialize)]
struct Fixture {
    world: Source,
    controller: String,
}

#[test]
fn one_robot_worlds_run_as_before_robots_could_be_several() {
    // `nfnav run WORLD --controller C --json` on a world of every kind of suite (shipped files
    // and generated ones): `paper`'s of version 0.13.0, the last with one robot only; `robust`'s
    // of 0.17.0, whose approach changed what it does (0.13.0–0.16.0 ran as 0.13.0 did).
    let text = std::fs::read_to_string(support::repo("tests/fixtures/one_robot.jsonl")).unwrap();
    let mut checked = 0;
    for line in text.lines() {
        let f: Fixture = serde_json::from_str(line).unwrap();
        // Compared as text: JSON writes each f64 in the shortest form that reads back exactly.
        let (_, expected) = line.split_once("\"outcome\": ").unwrap();
        let expected = expected.strip_suffix('}').unwrap();
        let world = match &f.world {
            Source::File(path) => World::load(&support::repo(path)).unwrap(),
            Source::Generate { kind, level, seed, index } => {
                let mut k = Kind::default_named(kind).unwrap();
                if let (Kind::Dynamic(p), Some(l)) = (&mut k, level) {
                    p.level = Level::named(l).unwrap();
                }
                generate::generate(&k, *seed, *index).unwrap()
            }
        };
        let mut driver = controllers::build(&Choice::named(&f.controller)).unwrap();
        let mut sim = Simulation::new(&world, SimConfig::default()).unwrap();
        let outcome = sim.run(&mut [&mut DriverPlugin(driver.as_mut()) as &mut dyn Plugin]);
        assert_eq!(
            serde_json::to_string(&outcome).unwrap(),
            expected,
            "{} with {}",
            world.name,
            f.controller
        );
        checked += 1;
    }
    assert_eq!(checked, 22);
}

#[test]
fn bench_shards_of_a_suite_of_several_robots_merge_to_the_unsharded_summary() {
    let dir = tempfile::tempdir().unwrap();
    let suite = dir.path().join("swaps.ron");
    std::fs::write(
        &suite,
        "Suite(name: \"swaps\", worlds: [Generate(kind: Swap((robots: 3)), seed: 4, count: 3)])",
    )
    .unwrap();
    let run = |extra: &[&str], file: &str| {
        let out = dir.path().join(file);
        let mut args =
            vec!["bench", suite.to_str().unwrap(), "--time-limit", "90", "--out", out.to_str().unwrap()];
        args.extend_from_slice(extra);
        let (ok, stdout, err) = support::nfnav(&args, "");
        assert!(ok, "{err}");
        (out, stdout)
    };
    let (whole, printed) = run(&[], "whole.jsonl");
    let (s0, _) = run(&["--shard", "0/2"], "s0.jsonl");
    let (s1, _) = run(&["--shard", "1/2"], "s1.jsonl");
    let records = |p: &std::path::Path| -> Vec<neurofuzzy_nav::bench::Record> {
        let text = std::fs::read_to_string(p).unwrap();
        let mut v: Vec<neurofuzzy_nav::bench::Record> =
            text.lines().map(|l| serde_json::from_str(l).unwrap()).collect();
        v.sort_by_key(|r| r.episode);
        v.iter().map(|r| r.without_timing()).collect()
    };
    let all = records(&whole);
    assert_eq!(all.len(), 3);
    let mut merged = records(&s0);
    merged.extend(records(&s1));
    merged.sort_by_key(|r| r.episode);
    assert_eq!(all, merged);
    for r in &all {
        let fleet = r.outcome.as_ref().unwrap().fleet.as_ref().unwrap();
        assert_eq!(fleet.robots.len(), 3, "every robot's outcome is in the record");
    }
    let (ok, summary, err) =
        support::nfnav(&["bench", "summarize", s0.to_str().unwrap(), s1.to_str().unwrap()], "");
    assert!(ok, "{err}");
    assert_eq!(summary, printed);
    assert!(summary.contains("robot success %") && summary.contains("robot-robot contacts"), "{summary}");
}
