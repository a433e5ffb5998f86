//! The paper's claims in physics: every world's target is reached without contact, with all 48
//! rules and with the paper's 38; the state memory is what frees the robot from U-shaped traps;
//! runs are deterministic. All assertions are on the simulated world's outcome.

mod support;

use support::world;

use neurofuzzy_nav::fuzzy::{Controller, Params, RuleBase};
use neurofuzzy_nav::nav::channels::MEMORY_STATE;
use neurofuzzy_nav::nav::{Navigator, NavigatorConfig};
use neurofuzzy_nav::sim::{DriverPlugin, Outcome, Plugin, Recorder, SimConfig, Simulation};

fn run(name: &str, rules: RuleBase, memory: bool) -> (Outcome, Recorder) {
    let w = world(name);
    let mut config = NavigatorConfig::default();
    if !memory {
        config.memory = None;
    }
    let mut nav = Navigator::new(Controller::new(Params::paper_tuned(), rules), config);
    let mut rec = Recorder::new();
    let mut sim = Simulation::new(&w, SimConfig::default()).unwrap();
    let outcome = sim.run(&mut [&mut DriverPlugin(&mut nav) as &mut dyn Plugin, &mut rec]);
    (outcome, rec)
}

fn assert_reached_safely(name: &str) {
    for (label, rules) in [("48 rules", RuleBase::paper_all()), ("paper's 38 rules", RuleBase::paper38())] {
        let (o, _) = run(name, rules, true);
        let w = world(name);
        assert!(o.reached, "{name} with {label}: not reached, {o:?}");
        assert!(o.time_s <= w.time_limit, "{name} with {label}: {o:?}");
        assert!(o.final_distance_m <= w.reach_radius, "{name} with {label}: {o:?}");
        assert_eq!(o.collisions, 0, "{name} with {label}: contacts {:?}", o.contacts);
        assert!(o.min_clearance_m >= 0.02, "{name} with {label}: clearance {} m", o.min_clearance_m);
        assert!(!o.dead_cycle, "{name} with {label}");
    }
}

#[test]
fn training_world_is_reached_without_contact() {
    assert_reached_safely("training");
}

#[test]
fn u_trap_is_reached_without_contact() {
    assert_reached_safely("u_trap");
}

#[test]
fn complex_static_is_reached_without_contact() {
    assert_reached_safely("complex_static");
}

#[test]
fn target_moving_on_a_line_is_caught() {
    assert_reached_safely("target_line");
}

#[test]
fn target_moving_on_a_circle_is_caught() {
    assert_reached_safely("target_circle");
}

#[test]
fn moving_obstacles_are_dodged() {
    assert_reached_safely("moving_obstacles");
}

fn assert_memory_is_what_escapes(name: &str) {
    for (label, rules) in [("48 rules", RuleBase::paper_all()), ("paper's 38 rules", RuleBase::paper38())] {
        let (without, rec) = run(name, rules.clone(), false);
        assert!(!without.reached, "{name} with {label}: reached without memory: {without:?}");
        assert!(without.dead_cycle, "{name} with {label}: dead-cycle indicator did not fire: {without:?}");
        assert_eq!(without.time_s, world(name).time_limit);
        assert!(rec.snapshots.iter().all(|s| s.value(&MEMORY_STATE) == Some(0.0)));
        let (with, rec) = run(name, rules, true);
        assert!(with.reached && !with.dead_cycle, "{name} with {label}: {with:?}");
        // It escaped by using states 1/2, and ended in state 0 heading for the real target.
        assert!(
            rec.snapshots.iter().any(|s| s.value(&MEMORY_STATE) != Some(0.0)),
            "{name} with {label}: memory never engaged"
        );
    }
}

#[test]
fn without_state_memory_the_u_trap_catches_the_robot() {
    assert_memory_is_what_escapes("u_trap");
}

#[test]
fn without_state_memory_the_complex_world_catches_the_robot() {
    assert_memory_is_what_escapes("complex_static");
}

#[test]
fn two_runs_give_identical_trajectories() {
    let (a, ra) = run("moving_obstacles", RuleBase::paper_all(), true);
    let (b, rb) = run("moving_obstacles", RuleBase::paper_all(), true);
    assert_eq!(a, b);
    assert_eq!(ra.snapshots.len(), rb.snapshots.len());
    for (x, y) in ra.snapshots.iter().zip(&rb.snapshots) {
        assert_eq!(x.robot.position.x.to_bits(), y.robot.position.x.to_bits());
        assert_eq!(x.robot.position.y.to_bits(), y.robot.position.y.to_bits());
        assert_eq!(x.robot.heading.to_bits(), y.robot.heading.to_bits());
    }
}

#[test]
fn nfnav_run_json_reports_the_outcome() {
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_nfnav"))
        .args(["run", support::repo("worlds/u_trap.ron").to_str().unwrap(), "--no-memory", "--json"])
        .output()
        .unwrap();
    assert!(out.status.success());
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["world"], "u_trap");
    assert_eq!(v["reached"], false);
    assert_eq!(v["dead_cycle"], true);
    assert_eq!(v["collisions"], 0);
    for key in ["time_s", "path_length_m", "min_clearance_m", "final_distance_m"] {
        assert!(v[key].is_number(), "{key} missing in {v}");
    }
    let bad = std::process::Command::new(env!("CARGO_BIN_EXE_nfnav"))
        .args(["run", "no/such.ron"])
        .output()
        .unwrap();
    assert!(!bad.status.success());
    assert!(String::from_utf8_lossy(&bad.stderr).contains("no/such.ron"));
}
