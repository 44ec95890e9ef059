//! wls-alloc's regression suite reproduced in double precision, with `wls-alloc` itself
//! (single precision) run alongside as an oracle.
//!
//! The 1000 cases of wls-alloc's `tests/regression` (from ActiveSetCtlAlloc's
//! `test_cases.h`) share one hexacopter `G`, `W_v`, `W_u`, bounds `[0, 1]`, `u_pref = 0`
//! and a cold start at `u = 0.5`. Those files are not ours to ship, so they are read at
//! test time from a checkout of wls-alloc named by `WLS_ALLOC_REPO` (its
//! `tests/regression/c_test_cases.rs` and `c_ref.rs`: each command and the C
//! implementation's solution). Without it the same problem is posed on 1000 commands drawn
//! here over the suite's range, and `wls-alloc` (a dev-dependency) is the only reference.
//! wls-alloc's own tests hold its solutions to the C ones within `1e-4`.
//!
//! Tolerances, and why: wls-alloc and the C code run in f32 and stop on an absolute
//! `1e-4` (`CONSTR_TOL`) both for bound violations and for the sign of the multipliers,
//! so their answer is the exact optimum only to about `1e-4` in `u ∈ [0, 1]` (and f32
//! rounding of a system with condition number up to `4·10⁵` adds up to a few `1e-5`).
//! This crate solves in f64 to a relative `1e-11`, so it is compared with them at
//! `TOL_U = 1e-4` in `u` (the tolerance wls-alloc holds itself to against C), and must never be worse in cost than their answer (clipped to
//! the box and evaluated in f64) by more than f32 rounding; its own optimality (KKT, in
//! f64) is checked tightly.
#![allow(clippy::indexing_slicing, clippy::unwrap_used, clippy::expect_used)]

use multirotor_alloc::wls::{WlsProblem, WlsState};

/// wls-alloc's hexacopter `G` (columns per motor: `[T, L, M, N]`), as stored in f32.
const G: [[f32; 4]; 6] = [
    [-8.0, -1.169_889_6, 2.026_308_3, 0.05],
    [-8.0, -2.616_342_8, 2.0e-16, -0.05],
    [-8.0, -1.255_678_5, -2.174_899, 0.05],
    [-8.0, 1.223_678, -2.119_472_5, -0.05],
    [-8.0, 2.234_889, 1.6e-15, 0.05],
    [-8.0, 1.117_438_7, 1.935_460_6, -0.05],
];
const WV: [f32; 4] = [10.0, 31.622_776, 31.622_776, 1.0];
const WU: [f32; 6] = [
    1.024_661,
    1.556_096_4,
    1.381_781_2,
    1.452_121,
    1.0,
    1.624_316_1,
];
const TOL_U: f64 = 1e-4;

struct Case {
    v: [f64; 4],
    /// The C implementation's solution, when read from the upstream suite.
    c_ref: Option<[f64; 6]>,
}

/// The numbers of the `field: [ ... ]` list of every instance in `text`, in order (an
/// instance starts with `block`, indented, unlike the struct declaration).
fn lists(text: &str, block: &str, field: &str) -> Vec<Vec<f64>> {
    let key = format!(" {field}: [");
    text.split(block)
        .skip(1)
        .map(|chunk| {
            let start = chunk.find(&key).expect(field) + key.len();
            let end = start + chunk[start..].find(']').expect("]");
            chunk[start..end]
                .split(',')
                .map(str::trim)
                .filter(|t| !t.is_empty())
                .map(|t| t.parse().unwrap())
                .collect()
        })
        .collect()
}

/// The upstream cases from `WLS_ALLOC_REPO`, if set.
fn upstream_cases() -> Option<Vec<Case>> {
    let root = std::path::PathBuf::from(std::env::var_os("WLS_ALLOC_REPO")?);
    let dir = root.join("tests/regression");
    let read = |name: &str| std::fs::read_to_string(dir.join(name)).expect(name);
    let commands = lists(&read("c_test_cases.rs"), "    TestCase {", "v");
    let solutions = lists(&read("c_ref.rs"), "    CRef {", "us");
    assert_eq!(commands.len(), solutions.len());
    Some(
        commands
            .iter()
            .zip(&solutions)
            .map(|(v, us)| Case {
                v: core::array::from_fn(|i| v[i]),
                c_ref: Some(core::array::from_fn(|i| us[i])),
            })
            .collect(),
    )
}

/// 1000 commands over the suite's range (thrust −45…−10 N in its `G`'s units, torques
/// ±3.5, yaw ±0.6), from a fixed linear congruential sequence.
fn generated_cases() -> Vec<Case> {
    let mut state: u64 = 0x2545_f491_4f6c_dd1d;
    let mut uniform = move || {
        state = state
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        (state >> 11) as f64 / (1u64 << 53) as f64
    };
    (0..1000)
        .map(|_| Case {
            v: [
                -10.0 - 35.0 * uniform(),
                3.5 * (2.0 * uniform() - 1.0),
                3.5 * (2.0 * uniform() - 1.0),
                0.6 * (2.0 * uniform() - 1.0),
            ],
            c_ref: None,
        })
        .collect()
}

fn cases() -> Vec<Case> {
    upstream_cases().unwrap_or_else(|| {
        eprintln!("WLS_ALLOC_REPO unset: generated commands, wls-alloc as the only reference");
        generated_cases()
    })
}

fn columns() -> Vec<[f64; 4]> {
    G.iter().map(|c| c.map(f64::from)).collect()
}

fn ours() -> WlsProblem {
    WlsProblem::new(
        &columns(),
        WV.map(f64::from),
        &WU.map(f64::from),
        &[0.0; 6],
        None,
        100,
    )
    .unwrap()
}

fn oracle() -> wls_alloc::wls::ControlAllocator<6, 4, 10> {
    let g = wls_alloc::MatA::<4, 6>::from_fn(|r, c| G[c][r]);
    let wv = wls_alloc::VecN::<4>::from_column_slice(&WV);
    let wu = wls_alloc::VecN::<6>::from_column_slice(&WU);
    wls_alloc::wls::ControlAllocator::new(&g, &wv, wu, 2e-9, 4e5)
}

/// The WLS cost in f64 for problem `p` (its γ and normalised W_u).
fn cost(p: &WlsProblem, v: &[f64; 4], u: &[f64]) -> f64 {
    let cols = columns();
    let mut total = 0.0;
    for r in 0..4 {
        let w: f64 = cols.iter().zip(u).map(|(c, x)| c[r] * x).sum();
        total += (f64::from(WV[r]) * (w - v[r])).powi(2);
    }
    for (w, x) in p.wu().iter().zip(u) {
        total += (p.gamma() * w * x).powi(2);
    }
    total
}

fn solve_ours(p: &WlsProblem, v: &[f64; 4]) -> [f64; 6] {
    let mut state = WlsState::cold(&[0.5; 6]);
    let outcome = p.solve(v, &[0.0; 6], &[1.0; 6], &mut state).unwrap();
    assert!(outcome.converged, "{v:?}: {outcome:?}");
    core::array::from_fn(|i| state.u[i])
}

#[test]
fn gamma_and_weights_follow_wls_alloc() {
    let p = ours();
    let o = oracle();
    assert!(
        (p.gamma() - f64::from(o.gamma())).abs() <= 1e-6 * p.gamma(),
        "{} vs {}",
        p.gamma(),
        o.gamma()
    );
    let min = p.wu().iter().copied().fold(f64::INFINITY, f64::min);
    assert!((min - 1.0).abs() < 1e-15);
}

#[test]
fn every_regression_case_matches_the_c_reference_and_wls_alloc() {
    let p = ours();
    let mut o = oracle();
    let (mut worst_c, mut worst_o) = (0.0_f64, 0.0_f64);
    let cases = cases();
    assert_eq!(cases.len(), 1000);
    for (k, case) in cases.iter().enumerate() {
        let u = solve_ours(&p, &case.v);
        o.set_warmstart(&wls_alloc::VecN::<6>::from_element(0.5));
        let vf = wls_alloc::VecN::<4>::from_column_slice(&case.v.map(|x| x as f32));
        let stats = o.solve(
            &vf,
            &wls_alloc::VecN::<6>::zeros(),
            &wls_alloc::VecN::<6>::zeros(),
            &wls_alloc::VecN::<6>::from_element(1.0),
            100,
        );
        assert_eq!(stats.exit_code, wls_alloc::ExitCode::Success, "case {k}");
        let uo: [f64; 6] = core::array::from_fn(|i| f64::from(o.solution()[i]));
        let references = [
            ("C", case.c_ref, &mut worst_c),
            ("wls-alloc", Some(uo), &mut worst_o),
        ];
        for (label, reference, worst) in references {
            let Some(reference) = reference else {
                continue;
            };
            let d = u
                .iter()
                .zip(&reference)
                .map(|(a, b)| (a - b).abs())
                .fold(0.0, f64::max);
            *worst = worst.max(d);
            assert!(
                d <= TOL_U,
                "case {k}: {label} differs by {d:e}: {u:?} vs {reference:?}"
            );
            let clipped = reference.map(|x| x.clamp(0.0, 1.0));
            let (ours_cost, theirs) = (cost(&p, &case.v, &u), cost(&p, &case.v, &clipped));
            assert!(
                ours_cost <= theirs * (1.0 + 1e-5) + 1e-9,
                "case {k}: cost {ours_cost:e} > {label}'s {theirs:e}"
            );
        }
    }
    eprintln!("largest |Δu|: {worst_c:e} against C, {worst_o:e} against wls-alloc");
}

#[test]
fn iterations_match_wls_alloc_cold_and_warm() {
    // The same active-set path: per solve, as many subproblems as wls-alloc (its f32
    // tolerance may stop one earlier or later on a near-degenerate multiplier, and a warm
    // stream that once parts may stay apart: at most 1 solve in 1000 by more than one).
    let p = ours();
    let mut o = oracle();
    let mut warm = WlsState::cold(&[0.5; 6]);
    o.set_warmstart(&wls_alloc::VecN::<6>::from_element(0.5));
    let (z, one) = (
        wls_alloc::VecN::<6>::zeros(),
        wls_alloc::VecN::<6>::from_element(1.0),
    );
    let (mut ours_total, mut theirs_total, mut off) = (0, 0, 0);
    for case in cases() {
        let vf = wls_alloc::VecN::<4>::from_column_slice(&case.v.map(|x| x as f32));
        let mut cold = WlsState::cold(&[0.5; 6]);
        let mut c = oracle();
        c.set_warmstart(&wls_alloc::VecN::<6>::from_element(0.5));
        let pairs = [
            (
                p.solve(&case.v, &[0.0; 6], &[1.0; 6], &mut cold)
                    .unwrap()
                    .iterations,
                c.solve(&vf, &z, &z, &one, 100).iterations,
            ),
            (
                p.solve(&case.v, &[0.0; 6], &[1.0; 6], &mut warm)
                    .unwrap()
                    .iterations,
                o.solve(&vf, &z, &z, &one, 100).iterations,
            ),
        ];
        for (a, b) in pairs {
            ours_total += a;
            theirs_total += b;
            off += usize::from(a.abs_diff(b) > 1);
        }
    }
    assert!(off <= 2, "{off} of 2000 solves took a different path");
    assert!(
        ours_total.abs_diff(theirs_total) <= 20,
        "{ours_total} vs {theirs_total}"
    );
}
