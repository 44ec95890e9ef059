//! Batches split over threads: with no smoothing every row's result is a fresh allocator's
//! first, bit for bit, whatever piece the row falls in.

use tilt_qp::{
    allocate_split, ThrustSet, TiltAllocate, TiltAllocation, TiltAllocator, TiltPseudoInverse,
    TiltRelaxed, TiltRotorVehicle, TiltSettings, TiltStatus,
};

fn paper() -> TiltRotorVehicle {
    TiltRotorVehicle::nery_bezerra_santos().unwrap()
}

/// Producible commands near hover and saturating ones (a component beyond reach, or a
/// torque the thrust cannot give), interleaved, from a fixed linear congruential stream.
fn wrenches(vehicle: &TiltRotorVehicle, rows: usize) -> Vec<[f64; 6]> {
    let reach = vehicle.max_wrench();
    let mut state = 0x2545_f491_4f6c_dd1d_u64;
    let mut draw = move || {
        state = state
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1);
        (state >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    };
    (0..rows)
        .map(|k| {
            let scale = if k % 3 == 2 { 1.5 } else { 0.08 };
            let mut u = [0.0; 6];
            for (j, (u, r)) in u.iter_mut().zip(reach).enumerate() {
                *u = r * scale * draw();
                if j == 2 {
                    *u = r * (0.4 + 0.1 * draw()) + if k % 3 == 2 { *u } else { 0.0 };
                }
            }
            u
        })
        .collect()
}

/// Bit-exact text of a result (`{:?}` of f64 tells -0.0 from 0.0 and round-trips), but for
/// `iterations`: the polytope's active-set method starts from the previous row's working
/// set, so the work it reports depends on the rows before; the solution does not.
fn bits(r: &TiltAllocation) -> String {
    let mut r = r.clone();
    r.iterations = 0;
    format!("{r:?}")
}

fn split<A: TiltAllocate + Send>(first: A, wrenches: &[[f64; 6]], pieces: usize) -> Vec<String> {
    let mut forks: Vec<A> = (1..pieces).map(|_| first.fork().unwrap()).collect();
    let mut first = first;
    let mut states: Vec<&mut A> = std::iter::once(&mut first).chain(&mut forks).collect();
    let mut sinks = vec![Vec::new(); pieces];
    allocate_split(
        &mut states,
        wrenches,
        &mut sinks,
        |s: &mut Vec<String>, r| s.push(bits(r)),
    )
    .unwrap();
    sinks.concat()
}

/// The first row that differs, if any, named in the failure.
fn same(got: &[String], want: &[String], pieces: usize) {
    assert_eq!(got.len(), want.len());
    let first = got.iter().zip(want).position(|(a, b)| a != b);
    if let Some(i) = first {
        panic!("{pieces} pieces: row {i} differs:\n{}\n{}", got[i], want[i]);
    }
}

fn check_split<A: TiltAllocate + Send>(fresh: impl Fn() -> A) {
    let alloc = fresh();
    assert!(alloc.rows_independent());
    let u = wrenches(alloc.vehicle(), 30);
    let single: Vec<TiltAllocation> = u.iter().map(|u| fresh().allocate(u).unwrap()).collect();
    // Both kinds of command are in the batch.
    assert!(single.iter().any(|r| r.status == TiltStatus::Solved));
    assert!(single.iter().any(|r| r.status == TiltStatus::Saturated));
    let single: Vec<String> = single.iter().map(bits).collect();
    for pieces in [1, 2, 3, 7] {
        same(&split(fresh(), &u, pieces), &single, pieces);
    }
    // A state that has run other commands first gives the same again.
    let mut used = fresh();
    for u in u.iter().rev() {
        used.allocate(u).unwrap();
    }
    same(&split(used, &u, 3), &single, 3);
}

fn settings(thrust_set: ThrustSet) -> TiltSettings {
    TiltSettings {
        thrust_set,
        ..TiltSettings::default()
    }
}

const SETS: [ThrustSet; 2] = [ThrustSet::Soc, ThrustSet::Polytope { facets: 8 }];

#[test]
fn proposed_split_matches_fresh_single_calls() {
    for set in SETS {
        check_split(|| TiltAllocator::new(paper(), settings(set)).unwrap());
    }
}

#[test]
fn proposed_without_shortcut_split_matches_fresh_single_calls() {
    for set in SETS {
        let s = TiltSettings {
            shortcut: false,
            ..settings(set)
        };
        check_split(|| TiltAllocator::new(paper(), s.clone()).unwrap());
    }
}

#[test]
fn relaxed_split_matches_fresh_single_calls() {
    for set in SETS {
        check_split(|| TiltRelaxed::new(paper(), settings(set)).unwrap());
    }
}

#[test]
fn pseudo_inverse_split_matches_fresh_single_calls() {
    check_split(|| TiltPseudoInverse::new(paper()));
}

/// With smoothing the rows are not independent (each pulls toward the previous result), so
/// the allocators say a batch must stay sequential.
#[test]
fn smoothing_keeps_rows_dependent() {
    for set in SETS {
        let s = settings(set).with_smoothing(0.1);
        let u = wrenches(&paper(), 6);
        let mut one = TiltAllocator::new(paper(), s.clone()).unwrap();
        assert!(!one.rows_independent());
        assert!(!TiltRelaxed::new(paper(), s.clone())
            .unwrap()
            .rows_independent());
        let sequence: Vec<String> = u.iter().map(|u| bits(&one.allocate(u).unwrap())).collect();
        let fresh: Vec<String> = u
            .iter()
            .map(|u| {
                bits(
                    &TiltAllocator::new(paper(), s.clone())
                        .unwrap()
                        .allocate(u)
                        .unwrap(),
                )
            })
            .collect();
        assert_ne!(sequence, fresh, "smoothing had no effect");
    }
}

/// A failed solve returns the kept command; in a batch of independent rows that is the
/// upright start, as for a fresh allocator, not the row before (which depends on the split).
#[test]
fn failed_rows_match_fresh_single_calls() {
    let s = TiltSettings {
        // At 6 Clarabel iterations some rows are solved, others stop at the limit (Clarabel
        // alone: the active set would solve them all).
        max_iter: 6,
        active_set: false,
        ..settings(ThrustSet::Soc)
    };
    let fresh = || TiltRelaxed::new(paper(), s.clone()).unwrap();
    let u = wrenches(&paper(), 12);
    let single: Vec<TiltAllocation> = u.iter().map(|u| fresh().allocate(u).unwrap()).collect();
    assert!(single.iter().any(|r| r.status == TiltStatus::MaxIterations));
    assert!(single.iter().any(|r| r.status == TiltStatus::Solved));
    let single: Vec<String> = single.iter().map(bits).collect();
    let mut used = fresh();
    used.allocate(&u[0]).unwrap();
    for pieces in [1, 2, 3, 7] {
        same(&split(used.fork().unwrap(), &u, pieces), &single, pieces);
    }
    let mut states = [&mut used];
    let mut sinks = [Vec::new()];
    allocate_split(&mut states, &u, &mut sinks, |s: &mut Vec<String>, r| {
        s.push(bits(r))
    })
    .unwrap();
    same(&sinks[0], &single, 1);
}
