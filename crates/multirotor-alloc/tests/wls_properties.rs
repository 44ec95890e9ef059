//! What follows from the WLS problem's definition: the solution is inside the box and
//! satisfies the KKT conditions; warm and cold starts agree; inputs with `lower = upper`
//! are pinned; the `γ` rule and the weights are validated.
#![allow(clippy::indexing_slicing, clippy::unwrap_used, clippy::expect_used)]

use multirotor_alloc::wls::{WlsProblem, WlsState};
use proptest::prelude::*;

#[derive(Debug, Clone)]
struct Setup {
    columns: Vec<[f64; 4]>,
    wv: [f64; 4],
    wu: Vec<f64>,
    u_pref: Vec<f64>,
}

/// `∇` of the cost (halved) in f64, computed from the definition.
fn gradient(s: &Setup, p: &WlsProblem, v: &[f64; 4], u: &[f64]) -> Vec<f64> {
    let residual: Vec<f64> = (0..4)
        .map(|r| s.columns.iter().zip(u).map(|(c, x)| c[r] * x).sum::<f64>() - v[r])
        .collect();
    (0..s.columns.len())
        .map(|i| {
            let data: f64 = (0..4)
                .map(|r| s.wv[r] * s.wv[r] * s.columns[i][r] * residual[r])
                .sum();
            let g = p.gamma();
            data + g * g * p.wu()[i] * p.wu()[i] * (u[i] - s.u_pref[i])
        })
        .collect()
}

fn assert_kkt(s: &Setup, p: &WlsProblem, v: &[f64; 4], lo: &[f64], hi: &[f64], u: &[f64]) {
    let g = gradient(s, p, v, u);
    let scale = g.iter().fold(0.0_f64, |m, x| m.max(x.abs())).max(1e-300);
    // Relative to the gradient of the data term at the box's widest point.
    let h_scale: f64 = s
        .columns
        .iter()
        .map(|c| (0..4).map(|r| (s.wv[r] * c[r]).powi(2)).sum::<f64>())
        .fold(0.0, f64::max);
    let u_scale = lo.iter().chain(hi).fold(0.0_f64, |m, x| m.max(x.abs()));
    let tol = 1e-8 * h_scale * u_scale.max(1e-300);
    for i in 0..u.len() {
        assert!(u[i] >= lo[i] && u[i] <= hi[i], "u[{i}] = {} outside", u[i]);
        let at_lo = u[i] <= lo[i];
        let at_hi = u[i] >= hi[i];
        if lo[i] == hi[i] {
            continue;
        }
        if at_lo {
            assert!(
                g[i] >= -tol,
                "lower bound {i}: gradient {} (scale {scale:e})",
                g[i]
            );
        } else if at_hi {
            assert!(g[i] <= tol, "upper bound {i}: gradient {}", g[i]);
        } else {
            assert!(
                g[i].abs() <= tol,
                "free {i}: gradient {} (tol {tol:e})",
                g[i]
            );
        }
    }
}

fn setup_strategy() -> impl Strategy<Value = (Setup, [f64; 4], Vec<f64>, Vec<f64>)> {
    (4usize..=8).prop_flat_map(|n| {
        (
            prop::collection::vec(prop::array::uniform4(-2.0..2.0f64), n),
            prop::array::uniform4(0.1..30.0f64),
            prop::collection::vec(0.5..3.0f64, n),
            prop::collection::vec(0.0..1.0f64, n),
            prop::array::uniform4(-6.0..6.0f64),
            prop::collection::vec((0.0..0.4f64, 0.6..1.0f64), n),
        )
            .prop_map(|(mut columns, wv, wu, u_pref, v, bounds)| {
                for c in &mut columns {
                    c[0] = c[0].abs() + 0.5;
                }
                let (lo, hi) = bounds.into_iter().unzip();
                (
                    Setup {
                        columns,
                        wv,
                        wu,
                        u_pref,
                    },
                    v,
                    lo,
                    hi,
                )
            })
    })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(300))]

    #[test]
    fn solution_is_feasible_and_optimal((s, v, lo, hi) in setup_strategy()) {
        let p = WlsProblem::new(&s.columns, s.wv, &s.wu, &s.u_pref, None, 100).unwrap();
        let mut state = WlsState::cold(&vec![0.5; s.columns.len()]);
        let out = p.solve(&v, &lo, &hi, &mut state).unwrap();
        prop_assert!(out.converged);
        assert_kkt(&s, &p, &v, &lo, &hi, &state.u[..s.columns.len()]);
    }

    #[test]
    fn warm_start_reaches_the_cold_answer((s, v, lo, hi) in setup_strategy(), v2 in prop::array::uniform4(-6.0..6.0f64)) {
        let n = s.columns.len();
        let p = WlsProblem::new(&s.columns, s.wv, &s.wu, &s.u_pref, None, 100).unwrap();
        let mut warm = WlsState::cold(&vec![0.5; n]);
        p.solve(&v2, &lo, &hi, &mut warm).unwrap();
        p.solve(&v, &lo, &hi, &mut warm).unwrap();
        let mut cold = WlsState::cold(&vec![0.5; n]);
        p.solve(&v, &lo, &hi, &mut cold).unwrap();
        // Strictly convex: one optimum.
        for i in 0..n {
            prop_assert!((warm.u[i] - cold.u[i]).abs() <= 1e-7, "{:?} vs {:?}", warm.u, cold.u);
        }
    }
}

fn quad() -> Setup {
    let (k, l, d) = (1.0, 0.2, 0.05);
    Setup {
        columns: vec![
            [k, -l * k, l * k, d],
            [k, l * k, -l * k, d],
            [k, l * k, l * k, -d],
            [k, -l * k, -l * k, -d],
        ],
        wv: [10.0, 3.0, 3.0, 1.0],
        wu: vec![1.0; 4],
        u_pref: vec![0.0; 4],
    }
}

#[test]
fn a_producible_command_is_met_as_the_regulariser_vanishes() {
    // The regulariser biases direction k by about γ² / (γ² + σ_k): with the default γ that
    // is 10 % on this quadrotor's weak yaw axis, with γ = 1e-5 it is 1e-8.
    let s = quad();
    let p = WlsProblem::new(&s.columns, s.wv, &s.wu, &s.u_pref, Some(1e-5), 100).unwrap();
    let v = [2.0, 0.05, -0.02, 0.01];
    let mut state = WlsState::cold(&[0.5; 4]);
    p.solve(&v, &[0.0; 4], &[1.0; 4], &mut state).unwrap();
    for r in 0..4 {
        let w: f64 = s.columns.iter().zip(&state.u).map(|(c, x)| c[r] * x).sum();
        assert!(
            (w - v[r]).abs() <= 1e-6 * v[r].abs(),
            "row {r}: {w} vs {}",
            v[r]
        );
    }
}

#[test]
fn pinned_inputs_stay_pinned_and_the_rest_is_optimal() {
    let s = quad();
    let p = WlsProblem::new(&s.columns, s.wv, &s.wu, &s.u_pref, None, 100).unwrap();
    let (lo, hi) = ([0.0, 0.3, 0.0, 0.0], [1.0, 0.3, 1.0, 1.0]);
    let v = [3.5, 0.2, 0.1, 0.05];
    let mut state = WlsState::cold(&[0.5; 4]);
    let out = p.solve(&v, &lo, &hi, &mut state).unwrap();
    assert!(out.converged && out.iterations < 10, "{out:?}");
    assert_eq!(state.u[1], 0.3);
    assert_kkt(&s, &p, &v, &lo, &hi, &state.u[..4]);
}

#[test]
fn iteration_limit_is_reported_with_a_feasible_iterate() {
    let s = quad();
    let p = WlsProblem::new(&s.columns, s.wv, &s.wu, &s.u_pref, None, 1).unwrap();
    let mut state = WlsState::cold(&[0.5; 4]);
    let out = p
        .solve(&[10.0, 1.0, -1.0, 0.5], &[0.0; 4], &[1.0; 4], &mut state)
        .unwrap();
    assert!(!out.converged);
    assert!(state.u[..4].iter().all(|x| (0.0..=1.0).contains(x)));
}

#[test]
fn settings_are_validated_and_named() {
    let s = quad();
    let new = |wv: [f64; 4], wu: &[f64], pref: &[f64], gamma, it| {
        WlsProblem::new(&s.columns, wv, wu, pref, gamma, it)
            .map(|_| ())
            .map_err(|e| e.to_string())
    };
    let ok = [1.0; 4];
    let err = |r: Result<(), String>| r.unwrap_err();
    assert!(err(new([1.0, 0.0, 1.0, 1.0], &ok, &ok, None, 10)).contains("wv[1] = 0"));
    assert!(err(new(ok, &[1.0, f64::NAN, 1.0, 1.0], &ok, None, 10)).contains("wu[1] = NaN"));
    assert!(err(new(ok, &[1.0, -1.0, 1.0, 1.0], &ok, None, 10)).contains("wu[1] = -1"));
    assert!(err(new(ok, &ok, &[0.0, f64::INFINITY, 0.0, 0.0], None, 10)).contains("u_pref[1]"));
    assert!(err(new(ok, &ok, &ok, Some(0.0), 10)).contains("gamma = 0"));
    assert!(err(new(ok, &ok, &ok, None, 0)).contains("max_iter"));
    assert!(err(new(ok, &[1.0; 3], &ok, None, 10)).contains("wu has length 3"));
    assert!(new(ok, &ok, &ok, Some(0.1), 10).is_ok());
}

#[test]
fn wu_is_normalised_by_its_minimum() {
    let s = quad();
    let p = WlsProblem::new(&s.columns, s.wv, &[2.0, 4.0, 8.0, 2.0], &s.u_pref, None, 10).unwrap();
    assert_eq!(p.wu(), &[1.0, 2.0, 4.0, 1.0]);
}
