//! `WLS` against the `wls-alloc` crate on wls-alloc's own benchmark problem (its
//! `benches/solver.rs`, `hex_6x4`: cold start at `u = 0.5`, `imax = 100`) and on a warm
//! stream of 1000 commands over its regression suite's range; `Prioritized` against one Clarabel solve of its
//! roll/pitch program on the Table 1 hexacopter.

use alloc_benches::{hexa_commands, OneClarabelSolve};
use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use multirotor_alloc::wls::{WlsProblem, WlsState};
use multirotor_alloc::{Allocate, Allocation, Multirotor, Prioritized, Wls};
use std::hint::black_box;
use wca_core::Hexacopter;

/// wls-alloc's `HEX_JG` (columns `[T, L, M, N]` per motor), `W_v`, `W_u` and command.
const G: [[f32; 4]; 6] = [
    [-8.0, -1.169_889_6, 2.026_308_3, 0.05],
    [-8.0, -2.616_343, 0.0, -0.05],
    [-8.0, -1.255_678_5, -2.174_899, 0.05],
    [-8.0, 1.223_678, -2.119_472_5, -0.05],
    [-8.0, 2.234_889, 0.0, 0.05],
    [-8.0, 1.117_438_7, 1.935_460_6, -0.05],
];
const WV: [f32; 4] = [10.0, 31.622_776, 31.622_776, 1.0];
const WU: [f32; 6] = [
    1.024_661,
    1.556_096_5,
    1.381_781_2,
    1.452_120_9,
    1.0,
    1.624_316_1,
];
const V: [f32; 4] = [-17.588_512, 0.817_079, -0.943_119, -0.574_301];

/// 1000 commands over the range of wls-alloc's regression suite (thrust −45…−10 in its
/// `G`'s units, roll and pitch ±3.5, yaw ±0.6), from a fixed linear congruential sequence
/// (the suite's own file is not ours to ship; the timing needs only commands like its).
fn regression_commands() -> Vec<[f64; 4]> {
    let mut state: u64 = 0x2545_f491_4f6c_dd1d;
    let mut uniform = move || {
        state = state
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        (state >> 11) as f64 / (1u64 << 53) as f64
    };
    (0..1000)
        .map(|_| {
            [
                -10.0 - 35.0 * uniform(),
                3.5 * (2.0 * uniform() - 1.0),
                3.5 * (2.0 * uniform() - 1.0),
                0.6 * (2.0 * uniform() - 1.0),
            ]
        })
        .collect()
}

fn ours() -> WlsProblem {
    let columns: Vec<[f64; 4]> = G.iter().map(|c| c.map(f64::from)).collect();
    WlsProblem::new(
        &columns,
        WV.map(f64::from),
        &WU.map(f64::from),
        &[0.0; 6],
        None,
        100,
    )
    .unwrap()
}

fn wls(c: &mut Criterion) {
    use wls_alloc::{MatA, VecN};
    let g = MatA::<4, 6>::from_fn(|r, j| G[j][r]);
    let wv = VecN::<4>::from_column_slice(&WV);
    let mut wu = VecN::<6>::from_column_slice(&WU);
    let (a, gamma) = wls_alloc::raw::setup_a::<6, 4, 10>(&g, &wv, &mut wu, 2e-9, 4e5);
    let b = wls_alloc::raw::setup_b::<6, 4, 10>(
        &VecN::<4>::from_column_slice(&V),
        &VecN::<6>::zeros(),
        &wv,
        &wu,
        gamma,
    );
    let (lb, ub) = (VecN::<6>::zeros(), VecN::<6>::from_element(1.0));
    let problem = ours();
    let v = V.map(f64::from);

    let mut group = c.benchmark_group("wls/bench-problem");
    group.bench_function("wls-alloc", |bench| {
        bench.iter(|| {
            let mut us = VecN::<6>::from_element(0.5);
            let mut ws = [0i8; 6];
            wls_alloc::raw::solve::<6, 4, 10>(
                black_box(&a),
                black_box(&b),
                &lb,
                &ub,
                &mut us,
                &mut ws,
                100,
            );
            us
        })
    });
    group.bench_function("ours", |bench| {
        bench.iter(|| {
            let mut state = WlsState::cold(&[0.5; 6]);
            problem
                .solve(black_box(&v), &[0.0; 6], &[1.0; 6], &mut state)
                .ok();
            state
        })
    });
    group.finish();

    let commands = regression_commands();
    let mut group = c.benchmark_group("wls/regression-stream");
    group.throughput(Throughput::Elements(commands.len() as u64));
    let mut alloc = wls_alloc::wls::ControlAllocator::<6, 4, 10>::new(
        &g,
        &wv,
        VecN::<6>::from_column_slice(&WU),
        2e-9,
        4e5,
    );
    let single: Vec<VecN<4>> = commands
        .iter()
        .map(|v| VecN::<4>::from_column_slice(&v.map(|x| x as f32)))
        .collect();
    let zeros = VecN::<6>::zeros();
    group.bench_function("wls-alloc-warm", |bench| {
        bench.iter(|| {
            for v in &single {
                black_box(alloc.solve(black_box(v), &zeros, &lb, &ub, 100));
            }
        })
    });
    let mut state = WlsState::cold(&[0.5; 6]);
    group.bench_function("ours-warm", |bench| {
        bench.iter(|| {
            for v in &commands {
                black_box(
                    problem
                        .solve(black_box(v), &[0.0; 6], &[1.0; 6], &mut state)
                        .ok(),
                );
            }
        })
    });
    let rows: Vec<Vec<f64>> = (0..4)
        .map(|r| G.iter().map(|c| f64::from(c[r])).collect())
        .collect();
    let veh = Multirotor::new(
        [&rows[0], &rows[1], &rows[2], &rows[3]],
        &[0.0; 6],
        &[1.0; 6],
    )
    .unwrap();
    let mut law = Wls::new(
        &veh,
        WV.map(f64::from),
        &WU.map(f64::from),
        Some(&[0.0; 6]),
        None,
        100,
    )
    .unwrap();
    let mut out = Allocation::default();
    group.bench_function("ours-warm-via-allocate", |bench| {
        bench.iter(|| {
            for v in &commands {
                black_box(law.allocate(black_box(*v), None, &mut out).ok());
            }
        })
    });
    group.finish();
}

fn prioritized(c: &mut Criterion) {
    let hexa = Hexacopter::ducard_hua_2023();
    let veh = Multirotor::from_hexacopter(&hexa);
    // Only commands the pseudo-inverse cannot produce, so every call runs programs.
    let mut pinv = multirotor_alloc::PseudoInverse::new(&veh);
    let mut out = Allocation::default();
    let commands: Vec<[f64; 4]> = hexa_commands(&hexa, 4096, 7)
        .into_iter()
        .filter(|v| {
            pinv.allocate(*v, None, &mut out).unwrap();
            out.saturated
        })
        .take(128)
        .collect();
    let mut group = c.benchmark_group("prioritized/hexa-unproducible-by-pinv");
    group.throughput(Throughput::Elements(commands.len() as u64));
    let mut baseline = OneClarabelSolve::new(&veh);
    group.bench_function("one-clarabel-solve", |bench| {
        bench.iter(|| {
            for v in &commands {
                black_box(baseline.solve(black_box(v)));
            }
        })
    });
    group.bench_function("one-clarabel-solve-with-setup", |bench| {
        bench.iter(|| {
            for v in &commands {
                black_box(baseline.solve_fresh(black_box(v)));
            }
        })
    });
    let mut p = Prioritized::new(&veh).unwrap();
    group.bench_function("prioritized", |bench| {
        bench.iter(|| {
            for v in &commands {
                black_box(p.allocate(black_box(*v), None, &mut out).ok());
            }
        })
    });
    group.finish();
}

criterion_group!(benches, wls, prioritized);
criterion_main!(benches);
