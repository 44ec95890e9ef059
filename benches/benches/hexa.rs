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

struct Buffers {
    omega: Vec<[f64; 6]>,
    omega_sq: Vec<[f64; 6]>,
    achieved: Vec<[f64; 4]>,
    weights: Vec<[f64; 3]>,
    saturated: Vec<bool>,
}

impl Buffers {
    fn new(k: usize) -> Self {
        Self {
            omega: vec![[0.0; 6]; k],
            omega_sq: vec![[0.0; 6]; k],
            achieved: vec![[0.0; 4]; k],
            weights: vec![[0.0; 3]; k],
            saturated: vec![false; k],
        }
    }
    fn out(&mut self) -> BatchOutput<'_> {
        BatchOutput {
            omega: &mut self.omega,
            omega_sq: &mut self.omega_sq,
            achieved: &mut self.achieved,
            weights: &mut self.weights,
            saturated: &mut self.saturated,
        }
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

criterion_group!(benches, single, batch);
criterion_main!(benches);
