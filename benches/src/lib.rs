//! Shared inputs and peer allocators for the criterion benchmarks.

use nalgebra::{SMatrix, SVector};
use tilt_qp::TiltRotorVehicle;
use wca_core::Hexacopter;

/// A small deterministic generator (xorshift64*), so every run sees the same commands.
pub struct Rng(u64);

impl Rng {
    pub fn new(seed: u64) -> Self {
        Self(seed.max(1))
    }
    /// Uniform in `[0, 1)`.
    pub fn unit(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        (self.0.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 11) as f64 / (1u64 << 53) as f64
    }
    pub fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.unit()
    }
}

/// Hexacopter commands `[T, L, M, N]`: 3 in 4 inside the flight envelope, the rest
/// saturating in thrust, torque or yaw, as a real loop sees them.
pub fn hexa_commands(hexa: &Hexacopter, k: usize, seed: u64) -> Vec<[f64; 4]> {
    let mut rng = Rng::new(seed);
    let (t_lo, t_hi) = (hexa.thrust_min(), hexa.thrust_max());
    (0..k)
        .map(|i| {
            let scale = if i % 4 == 3 { 3.0 } else { 1.0 };
            [
                rng.uniform(t_lo, t_hi) * if i % 8 == 7 { 1.5 } else { 1.0 },
                rng.uniform(-3.0, 3.0) * scale,
                rng.uniform(-3.0, 3.0) * scale,
                rng.uniform(-0.1, 0.1) * scale,
            ]
        })
        .collect()
}

/// The least a user could write: `Ω = A⁺ v` with nalgebra's pseudo-inverse, clipped.
pub struct PinvClip {
    pinv: SMatrix<f64, 6, 4>,
    forward: SMatrix<f64, 4, 6>,
    bounds: (f64, f64),
}

impl PinvClip {
    pub fn new(hexa: &Hexacopter) -> Self {
        let a = hexa.allocation_matrix();
        let forward = SMatrix::<f64, 4, 6>::from_fn(|r, c| a[r][c]);
        let pinv = forward.pseudo_inverse(1e-12).expect("A has full row rank");
        Self {
            pinv,
            forward,
            bounds: hexa.omega_sq_bounds(),
        }
    }

    /// Speeds and produced wrench.
    #[inline]
    pub fn allocate(&self, v: &[f64; 4]) -> ([f64; 6], [f64; 4]) {
        let omega_sq = (self.pinv * SVector::<f64, 4>::from_column_slice(v))
            .map(|x| x.clamp(self.bounds.0, self.bounds.1));
        let achieved = self.forward * omega_sq;
        (omega_sq.map(f64::sqrt).into(), achieved.into())
    }
}

/// `wls-alloc` (active-set weighted least squares, f32) on the same hexacopter, set up for
/// thrust first: `min |W_v (G u − v)|² + γ² |u − u_pref|²`, `0 ≤ u ≤ 1` with
/// `Ω = Ω_min + u (Ω_max − Ω_min)` and `W_v = (100, 10, 10, 1)` on rows scaled to O(1).
pub struct Wls {
    inner: wls_alloc::wls::ControlAllocator<6, 4, 10>,
    offset: [f64; 4],
    row_scale: [f64; 4],
    bounds: (f64, f64),
    umin: wls_alloc::VecN<6>,
    umax: wls_alloc::VecN<6>,
    u_pref: wls_alloc::VecN<6>,
}

impl Wls {
    pub fn new(hexa: &Hexacopter) -> Self {
        let a = hexa.allocation_matrix();
        let bounds = hexa.omega_sq_bounds();
        let span = bounds.1 - bounds.0;
        let row_scale = [
            1.0 / hexa.thrust_max(),
            1.0 / (hexa.arm() * hexa.thrust_max() / 4.0),
            1.0 / (hexa.arm() * hexa.thrust_max() / 4.0),
            1.0 / hexa.yaw_torque_max(),
        ];
        let g = wls_alloc::MatA::<4, 6>::from_fn(|r, c| (a[r][c] * span * row_scale[r]) as f32);
        let offset = core::array::from_fn(|r| a[r].iter().sum::<f64>() * bounds.0);
        let wv = wls_alloc::VecN::<4>::from_column_slice(&[100.0, 10.0, 10.0, 1.0]);
        let wu = wls_alloc::VecN::<6>::from_element(1.0);
        Self {
            inner: wls_alloc::wls::ControlAllocator::new(&g, &wv, wu, 2e-9, 4e5),
            offset,
            row_scale,
            bounds,
            umin: wls_alloc::VecN::<6>::from_element(0.0),
            umax: wls_alloc::VecN::<6>::from_element(1.0),
            u_pref: wls_alloc::VecN::<6>::from_element(0.5),
        }
    }

    /// Speeds for one command (warm-started from the previous one).
    #[inline]
    pub fn allocate(&mut self, v: &[f64; 4]) -> [f64; 6] {
        let scaled: [f32; 4] =
            core::array::from_fn(|r| ((v[r] - self.offset[r]) * self.row_scale[r]) as f32);
        let rhs = wls_alloc::VecN::<4>::from_column_slice(&scaled);
        self.inner
            .solve(&rhs, &self.u_pref, &self.umin, &self.umax, 100);
        let u = self.inner.solution();
        core::array::from_fn(|i| {
            (self.bounds.0 + f64::from(u[i]) * (self.bounds.1 - self.bounds.0)).sqrt()
        })
    }
}

/// Wrenches for a vectoring-rotor vehicle: `Γ x` with every rotor's thrust drawn inside
/// its convex set (producible), or those times 4 (mostly not).
pub fn tilt_wrenches(
    vehicle: &TiltRotorVehicle,
    k: usize,
    producible: bool,
    seed: u64,
) -> Vec<[f64; 6]> {
    let mut rng = Rng::new(seed);
    (0..k)
        .map(|_| {
            let x: Vec<f64> = vehicle
                .rotors()
                .iter()
                .flat_map(|r| {
                    let tilt = rng.uniform(-r.tilt_max, r.tilt_max);
                    let lo = r.thrust_min() / tilt.cos();
                    let f = rng.uniform(
                        lo,
                        r.thrust_max() * (r.tilt_max / 16.0).cos().max(lo / r.thrust_max()),
                    );
                    [-f * tilt.sin(), f * tilt.cos()]
                })
                .collect();
            let u = vehicle.wrench(&x);
            if producible {
                u
            } else {
                u.map(|c| 4.0 * c)
            }
        })
        .collect()
}

/// The baseline of `Prioritized`: ONE Clarabel solve of its roll/pitch program (maximise
/// `λ` with `T` held and `(L, M) = λ (L̂, M̂)`, inputs scaled to `[0, 1]`, rows to their
/// range), written here independently of `multirotor-alloc`. `solve` updates `b` and the
/// `λ` column in place and solves (no set-up); `solve_fresh` builds the solver each time.
pub struct OneClarabelSolve {
    scaled: Vec<[f64; 4]>,
    base: [f64; 4],
    scale: [f64; 4],
    solver: clarabel::solver::DefaultSolver<f64>,
    values: Vec<f64>,
    lambda_index: [usize; 2],
    b: Vec<f64>,
}

impl OneClarabelSolve {
    pub fn new(veh: &multirotor_alloc::Multirotor) -> Self {
        let n = veh.n();
        let (lo, hi) = (veh.lower(), veh.upper());
        let scale: [f64; 4] = core::array::from_fn(|r| {
            veh.row(r)
                .iter()
                .zip(lo.iter().zip(hi))
                .map(|(a, (l, h))| a.abs() * (h - l))
                .sum()
        });
        let scaled: Vec<[f64; 4]> = (0..n)
            .map(|j| core::array::from_fn(|r| veh.row(r)[j] * (hi[j] - lo[j]) / scale[r]))
            .collect();
        let base = veh.wrench(lo);
        let (a, values, lambda_index, b) = Self::matrix(&scaled, [0.0; 4]);
        let solver = Self::build(&a, &b, n);
        Self {
            scaled,
            base,
            scale,
            solver,
            values,
            lambda_index,
            b,
        }
    }

    fn settings() -> clarabel::solver::DefaultSettings<f64> {
        clarabel::solver::DefaultSettingsBuilder::default()
            .verbose(false)
            .presolve_enable(false)
            .input_sparse_dropzeros(false)
            .build()
            .expect("valid settings")
    }

    /// Rows: L, M (equalities), ±T (band), ±x_i, ±λ; `b` from the scaled command `v`.
    fn matrix(
        scaled: &[[f64; 4]],
        v: [f64; 4],
    ) -> (
        clarabel::algebra::CscMatrix<f64>,
        Vec<f64>,
        [usize; 2],
        Vec<f64>,
    ) {
        let n = scaled.len();
        let rows = 4 + 2 * n + 2;
        let (mut colptr, mut rowval, mut values) = (vec![0], vec![], vec![]);
        for (j, c) in scaled.iter().enumerate() {
            for (row, value) in [(0, c[1]), (1, c[2]), (2, c[0]), (3, -c[0])] {
                rowval.push(row);
                values.push(value);
            }
            rowval.extend([4 + 2 * j, 5 + 2 * j]);
            values.extend([1.0, -1.0]);
            colptr.push(rowval.len());
        }
        let lambda_index = [values.len(), values.len() + 1];
        rowval.extend([0, 1, rows - 2, rows - 1]);
        values.extend([-v[1], -v[2], 1.0, -1.0]);
        colptr.push(rowval.len());
        let a = clarabel::algebra::CscMatrix::new(rows, n + 1, colptr, rowval, values.clone());
        let b = vec![0.0; rows];
        (a, values, lambda_index, b)
    }

    fn build(
        a: &clarabel::algebra::CscMatrix<f64>,
        b: &[f64],
        n: usize,
    ) -> clarabel::solver::DefaultSolver<f64> {
        use clarabel::solver::SupportedConeT::{NonnegativeConeT, ZeroConeT};
        let p = clarabel::algebra::CscMatrix::new(n + 1, n + 1, vec![0; n + 2], vec![], vec![]);
        let mut q = vec![0.0; n + 1];
        q[n] = -1.0;
        let cones = [ZeroConeT(2), NonnegativeConeT(b.len() - 2)];
        clarabel::solver::DefaultSolver::new(&p, &q, a, b, &cones, Self::settings())
            .expect("valid program")
    }

    /// `(b, λ column)` for command `v`, the thrust held at `T̂` clamped to the range.
    fn data(&self, v: &[f64; 4]) -> ([f64; 4], Vec<f64>) {
        let n = self.scaled.len();
        let s: [f64; 4] = core::array::from_fn(|r| v[r] / self.scale[r]);
        let t = ((v[0] - self.base[0]) / self.scale[0]).clamp(0.0, 1.0);
        let mut b = vec![0.0; 4 + 2 * n + 2];
        b[0] = -self.base[1] / self.scale[1];
        b[1] = -self.base[2] / self.scale[2];
        b[2] = t + 1e-8;
        b[3] = -t + 1e-8;
        for j in 0..n {
            b[4 + 2 * j] = 1.0;
        }
        b[4 + 2 * n] = 1.0;
        (s, b)
    }

    /// One solve on the built solver; returns `λ`.
    pub fn solve(&mut self, v: &[f64; 4]) -> f64 {
        use clarabel::solver::IPSolver;
        let (s, b) = self.data(v);
        self.b.copy_from_slice(&b);
        self.values[self.lambda_index[0]] = -s[1];
        self.values[self.lambda_index[1]] = -s[2];
        self.solver.update_A(&self.values).expect("same pattern");
        self.solver.update_b(&self.b).expect("same length");
        self.solver.solve();
        self.solver.solution.x[self.scaled.len()]
    }

    /// One solve with the solver built for it (set-up included); returns `λ`.
    pub fn solve_fresh(&self, v: &[f64; 4]) -> f64 {
        use clarabel::solver::IPSolver;
        let (s, b) = self.data(v);
        let (a, _, _, _) = Self::matrix(&self.scaled, s);
        let mut solver = Self::build(&a, &b, self.scaled.len());
        solver.solve();
        solver.solution.x[self.scaled.len()]
    }
}
