//! A batch that asks for some outputs writes exactly those, equal to the full batch's, for
//! every subset, on the lane path and the remainder rows alike.

use wca_core::{Allocator, BatchOutput, Cca, Hexacopter, Wca, WcaMode};

fn commands(k: usize) -> Vec<[f64; 4]> {
    (0..k)
        .map(|i| {
            let x = i as f64;
            [
                5.0 + (x * 7.3) % 90.0,
                (x * 0.37).sin() * 8.0,
                (x * 0.91).cos() * 8.0,
                (x * 0.13).sin(),
            ]
        })
        .collect()
}

struct Columns {
    omega: Vec<[f64; 6]>,
    omega_sq: Vec<[f64; 6]>,
    achieved: Vec<[f64; 4]>,
    weights: Vec<[f64; 3]>,
    saturated: Vec<bool>,
}

impl Columns {
    fn new(k: usize) -> Self {
        Self {
            omega: vec![[-1.0; 6]; k],
            omega_sq: vec![[-1.0; 6]; k],
            achieved: vec![[-1.0; 4]; k],
            weights: vec![[-1.0; 3]; k],
            saturated: vec![false; k],
        }
    }
    fn out(&mut self, mask: u32) -> BatchOutput<'_> {
        let want = |bit: u32| mask & (1 << bit) != 0;
        BatchOutput {
            omega: want(0).then_some(&mut self.omega[..]),
            omega_sq: want(1).then_some(&mut self.omega_sq[..]),
            achieved: want(2).then_some(&mut self.achieved[..]),
            weights: want(3).then_some(&mut self.weights[..]),
            saturated: want(4).then_some(&mut self.saturated[..]),
        }
    }
}

fn check(allocator: &impl Allocator) {
    let k = 8 * 5 + 3;
    let v = commands(k);
    let mut full = Columns::new(k);
    allocator.allocate_batch(&v, full.out(0b11111)).unwrap();
    for mask in 0..32u32 {
        let mut part = Columns::new(k);
        allocator.allocate_batch(&v, part.out(mask)).unwrap();
        let untouched = Columns::new(k);
        let pick = |bit: u32| mask & (1 << bit) != 0;
        assert_eq!(
            part.omega,
            if pick(0) {
                &full.omega
            } else {
                &untouched.omega
            }
            .clone()
        );
        assert_eq!(
            part.omega_sq,
            if pick(1) {
                &full.omega_sq
            } else {
                &untouched.omega_sq
            }
            .clone()
        );
        assert_eq!(
            part.achieved,
            if pick(2) {
                &full.achieved
            } else {
                &untouched.achieved
            }
            .clone()
        );
        assert_eq!(
            part.weights,
            if pick(3) {
                &full.weights
            } else {
                &untouched.weights
            }
            .clone()
        );
        assert_eq!(
            part.saturated,
            if pick(4) {
                &full.saturated
            } else {
                &untouched.saturated
            }
            .clone()
        );
    }
    for (row, command) in v.iter().enumerate() {
        let r = allocator.allocate(*command).unwrap();
        assert_eq!(
            (full.omega[row], full.achieved[row], full.saturated[row]),
            (r.omega, r.achieved, r.saturated)
        );
    }
}

#[test]
fn every_subset_of_outputs_matches_the_full_batch() {
    let hexa = Hexacopter::ducard_hua_2023();
    check(&Wca::new(hexa, 0.05, WcaMode::Interpolated).unwrap());
    check(&Wca::new(hexa, 0.05, WcaMode::Edge).unwrap());
    check(&Cca::new(hexa));
}
