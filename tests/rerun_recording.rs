//! Recordings read back with Rerun's own decoder: every entity and sample is there, the static
//! world comes before any per-period data, every 2D view of the layout draws the obstacles, and
//! the entity count does not grow with the run's length.

mod support;

#[path = "../examples/dynamic_target.rs"]
mod dynamic_target;
#[path = "../examples/u_trap.rs"]
mod u_trap;

use std::collections::BTreeMap;
use std::path::Path;

use neurofuzzy_nav::fuzzy::Controller;
use neurofuzzy_nav::nav::{Navigator, NavigatorConfig};
use neurofuzzy_nav::rerun_log::{self, Layout, RerunLogger, TRAIL_EVERY, ViewKind};
use neurofuzzy_nav::sim::{DriverPlugin, Plugin, SimConfig, Simulation};
use re_chunk::Chunk;
use re_log_types::{LogMsg, StoreKind};

/// The recording's chunks (not the blueprint's), in file order.
fn chunks(path: &Path) -> Vec<Chunk> {
    let file = std::io::BufReader::new(std::fs::File::open(path).unwrap());
    let mut out = Vec::new();
    for msg in re_log_encoding::DecoderApp::decode_eager(file).unwrap() {
        if let LogMsg::ArrowMsg(store, arrow) = msg.unwrap()
            && store.kind() == StoreKind::Recording
        {
            out.push(Chunk::from_arrow_msg(&arrow).unwrap());
        }
    }
    out
}

fn record(world: &str, seconds: f64, path: &Path) {
    let world = support::world(world);
    let mut nav = Navigator::new(Controller::default(), NavigatorConfig::default());
    let mut logger = RerunLogger::new(rerun_log::save_to(path, "test").unwrap());
    let mut sim =
        Simulation::new(&world, SimConfig { time_limit: Some(seconds), ..SimConfig::default() }).unwrap();
    sim.run(&mut [&mut DriverPlugin(&mut nav) as &mut dyn Plugin, &mut logger]);
    logger.finish().unwrap();
}

#[test]
fn a_recording_reads_back_with_every_entity_and_sample() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("short.rrd");
    let seconds = 8.0;
    record("moving_obstacles", seconds, &path);
    let periods = (seconds / 0.1).round() as usize;

    // Rows on the sim_time timeline, per entity.
    let mut rows: BTreeMap<String, usize> = BTreeMap::new();
    let mut statics: BTreeMap<String, usize> = BTreeMap::new();
    for chunk in chunks(&path) {
        let entity = chunk.entity_path().to_string();
        match chunk.timelines().get(&"sim_time".into()) {
            Some(t) => *rows.entry(entity).or_default() += t.num_rows(),
            None => *statics.entry(entity).or_default() += chunk.num_rows(),
        }
    }
    for entity in [
        "/world/map/robot/footprint",
        "/world/map/robot/heading",
        "/world/map/robot/sonar",
        "/world/map/target",
        "/world/map/movers/0",
        "/world/map/movers/2",
        "/plots/wheel_speed/left_cmd",
        "/plots/wheel_speed/right_measured",
        "/plots/accel/left",
        "/plots/inputs/d_front",
        "/plots/inputs/target_bearing",
        "/plots/memory/state",
        "/plots/memory/d_c",
        "/rules/strength",
    ] {
        assert_eq!(rows.get(entity), Some(&periods), "{entity}: {rows:?}");
    }
    // The recent trail is re-logged every few periods, not every period; no roll-over yet.
    let trail = rows["/world/map/robot/trail/recent"];
    assert_eq!(trail, periods.div_ceil(TRAIL_EVERY), "{trail}");
    assert!(!rows.contains_key("/world/map/robot/trail/past"));
    for entity in [
        "/world/map/obstacles",
        "/world/map/movers/1",
        "/world/map/robot/path",
        "/world/map",
        "/plots/wheel_speed/left_cmd",
        "/plots/inputs/d_left",
    ] {
        assert!(statics.contains_key(entity), "static {entity} missing: {statics:?}");
    }
}

#[test]
fn the_entity_count_does_not_grow_with_the_run() {
    let dir = tempfile::tempdir().unwrap();
    let entities = |seconds: f64| {
        let path = dir.path().join(format!("{seconds}.rrd"));
        record("u_trap", seconds, &path);
        chunks(&path).iter().map(|c| c.entity_path().to_string()).collect::<std::collections::BTreeSet<_>>()
    };
    let (short, long) = (entities(60.0), entities(600.0));
    // Both runs have rolled their trails over (a piece is 10 s); ten times longer adds nothing but
    // D_m, which only has values once the state memory engages (around 330 s here).
    for e in ["/world/map/robot/trail/past", "/world/map/robot/trail/recent", "/world/map/target/trail/past"]
    {
        assert!(short.contains(e) && long.contains(e), "{e}");
    }
    let added: Vec<_> = long.difference(&short).collect();
    assert_eq!(added, ["/plots/memory/d_m"], "{added:?}");
    assert!(short.is_subset(&long));
}

/// For every 2D view of `layout`: the obstacles under its origin are in the recording, static,
/// and ahead of every per-period chunk under that origin (so a viewer still reading the file
/// draws them), and the view's query (`$origin/**`) includes them.
fn assert_every_map_draws_its_obstacles(layout: &Layout, path: &Path) {
    let chunks = chunks(path);
    let maps: Vec<_> = layout.views().into_iter().filter(|v| v.kind == ViewKind::Map).collect();
    assert!(!maps.is_empty());
    for view in maps {
        let origin = format!("/{}", view.origin);
        let obstacles = format!("{origin}/map/obstacles");
        let at = chunks
            .iter()
            .position(|c| c.entity_path().to_string() == obstacles)
            .unwrap_or_else(|| panic!("{}: no {obstacles}", view.name));
        let chunk = &chunks[at];
        assert!(chunk.is_static(), "{obstacles} is static");
        assert!(chunk.num_rows() == 1 && chunk.components().iter().count() >= 1, "{obstacles}: geometry");
        let first_temporal = chunks
            .iter()
            .position(|c| !c.is_static() && c.entity_path().to_string().starts_with(&origin))
            .unwrap_or(usize::MAX);
        assert!(
            at < first_temporal,
            "{}: obstacles at chunk {at}, after per-period data at {first_temporal}",
            view.name
        );
        assert!(obstacles.starts_with(&format!("{origin}/")), "under the view's origin");
    }
}

#[test]
fn every_view_of_each_example_draws_the_obstacles() {
    let dir = tempfile::tempdir().unwrap();
    let trap = dir.path().join("u_trap.rrd");
    let outcomes = u_trap::record(&trap).unwrap();
    assert!(outcomes[0].reached && !outcomes[1].reached);
    assert_every_map_draws_its_obstacles(&u_trap::layout(), &trap);
    let fig14 = dir.path().join("dynamic_target.rrd");
    assert!(dynamic_target::record(&fig14).unwrap().0.reached);
    assert_every_map_draws_its_obstacles(&dynamic_target::layout(), &fig14);
}

#[test]
fn a_fleet_recording_has_each_robots_entities_and_every_plot_tab_has_data() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("fleet.rrd");
    let world = support::world("swap8");
    let layout = rerun_log::layout_for(&world);
    let mut fleet = neurofuzzy_nav::sim::FleetPlugin(
        neurofuzzy_nav::controllers::build_fleet(
            &neurofuzzy_nav::controllers::Choice::paper(),
            &world,
            ".".as_ref(),
        )
        .unwrap(),
    );
    let mut logger = RerunLogger::new(rerun_log::save_with(&path, "test", &layout).unwrap());
    let mut sim =
        Simulation::new(&world, SimConfig { time_limit: Some(5.0), ..SimConfig::default() }).unwrap();
    sim.run(&mut [&mut fleet as &mut dyn Plugin, &mut logger]);
    logger.finish().unwrap();
    let periods = 50;
    let mut rows: BTreeMap<String, usize> = BTreeMap::new();
    for chunk in chunks(&path) {
        if let Some(t) = chunk.timelines().get(&"sim_time".into()) {
            *rows.entry(chunk.entity_path().to_string()).or_default() += t.num_rows();
        }
    }
    for r in &world.robots {
        for part in ["footprint", "heading", "sonar", "target"] {
            let entity = format!("/world/map/robots/{}/{part}", r.name);
            assert_eq!(rows.get(&entity), Some(&periods), "{entity}");
        }
        let entity = format!("/plots/{}/wheel_speed/left_cmd", r.name);
        assert_eq!(rows.get(&entity), Some(&periods), "{entity}");
    }
    assert!(!rows.keys().any(|e| e.starts_with("/world/map/robot/")), "no one-robot paths in a fleet");
    // One World view over every robot; each plot view (a tab per robot) shows that robot's series.
    let views = layout.views();
    assert_eq!(views.iter().filter(|v| v.kind == ViewKind::Map).count(), 1);
    let plots: Vec<_> = views.iter().filter(|v| v.kind == ViewKind::Plot).collect();
    assert_eq!(plots.len(), 2 * world.robots.len());
    for v in plots {
        let origin = format!("/{}/", v.origin);
        assert!(rows.keys().any(|e| e.starts_with(&origin)), "{}: nothing under {origin}", v.name);
    }
    assert_every_map_draws_its_obstacles(&layout, &path);
}

/// Collects the robust navigator's beliefs and the true pose, period by period.
#[derive(Default)]
struct BeliefLog {
    periods: Vec<(
        neurofuzzy_nav::telemetry::Beliefs,
        neurofuzzy_nav::sim::RobotState,
        neurofuzzy_nav::geometry::Point,
    )>,
}

impl Plugin for BeliefLog {
    fn on_control(&mut self, ctx: &mut neurofuzzy_nav::sim::ControlContext<'_>) {
        let b = ctx.telemetry.beliefs().expect("asked for").clone();
        self.periods.push((b, ctx.sim.robot(), ctx.sim.target_position()));
    }
    fn wants_beliefs(&self) -> bool {
        true
    }
}

/// The robust navigator in `world` for `seconds`, with `extra` plugins after it: its path.
fn robust_run(world: &neurofuzzy_nav::world::World, seconds: f64, extra: &mut dyn Plugin) -> Vec<[u64; 2]> {
    run_with("robust", world, seconds, extra)
}

/// Runs the named controller for `seconds` with `extra` attached; the path's bits, step by step.
fn run_with(
    controller: &str,
    world: &neurofuzzy_nav::world::World,
    seconds: f64,
    extra: &mut dyn Plugin,
) -> Vec<[u64; 2]> {
    use neurofuzzy_nav::controllers::{self, Choice};
    let mut driver = controllers::build(&Choice::named(controller)).unwrap();
    let mut sim =
        Simulation::new(world, SimConfig { time_limit: Some(seconds), ..SimConfig::default() }).unwrap();
    let mut path = Vec::new();
    while sim.step(&mut [&mut DriverPlugin(driver.as_mut()) as &mut dyn Plugin, extra]) {
        let p = sim.robot().position;
        path.push([p.x.to_bits(), p.y.to_bits()]);
    }
    path
}

/// Distance from `p` to the nearest obstacle surface of `world`.
fn to_obstacles(world: &neurofuzzy_nav::world::World, p: neurofuzzy_nav::geometry::Point) -> f64 {
    world
        .obstacles
        .iter()
        .map(|o| {
            let outline = o.outline(Default::default());
            let d = outline
                .points
                .windows(2)
                .map(|s| p.distance_to_segment(s[0], s[1]))
                .fold(f64::INFINITY, f64::min);
            (d - outline.half_width).max(0.0)
        })
        .fold(f64::INFINITY, f64::min)
}

#[test]
fn the_robust_navigators_beliefs_lie_where_the_world_is_and_change_nothing() {
    let world = support::world("complex_static");
    let start = world.robot.clone();
    let to_world =
        |p: neurofuzzy_nav::geometry::Point| start.position + p.rotated(start.heading_deg.to_radians());
    let mut log = BeliefLog::default();
    let with = robust_run(&world, 40.0, &mut log);
    // Asking for beliefs changes nothing the robot does, bit for bit.
    let without = robust_run(&world, 40.0, &mut |_: &mut neurofuzzy_nav::sim::ControlContext<'_>| {});
    assert_eq!(with, without);
    assert_eq!(log.periods.len(), 400);
    let mut doing = std::collections::BTreeSet::new();
    let mut maps = 0;
    for (k, (b, truth, target)) in log.periods.iter().enumerate() {
        doing.insert(b.doing);
        // Exact odometry: the believed pose, put in the world by the start pose, is the true one.
        let (at, heading) = b.pose.expect("a pose every period");
        assert!(to_world(at).distance(truth.position) < 0.02, "period {k}: {at:?} vs {:?}", truth.position);
        let turn =
            neurofuzzy_nav::geometry::wrap_angle(heading + start.heading_deg.to_radians() - truth.heading);
        // (Measured here: at most 6.6 mm and 0.030 rad in 40 s: the odometer integrates the
        // wheels' speeds once a period.)
        assert!(turn.abs() < 0.05, "period {k}: heading off by {turn}");
        // So is the target, but for that heading's error at its distance (0.03 rad at 13 m is
        // 0.39 m).
        let believed = to_world(b.target.expect("a target every period"));
        let bound = 0.02 + 0.05 * truth.position.distance(*target);
        assert!(believed.distance(*target) < bound, "period {k}: target believed at {believed:?}");
        // The route starts where the robot was when it planned and ends at the target it
        // believes in (its success disc, 0.1 m, and what the estimate moved since the plan, up
        // to the bound above).
        if let (Some(first), Some(last)) = (b.route.first(), b.route.last()) {
            assert!(first.distance(at) < 1.5, "period {k}: the way starts {first:?}, robot at {at:?}");
            let believed = b.target.expect("a target every period");
            assert!(
                last.distance(believed) <= 0.1 + bound,
                "period {k}: the way ends {last:?}, target {believed:?}"
            );
            let goal = b.subgoal.expect("a subgoal with a way");
            assert!(goal.distance(at) < 1.0, "period {k}: subgoal {goal:?}");
        }
        if let Some((cell, _)) = &b.map {
            maps += 1;
            assert_eq!(*cell, 0.05);
        }
    }
    assert_eq!(maps, 40, "the map once a second");
    // The map after 40 s (the pocket's walls seen from inside): most cells on an obstacle's
    // surface, to a cell's precision. The rest are the arcs of echoes off wall ends and corners
    // (an echo marks the middle half of its cone's arc: up to 0.33 m aside at 3 m) and the
    // spots the stall escape marked (1.2-1.4 m off a wall here). A map in another frame would
    // lie metres off.
    let last_map = &log.periods.iter().rev().find_map(|(b, _, _)| b.map.as_ref()).unwrap().1;
    let near = last_map.iter().filter(|&&c| to_obstacles(&world, to_world(c)) <= 0.15).count();
    assert!(
        last_map.len() > 300 && 2 * near > last_map.len(),
        "{near} of {} cells on a wall",
        last_map.len()
    );
    assert!(doing.contains("pursuit"), "{doing:?}");
}

#[test]
fn beliefs_are_drawn_under_the_robot_for_a_navigator_that_keeps_them_unless_told_not_to() {
    let dir = tempfile::tempdir().unwrap();
    let world = support::world("complex_static");
    let rows_of = |controller: &str, drawn: bool| {
        let path = dir.path().join(format!("{controller}_{drawn}.rrd"));
        let mut logger = RerunLogger::new(rerun_log::save_to(&path, "test").unwrap()).with_beliefs(drawn);
        run_with(controller, &world, 10.0, &mut logger);
        logger.finish().unwrap();
        let (mut rows, mut statics) = (BTreeMap::<String, usize>::new(), BTreeMap::<String, usize>::new());
        for chunk in chunks(&path) {
            let entity = chunk.entity_path().to_string();
            match chunk.timelines().get(&"sim_time".into()) {
                Some(t) => *rows.entry(entity).or_default() += t.num_rows(),
                None => *statics.entry(entity).or_default() += chunk.num_rows(),
            }
        }
        (rows, statics)
    };
    let (rows, statics) = rows_of("robust", true);
    for part in ["pose", "target", "route", "subgoal", "movers"] {
        assert_eq!(rows.get(&format!("/world/map/robot/beliefs/{part}")), Some(&100), "{part}: {rows:?}");
    }
    assert_eq!(rows.get("/world/map/robot/beliefs/map"), Some(&10), "once a second");
    assert!(statics.contains_key("/world/map/robot/beliefs"), "the odometry frame's transform");
    let (rows, statics) = rows_of("robust", false);
    assert!(!rows.keys().chain(statics.keys()).any(|e| e.contains("beliefs")), "{rows:?}");
    // The paper's navigator keeps no beliefs: asked for them, it leaves no trace of any.
    let (rows, statics) = rows_of("paper", true);
    assert!(rows.contains_key("/world/map/robot/sonar"), "{rows:?}");
    assert!(!rows.keys().chain(statics.keys()).any(|e| e.contains("beliefs")), "{rows:?}");
}
