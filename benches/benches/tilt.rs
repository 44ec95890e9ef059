//! The vectoring-rotor allocators over rotor counts and thrust sets.

use alloc_benches::tilt_wrenches;
use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use std::hint::black_box;
use tilt_qp::{
    ThrustSet, TiltAllocate, TiltAllocation, TiltAllocator, TiltPseudoInverse, TiltRelaxed,
    TiltRotorVehicle, TiltSettings,
};

const ROUND: usize = 64;

fn vehicle(n: usize) -> TiltRotorVehicle {
    TiltRotorVehicle::regular(
        n,
        0.25,
        2.5e-5,
        5e-7,
        100.0,
        500.0,
        core::f64::consts::FRAC_PI_3,
    )
    .unwrap()
}

fn run(
    g: &mut criterion::BenchmarkGroup<'_, criterion::measurement::WallTime>,
    name: String,
    a: &mut dyn TiltAllocate,
    wrenches: &[[f64; 6]],
) {
    let mut out = TiltAllocation::new(a.vehicle().len());
    g.bench_function(name, |b| {
        b.iter(|| {
            for u in wrenches {
                a.allocate_into(black_box(u), &mut out).unwrap();
                black_box(&out);
            }
        })
    });
}

fn tilt(c: &mut Criterion) {
    let mut g = c.benchmark_group("tilt");
    g.sample_size(20);
    g.throughput(Throughput::Elements(ROUND as u64));
    for n in [4, 6, 8, 12, 16] {
        let v = vehicle(n);
        for producible in [true, false] {
            let wrenches = tilt_wrenches(&v, ROUND, producible, n as u64);
            let kind = if producible {
                "producible"
            } else {
                "saturating"
            };
            let sets = [
                ("soc".to_string(), ThrustSet::Soc),
                ("polytope4".into(), ThrustSet::Polytope { facets: 4 }),
                ("polytope8".into(), ThrustSet::Polytope { facets: 8 }),
                ("polytope16".into(), ThrustSet::Polytope { facets: 16 }),
            ];
            for (name, set) in sets {
                let settings = TiltSettings::default().with_thrust_set(set);
                let mut a = TiltAllocator::new(v.clone(), settings.clone()).unwrap();
                run(&mut g, format!("{name}/n{n}/{kind}"), &mut a, &wrenches);
                if set == ThrustSet::Soc {
                    let mut qp_only = TiltAllocator::new(
                        v.clone(),
                        TiltSettings {
                            shortcut: false,
                            ..settings
                        },
                    )
                    .unwrap();
                    run(
                        &mut g,
                        format!("soc-no-shortcut/n{n}/{kind}"),
                        &mut qp_only,
                        &wrenches,
                    );
                }
            }
            run(
                &mut g,
                format!("pseudo-inverse/n{n}/{kind}"),
                &mut TiltPseudoInverse::new(v.clone()),
                &wrenches,
            );
            let mut relaxed = TiltRelaxed::new(v.clone(), TiltSettings::default()).unwrap();
            run(
                &mut g,
                format!("relaxed/n{n}/{kind}"),
                &mut relaxed,
                &wrenches,
            );
        }
    }
    g.finish();
}

criterion_group!(benches, tilt);
criterion_main!(benches);
