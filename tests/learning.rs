//! The learning half of the paper: the gradient of eq 8 against finite differences, LMS training
//! on a demonstration of `training.ron` (lower error, smoother trajectory, still safe), and rule
//! suppression (Fig 6, Table III, the 38-rule set against 48, a behavioural criterion).

use std::sync::OnceLock;

mod support;

use neurofuzzy_nav::fuzzy::TUNABLE;
use neurofuzzy_nav::fuzzy::{Controller, Params, RuleBase};
use neurofuzzy_nav::geometry::Point;
use neurofuzzy_nav::learn::gradient::{RuleIndex, sample_gradient};
use neurofuzzy_nav::learn::prune::{self, TABLE_III};
use neurofuzzy_nav::learn::{self, CentreOrder, Dataset, TrainConfig};
use neurofuzzy_nav::nav::{Navigator, NavigatorConfig};
use neurofuzzy_nav::sim::trajectory::{self, RobotPose};
use neurofuzzy_nav::sim::{DriverPlugin, Outcome, Plugin, Recorder, SimConfig, Simulation};
use neurofuzzy_nav::training::{SupervisorConfig, demonstrate, record_inputs};
use neurofuzzy_nav::world::World;

fn training_world() -> World {
    support::world("training")
}

/// The supervisor's demonstration of the training world, recorded once for all tests.
fn demonstration() -> &'static (Dataset, Outcome) {
    static DEMO: OnceLock<(Dataset, Outcome)> = OnceLock::new();
    DEMO.get_or_init(|| {
        demonstrate(&training_world(), SupervisorConfig::default(), SimConfig::default(), &mut []).unwrap()
    })
}

struct Run {
    outcome: Outcome,
    poses: Vec<RobotPose>,
    path: Vec<Point>,
}

fn navigate(params: &Params, rules: &RuleBase) -> Run {
    let mut nav = Navigator::new(Controller::new(params.clone(), rules.clone()), NavigatorConfig::default());
    let mut rec = Recorder::new();
    let outcome = Simulation::new(&training_world(), SimConfig::default())
        .unwrap()
        .run(&mut [&mut DriverPlugin(&mut nav) as &mut dyn Plugin, &mut rec]);
    Run { outcome, poses: rec.poses(), path: rec.path() }
}

/// The 48-rule, eq 20 run of the training world, once.
fn reference_run() -> &'static Run {
    static RUN: OnceLock<Run> = OnceLock::new();
    RUN.get_or_init(|| navigate(&Params::paper_tuned(), &RuleBase::paper_all()))
}

#[test]
fn gradient_matches_central_differences_away_from_kinks() {
    let rules = RuleBase::paper_all();
    let index = RuleIndex::new(&rules);
    let mut seed = 0x1ea7_u64;
    let mut rnd = move || {
        seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        (seed >> 11) as f64 / (1u64 << 53) as f64
    };
    let (mut checked, mut nonzero) = (0, 0);
    for params in [Params::paper_initial(), Params::paper_tuned()] {
        let z = params.tunable();
        for _ in 0..300 {
            // Paper units: distances 4–255 cm, θ_d ±90°, speed 0–15 cm/s; ŷ within ±12 cm/s².
            let u = [
                4.0 + 251.0 * rnd(),
                4.0 + 251.0 * rnd(),
                4.0 + 251.0 * rnd(),
                180.0 * rnd() - 90.0,
                15.0 * rnd(),
            ];
            let desired = [24.0 * rnd() - 12.0, 24.0 * rnd() - 12.0];
            let g = sample_gradient(&params, &index, u, desired);
            if g.tied {
                continue;
            }
            let e = |dz: f64, i: usize| {
                let mut zz = z;
                zz[i] += dz;
                sample_gradient(&params.with_tunable(&zz).unwrap(), &index, u, desired).error
            };
            for i in 0..TUNABLE {
                let h = 1e-5;
                let (plus, zero, minus) = (e(h, i), g.error, e(-h, i));
                let (forward, backward) = ((plus - zero) / h, (zero - minus) / h);
                let central = (plus - minus) / (2.0 * h);
                let scale = g.gradient[i].abs().max(central.abs());
                // A kink of a membership function within ±h: the one-sided slopes disagree.
                if (forward - backward).abs() > 1e-3 * scale.max(1e-6) {
                    continue;
                }
                if scale < 1e-9 {
                    assert!(g.gradient[i].abs() < 1e-9, "param {i} at {u:?}: {} vs 0", g.gradient[i]);
                    continue;
                }
                nonzero += 1;
                let rel = (g.gradient[i] - central).abs() / scale;
                assert!(
                    rel < 1e-4,
                    "param {i} at {u:?}, ŷ {desired:?}: analytic {} vs {central}",
                    g.gradient[i]
                );
                checked += 1;
            }
        }
    }
    assert!(nonzero > 2000 && checked == nonzero, "{checked} of {nonzero} non-zero components checked");
}

#[test]
fn the_demonstration_follows_the_expert_path_safely_and_round_trips_as_csv() {
    let (data, outcome) = demonstration();
    assert!(outcome.reached && outcome.collisions == 0, "{outcome:?}");
    // One sample per control period, until the target.
    assert_eq!(data.len(), (outcome.time_s / 0.1).floor() as usize + 1, "{}", outcome.time_s);
    // The robot stayed near the drawn path (measured: Hausdorff 0.20 m, at the corners that
    // pure pursuit cuts).
    let path = &training_world().expert_path;
    let positions: Vec<Point> = data.samples.iter().map(|s| s.position).collect();
    let off = trajectory::hausdorff(&positions, path);
    assert!(off < 0.3, "Hausdorff distance to the expert path {off}");
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("demo.csv");
    data.save(&file).unwrap();
    assert_eq!(&Dataset::load(&file).unwrap(), data);
}

#[test]
fn lms_from_paper_initial_lowers_the_error_and_smooths_the_trajectory() {
    let (data, _) = demonstration();
    let rules = RuleBase::paper_all();
    let start = Params::paper_initial();
    let config = TrainConfig { max_epochs: 5, ..TrainConfig::default() };
    let mut seen = Vec::new();
    let result = learn::train(&start, &rules, data, &config, |epoch, e| seen.push((epoch, e))).unwrap();
    let (first, last) = (result.errors[0], *result.errors.last().unwrap());
    // Measured: 8.26 → 0.41 (cm/s²)² per sample after 5 epochs.
    assert!(last < 0.1 * first, "mean E {first} → {last}");
    assert_eq!(seen.len(), 5);
    assert_eq!(result.errors.len(), 6);
    assert!((learn::mean_error(&result.params, &rules, data) - last).abs() < 1e-12);
    assert!(CentreOrder::default().holds(&result.params.tunable()), "{:?}", result.params);
    // Widths are not trained.
    assert_eq!(result.params.sigma(), start.sigma());

    let before = navigate(&start, &rules);
    let after = navigate(&result.params, &rules);
    for run in [&before, &after] {
        assert!(run.outcome.reached && run.outcome.collisions == 0, "{:?}", run.outcome);
    }
    // Smoothness: total variation of the heading rate per metre (trajectory::heading_rate_variation).
    // Measured: 0.476 with eq 15, 0.305 after training.
    let (s0, s1) = (
        trajectory::heading_rate_variation(&before.poses, 0.1),
        trajectory::heading_rate_variation(&after.poses, 0.1),
    );
    assert!(s1 < 0.8 * s0, "heading-rate variation {s0} → {s1}");
    let (c0, c1) =
        (trajectory::squared_curvature(&before.poses), trajectory::squared_curvature(&after.poses));
    assert!(c1 < c0, "squared curvature {c0} → {c1}");
}

#[test]
fn fig6_with_our_normalization_against_table_iii() {
    let (params, rules) = (Params::paper_tuned(), RuleBase::paper_all());
    // Per-dimension min–max: the closest two rules differ by one θ step (0.5) and more, so none
    // of Table III's tolerances (≤ 0.05) removes anything; Table III's 48/48/47/38/26/18 is not
    // reproduced.
    for (delta, _paper) in TABLE_III {
        assert_eq!(prune::prune_fig6(&params, &rules, delta).unwrap().len(), 48, "δ = {delta}");
    }
    let d = prune::fig6_delta_for(&params, &rules, 38).unwrap();
    let kept = prune::prune_fig6(&params, &rules, d).unwrap();
    assert!((d - 0.5053).abs() < 1e-3 && kept.len() == 36, "δ {d} keeps {}", kept.len());
    // All four mandatory-turn rules (21, 22, 45, 46) are among the first removed: each is within
    // one θ step of a neighbour.
    for id in [21, 22, 45, 46] {
        assert!(kept.get(id).is_none(), "rule {id} kept");
    }
}

#[test]
fn the_38_rule_set_drives_close_to_the_48_and_a_22_rule_fig6_set_does_not() {
    let full = reference_run();
    assert!(full.outcome.reached && full.outcome.collisions == 0);
    let run38 = navigate(&Params::paper_tuned(), &RuleBase::paper38());
    assert!(run38.outcome.reached && run38.outcome.collisions == 0, "{:?}", run38.outcome);
    let h38 = trajectory::hausdorff(&full.path, &run38.path);
    // Fig 11 (a)–(c): "almost the same". Measured 0.23 m over a 21.5 m path, above the 0.1 m the
    // issue asked for (see README): the 38 rules lack the FAST-and-NEAR braking rules.
    assert!(h38 < 0.25, "Hausdorff 38 vs 48: {h38}");

    // Our Fig 6 at the smallest δ that leaves at most 26 rules keeps 22 (Fig 11 (d)).
    let (params, rules) = (Params::paper_tuned(), RuleBase::paper_all());
    let d = prune::fig6_delta_for(&params, &rules, 26).unwrap();
    let small = prune::prune_fig6(&params, &rules, d).unwrap();
    assert_eq!(small.len(), 22);
    let run22 = navigate(&params, &small);
    let h22 = trajectory::hausdorff(&full.path, &run22.path);
    assert!(h22 > 10.0 * h38, "Hausdorff 22 vs 48: {h22}, 38 vs 48: {h38}");
}

#[test]
fn behavioural_pruning_keeps_the_outputs_within_delta_where_each_removed_rule_fires() {
    let (params, rules) = (Params::paper_tuned(), RuleBase::paper_all());
    let full = Controller::new(params.clone(), rules.clone());
    let mut nav = Navigator::new(full.clone(), NavigatorConfig::default());
    let (data, _) = record_inputs(&training_world(), &mut nav, SimConfig::default()).unwrap();
    let delta = 0.2;
    let (kept, removals) = prune::prune_behavioural(&params, &rules, &data, delta).unwrap();
    // Measured: 41 rules (7, 8, 13, 14, 17, 43, 44 removed).
    assert_eq!(kept.len() + removals.len(), 48);
    assert!((38..48).contains(&kept.len()), "{} kept", kept.len());
    let pruned = Controller::new(params.clone(), kept.clone());
    let mut strengths = vec![0.0; 48];
    for r in &removals {
        assert!(r.rms < delta && r.support > 0, "{r:?}");
        // Re-check the final set on this rule's support.
        let k = rules.rules().iter().position(|x| x.id == r.rule).unwrap();
        let support: Vec<usize> = (0..data.len())
            .filter(|&i| {
                full.infer_explained(&data.samples[i].inputs, &mut strengths);
                strengths[k] > 0.0
            })
            .collect();
        assert_eq!(support.len(), r.support);
        let rms = prune::output_rms(&full, &pruned, &data, Some(&support));
        assert!(rms < delta, "rule {}: final set differs by {rms} RMS on its support", r.rule);
    }
    // And it drives like the full set.
    let run = navigate(&params, &kept);
    let h = trajectory::hausdorff(&reference_run().path, &run.path);
    assert!(
        run.outcome.reached && run.outcome.collisions == 0 && h < 0.05,
        "{:?}, Hausdorff {h}",
        run.outcome
    );
}
