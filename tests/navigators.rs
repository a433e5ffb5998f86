//! The controllers beyond the paper, in the simulated world: the robust navigator and the
//! Bug2, VFH+, DWA and APF baselines, each built by name as `nfnav --controller` builds it.
//! Every assertion is on the simulation's outcome (positions, contacts, time), not on what a
//! controller believes.

mod support;

use neurofuzzy_nav::baselines::bug2;
use neurofuzzy_nav::bench::generate::{self, Kind};
use neurofuzzy_nav::controllers::{self, Choice};
use neurofuzzy_nav::geometry::Point;
use neurofuzzy_nav::nav::robust::{Escaping, GivingWay};
use neurofuzzy_nav::nav::{RobustConfig, channels};
use neurofuzzy_nav::robot::noise::NoiseModel;
use neurofuzzy_nav::ron_file::RonFile;
use neurofuzzy_nav::sim::{ContactWith, DriverPlugin, Outcome, Plugin, RobotMotion, SimConfig, Simulation};
use neurofuzzy_nav::world::World;

use support::{repo, world, world_from};

/// Runs `world` with the controller `name` (its defaults): the outcome, the robot's path and
/// where the target was at the end.
fn drive(name: &str, world: &World) -> (Outcome, Vec<Point>, Point) {
    drive_with(Choice::named(name), world)
}

fn drive_with(choice: Choice, world: &World) -> (Outcome, Vec<Point>, Point) {
    drive_configured(choice, world, SimConfig::default())
}

/// The same with the simulation's settings (noise, seed, time limit) given.
fn drive_configured(choice: Choice, world: &World, config: SimConfig) -> (Outcome, Vec<Point>, Point) {
    let mut driver = controllers::build(&choice).unwrap();
    let mut sim = Simulation::new(world, config).unwrap();
    let mut path = vec![sim.robot().position];
    while sim.step(&mut [&mut DriverPlugin(driver.as_mut()) as &mut dyn Plugin]) {
        path.push(sim.robot().position);
    }
    path.push(sim.robot().position);
    (sim.outcome().unwrap().clone(), path, sim.target_position())
}

/// Reached, untouched, and within the reach radius of the target at the end.
fn assert_reached_safely(name: &str, world: &World) {
    let (o, path, target) = drive(name, world);
    assert!(o.reached, "{name} in {}: {}", world.name, o.summary());
    assert_eq!(o.collisions, 0, "{name} in {}: {:?}", world.name, o.contacts);
    let end = *path.last().unwrap();
    assert!(end.distance(target) <= world.reach_radius + 0.01, "{name}: ends {end:?}, target {target:?}");
}

const EMPTY: &str = r#"World(
    name: "empty",
    robot: (position: (1.0, 1.0), heading_deg: 90.0),
    target: Fixed((6.0, 4.0)),
    obstacles: [],
    time_limit: 300.0,
    reach_radius: 0.2,
)"#;

/// A world in a 10 m walled box with the robot at (1, 5) facing +x: `obstacle` (RON) inside it.
fn in_box(name: &str, target: (f64, f64), obstacle: &str, time_limit: f64) -> World {
    world_from(&format!(
        r#"World(
    name: "{name}",
    robot: (position: (1.0, 5.0), heading_deg: 0.0),
    target: Fixed(({:?}, {:?})),
    obstacles: [
        {obstacle},
        Polyline(points: [(0.0, 0.0), (10.0, 0.0), (10.0, 10.0), (0.0, 10.0), (0.0, 0.0)], thickness: 0.2),
    ],
    time_limit: {time_limit:?},
    reach_radius: 0.2,
)"#,
        target.0, target.1
    ))
}

/// A 3 m wall at x = 4.5 from `y0` to `y0 + 3` across the straight line from the start to the
/// target (8, 5).
fn single_wall(y0: f64) -> World {
    in_box(
        "single_wall",
        (8.0, 5.0),
        &format!("Polyline(points: [(4.5, {y0:?}), (4.5, {:?})], thickness: 0.2)", y0 + 3.0),
        600.0,
    )
}

/// The target inside a closed 2 m box.
fn walled_in() -> World {
    in_box(
        "walled_in",
        (7.0, 5.0),
        "Polyline(points: [(6.0, 4.0), (8.0, 4.0), (8.0, 6.0), (6.0, 6.0), (6.0, 4.0)], thickness: 0.2)",
        900.0,
    )
}

const BASELINES: [&str; 4] = ["bug2", "vfh", "dwa", "apf"];

#[test]
fn every_baseline_reaches_the_target_in_an_empty_world() {
    let w = world_from(EMPTY);
    for name in BASELINES {
        assert_reached_safely(name, &w);
    }
}

#[test]
fn every_baseline_gets_round_a_single_wall_without_contact() {
    // 0.4 m of the wall below the line.
    let w = single_wall(4.6);
    for name in BASELINES {
        assert_reached_safely(name, &w);
    }
}

#[test]
fn bug2_gets_out_of_the_u_trap() {
    assert_reached_safely("bug2", &world("u_trap"));
}

#[test]
fn bug2_solves_a_maze_of_the_maze_suite() {
    // World 16 of `worlds/suites/maze.ron` (seed 1): the first Bug2 solves in the suite's run.
    let maze = generate::generate(&Kind::default_named("maze").unwrap(), 1, 16).unwrap();
    assert_reached_safely("bug2", &maze);
}

/// An open world (no walls round it) with the robot at (1, 3) facing +x and the target at
/// (7, 3.2): the M-line crosses x = 4 at (4, 3.1). `obstacles` is RON.
fn open_world(name: &str, obstacles: &str) -> World {
    world_from(&format!(
        r#"World(name: "{name}", robot: (position: (1.0, 3.0), heading_deg: 0.0),
        target: Fixed((7.0, 3.2)), time_limit: 600.0, reach_radius: 0.2, obstacles: [{obstacles}])"#
    ))
}

/// Where the M-line of [`open_world`] crosses x = 4, and its direction.
fn m_line_at_4() -> (Point, f64) {
    (Point::new(4.0, 3.1), 0.2f64.atan2(6.0))
}

/// Runs Bug2 in `world`: `None` if it reached the target untouched (within the reach radius at
/// the end), else why not.
fn bug2_fails(world: &World) -> Option<String> {
    let (o, path, target) = drive("bug2", world);
    let end = *path.last().unwrap();
    let arrived = o.reached && end.distance(target) <= world.reach_radius + 0.01;
    (!arrived || o.collisions > 0).then(|| format!("{}: {}", world.name, o.summary()))
}

#[test]
fn bug2_gets_round_a_2_5_m_wall_across_the_middle_of_the_m_line() {
    // The world of the report: one 2.5 m wall (0.2 m thick) centred at (4, 3), across the line
    // from (1, 3) to (7, 3.2).
    let w = open_world("wall_2_5", "Polyline(points: [(4.0, 1.75), (4.0, 4.25)], thickness: 0.2)");
    assert_reached_safely("bug2", &w);
}

/// Bug2 is complete in static worlds (Lumelsky & Stepanov): a wall across the M-line is got
/// round whatever its length and angle and wherever the line crosses it. Walls 0.5, 1, 2.5 and
/// 5 m long (0.2 m thick) at 0° (along the line, met end on), 30°, 60°, 90° and 135° to the
/// M-line, crossed at the middle and a tenth of the length from either end; those that would
/// come within 0.6 m of the start or the target are left out.
#[test]
fn bug2_gets_round_a_wall_of_any_length_and_angle() {
    let (cross, line) = m_line_at_4();
    let (start, target) = (Point::new(1.0, 3.0), Point::new(7.0, 3.2));
    let (mut failed, mut ran) = (Vec::new(), 0);
    for length in [0.5, 1.0, 2.5, 5.0] {
        for angle_deg in [0.0f64, 30.0, 60.0, 90.0, 135.0] {
            for offset in [0.0, 0.4, -0.4] {
                let dir = Point::from_angle(line + angle_deg.to_radians());
                let centre = cross + dir * (offset * length);
                let (a, b) = (centre - dir * (length / 2.0), centre + dir * (length / 2.0));
                if start.distance_to_segment(a, b) < 0.6 || target.distance_to_segment(a, b) < 0.6 {
                    continue;
                }
                ran += 1;
                let name = format!("wall_{length}m_{angle_deg}deg_{offset}");
                let wall = format!(
                    "Polyline(points: [({:?}, {:?}), ({:?}, {:?})], thickness: 0.2)",
                    a.x, a.y, b.x, b.y
                );
                failed.extend(bug2_fails(&open_world(&name, &wall)));
            }
        }
    }
    assert_eq!(ran, 57, "walls run");
    assert!(failed.is_empty(), "{} of {ran} walls not got round:\n{}", failed.len(), failed.join("\n"));
}

/// Clusters of cylinders across the M-line: followed round as one boundary where their gaps
/// are too narrow to follow through, and left beyond them.
#[test]
fn bug2_gets_round_a_cluster_of_cylinders_across_the_m_line() {
    let (cross, line) = m_line_at_4();
    let mut failed = Vec::new();
    // (columns, rows, radius, gap between cylinders, the cluster's angle to the M-line).
    for (cols, rows, radius, gap, angle_deg) in
        [(3, 3, 0.1, 0.05, 0.0), (2, 5, 0.075, 0.15, 20.0), (1, 5, 0.15, 0.3, 90.0), (4, 2, 0.1, 0.15, 60.0)]
    {
        let step = 2.0 * radius + gap;
        let (u, v) = (
            Point::from_angle(line + f64::to_radians(angle_deg)),
            Point::from_angle(line + f64::to_radians(angle_deg + 90.0)),
        );
        let mut circles = Vec::new();
        for i in 0..cols {
            for j in 0..rows {
                let p = cross
                    + u * ((i as f64 - (cols - 1) as f64 / 2.0) * step)
                    + v * ((j as f64 - (rows - 1) as f64 / 2.0) * step);
                circles.push(format!("Circle(center: ({:?}, {:?}), radius: {radius:?})", p.x, p.y));
            }
        }
        let name = format!("cluster_{cols}x{rows}_{radius}_{gap}_{angle_deg}deg");
        failed.extend(bug2_fails(&open_world(&name, &circles.join(", "))));
    }
    assert!(failed.is_empty(), "{} clusters not got round:\n{}", failed.len(), failed.join("\n"));
}

#[test]
fn bug2_rounds_the_corner_where_its_wall_ends_whatever_is_ahead_on_the_left() {
    // BARN world 114: following a cylinder on its right, Bug2 met the next one ahead on the
    // left just where the first ended. Turning left for it (anything ahead before the corner)
    // made the gap between them a wall: the robot went round the whole room, back to its hit
    // point, and said "unreachable" after 327 s. The right-hand rule rounds the corner first.
    let w = World::load(&repo("worlds/barn/world_114.ron")).unwrap();
    assert_reached_safely("bug2", &w);
}

#[test]
fn bug2_passing_its_hit_point_the_other_way_is_not_a_loop() {
    // Maze 13 of the maze suite: after its second hit Bug2 came back near that hit point, and
    // when any return within 0.3 m counted as the boundary coming back, the run ended
    // "unreachable" after 141 s. Only a return the same way round counts now.
    let maze = generate::generate(&Kind::default_named("maze").unwrap(), 1, 13).unwrap();
    assert_reached_safely("bug2", &maze);
}

#[test]
fn bug2_gets_round_the_cylinder_cluster() {
    // A block of touching cylinders with short arms towards the robot: followed as one
    // boundary and left beyond it (it ended in a false "unreachable" before Bug2 looked).
    let w = World::load(&repo("tests/fixtures/worlds/cylinder_cluster.ron")).unwrap();
    assert_reached_safely("bug2", &w);
}

/// Runs Bug2 in `world` and says whether it ended saying the target is unreachable: the
/// `bug2/mode` channel in the last period and the run's summary line (`nfnav run` prints it).
fn bug2_says_unreachable(world: &World) -> (Outcome, bool) {
    let mut bug2 = controllers::build(&Choice::named("bug2")).unwrap();
    let mut sim = Simulation::new(world, SimConfig::default()).unwrap();
    let o = sim.run(&mut [&mut DriverPlugin(bug2.as_mut()) as &mut dyn Plugin]);
    let mode = sim.telemetry().mode::<bug2::State>(&bug2::MODE);
    let verdict = bug2.report().iter().any(|(what, v)| *what == "verdict" && v.contains("unreachable"));
    assert_eq!(mode == Some(bug2::State::Unreachable), verdict, "the mode and the summary agree");
    (o, verdict)
}

#[test]
fn bug2_says_a_walled_in_target_is_unreachable_and_stops() {
    // A closed 2 m box round the target in a walled room, and a closed ring (an octagon, corners
    // 1.2 m from the target) round the target in the open world.
    let ring: Vec<String> = (0..=8)
        .map(|k| Point::new(7.0, 3.2) + Point::from_angle(f64::from(k) * std::f64::consts::FRAC_PI_4) * 1.2)
        .map(|p| format!("({:?}, {:?})", p.x, p.y))
        .collect();
    let ring = open_world("ring", &format!("Polyline(points: [{}], thickness: 0.2)", ring.join(", ")));
    for (w, lap) in [(walled_in(), 8.0), (ring, 8.0)] {
        let (o, unreachable) = bug2_says_unreachable(&w);
        assert!(unreachable && !o.reached, "{}: {}", w.name, o.summary());
        assert_eq!(o.collisions, 0, "{}: {:?}", w.name, o.contacts);
        // It went round the wall once and stopped, long before the time limit.
        assert!(o.time_s < 0.8 * w.time_limit, "{}: {}", w.name, o.time_s);
        assert!(
            o.path_length_m > lap,
            "{}: a lap of the wall at a distance, and the way there: {}",
            w.name,
            o.path_length_m
        );
    }
}

#[test]
fn apf_is_trapped_by_a_wall_across_the_middle_of_its_way() {
    // The same 3 m wall with the line through its middle: attraction and repulsion balance in
    // front of it (no echo within the influence distance pushes sideways), and APF stays there.
    let w = single_wall(3.5);
    let (o, path, _) = drive("apf", &w);
    assert!(!o.reached && o.dead_cycle, "{}", o.summary());
    assert_eq!(o.collisions, 0, "{:?}", o.contacts);
    let end = *path.last().unwrap();
    assert!(end.x < 4.5 && (end.y - 5.0).abs() < 1.0, "stays before the wall: {end:?}");
}

#[test]
fn apf_is_trapped_in_the_u_trap() {
    // The potential field's known failure (Koren & Borenstein 1991): inside the U, attraction
    // and repulsion balance and the robot stays there.
    let w = world("u_trap");
    let (o, path, _) = drive("apf", &w);
    assert!(!o.reached, "{}", o.summary());
    assert_eq!(o.collisions, 0, "{:?}", o.contacts);
    let end = *path.last().unwrap();
    assert!((8.0..12.0).contains(&end.x) && (7.0..13.0).contains(&end.y), "ends inside the U: {end:?}");
}

#[test]
fn every_controller_is_deterministic() {
    let w = single_wall(4.6);
    for name in ["robust", "bug2", "vfh", "dwa", "apf"] {
        let (_, a, _) = drive(name, &w);
        let (_, b, _) = drive(name, &w);
        assert!(same_path(&a, &b), "{name}");
    }
}

#[test]
fn robust_reaches_every_paper_world_without_contact() {
    for name in ["training", "u_trap", "complex_static", "target_line", "target_circle", "moving_obstacles"] {
        assert_reached_safely("robust", &world(name));
    }
}

#[test]
fn robust_gets_past_the_cylinder_cluster_where_the_paper_stalls() {
    let w = World::load(&repo("tests/fixtures/worlds/cylinder_cluster.ron")).unwrap();
    // The paper's navigator: stands before the block, never reaching, the memory never engaged.
    let (paper, path, _) = drive("paper", &w);
    assert!(!paper.reached && paper.dead_cycle, "{}", paper.summary());
    assert_eq!(paper.collisions, 0);
    let end = *path.last().unwrap();
    assert!(end.x < 4.0 && end.distance(Point::new(8.0, 5.0)) > 4.0, "stalled before the block: {end:?}");
    assert!(paper.path_length_m < 8.0, "{}", paper.path_length_m);
    // The robust navigator gets round it.
    assert_reached_safely("robust", &w);
}

#[test]
fn robust_leaves_the_u_trap_without_the_state_memory() {
    let config = RobustConfig::default();
    assert!(config.memory.is_none(), "the robust navigator's default has the paper's memory off");
    let w = world("u_trap");
    assert_reached_safely("robust", &w);
    // And switching its strategies off one at a time shows which one does it: without the
    // route it is caught like the paper's navigator without memory.
    let choice = Choice { without: vec!["route".into()], ..Choice::named("robust") };
    let (o, _, _) = drive_with(choice, &w);
    assert!(!o.reached, "without the route: {}", o.summary());
}

#[test]
fn the_stall_escape_drives_the_robot_away_from_where_it_stalled() {
    // World 0 of `worlds/suites/maze.ron` (seed 1): the robot stalls beside wall ends. Each
    // escape turns until the strip ahead is open, then drives on; measured on the simulated
    // robot, the drives must take it somewhere (before they could not start: the strip ahead
    // was measured only 0.1 m out, never the 0.3 m the escape waits for), and it must get out.
    let maze = generate::generate(&Kind::default_named("maze").unwrap(), 1, 0).unwrap();
    let mut driver = controllers::build(&Choice::named("robust")).unwrap();
    let mut sim = Simulation::new(&maze, SimConfig::default()).unwrap();
    let (mut escapes, mut driven, mut was_escaping) = (0, 0.0, false);
    let mut last = sim.robot().position;
    while sim.step(&mut [&mut DriverPlugin(driver.as_mut()) as &mut dyn Plugin]) {
        let escape = sim.telemetry().mode(&channels::ESCAPE).unwrap_or(Escaping::None);
        let here = sim.robot().position;
        if escape == Escaping::DrivingOn {
            driven += here.distance(last);
        }
        let escaping = escape != Escaping::None;
        escapes += (escaping && !was_escaping) as u32;
        was_escaping = escaping;
        last = here;
    }
    let o = sim.outcome().unwrap();
    assert!(escapes >= 1, "no stall to escape from: {}", o.summary());
    assert!(driven >= 0.1, "{escapes} escapes drove the robot {driven:.3} m in all");
    assert!(o.reached && o.collisions == 0, "{}", o.summary());
}

/// Drives crossing world `index` (seed 1) twice: without `strategy`, asserting a mover hits the
/// robot; then with every strategy, asserting it arrives untouched. Returns how far the simulated
/// robot moved backwards (against its heading) and how much it turned while the navigator said
/// it gave way as `giving_way` (on the `YIELDING` channel), m and rad.
fn gives_way_where_it_was_hit_without(strategy: &str, index: u32, giving_way: GivingWay) -> (f64, f64) {
    let world = generate::generate(&Kind::default_named("crossing").unwrap(), 1, index).unwrap();
    let without = Choice { without: vec![strategy.into()], ..Choice::named("robust") };
    let (o, _, _) = drive_with(without, &world);
    assert!(
        o.contacts.iter().any(|c| matches!(c.with, ContactWith::Mover(_))),
        "without {strategy}: {}",
        o.summary()
    );
    let mut driver = controllers::build(&Choice::named("robust")).unwrap();
    let mut sim = Simulation::new(&world, SimConfig::default()).unwrap();
    let (mut backed, mut turned, mut last) = (0.0, 0.0, sim.robot());
    while sim.step(&mut [&mut DriverPlugin(driver.as_mut()) as &mut dyn Plugin]) {
        let now = sim.robot();
        if sim.telemetry().mode(&channels::YIELDING) == Some(giving_way) {
            backed -= (now.position - last.position).dot(Point::from_angle(last.heading));
            let d = now.heading - last.heading;
            turned += d.sin().atan2(d.cos()).abs();
        }
        last = now;
    }
    let o = sim.outcome().unwrap();
    assert!(o.reached && o.collisions == 0, "{}", o.summary());
    (backed, turned)
}

#[test]
fn the_retreat_backs_the_robot_out_of_a_movers_way() {
    // World 5 of `worlds/suites/crossing.ron` (seed 1): a mover comes across the robot's way
    // from the front right. Standing to let it pass (the approach strategy alone) parks the
    // robot in its path and it is hit; backing up along the trail lets it pass. Measured on the
    // simulated robot: while retreating, it moves backwards (against its heading).
    let (backed, _) = gives_way_where_it_was_hit_without("retreat", 5, GivingWay::Retreat);
    assert!(backed >= 0.3, "backed up {backed:.3} m in all");
}

#[test]
fn the_graze_arc_takes_the_still_robot_out_of_a_passing_movers_way() {
    // World 70 of `worlds/suites/crossing.ron` (seed 1): the robot stands (the mover's echo
    // closes the guard's strip) while the mover passes alongside a few cm off, closing too slowly
    // for the approach strategy, and runs into it. Backing on an arc away from its side lets it
    // pass. Measured on the simulated robot: while arcing it moves backwards and turns.
    let (backed, turned) = gives_way_where_it_was_hit_without("graze", 70, GivingWay::Graze);
    assert!(backed >= 0.1 && turned >= 0.3, "backed up {backed:.3} m, turned {turned:.3} rad on arcs");
}

#[test]
fn the_graze_arc_is_not_refused_for_the_passing_movers_own_echoes() {
    // World 86 of `worlds/suites/crossing.ron` (seed 1): when the mover closes in on the
    // standing robot from the left, the echo map holds obstacle cells behind the robot on that
    // side (most likely the mover's own earlier echoes: the map keeps them until a cone sees
    // the cells free). Checking the arc's way against them refused it, and the mover hit the
    // robot (once; three times without `graze`); the check now leaves the echo's side out.
    let (backed, turned) = gives_way_where_it_was_hit_without("graze", 86, GivingWay::Graze);
    assert!(backed >= 0.1 && turned >= 0.3, "backed up {backed:.3} m, turned {turned:.3} rad on arcs");
}

#[test]
fn the_graze_arc_backs_only_into_space_known_free() {
    // World 26 of the clutter generator at seed 2 (a held-out suite's; static): a cone turning
    // over a cylinder fires `graze` (a reading falling on the still robot), and at 916 s an arc
    // backed the robot into another cylinder, under a way check that held the pose ahead only to
    // within 8 cm of a trail ending where the robot stood. The arc now backs only into space its
    // disc swept or its sonars saw free. Measured on the simulated robot over the whole episode:
    // arcs are driven, and nothing is touched.
    let world = generate::generate(&Kind::default_named("clutter").unwrap(), 2, 26).unwrap();
    let mut driver = controllers::build(&Choice::named("robust")).unwrap();
    let mut sim = Simulation::new(&world, SimConfig::default()).unwrap();
    let (mut arcs, mut was_arcing) = (0, false);
    while sim.step(&mut [&mut DriverPlugin(driver.as_mut()) as &mut dyn Plugin]) {
        let arcing = sim.telemetry().mode(&channels::YIELDING) == Some(GivingWay::Graze);
        arcs += (arcing && !was_arcing) as u32;
        was_arcing = arcing;
    }
    let o = sim.outcome().unwrap();
    assert!(arcs >= 5, "{arcs} arcs: {}", o.summary());
    assert_eq!(o.collisions, 0, "{}", o.summary());
}

#[test]
fn the_narrow_way_takes_the_robot_through_a_gap_the_usual_plan_closes() {
    // World 49 of the clutter generator at seed 1 (the tuned suite; static): the route
    // inflating the echo cells by the robot's radius closes its way on the map, and without the
    // narrow plan the robot circles through the unknown space round the field until the time
    // limit (6.0 m from the target after 300 s). The narrow plan takes the way through (114 of
    // its 354 plans): reached in 141 s, nothing touched. (World 30, this test's world up to
    // 0.16.0, is reached without the narrow plan since the approach ignores still walls: its
    // false retreats had kept the robot from the gap.)
    let world = generate::generate(&Kind::default_named("clutter").unwrap(), 1, 49).unwrap();
    let config = SimConfig { time_limit: Some(300.0), ..SimConfig::default() };
    let (o, path, target) = drive_configured(Choice::named("robust"), &world, config.clone());
    assert!(o.reached && o.time_s < 200.0, "{}", o.summary());
    assert_eq!(o.collisions, 0, "{:?}", o.contacts);
    assert!(path.last().unwrap().distance(target) <= world.reach_radius + 0.01);
    let without = Choice { without: vec!["narrow".into()], ..Choice::named("robust") };
    let (o, path, target) = drive_configured(without, &world, config);
    assert!(!o.reached, "{}", o.summary());
    assert!(path.last().unwrap().distance(target) > 3.0, "{}", o.summary());
}

/// Whether two paths are the same, bit for bit.
fn same_path(a: &[Point], b: &[Point]) -> bool {
    a.len() == b.len()
        && a.iter().zip(b).all(|(p, q)| p.x.to_bits() == q.x.to_bits() && p.y.to_bits() == q.y.to_bits())
}

/// Runs `world` with `choice` and the sensors' errors drawn from `noise` with `seed`: the outcome
/// and how far from the target the robot ended.
fn drive_noisy(
    choice: Choice,
    world: &World,
    noise: &NoiseModel,
    seed: u64,
    time_limit: f64,
) -> (Outcome, f64) {
    let config =
        SimConfig { noise: Some(noise.clone()), seed, time_limit: Some(time_limit), ..SimConfig::default() };
    let (outcome, path, target) = drive_configured(choice, world, config);
    (outcome, path.last().unwrap().distance(target))
}

/// The robust navigator with a shipped controller file of `worlds/controllers/`.
fn robust_with(file: &str) -> Choice {
    Choice { config_file: Some(repo(&format!("worlds/controllers/{file}"))), ..Choice::named("robust") }
}

/// [`drive_noisy`], asserting that the robot ended at the target (within its reach radius).
fn reach_noisy(choice: Choice, world: &World, noise: &NoiseModel, seed: u64, time_limit: f64) -> Outcome {
    let (o, miss) = drive_noisy(choice, world, noise, seed, time_limit);
    assert!(o.reached, "{}", o.summary());
    assert!(miss <= world.reach_radius + 0.01, "ends {miss} m from the target");
    o
}

#[test]
fn robust_gets_through_a_barn_world_with_typical_noise() {
    // BARN world 30 with the typical sonar and odometer errors (5 % missed echoes): the robust
    // navigator takes about 90 s with exact sensors. With noise the approach strategy used to
    // fit a closing rate across a reading's jump (a side cone's nearest point passing to a
    // nearer cylinder) and, the robot standing, retreat from it: seeds 0-3 took 118-279 s with
    // 3-24 retreats, hence a bound of 250 s. Windows with a jump fit no rate now: 97-121 s, 1-5
    // retreats, and the bound is back at the 150 s it was up to 0.6.2.
    let w = World::load(&repo("worlds/barn/world_30.ron")).unwrap();
    let typical = NoiseModel::typical();
    for seed in 0..4 {
        let (o, miss) = drive_noisy(Choice::named("robust"), &w, &typical, seed, 300.0);
        assert!(o.reached && o.collisions == 0, "seed {seed}: {}", o.summary());
        assert!(o.time_s < 150.0, "seed {seed}: {} s", o.time_s);
        assert!(miss <= w.reach_radius + 0.01, "seed {seed}: ends {miss} m from the target");
    }
}

/// Two 4 × 4 m rooms side by side, joined by a 0.9 m door in the far corner of the wall between
/// them: the straight line from the start to the target runs into the wall.
const TWO_ROOMS: &str = r#"World(
    name: "two_rooms",
    robot: (position: (1.5, 1.2), heading_deg: 0.0),
    target: Fixed((6.5, 1.2)),
    obstacles: [
        Polyline(points: [(0.0, 0.0), (8.0, 0.0), (8.0, 4.0), (0.0, 4.0), (0.0, 0.0)], thickness: 0.2),
        Polyline(points: [(4.0, 0.0), (4.0, 2.9)], thickness: 0.2),
        Polyline(points: [(4.0, 3.8), (4.0, 4.0)], thickness: 0.2),
    ],
    time_limit: 600.0,
    reach_radius: 0.2,
)"#;

#[test]
fn robust_finds_the_door_out_of_a_room_with_exact_and_with_noisy_sensors() {
    // The shortest way for the robot's disc is 6.2 m. Robust with exact sensors drives 7.2 m
    // (path ratio 1.16); with the typical noise profile, seeds 0-5, 6.4-7.4 m (1.03-1.19;
    // 0.14.0's navigator, whose mover strategies backed up on noisy walls: 6.4-8.3 m).
    let w = world_from(TWO_ROOMS);
    let optimal = neurofuzzy_nav::planner::shortest_path(&w, &Default::default()).unwrap().length;
    assert!((optimal - 6.2).abs() < 0.2, "shortest way {optimal} m");
    let (o, path, target) = drive("robust", &w);
    assert!(o.reached && o.collisions == 0, "exact: {}", o.summary());
    assert!(path.last().unwrap().distance(target) <= w.reach_radius + 0.01);
    assert!(o.path_length_m <= 1.5 * optimal, "exact: path ratio {}", o.path_length_m / optimal);
    let typical = NoiseModel::typical();
    for seed in 0..4 {
        let (o, miss) = drive_noisy(Choice::named("robust"), &w, &typical, seed, 600.0);
        assert!(o.reached && o.collisions == 0, "seed {seed}: {}", o.summary());
        assert!(miss <= w.reach_radius + 0.01, "seed {seed}: ends {miss} m from the target");
        assert!(o.path_length_m <= 1.3 * optimal, "seed {seed}: path ratio {}", o.path_length_m / optimal);
    }
}

/// The navigator of `worlds/controllers/FILE` through the door of the two rooms and across the
/// first office of the office suite, exact sensors: each reached untouched within 1.5 × the
/// shortest way.
fn through_the_door_and_the_first_office(file: &str) {
    let w = world_from(TWO_ROOMS);
    let optimal = neurofuzzy_nav::planner::shortest_path(&w, &Default::default()).unwrap().length;
    let (o, path, target) = drive_with(robust_with(file), &w);
    assert!(o.reached && o.collisions == 0, "{}", o.summary());
    assert!(path.last().unwrap().distance(target) <= w.reach_radius + 0.01);
    assert!(o.path_length_m <= 1.5 * optimal, "path ratio {}", o.path_length_m / optimal);
    let kind = neurofuzzy_nav::bench::generate::Kind::default_named("office").unwrap();
    let office = &neurofuzzy_nav::bench::generate::generate(&kind, 1, 0).unwrap();
    let optimal = neurofuzzy_nav::planner::shortest_path(office, &Default::default()).unwrap().length;
    let (o, _, _) = drive_with(robust_with(file), office);
    assert!(o.reached && o.collisions == 0, "office: {}", o.summary());
    assert!(o.path_length_m <= 1.5 * optimal, "office: path ratio {}", o.path_length_m / optimal);
}

#[test]
fn the_weighted_search_finds_the_door_out_of_a_room_and_through_an_office() {
    // `worlds/controllers/robust-weighted-search.ron`: the route's search with its heuristic
    // weighted by 1.5 (fewer cells expanded per plan, a way up to about 1.5 × the map's
    // shortest). The first office: 150 s, path ratio 1.15 (the default search: 132 s, 1.11).
    through_the_door_and_the_first_office("robust-weighted-search.ron");
}

#[test]
fn with_learned_goal_distances_the_door_out_of_a_room_and_the_way_through_an_office_are_found() {
    // `worlds/controllers/robust-goal-distances.ron`: each plan learns its cells' distances to
    // the goal and the next plans use them for 10 s (fewer cells expanded where a room's door
    // lies behind the robot). The first office: 110 s, path ratio 1.03 (the default search:
    // 132 s, 1.11).
    through_the_door_and_the_first_office("robust-goal-distances.ron");
}

#[test]
fn with_typical_noise_and_intrusions_a_mover_crossing_ahead_while_the_robot_turns_is_yielded_to() {
    // World 39 of `worlds/suites/crossing.ron` (seed 1) with the typical noise profile and its
    // record's seed. With noisy sonars the closing rate is fitted over a second of readings all
    // taken turning slowly, so a robot turning on the spot is blind to what closes in: as
    // shipped a mover crossing ahead hits it at 39 s while it turns. With the intrusion test
    // (`ApproachConfig::intrusion_periods`, opt-in: `worlds/controllers/robust-intrusions.ron`),
    // the mover's echo is heard where the echo map held the space free, the robot yields, and
    // it arrives untouched. Measured on the simulated world: the contact and what the robot did
    // then.
    let world = generate::generate(&Kind::default_named("crossing").unwrap(), 1, 39).unwrap();
    let (typical, seed) = (NoiseModel::typical(), 1179953353565833141);
    let (o, _) = drive_noisy(Choice::named("robust"), &world, &typical, seed, 400.0);
    let hit = o.contacts.first().and_then(|c| c.mover.filter(|_| matches!(c.with, ContactWith::Mover(_))));
    assert!(hit.is_some_and(|h| h.robot_motion == RobotMotion::Turning), "as shipped: {}", o.summary());
    let o = reach_noisy(robust_with("robust-intrusions.ron"), &world, &typical, seed, 400.0);
    assert!(o.collisions == 0, "with intrusions: {}", o.summary());
}

#[test]
fn with_typical_noise_maze_51_is_driven_near_its_shortest_way_as_glancing_walls_are_kept() {
    // World 51 of `worlds/suites/maze.ron` (seed 1) with the typical noise profile and its
    // record's seed. The robot maps a corridor's wall whole, its side sonars meeting it
    // squarely, then turns at the wall's end: its cones sweep along the wall at a glancing
    // angle and hear nothing (specular misses). As shipped the map keeps the wall against
    // those readings (`EchoMapConfig::keep_glancing_walls`): 177 s, 12.3 m for an 11.3 m way.
    // With glancing walls erased (`worlds/controllers/robust-glancing-walls-erased.ron`, the
    // default up to 0.19.0) they carve it free, the plan turns back through it and the robot
    // drives back along the corridor: 601 s, 31.5 m. Measured on the simulated world.
    let world = generate::generate(&Kind::default_named("maze").unwrap(), 1, 51).unwrap();
    let optimal = neurofuzzy_nav::planner::shortest_path(&world, &Default::default()).unwrap().length;
    let (typical, seed) = (NoiseModel::typical(), 8148501213618631458);
    let o = reach_noisy(Choice::named("robust"), &world, &typical, seed, 1200.0);
    assert!(o.collisions == 0, "as shipped: {}", o.summary());
    assert!(o.path_length_m < 1.3 * optimal, "as shipped: {} m for a {optimal} m way", o.path_length_m);
    let (o, _) = drive_noisy(robust_with("robust-glancing-walls-erased.ron"), &world, &typical, seed, 1200.0);
    assert!(
        o.path_length_m > 2.0 * optimal,
        "glancing walls erased: {} m for a {optimal} m way",
        o.path_length_m
    );
}

#[test]
fn the_dropout_bridge_is_inert_with_exact_sensors() {
    let w = world("complex_static");
    let (_, a, _) = drive("robust", &w);
    let without = Choice { without: vec!["dropout".into()], ..Choice::named("robust") };
    let (_, b, _) = drive_with(without, &w);
    assert!(same_path(&a, &b));
}

/// Periods in which the robust navigator gave way (yield, retreat, graze) in `world`, exact
/// sensors, and the outcome.
fn periods_giving_way(world: &World) -> (Outcome, [u32; 3]) {
    periods_giving_way_with(&Choice::named("robust"), world)
}

/// [`periods_giving_way`] for the navigator `choice` builds.
fn periods_giving_way_with(choice: &Choice, world: &World) -> (Outcome, [u32; 3]) {
    let mut driver = controllers::build(choice).unwrap();
    let mut sim = Simulation::new(world, SimConfig::default()).unwrap();
    let mut counts = [0; 3];
    while sim.step(&mut [&mut DriverPlugin(driver.as_mut()) as &mut dyn Plugin]) {
        if sim.step_count().is_multiple_of(sim.steps_per_control()) {
            match sim.telemetry().mode(&channels::YIELDING) {
                Some(GivingWay::Yield) => counts[0] += 1,
                Some(GivingWay::Retreat) => counts[1] += 1,
                Some(GivingWay::Graze) => counts[2] += 1,
                _ => {}
            }
        }
    }
    (sim.outcome().unwrap().clone(), counts)
}

#[test]
fn no_graze_arc_fires_at_office_0s_walls_heard_long_ago() {
    // An echo on a cell the echo map has held for 5 s before the graze window is a wall heard
    // long ago, not a mover (`GrazeConfig::heard_before`). In office 0 (no movers) a graze
    // started by every falling echo (`worlds/controllers/robust-graze-every-echo.ron`) arcs 3
    // times at walls (132 s); as shipped, never (115 s), and the target is reached without
    // contact all the same.
    let office = generate::generate(&Kind::default_named("office").unwrap(), 1, 0).unwrap();
    let (every, [_, _, every_grazed]) =
        periods_giving_way_with(&robust_with("robust-graze-every-echo.ron"), &office);
    let (o, [yielded, retreated, grazed]) = periods_giving_way(&office);
    assert!(every.reached && every_grazed > 0, "{} grazing {every_grazed}", every.summary());
    assert!(o.reached && o.collisions == 0, "{}", o.summary());
    assert_eq!((yielded, retreated, grazed), (0, 0, 0), "periods yielding, retreating, grazing");
    assert!(o.time_s < every.time_s, "{} s against {} s", o.time_s, every.time_s);
}

#[test]
fn with_exact_sensors_no_still_wall_is_taken_for_a_mover() {
    // An approach counts only where the echo lies in space the sonars saw free lately, which a
    // still obstacle's never does. Before, a side cone's edge sweeping along a wall met obliquely
    // read as a closing mover: in office 0 of the office suite (seed 1, no movers) the robot
    // yielded 893 periods and retreated 23 times, reaching the target after 273 s; now 115 s,
    // neither. In complex_static a cone turning slowly onto a wall met 5° off parallel read so
    // too (a retreat at 371.7 s) until the cell outside its leading edge was asked as well. The
    // graze arc is a trigger of its own (a reading under 0.12 m falling while the robot
    // stands); it leaves out walls heard long ago, and still arcs once in the U-trap.
    let office = generate::generate(&Kind::default_named("office").unwrap(), 1, 0).unwrap();
    for w in [office, world("complex_static"), world("u_trap")] {
        let (o, [yielded, retreated, grazed]) = periods_giving_way(&w);
        assert!(o.reached && o.collisions == 0, "{}: {}", w.name, o.summary());
        assert_eq!((yielded, retreated), (0, 0), "{}: periods yielding, retreating", w.name);
        if w.name != "u_trap" {
            assert_eq!(grazed, 0, "{}: periods grazing", w.name);
        }
    }
}
