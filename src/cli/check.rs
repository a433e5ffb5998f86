//! `nfnav check WORLD.ron`: validate a world file and say what it contains.

use std::path::PathBuf;

use neurofuzzy_nav::ron_file::RonFile;
use neurofuzzy_nav::world::{Motion, World};

use super::CliResult;

#[derive(clap::Args)]
pub struct Args {
    /// The world file to check.
    world: PathBuf,
}

fn plural(n: usize, word: &str) -> String {
    format!("{n} {word}{}", if n == 1 { "" } else { "s" })
}

fn describe_motion(m: &Motion) -> String {
    match m {
        Motion::Fixed(p) => format!("fixed at {p}"),
        Motion::Path { points, speed, repeat } => {
            format!(
                "on a path of {} from {} at {speed} m/s ({repeat:?})",
                plural(points.len(), "point"),
                points[0]
            )
        }
        Motion::Circle { center, radius, speed, .. } => {
            format!("on a circle of radius {radius} m around {center} at {speed} m/s")
        }
    }
}

pub fn run(args: Args) -> CliResult {
    let w = World::load(&args.world)?;
    println!("{}: world \"{}\" is valid", args.world.display(), w.name);
    if w.robots.is_empty() {
        println!("  robot starts at {} heading {}°", w.robot.position, w.robot.heading_deg);
        println!("  target {}", describe_motion(&w.target));
    } else {
        println!("  {}", plural(w.robots.len(), "robot"));
        for r in &w.robots {
            let controller = r.controller.as_ref().map_or(String::new(), |c| format!(", controller {c}"));
            println!(
                "    {}: starts at {} heading {}°, target {}{controller}",
                r.name,
                r.position,
                r.heading_deg,
                describe_motion(&r.target)
            );
        }
    }
    let mut kinds: Vec<(&str, usize)> = Vec::new();
    for o in &w.obstacles {
        match kinds.iter_mut().find(|(k, _)| *k == o.kind()) {
            Some(e) => e.1 += 1,
            None => kinds.push((o.kind(), 1)),
        }
    }
    let kinds: Vec<String> = kinds.iter().map(|(k, n)| format!("{n} {k}")).collect();
    println!("  {} ({})", plural(w.obstacles.len(), "obstacle"), kinds.join(", "));
    println!("  {}", plural(w.movers.len(), "mover"));
    for (i, m) in w.movers.iter().enumerate() {
        println!("    mover {i}: {} {}", m.shape.kind(), describe_motion(&m.motion));
    }
    println!("  time limit {} s, reach radius {} m", w.time_limit, w.reach_radius);
    if !w.expert_path.is_empty() {
        println!("  expert path of {}", plural(w.expert_path.len(), "point"));
    }
    if let Some(n) = &w.noise {
        let (s, o) = (&n.sonar, &n.odometry);
        println!(
            "  sensor noise: sonar σ {} m + {} × range, {} missed echoes, {} short readings, specular beyond {}; odometer slip up to {}, wheels mismatched ±{}, σ {} m/s + {} × speed; {}",
            s.sigma_m,
            s.range_fraction,
            s.missed_echo_probability,
            s.short_reading_probability,
            s.specular_incidence_deg.map_or("never".into(), |a| format!("{a}°")),
            o.slip,
            o.wheel_mismatch,
            o.sigma_m_s,
            o.speed_fraction,
            plural(n.faults.len(), "sonar fault")
        );
    }
    Ok(())
}
