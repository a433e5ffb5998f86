//! A short run recorded to an `.rrd` file, read back with Rerun's own decoder: the entity paths
//! are there, and each per-period entity has one sample per control period on `sim_time`.

use std::collections::BTreeMap;

use neurofuzzy_nav::fuzzy::Controller;
use neurofuzzy_nav::nav::{Navigator, NavigatorConfig};
use neurofuzzy_nav::rerun_log::{self, RerunLogger, TRAIL_PIECE};
use neurofuzzy_nav::ron_file::RonFile;
use neurofuzzy_nav::sim::{Plugin, SimConfig, Simulation};
use neurofuzzy_nav::world::World;
use re_log_types::{LogMsg, StoreKind};

#[test]
fn a_recording_reads_back_with_every_entity_and_sample() {
    let world =
        World::load(concat!(env!("CARGO_MANIFEST_DIR"), "/worlds/moving_obstacles.ron").as_ref()).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("short.rrd");
    let seconds = 8.0;
    let mut nav = Navigator::new(Controller::default(), NavigatorConfig::default());
    let mut logger = RerunLogger::new(rerun_log::save_to(&path, "test").unwrap());
    let mut sim =
        Simulation::new(&world, SimConfig { time_limit: Some(seconds), ..SimConfig::default() }).unwrap();
    sim.run(&mut [&mut nav as &mut dyn Plugin, &mut logger]);
    logger.finish().unwrap();
    let periods = (seconds / 0.1).round() as usize;

    // Rows on the sim_time timeline, per entity, in the recording (not the blueprint).
    let file = std::io::BufReader::new(std::fs::File::open(&path).unwrap());
    let mut rows: BTreeMap<String, usize> = BTreeMap::new();
    let mut statics: BTreeMap<String, usize> = BTreeMap::new();
    for msg in re_log_encoding::DecoderApp::decode_eager(file).unwrap() {
        if let LogMsg::ArrowMsg(store, arrow) = msg.unwrap() {
            if store.kind() != StoreKind::Recording {
                continue;
            }
            let chunk = re_chunk::Chunk::from_arrow_msg(&arrow).unwrap();
            let entity = chunk.entity_path().to_string();
            match chunk.timelines().get(&"sim_time".into()) {
                Some(t) => *rows.entry(entity).or_default() += t.num_rows(),
                None => *statics.entry(entity).or_default() += chunk.num_rows(),
            }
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
    // The trail's first piece is re-logged every few periods, not every period.
    let trail = rows["/world/map/robot/trail/000"];
    assert!(periods < TRAIL_PIECE && trail == periods.div_ceil(rerun_log::TRAIL_EVERY), "{trail}");
    for entity in [
        "/world/map/obstacles",
        "/world/map/movers/1",
        "/world/map/robot/path",
        "/world/map",
        "/plots/wheel_speed/left_cmd",
    ] {
        assert!(statics.contains_key(entity), "static {entity} missing: {statics:?}");
    }
}
