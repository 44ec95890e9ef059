//! The general multirotor methods on the same commands, one call each: SequentialDesaturation
//! and PriorityMixer against PseudoInverse (the baseline), on a quad × and on the Table 1
//! hexacopter.

use criterion::measurement::WallTime;
use criterion::{criterion_group, criterion_main, BenchmarkGroup, Criterion, Throughput};
use multirotor_alloc::{
    Airmode, Allocate, Allocation, Frame, Multirotor, PriorityMixer, PseudoInverse,
    SequentialDesaturation,
};
use std::hint::black_box;
use wca_core::Hexacopter;

const ROUND: usize = 1024;

/// Commands spread over and beyond the vehicle's reach (about a third saturate), fixed seed.
fn commands(veh: &Multirotor) -> Vec<[f64; 4]> {
    let mut state = 0x853c_49e6_748f_ea9bu64;
    let mut next = move || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        (state >> 11) as f64 / (1u64 << 53) as f64
    };
    let r = veh.reach();
    (0..ROUND)
        .map(|_| {
            [
                (0.1 + 0.8 * next()) * r[0],
                (next() - 0.5) * 0.6 * r[1],
                (next() - 0.5) * 0.6 * r[2],
                (next() - 0.5) * 0.6 * r[3],
            ]
        })
        .collect()
}

fn run(g: &mut BenchmarkGroup<'_, WallTime>, name: &str, a: &mut dyn Allocate, v: &[[f64; 4]]) {
    let mut out = Allocation::default();
    g.bench_function(name, |b| {
        b.iter(|| {
            for c in v {
                black_box(a.allocate(black_box(*c), None, &mut out).ok());
            }
        })
    });
}

fn vehicle(c: &mut Criterion, label: &str, veh: &Multirotor) {
    let v = commands(veh);
    let mut g = c.benchmark_group(format!("multirotor/{label}"));
    g.throughput(Throughput::Elements(ROUND as u64));
    run(&mut g, "pseudo-inverse", &mut PseudoInverse::new(veh), &v);
    for (name, airmode) in [
        ("sequential-desaturation", Airmode::Disabled),
        ("sequential-desaturation-rpy", Airmode::RollPitchYaw),
    ] {
        run(
            &mut g,
            name,
            &mut SequentialDesaturation::new(veh, airmode),
            &v,
        );
    }
    if let Ok(mut pm) = PriorityMixer::new(veh, 0.2, 0.5) {
        run(&mut g, "priority-mixer", &mut pm, &v);
    }
    g.finish();
}

fn methods(c: &mut Criterion) {
    if let Ok(quad) = Multirotor::preset(Frame::QuadX, 0.25, 1e-5, 2e-7, 100.0, 900.0) {
        vehicle(c, "quad_x", &quad);
    }
    let hexa = Multirotor::from_hexacopter(&Hexacopter::ducard_hua_2023());
    vehicle(c, "hexa", &hexa);
}

criterion_group!(benches, methods);
criterion_main!(benches);
