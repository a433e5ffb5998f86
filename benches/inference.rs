//! One inference with all 48 rules, single and batched.

use std::hint::black_box;

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use neurofuzzy_nav::fuzzy::{Accelerations, Controller, Inputs};

fn inputs(n: usize) -> Vec<Inputs> {
    (0..n)
        .map(|i| {
            let t = i as f64 / n as f64;
            Inputs {
                d_left: 0.1 + 2.5 * t,
                d_front: 2.6 - 2.5 * t,
                d_right: 0.3 + (7.0 * t).fract() * 2.0,
                target_bearing: (t - 0.5) * 6.0,
                speed: 0.15 * (3.0 * t).fract(),
            }
        })
        .collect()
}

fn bench(c: &mut Criterion) {
    let controller = Controller::default();
    let data = inputs(1024);
    let mut g = c.benchmark_group("infer");
    g.throughput(Throughput::Elements(1));
    let mut i = 0;
    g.bench_function("single_48_rules", |b| {
        b.iter(|| {
            i = (i + 1) & 1023;
            controller.infer(black_box(&data[i]))
        })
    });
    let mut q = [0.0; 48];
    g.bench_function("single_48_rules_with_strengths", |b| {
        b.iter(|| {
            i = (i + 1) & 1023;
            controller.infer_explained(black_box(&data[i]), &mut q)
        })
    });
    g.throughput(Throughput::Elements(data.len() as u64));
    let mut out = vec![Accelerations::default(); data.len()];
    g.bench_function("batch_1024", |b| b.iter(|| controller.infer_batch(black_box(&data), &mut out)));
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
