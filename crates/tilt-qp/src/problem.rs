//! The two conic programs, built once per allocator with an explicit sparsity pattern and
//! updated in place per command (only `b` or `q` change).

use clarabel::algebra::CscMatrix;
use clarabel::solver::{DefaultSettings, DefaultSolver, IPSolver, SolverStatus, SupportedConeT};
use nalgebra::DMatrix;

use crate::error::TiltError;
use crate::sets::{half_planes, ThrustSet};
use crate::settings::TiltSettings;
use crate::vehicle::TiltRotorVehicle;

/// A Clarabel problem whose leading entries of `b` and all of `q` are rewritten in place
/// between solves.
pub(crate) struct Conic {
    solver: DefaultSolver<f64>,
    b_index: Vec<usize>,
    b_head: Vec<f64>,
    q_index: Vec<usize>,
    q: Vec<f64>,
    /// False once an update was refused (checked at construction, so never in practice).
    healthy: bool,
}

impl std::fmt::Debug for Conic {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Conic")
            .field("variables", &self.q.len())
            .field("rows", &self.solver.solution.z.len())
            .finish()
    }
}

/// One solve's outcome.
pub(crate) struct Outcome<'a> {
    pub status: SolverStatus,
    pub x: &'a [f64],
    pub cost: f64,
    pub iterations: u32,
}

impl Conic {
    fn new(
        p: &CscMatrix<f64>,
        a: &CscMatrix<f64>,
        b: &[f64],
        cones: &[SupportedConeT<f64>],
        settings: DefaultSettings<f64>,
        b_updated: usize,
    ) -> Result<Self, TiltError> {
        let n = p.n;
        let q = vec![0.0; n];
        let solver = DefaultSolver::new(p, &q, a, b, cones, settings)
            .map_err(|e| TiltError::Setup(e.to_string()))?;
        if !solver.is_data_update_allowed() {
            return Err(TiltError::Setup(
                "Clarabel does not allow data updates on this problem".into(),
            ));
        }
        Ok(Self {
            solver,
            b_index: (0..b_updated).collect(),
            b_head: vec![0.0; b_updated],
            q_index: (0..n).collect(),
            q,
            healthy: true,
        })
    }

    fn set_b_head(&mut self, values: impl IntoIterator<Item = f64>) {
        for (slot, v) in self.b_head.iter_mut().zip(values) {
            *slot = v;
        }
        let data = self.b_index.iter().zip(self.b_head.iter());
        self.healthy &= self.solver.update_b(&data).is_ok();
    }

    /// Rewrites the values of `P` (same pattern).
    fn set_p(&mut self, p: &CscMatrix<f64>) {
        self.healthy &= self.solver.update_P(p).is_ok();
    }

    fn set_q(&mut self, values: impl IntoIterator<Item = f64>) {
        for (slot, v) in self.q.iter_mut().zip(values) {
            *slot = v;
        }
        let data = self.q_index.iter().zip(self.q.iter());
        self.healthy &= self.solver.update_q(&data).is_ok();
    }

    fn solve(&mut self) -> Outcome<'_> {
        if !self.healthy {
            return Outcome {
                status: SolverStatus::NumericalError,
                x: &self.solver.solution.x,
                cost: f64::NAN,
                iterations: 0,
            };
        }
        self.solver.solve();
        let s = &self.solver.solution;
        Outcome {
            status: s.status,
            x: &s.x,
            cost: s.obj_val,
            iterations: s.iterations,
        }
    }
}

/// Column-wise `(row, value)` lists to CSC, keeping every listed entry (zeros too) so the
/// pattern never changes.
fn csc(rows: usize, columns: &[Vec<(usize, f64)>]) -> CscMatrix<f64> {
    let mut colptr = vec![0];
    let (mut rowval, mut nzval) = (Vec::new(), Vec::new());
    for column in columns {
        for &(r, v) in column {
            rowval.push(r);
            nzval.push(v);
        }
        colptr.push(rowval.len());
    }
    CscMatrix::new(rows, columns.len(), colptr, rowval, nzval)
}

/// The constraint rows of `C = C_1 × … × C_n` appended below `start` rows, with their `b`
/// and cones: the half-planes of every rotor, then one 3-row second-order cone per rotor
/// (`(f_max, f_y, f_z) ∈ SOC`) for the exact set.
fn thrust_set_rows(
    vehicle: &TiltRotorVehicle,
    set: ThrustSet,
    start: usize,
    columns: &mut [Vec<(usize, f64)>],
    b: &mut Vec<f64>,
    cones: &mut Vec<SupportedConeT<f64>>,
) {
    let mut row = start;
    let mut linear = 0;
    for (i, rotor) in vehicle.rotors().iter().enumerate() {
        for (a, bound) in half_planes(rotor, set) {
            columns[2 * i].push((row, a[0]));
            columns[2 * i + 1].push((row, a[1]));
            b.push(bound);
            row += 1;
            linear += 1;
        }
    }
    cones.push(SupportedConeT::NonnegativeConeT(linear));
    if set == ThrustSet::Soc {
        for (i, rotor) in vehicle.rotors().iter().enumerate() {
            columns[2 * i].push((row + 1, -1.0));
            columns[2 * i + 1].push((row + 2, -1.0));
            b.extend([rotor.thrust_max(), 0.0, 0.0]);
            cones.push(SupportedConeT::SecondOrderConeT(3));
            row += 3;
        }
    }
}

/// Per-variable diagonal of the cost `Σ w_i |f_i|² + λ |x − x_prev|²` (times 2, Clarabel's ½).
fn cost_diagonal(settings: &TiltSettings, n: usize) -> Vec<f64> {
    settings
        .cost_diagonal(n)
        .into_iter()
        .map(|d| 2.0 * d)
        .collect()
}

/// Problem 2 of the paper: min cost s.t. `Γ x = u`, `x ∈ C`. Per command: `b[0..6] = u`,
/// and `q = −2λ x_prev` when smoothing.
#[derive(Debug)]
pub(crate) struct ExactProblem {
    conic: Conic,
    smoothing: f64,
}

impl ExactProblem {
    pub fn new(vehicle: &TiltRotorVehicle, settings: &TiltSettings) -> Result<Self, TiltError> {
        let n = vehicle.len();
        let gamma = vehicle.effectiveness();
        let mut columns: Vec<Vec<(usize, f64)>> = (0..2 * n)
            .map(|j| (0..6).map(|r| (r, gamma[(r, j)])).collect())
            .collect();
        let mut b = vec![0.0; 6];
        let mut cones = vec![SupportedConeT::ZeroConeT(6)];
        thrust_set_rows(
            vehicle,
            settings.thrust_set,
            6,
            &mut columns,
            &mut b,
            &mut cones,
        );
        let a = csc(b.len(), &columns);
        let diag: Vec<Vec<(usize, f64)>> = cost_diagonal(settings, n)
            .into_iter()
            .enumerate()
            .map(|(j, d)| vec![(j, d)])
            .collect();
        let p = csc(2 * n, &diag);
        let conic = Conic::new(&p, &a, &b, &cones, settings.clarabel()?, 6)?;
        Ok(Self {
            conic,
            smoothing: settings.smoothing,
        })
    }

    pub fn solve(&mut self, u: &[f64; 6], previous: &[f64]) -> Outcome<'_> {
        if self.smoothing > 0.0 {
            let lambda = self.smoothing;
            self.conic.set_q(previous.iter().map(|x| -2.0 * lambda * x));
        }
        self.conic.set_b_head(u.iter().copied());
        self.conic.solve()
    }
}

/// The bounded fallback and the relaxed allocator: min `|W (Γ x − u)|² + ρ Σ w_i |f_i|²
/// (+ λ |x − x_prev|²)` s.t. `x ∈ C`. Per command only `q` changes.
///
/// For huge commands `q` dwarfs `P` and the interior-point method stalls, so the whole
/// objective is divided by `scale ≥ 1` (same minimiser): `P/scale`, `q/scale`.
#[derive(Debug)]
pub(crate) struct RelaxedProblem {
    conic: Conic,
    /// `−2 Γᵀ W²`, so that `q = −2 Γᵀ W² u − 2λ x_prev`.
    q_of_u: DMatrix<f64>,
    smoothing: f64,
    p: CscMatrix<f64>,
    p_scaled: CscMatrix<f64>,
    /// `|q|∞` above which the objective is scaled down: what `P` gives at the largest thrust.
    q_reference: f64,
    scale: f64,
    q: Vec<f64>,
}

impl RelaxedProblem {
    pub fn new(vehicle: &TiltRotorVehicle, settings: &TiltSettings) -> Result<Self, TiltError> {
        let n = vehicle.len();
        let gamma = vehicle.effectiveness();
        let w2 = DMatrix::from_diagonal(&nalgebra::DVector::from_iterator(
            6,
            settings.wrench_weights.iter().map(|w| w * w),
        ));
        let mut hessian = gamma.transpose() * &w2 * gamma * 2.0;
        for j in 0..2 * n {
            hessian[(j, j)] +=
                2.0 * (settings.regularization * settings.rotor_weight(j / 2) + settings.smoothing);
        }
        // Upper triangle, dense: the pattern is fixed whatever the values.
        let upper: Vec<Vec<(usize, f64)>> = (0..2 * n)
            .map(|j| (0..=j).map(|r| (r, hessian[(r, j)])).collect())
            .collect();
        let p = csc(2 * n, &upper);
        let mut columns = vec![Vec::new(); 2 * n];
        let (mut b, mut cones) = (Vec::new(), Vec::new());
        thrust_set_rows(
            vehicle,
            settings.thrust_set,
            0,
            &mut columns,
            &mut b,
            &mut cones,
        );
        let a = csc(b.len(), &columns);
        let conic = Conic::new(&p, &a, &b, &cones, settings.clarabel()?, 0)?;
        let largest_thrust = vehicle
            .rotors()
            .iter()
            .map(|r| r.thrust_max())
            .fold(0.0, f64::max);
        let q_reference = hessian.amax() * largest_thrust;
        Ok(Self {
            conic,
            q_of_u: gamma.transpose() * &w2 * -2.0,
            smoothing: settings.smoothing,
            p_scaled: p.clone(),
            p,
            q_reference,
            scale: 1.0,
            q: vec![0.0; 2 * n],
        })
    }

    pub fn solve(&mut self, u: &[f64; 6], previous: &[f64]) -> Outcome<'_> {
        let lambda = self.smoothing;
        // q = −2 Γᵀ W² u − 2λ x_prev, into a buffer kept between solves.
        let mut largest = 0.0f64;
        for (j, (qj, p)) in self.q.iter_mut().zip(previous).enumerate() {
            *qj = (0..6).map(|r| self.q_of_u[(j, r)] * u[r]).sum::<f64>() - 2.0 * lambda * p;
            largest = largest.max(qj.abs());
        }
        let scale = (largest / self.q_reference).max(1.0);
        if scale != self.scale {
            for (scaled, base) in self.p_scaled.nzval.iter_mut().zip(&self.p.nzval) {
                *scaled = base / scale;
            }
            self.conic.set_p(&self.p_scaled);
            self.scale = scale;
        }
        self.conic.set_q(self.q.iter().map(|qi| qi / scale));
        let mut outcome = self.conic.solve();
        outcome.cost *= scale;
        outcome
    }
}
