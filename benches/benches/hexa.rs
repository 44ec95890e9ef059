//! WCA and CCA against the peers a user would otherwise pick, on the Table 1 vehicle.

use alloc_benches::{hexa_commands, PinvClip, Wls};
use criterion::measurement::WallTime;
use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use std::hint::black_box;
use wca_core::{Allocator, BatchOutput, Cca, Hexacopter, Wca, WcaMode};

const YAW_RESERVE: f64 = 0.05;
const ROUND: usize = 1024;

fn single(c: &mut Criterion) {
    let hexa = Hexacopter::ducard_hua_2023();
    let commands = hexa_commands(&hexa, ROUND, 1);
    let mut g = c.benchmark_group("hexa/single");
    g.throughput(Throughput::Elements(ROUND as u64));
    fn run<A: Allocator>(
        g: &mut criterion::BenchmarkGroup<'_, WallTime>,
        name: &str,
        a: &A,
        commands: &[[f64; 4]],
    ) {
        g.bench_function(name, |b| {
            b.iter(|| {
                for v in commands {
                    black_box(a.allocate(black_box(*v)).ok());
                }
            })
        });
    }
    let wca = Wca::new(hexa, YAW_RESERVE, WcaMode::Interpolated).unwrap();
    run(&mut g, "wca-interpolated", &wca, &commands);
    run(
        &mut g,
        "wca-edge",
        &Wca::new(hexa, YAW_RESERVE, WcaMode::Edge).unwrap(),
        &commands,
    );
    run(&mut g, "cca", &Cca::new(hexa), &commands);
    let pinv = PinvClip::new(&hexa);
    g.bench_function("nalgebra-pinv-clip", |b| {
        b.iter(|| {
            for v in &commands {
                black_box(pinv.allocate(black_box(v)));
            }
        })
    });
    let mut wls = Wls::new(&hexa);
    g.bench_function("wls-alloc", |b| {
        b.iter(|| {
            for v in &commands {
                black_box(wls.allocate(black_box(v)));
            }
        })
    });
    g.finish();
}

/// One WCA call on commands inside the CCA hexagon, between the two hexagons, on the WCA
/// hexagon's edge and far outside it (with thrust and yaw beyond range): branch-free laws
/// take the same time in every region.
fn regions(c: &mut Criterion) {
    let hexa = Hexacopter::ducard_hua_2023();
    let wca = Wca::new(hexa, YAW_RESERVE, WcaMode::Interpolated).unwrap();
    let mut g = c.benchmark_group("hexa/regions");
    g.throughput(Throughput::Elements(ROUND as u64));
    let thrust = 30.0;
    let r = wca_core::reachable(&hexa, thrust, YAW_RESERVE).unwrap();
    // Points at a fraction of the hexagons' size along directions spread over the circle.
    let at = |scale: f64, t: f64, yaw: f64| -> Vec<[f64; 4]> {
        (0..ROUND)
            .map(|i| {
                let angle = i as f64 * 2.399_963; // golden angle: every direction once
                let (l, m) = (angle.cos() * r.wca_l_max, angle.sin() * r.wca_m_max);
                [t, scale * l, scale * m, yaw]
            })
            .collect()
    };
    let cca_scale = 0.5 * r.cca_l_max / r.wca_l_max;
    for (name, commands) in [
        ("inside-cca", at(cca_scale, thrust, 0.01)),
        ("between", at(0.95, thrust, 0.01)),
        ("outside", at(1e6, 1e3, 5.0)),
    ] {
        g.bench_function(name, |b| {
            b.iter(|| {
                for v in &commands {
                    black_box(wca.allocate(black_box(*v)).ok());
                }
            })
        });
    }
    g.finish();
}

struct Buffers {
    omega: Vec<[f64; 6]>,
    omega_sq: Vec<[f64; 6]>,
    achieved: Vec<[f64; 4]>,
    weights: Vec<[f64; 3]>,
    /// `thrust_limited`, `torque_limited`, `yaw_limited`, `saturated`.
    flags: [Vec<bool>; 4],
}

impl Buffers {
    fn new(k: usize) -> Self {
        Self {
            omega: vec![[0.0; 6]; k],
            omega_sq: vec![[0.0; 6]; k],
            achieved: vec![[0.0; 4]; k],
            weights: vec![[0.0; 3]; k],
            flags: std::array::from_fn(|_| vec![false; k]),
        }
    }
    fn out(&mut self) -> BatchOutput<'_> {
        let [t, q, y, s] = &mut self.flags;
        BatchOutput::all(
            &mut self.omega,
            &mut self.omega_sq,
            &mut self.achieved,
            &mut self.weights,
            [t, q, y, s],
        )
    }
}

fn batch(c: &mut Criterion) {
    let hexa = Hexacopter::ducard_hua_2023();
    let wca = Wca::new(hexa, YAW_RESERVE, WcaMode::Interpolated).unwrap();
    let mut g = c.benchmark_group("hexa/batch");
    g.sample_size(10);
    for k in [1_000, 4_000, 16_000, 64_000, 256_000, 1_000_000] {
        let commands = hexa_commands(&hexa, k, 2);
        let mut buffers = Buffers::new(k);
        g.throughput(Throughput::Elements(k as u64));
        g.bench_function(format!("wca/{k}"), |b| {
            b.iter(|| wca.allocate_batch(&commands, buffers.out()).unwrap())
        });
        g.bench_function(format!("wca-parallel/{k}"), |b| {
            b.iter(|| {
                wca_core::allocate_batch_parallel(&wca, &commands, buffers.out(), 1 << 13).unwrap()
            })
        });
    }
    g.finish();
}

criterion_group!(benches, single, regions, batch);
criterion_main!(benches);
