//! A batch that asks for some outputs writes exactly those, equal to the full batch's, for
//! every subset, on the lane path and the remainder rows alike; and every row equals a
//! single call, limit flags included.

use wca_core::{Allocation, Allocator, BatchOutput, Cca, Hexacopter, Wca, WcaMode};

fn commands(k: usize) -> Vec<[f64; 4]> {
    (0..k)
        .map(|i| {
            let x = i as f64;
            // Large torques and yaw on some rows, small ones on the others.
            let torque = if i % 3 == 0 { 8.0 } else { 0.3 };
            let yaw = if i % 4 == 0 { 1.0 } else { 0.03 };
            [
                5.0 + (x * 7.3) % 90.0,
                (x * 0.37).sin() * torque,
                (x * 0.91).cos() * torque,
                (x * 0.13).sin() * yaw,
            ]
        })
        .collect()
}

#[derive(Clone, PartialEq, Debug)]
struct Columns {
    omega: Vec<[f64; 6]>,
    omega_sq: Vec<[f64; 6]>,
    achieved: Vec<[f64; 4]>,
    weights: Vec<[f64; 3]>,
    /// `[thrust_limited, torque_limited, yaw_limited, saturated]`.
    flags: [Vec<bool>; 4],
}

const OUTPUTS: u32 = 8;

impl Columns {
    fn new(k: usize) -> Self {
        Self {
            omega: vec![[-1.0; 6]; k],
            omega_sq: vec![[-1.0; 6]; k],
            achieved: vec![[-1.0; 4]; k],
            weights: vec![[-1.0; 3]; k],
            // `true`: a flag not written stays set, so a wrongly skipped `false` shows.
            flags: core::array::from_fn(|_| vec![true; k]),
        }
    }
    fn out(&mut self, mask: u32) -> BatchOutput<'_> {
        let want = |bit: u32| mask & (1 << bit) != 0;
        let [t, q, y, s] = &mut self.flags;
        BatchOutput {
            omega: want(0).then_some(&mut self.omega[..]),
            omega_sq: want(1).then_some(&mut self.omega_sq[..]),
            achieved: want(2).then_some(&mut self.achieved[..]),
            weights: want(3).then_some(&mut self.weights[..]),
            thrust_limited: want(4).then_some(&mut t[..]),
            torque_limited: want(5).then_some(&mut q[..]),
            yaw_limited: want(6).then_some(&mut y[..]),
            saturated: want(7).then_some(&mut s[..]),
        }
    }
    /// `self` with only the outputs of `mask` kept from `full`, the others from `fresh`.
    fn pick(full: &Self, fresh: &Self, mask: u32) -> Self {
        let want = |bit: u32| mask & (1 << bit) != 0;
        let of = |bit: u32| if want(bit) { full } else { fresh };
        Self {
            omega: of(0).omega.clone(),
            omega_sq: of(1).omega_sq.clone(),
            achieved: of(2).achieved.clone(),
            weights: of(3).weights.clone(),
            flags: core::array::from_fn(|k| of(4 + k as u32).flags[k].clone()),
        }
    }
}

fn flags(r: &Allocation) -> [bool; 4] {
    [
        r.thrust_limited,
        r.torque_limited,
        r.yaw_limited,
        r.saturated,
    ]
}

fn check(allocator: &impl Allocator) {
    let k = 8 * 5 + 3;
    let v = commands(k);
    let mut full = Columns::new(k);
    allocator
        .allocate_batch(&v, full.out((1 << OUTPUTS) - 1))
        .unwrap();
    let fresh = Columns::new(k);
    for mask in 0..(1 << OUTPUTS) {
        let mut part = Columns::new(k);
        allocator.allocate_batch(&v, part.out(mask)).unwrap();
        assert_eq!(part, Columns::pick(&full, &fresh, mask), "mask {mask:#b}");
    }
    let mut limited = [0; 4];
    for (row, command) in v.iter().enumerate() {
        let r = allocator.allocate(*command).unwrap();
        let batch_flags = core::array::from_fn(|j| full.flags[j][row]);
        assert_eq!(
            (full.omega[row], full.achieved[row], batch_flags),
            (r.omega, r.achieved, flags(&r))
        );
        for (count, flag) in limited.iter_mut().zip(flags(&r)) {
            *count += usize::from(flag);
        }
    }
    // The commands reach beyond every limit somewhere, and stay inside on some rows.
    assert!(limited.iter().all(|&c| c > 0 && c < k), "{limited:?}");
}

#[test]
fn every_subset_of_outputs_matches_the_full_batch() {
    let hexa = Hexacopter::ducard_hua_2023();
    check(&Wca::new(hexa, 0.05, WcaMode::Interpolated).unwrap());
    check(&Wca::new(hexa, 0.05, WcaMode::Edge).unwrap());
    check(&Cca::new(hexa));
}
