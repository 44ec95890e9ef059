//! Per-call bounds on the rotors' speeds and tilts (rate limits, Lemmas 1–2 of the paper):
//! every method keeps its result inside them, producible commands within them are solved,
//! and the vehicle's own limits passed explicitly change nothing.

use multirotor_alloc::rate_bounds;
use proptest::prelude::*;
use tilt_qp::{
    check_rotor_bounds, RotorBounds, ThrustSet, TiltAllocate, TiltAllocation, TiltAllocator,
    TiltError, TiltPseudoInverse, TiltRelaxed, TiltRotorVehicle, TiltSettings, TiltStatus,
};

fn paper() -> TiltRotorVehicle {
    TiltRotorVehicle::nery_bezerra_santos().unwrap()
}

fn own(vehicle: &TiltRotorVehicle) -> Vec<RotorBounds> {
    vehicle.rotors().iter().map(RotorBounds::of).collect()
}

fn methods(vehicle: &TiltRotorVehicle, set: ThrustSet) -> Vec<Box<dyn TiltAllocate>> {
    let settings = TiltSettings::default().with_thrust_set(set);
    vec![
        Box::new(TiltAllocator::new(vehicle.clone(), settings.clone()).unwrap()),
        Box::new(TiltRelaxed::new(vehicle.clone(), settings).unwrap()),
        Box::new(TiltPseudoInverse::new(vehicle.clone())),
    ]
}

/// Sub-intervals of each rotor's limits from unit draws `(a, b, c, d)`: speed `[lo, hi]`
/// and tilt `[lo, hi]`, each the sorted pair of two points of the limits.
fn sub_intervals(vehicle: &TiltRotorVehicle, draws: &[[f64; 4]]) -> Vec<RotorBounds> {
    let within = |lo: f64, hi: f64, a: f64, b: f64| {
        let (x, y) = (lo + a * (hi - lo), lo + b * (hi - lo));
        [x.min(y), x.max(y)]
    };
    vehicle
        .rotors()
        .iter()
        .zip(draws)
        .map(|(r, &[a, b, c, d])| RotorBounds {
            speed: within(r.omega_min, r.omega_max, a, b),
            tilt: within(-r.tilt_max, r.tilt_max, c, d),
        })
        .collect()
}

/// Narrows each rotor's intervals, where a width `w` is given (speed, tilt), to `10^w` of
/// the rotor's range above their lower end: thin intervals, which uniform draws never give.
fn thinned(
    vehicle: &TiltRotorVehicle,
    mut bounds: Vec<RotorBounds>,
    widths: &[(Option<f64>, Option<f64>)],
) -> Vec<RotorBounds> {
    for ((r, b), &(speed, tilt)) in vehicle.rotors().iter().zip(&mut bounds).zip(widths) {
        if let Some(w) = speed {
            let width = 10f64.powf(w) * (r.omega_max - r.omega_min);
            b.speed[1] = (b.speed[0] + width).min(r.omega_max);
        }
        if let Some(w) = tilt {
            b.tilt[1] = (b.tilt[0] + 10f64.powf(w) * 2.0 * r.tilt_max).min(r.tilt_max);
        }
    }
    bounds
}

fn widths() -> impl Strategy<Value = Vec<(Option<f64>, Option<f64>)>> {
    let width = || prop_oneof![2 => Just(None), 1 => (-7.0..-3.0f64).prop_map(Some)];
    prop::collection::vec((width(), width()), 6)
}

fn assert_inside(r: &TiltAllocation, bounds: &[RotorBounds]) -> Result<(), TestCaseError> {
    for ((w, e), b) in r.omega.iter().zip(&r.tilt).zip(bounds) {
        prop_assert!(
            (b.speed[0]..=b.speed[1]).contains(w) && (b.tilt[0]..=b.tilt[1]).contains(e),
            "omega {w}, tilt {e} outside {b:?}"
        );
    }
    prop_assert!(r.achieved.iter().all(|x| x.is_finite()));
    Ok(())
}

fn sets() -> impl Strategy<Value = ThrustSet> {
    prop_oneof![
        Just(ThrustSet::Soc),
        (1usize..16).prop_map(|facets| ThrustSet::Polytope { facets })
    ]
}

/// A fixed seed and no failure file, as the other property tests.
fn deterministic(cases: u32) -> ProptestConfig {
    ProptestConfig {
        cases,
        rng_seed: proptest::test_runner::RngSeed::Fixed(20261221),
        failure_persistence: None,
        ..ProptestConfig::default()
    }
}

/// A thrust vector inside every rotor's per-call convex set: tilt within `[ε_lo, ε_hi]`,
/// magnitude from the floor (the tangent at the mid tilt φ: `|f| cos(ε − φ) ≥ k_f ω_lo²`)
/// up to the chords' distance from the origin (or `k_f ω_hi²` for the cone). `None` if a
/// rotor's set is too thin for a point of that form.
fn inside(
    vehicle: &TiltRotorVehicle,
    bounds: &[RotorBounds],
    set: ThrustSet,
    draws: &[(f64, f64)],
) -> Option<Vec<f64>> {
    let mut x = Vec::new();
    for ((r, b), &(a, c)) in vehicle.rotors().iter().zip(bounds).zip(draws) {
        let [lo, hi] = b.tilt;
        let (mid, tilt) = (0.5 * (lo + hi), lo + a * (hi - lo));
        let f_lo = r.kf * b.speed[0] * b.speed[0] / (tilt - mid).cos();
        let f_hi = r.kf * b.speed[1] * b.speed[1];
        let f_hi = match set {
            ThrustSet::Soc => f_hi,
            ThrustSet::Polytope { facets } => f_hi * ((hi - lo) / (2.0 * facets as f64)).cos(),
        };
        if f_lo >= f_hi * (1.0 - 1e-6) {
            return None;
        }
        let f = f_lo + (0.001 + 0.998 * c) * (f_hi - f_lo);
        x.extend([-f * tilt.sin(), f * tilt.cos()]);
    }
    Some(x)
}

proptest! {
    #![proptest_config(deterministic(120))]

    /// Whatever the command and the sub-intervals (degenerate and thin ones included), every
    /// method returns speeds and tilts inside them, and the optimisation methods' raw output
    /// lies inside them too, to [`tilt_qp::BOUND_TOLERANCE`] (no violation before the clip).
    #[test]
    fn results_stay_inside_per_call_bounds(
        unit in prop::array::uniform6(-1.0..1.0f64),
        scale in prop_oneof![Just(0.02), Just(0.1), Just(0.5), Just(3.0), Just(1e4)],
        lift in 0.0..0.7f64,
        draws in prop::collection::vec(prop::array::uniform4(prop_oneof![0.0..1.0f64, Just(0.5)]), 6),
        thin in widths(),
        set in sets(),
    ) {
        let vehicle = paper();
        let bounds = thinned(&vehicle, sub_intervals(&vehicle, &draws), &thin);
        // Commands scaled to the vehicle's reach: near hover, at the edge, far beyond.
        let reach = vehicle.max_wrench();
        let mut u: [f64; 6] = std::array::from_fn(|j| unit[j] * scale * reach[j]);
        u[2] += lift * reach[2];
        for (k, m) in methods(&vehicle, set).iter_mut().enumerate() {
            // Twice: the second call finds the bounds already in force.
            for _ in 0..2 {
                let r = m.allocate_within(&u, Some(&bounds)).unwrap();
                assert_inside(&r, &bounds)?;
                // On the cone a thin speed interval leaves a sliver of C_i on which Clarabel
                // can stall short of its tolerance (a known limitation): the clip still holds.
                let sliver = set == ThrustSet::Soc && thin.iter().any(|(s, _)| s.is_some());
                if k < 2 && !sliver && matches!(r.status, TiltStatus::Solved | TiltStatus::Saturated) {
                    prop_assert_eq!(r.violations, 0, "{:?}", r);
                }
            }
        }
    }

    /// A command some thrusts inside the per-call set produce is solved exactly by the
    /// proposed allocator, within the bounds, on every path (shortcut, active set, Clarabel
    /// on the cone and on the polytope).
    #[test]
    fn producible_within_bounds_is_solved(
        draws in prop::collection::vec(prop::array::uniform4(0.0..1.0f64), 6),
        points in prop::collection::vec((0.0..1.0f64, 0.0..1.0f64), 6),
        set in sets(),
        shortcut in any::<bool>(),
        active_set in any::<bool>(),
    ) {
        let vehicle = paper();
        let bounds = sub_intervals(&vehicle, &draws);
        let x = inside(&vehicle, &bounds, set, &points);
        prop_assume!(x.is_some());
        let u = vehicle.wrench(&x.unwrap_or_default());
        let settings = TiltSettings {
            shortcut,
            active_set,
            ..TiltSettings::default().with_thrust_set(set)
        };
        let mut qp = TiltAllocator::new(vehicle, settings).unwrap();
        // A call within other bounds first, so the programs are rewritten in place.
        qp.allocate(&u).unwrap();
        let r = qp.allocate_within(&u, Some(&bounds)).unwrap();
        prop_assert_eq!((r.status, r.violations), (TiltStatus::Solved, 0), "{:?}", r);
        assert_inside(&r, &bounds)?;
        let scale = u.iter().fold(1.0f64, |m, x| m.max(x.abs()));
        for (a, b) in r.achieved.iter().zip(&u) {
            prop_assert!((a - b).abs() <= 1e-6 * scale, "{:?} vs {:?}", r.achieved, u);
        }
    }
}

/// Commands near hover and beyond reach, from a fixed stream.
fn stream(vehicle: &TiltRotorVehicle, rows: usize) -> Vec<[f64; 6]> {
    let reach = vehicle.max_wrench();
    let mut state = 0x853c_49e6_748f_ea9b_u64;
    let mut draw = move || {
        state = state
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        (state >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    };
    (0..rows)
        .map(|k| {
            let scale = if k % 4 == 3 { 1.2 } else { 0.1 };
            let mut u: [f64; 6] = std::array::from_fn(|j| reach[j] * scale * draw());
            u[2] += 0.4 * reach[2];
            u
        })
        .collect()
}

/// The vehicle's own limits passed explicitly give the no-bounds result bit for bit, on a
/// fresh allocator and after other bounds were written in (the programs' data reach every
/// state through the same in-place update). Iteration counts aside: the active set starts
/// from the last working set.
#[test]
fn own_limits_equal_no_bounds() {
    let vehicle = paper();
    let own = own(&vehicle);
    let narrow = sub_intervals(&vehicle, &[[0.2, 0.7, 0.3, 0.9]; 6]);
    let bits = |r: TiltAllocation| TiltAllocation { iterations: 0, ..r };
    for set in [ThrustSet::Soc, ThrustSet::Polytope { facets: 8 }] {
        let (mut plain, mut explicit, mut back) = (
            methods(&vehicle, set),
            methods(&vehicle, set),
            methods(&vehicle, set),
        );
        for u in stream(&vehicle, 24) {
            let rows = plain.iter_mut().zip(&mut explicit).zip(&mut back);
            for (k, ((p, e), b)) in rows.enumerate() {
                let want = p.allocate(&u).unwrap();
                assert_eq!(e.allocate_within(&u, Some(&own)).unwrap(), want);
                b.allocate_within(&u, Some(&narrow)).unwrap();
                b.forget_command();
                let got = b.allocate_within(&u, Some(&own)).unwrap();
                let want = methods(&vehicle, set)[k].allocate(&u).unwrap();
                assert_eq!(bits(got), bits(want), "{set:?} {u:?}");
            }
        }
    }
}

/// A rate-limited stream: each command's bounds come from the previous command through
/// `rate_bounds` (speed rate and tilt rate), so by Lemmas 1–2 every step moves each speed
/// by at most `rate dt` and each tilt by at most `tilt_rate dt`.
#[test]
fn rate_limited_stream_moves_within_rate_times_dt() {
    let vehicle = paper();
    let n = vehicle.len();
    let (rate, tilt_rate, dt) = (2000.0, 4.0, 0.005);
    let omega_limits: Vec<[f64; 2]> = vehicle
        .rotors()
        .iter()
        .map(|r| [r.omega_min, r.omega_max])
        .collect();
    let tilt_limits: Vec<[f64; 2]> = vehicle
        .rotors()
        .iter()
        .map(|r| [-r.tilt_max, r.tilt_max])
        .collect();
    let column = |v: &[[f64; 2]], k: usize| v.iter().map(|x| x[k]).collect::<Vec<f64>>();
    for set in [ThrustSet::Soc, ThrustSet::Polytope { facets: 8 }] {
        for mut m in methods(&vehicle, set) {
            let mut previous = m.allocate(&stream(&vehicle, 1)[0]).unwrap();
            let mut at_limit = 0;
            for u in stream(&vehicle, 60) {
                let speed = rate_bounds(
                    &previous.omega,
                    &vec![rate; n],
                    dt,
                    &column(&omega_limits, 0),
                    &column(&omega_limits, 1),
                )
                .unwrap();
                let tilt = rate_bounds(
                    &previous.tilt,
                    &vec![tilt_rate; n],
                    dt,
                    &column(&tilt_limits, 0),
                    &column(&tilt_limits, 1),
                )
                .unwrap();
                let (s, t) = (speed.as_bounds(), tilt.as_bounds());
                let bounds: Vec<RotorBounds> = (0..n)
                    .map(|i| RotorBounds {
                        speed: [s.lower[i], s.upper[i]],
                        tilt: [t.lower[i], t.upper[i]],
                    })
                    .collect();
                let r = m.allocate_within(&u, Some(&bounds)).unwrap();
                for i in 0..n {
                    let (dw, de) = (
                        (r.omega[i] - previous.omega[i]).abs(),
                        (r.tilt[i] - previous.tilt[i]).abs(),
                    );
                    assert!(dw <= rate * dt * (1.0 + 1e-12), "speed step {dw}");
                    assert!(de <= tilt_rate * dt * (1.0 + 1e-12), "tilt step {de}");
                    let full =
                        dw >= rate * dt * (1.0 - 1e-6) || de >= tilt_rate * dt * (1.0 - 1e-6);
                    at_limit += usize::from(full);
                }
                previous = r;
            }
            // The limits acted: the stream jumps further than a step allows.
            assert!(at_limit > 0);
        }
    }
}

/// Bad bounds are refused with the parameter and rotor named, before anything changes:
/// the next call gives what it would have given without the bad one.
#[test]
fn bad_bounds_are_refused_and_leave_state_intact() {
    let vehicle = paper();
    let r0 = vehicle.rotors()[0].clone();
    let u = stream(&vehicle, 3);
    type Spoil = Box<dyn Fn(&mut RotorBounds)>;
    let cases: Vec<(Spoil, &str)> = vec![
        (Box::new(|b| b.speed[0] = f64::NAN), "speed_lower[2]"),
        (Box::new(|b| b.speed[1] = f64::INFINITY), "speed_upper[2]"),
        (
            Box::new(move |b| b.speed[0] = r0.omega_min - 1.0),
            "speed_lower[2]",
        ),
        (Box::new(|b| b.tilt[1] = 1.2), "tilt_upper[2]"),
        (Box::new(|b| b.tilt = [0.3, 0.1]), "tilt_upper[2]"),
        (Box::new(|b| b.speed = [400.0, 300.0]), "speed_upper[2]"),
    ];
    for (spoil, name) in cases {
        let mut bounds = own(&vehicle);
        spoil(&mut bounds[2]);
        match check_rotor_bounds(&vehicle, &bounds, None) {
            Err(TiltError::InvalidParameter { name: got, .. }) => assert_eq!(got, name),
            other => panic!("{name}: {other:?}"),
        }
        let settings = TiltSettings::default().with_smoothing(0.1);
        let mut spoilt = TiltAllocator::new(vehicle.clone(), settings.clone()).unwrap();
        let mut clean = TiltAllocator::new(vehicle.clone(), settings).unwrap();
        assert_eq!(
            spoilt.allocate(&u[0]).unwrap(),
            clean.allocate(&u[0]).unwrap()
        );
        assert!(matches!(
            spoilt.allocate_within(&u[1], Some(&bounds)),
            Err(TiltError::InvalidParameter { .. })
        ));
        assert_eq!(
            spoilt.allocate(&u[2]).unwrap(),
            clean.allocate(&u[2]).unwrap()
        );
    }
    let short = &own(&vehicle)[..5];
    assert!(check_rotor_bounds(&vehicle, short, None).is_err());
    match check_rotor_bounds(
        &vehicle,
        &{
            let mut b = own(&vehicle);
            b[4].tilt[0] = -2.0;
            b
        },
        Some(7),
    ) {
        Err(TiltError::InvalidParameter { name, .. }) => assert_eq!(name, "tilt_lower[7, 4]"),
        other => panic!("{other:?}"),
    }
}

/// A batch with one set of bounds per row, split over several states, gives each row what
/// one state gives it row by row, bit for bit (but for the active set's iteration count,
/// which depends on the rows before).
#[test]
fn split_batches_with_per_row_bounds_match_one_state() {
    let vehicle = paper();
    let u = stream(&vehicle, 30);
    let mut state = 0x2545_f491_4f6c_dd1d_u64;
    let mut draw = move || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        (state >> 11) as f64 / (1u64 << 53) as f64
    };
    let bounds: Vec<RotorBounds> = (0..u.len())
        .flat_map(|_| {
            let draws: Vec<[f64; 4]> = (0..6).map(|_| [draw(), draw(), draw(), draw()]).collect();
            sub_intervals(&vehicle, &draws)
        })
        .collect();
    let bits = |r: &TiltAllocation| {
        format!(
            "{:?}",
            TiltAllocation {
                iterations: 0,
                ..r.clone()
            }
        )
    };
    for set in [ThrustSet::Soc, ThrustSet::Polytope { facets: 8 }] {
        let settings = TiltSettings::default().with_thrust_set(set);
        let fresh = || TiltAllocator::new(vehicle.clone(), settings.clone()).unwrap();
        let mut one = fresh();
        let mut out = TiltAllocation::new(6);
        let want: Vec<String> = u
            .iter()
            .zip(bounds.chunks(6))
            .map(|(u, b)| {
                one.allocate_row_within_into(u, Some(b), &mut out).unwrap();
                bits(&out)
            })
            .collect();
        let mut states: Vec<TiltAllocator> = (0..3).map(|_| fresh()).collect();
        let mut refs: Vec<&mut TiltAllocator> = states.iter_mut().collect();
        let mut sinks = vec![Vec::new(); 3];
        tilt_qp::allocate_split_within(
            &mut refs,
            &u,
            tilt_qp::BatchBounds::PerRow(&bounds),
            &mut sinks,
            |s: &mut Vec<String>, r| s.push(bits(r)),
        )
        .unwrap();
        assert_eq!(sinks.concat(), want, "{set:?}");
    }
}
