//! The two conic programs, built once per allocator with an explicit sparsity pattern and
//! updated in place per command (only `b` or `q` change).

use clarabel::algebra::CscMatrix;
use clarabel::solver::{DefaultSettings, DefaultSolver, IPSolver, SolverStatus, SupportedConeT};
use nalgebra::DMatrix;

use crate::active_set::{ActiveSet, ActiveSetStatus};
use crate::cuts::{outer_half_planes, Polyhedral};
use crate::error::TiltError;
use crate::sets::{half_planes, half_planes_within, thrust_cap, HalfPlane, RotorBounds, ThrustSet};
use crate::settings::TiltSettings;
use crate::vehicle::{Rotor, TiltRotorVehicle};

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

    /// Rewrites the data of `C` (same pattern) from `layout`'s values.
    fn set_thrust_set(&mut self, layout: &SetLayout) {
        let a = layout.a_index.iter().zip(layout.a_values.iter());
        self.healthy &= self.solver.update_A(&a).is_ok();
        let b = layout.b_index.iter().zip(layout.b_values.iter());
        self.healthy &= self.solver.update_b(&b).is_ok();
    }

    fn solve(&mut self) -> Outcome<'_> {
        if !self.healthy {
            return Outcome {
                status: SolverStatus::NumericalError,
                x: &self.solver.solution.x,
                iterations: 0,
            };
        }
        self.solver.solve();
        let s = &self.solver.solution;
        Outcome {
            status: s.status,
            x: &s.x,
            iterations: s.iterations,
        }
    }
}

/// The active-set solver for a program, on the polytope or, for the cone, by its moving
/// tangents (`None` when switched off or when `H` cannot be inverted: then Clarabel alone),
/// with `H⁻¹` from `hessian`.
fn active_set_for(
    vehicle: &TiltRotorVehicle,
    settings: &TiltSettings,
    hessian: &DMatrix<f64>,
    equalities: Vec<f64>,
) -> Option<Polyhedral> {
    if !settings.active_set {
        return None;
    }
    let hinv = hessian.clone().cholesky()?.inverse();
    if !hinv.iter().all(|v| v.is_finite()) {
        return None;
    }
    let planes: Vec<_> = vehicle
        .rotors()
        .iter()
        .map(|r| match settings.thrust_set {
            ThrustSet::Soc => outer_half_planes(r, half_planes(r, ThrustSet::Soc)),
            ThrustSet::Polytope { .. } => half_planes(r, settings.thrust_set),
        })
        .collect();
    let scale = variable_limits(vehicle)
        .iter()
        .fold(0.0f64, |m, t| m.max(*t));
    // Symmetric: row-major is column-major.
    let solver = ActiveSet::new(
        hessian.iter().copied().collect(),
        hinv.iter().copied().collect(),
        equalities,
        &planes,
        scale,
    );
    Some(match settings.thrust_set {
        ThrustSet::Soc => Polyhedral::cone(solver, vehicle.rotors()),
        ThrustSet::Polytope { .. } => Polyhedral::polytope(solver),
    })
}

/// Runs the active-set solver if there is one: its status and iterations, or `None` when
/// Clarabel must solve (no solver, or it failed).
fn run_active_set(
    solver: Option<&mut Polyhedral>,
    c: &[f64],
    e: &[f64],
) -> Option<(SolverStatus, u32)> {
    let (status, iterations) = solver?.solve(c, e);
    let status = match status {
        ActiveSetStatus::Optimal => SolverStatus::Solved,
        // C is never empty (it holds its floor's mid point, whatever the call's bounds):
        // without equalities a claim of infeasibility is rounding (huge commands), and
        // Clarabel, which scales them, decides.
        ActiveSetStatus::Infeasible if !e.is_empty() => SolverStatus::PrimalInfeasible,
        ActiveSetStatus::Infeasible | ActiveSetStatus::Failed => return None,
    };
    Some((status, iterations))
}

/// The outcome of an active-set solve that ran.
fn active_outcome(
    solver: Option<&Polyhedral>,
    (status, iterations): (SolverStatus, u32),
) -> Outcome<'_> {
    Outcome {
        status,
        x: solver.map_or(&[][..], Polyhedral::x),
        iterations,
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
/// (`(f_max, f_y, f_z) ∈ SOC`) for the exact set. `columns` holds the `2n` columns of `A`.
/// Returns where the set's data goes, to be located in `A` once it is built
/// ([`SetLayout::locate`]).
fn thrust_set_rows(
    vehicle: &TiltRotorVehicle,
    set: ThrustSet,
    start: usize,
    columns: &mut [Vec<(usize, f64)>],
    b: &mut Vec<f64>,
    cones: &mut Vec<SupportedConeT<f64>>,
) -> SetLayout {
    let mut layout = SetLayout {
        a_index: Vec::new(),
        a_values: Vec::new(),
        b_index: Vec::new(),
        b_values: Vec::new(),
        planes: Vec::new(),
        rotor_planes: Vec::new(),
        set,
    };
    let mut row = start;
    let mut linear = 0;
    let (pairs, _) = columns.as_chunks_mut::<2>();
    for (i, ([fy, fz], rotor)) in pairs.iter_mut().zip(vehicle.rotors()).enumerate() {
        for (a, bound) in half_planes(rotor, set) {
            // (column, position in it) for now; an index into `nzval` in `SetLayout::locate`.
            layout
                .a_index
                .extend([2 * i, fy.len(), 2 * i + 1, fz.len()]);
            fy.push((row, a[0]));
            fz.push((row, a[1]));
            layout.b_index.push(b.len());
            b.push(bound);
            row += 1;
            linear += 1;
        }
    }
    cones.push(SupportedConeT::NonnegativeConeT(linear));
    if set == ThrustSet::Soc {
        for ([fy, fz], rotor) in pairs.iter_mut().zip(vehicle.rotors()) {
            fy.push((row + 1, -1.0));
            fz.push((row + 2, -1.0));
            layout.b_index.push(b.len());
            b.extend([rotor.thrust_max(), 0.0, 0.0]);
            cones.push(SupportedConeT::SecondOrderConeT(3));
            row += 3;
        }
    }
    layout
}

/// Where the data of `C` sits in a program, so that a call's bounds rewrite it in place (the
/// pattern of `A` and the rows never change): per rotor and half-plane the `nzval` indices
/// of its two entries in `A` and its row of `b`, then per rotor the row of its cone's
/// radius `k_f ω_hi²`; with buffers for the values.
#[derive(Debug)]
struct SetLayout {
    a_index: Vec<usize>,
    a_values: Vec<f64>,
    b_index: Vec<usize>,
    b_values: Vec<f64>,
    /// Every rotor's half-planes in order (for the active set), and one rotor's.
    planes: Vec<HalfPlane>,
    rotor_planes: Vec<HalfPlane>,
    set: ThrustSet,
}

impl SetLayout {
    /// Turns the `(column, position)` pairs of [`thrust_set_rows`] into `nzval` indices of `a`.
    fn locate(mut self, a: &CscMatrix<f64>) -> Self {
        let pairs: Vec<usize> = self
            .a_index
            .as_chunks::<2>()
            .0
            .iter()
            .map(|&[column, position]| a.colptr.get(column).copied().unwrap_or(0) + position)
            .collect();
        self.a_values = vec![0.0; pairs.len()];
        self.a_index = pairs;
        self.b_values = vec![0.0; self.b_index.len()];
        self
    }

    /// Fills the values for `bounds` (one per rotor).
    fn fill(&mut self, rotors: &[Rotor], bounds: &[RotorBounds]) {
        self.planes.clear();
        for (rotor, b) in rotors.iter().zip(bounds) {
            half_planes_within(rotor, b, self.set, &mut self.rotor_planes);
            self.planes.extend_from_slice(&self.rotor_planes);
        }
        let (a_pairs, _) = self.a_values.as_chunks_mut::<2>();
        for ((slot, bound), (a, value)) in a_pairs
            .iter_mut()
            .zip(self.b_values.iter_mut())
            .zip(&self.planes)
        {
            *slot = *a;
            *bound = *value;
        }
        let caps = self
            .b_values
            .get_mut(self.planes.len()..)
            .unwrap_or_default();
        for (slot, (rotor, b)) in caps.iter_mut().zip(rotors.iter().zip(bounds)) {
            *slot = thrust_cap(rotor, b);
        }
    }

    /// Writes the vehicle's own limits into `conic` through the in-place update, right after
    /// set-up: Clarabel equilibrates updated data in one pass, set-up's in several, so only
    /// then does a fresh program hold the same bits as one whose bounds came back to these.
    fn write_own(&mut self, conic: &mut Conic, vehicle: &TiltRotorVehicle) {
        let own: Vec<RotorBounds> = vehicle.rotors().iter().map(RotorBounds::of).collect();
        self.write(conic, None, vehicle, &own);
    }

    /// Writes the values into `conic` and, if there is one, the active set.
    fn write(
        &mut self,
        conic: &mut Conic,
        active: Option<&mut Polyhedral>,
        vehicle: &TiltRotorVehicle,
        bounds: &[RotorBounds],
    ) {
        self.fill(vehicle.rotors(), bounds);
        conic.set_thrust_set(self);
        if let Some(active) = active {
            active.set_bounds(&self.planes, vehicle.rotors(), bounds);
        }
    }
}

/// Each variable's largest magnitude over `C`: its rotor's `T_max`.
fn variable_limits(vehicle: &TiltRotorVehicle) -> Vec<f64> {
    vehicle
        .rotors()
        .iter()
        .flat_map(|r| [r.thrust_max(); 2])
        .collect()
}

/// Refuses a program whose objective could overflow over `C` (so a cost could be NaN),
/// from a bound on its magnitude there.
fn check_bound(name: &'static str, bound: f64) -> Result<(), TiltError> {
    if bound.is_finite() {
        Ok(())
    } else {
        Err(TiltError::invalid(
            name,
            bound,
            "finite: weights or smoothing too large for this vehicle's thrusts",
        ))
    }
}

/// Problem 2 of the paper: min `xᵀ D x − 2λ x_prevᵀ x` (that is `Σ w_i |f_i|² + λ |x −
/// x_prev|²` less a constant) s.t. `Γ x = u`, `x ∈ C`. Per command: `b[0..6] = u`, and
/// `q = −2λ x_prev` when smoothing.
#[derive(Debug)]
pub(crate) struct ExactProblem {
    conic: Conic,
    active: Option<Polyhedral>,
    layout: SetLayout,
    /// The active set's linear term `−2λ x_prev`.
    c: Vec<f64>,
    /// `D = diag(w_i + λ)`.
    diagonal: Vec<f64>,
    smoothing: f64,
}

impl ExactProblem {
    pub fn new(vehicle: &TiltRotorVehicle, settings: &TiltSettings) -> Result<Self, TiltError> {
        let n = vehicle.len();
        let diagonal = settings.cost_diagonal(n);
        let limits = variable_limits(vehicle);
        let lambda = settings.smoothing;
        check_bound(
            "Problem 2's objective bound Σ (D + 2λ) T_max²",
            diagonal
                .iter()
                .zip(&limits)
                .map(|(d, t)| (d + 2.0 * lambda) * t * t)
                .sum(),
        )?;
        let mut columns: Vec<Vec<(usize, f64)>> = vehicle
            .effectiveness()
            .column_iter()
            .map(|c| c.iter().copied().enumerate().collect())
            .collect();
        let mut b = vec![0.0; 6];
        let mut cones = vec![SupportedConeT::ZeroConeT(6)];
        let layout = thrust_set_rows(
            vehicle,
            settings.thrust_set,
            6,
            &mut columns,
            &mut b,
            &mut cones,
        );
        let a = csc(b.len(), &columns);
        let mut layout = layout.locate(&a);
        // Clarabel's ½ xᵀ P x: P = 2D.
        let p_columns: Vec<Vec<(usize, f64)>> = diagonal
            .iter()
            .enumerate()
            .map(|(j, d)| vec![(j, 2.0 * d)])
            .collect();
        let p = csc(2 * n, &p_columns);
        let mut conic = Conic::new(&p, &a, &b, &cones, settings.clarabel()?, 6)?;
        layout.write_own(&mut conic, vehicle);
        let hessian = DMatrix::from_diagonal(&nalgebra::DVector::from_iterator(
            2 * n,
            diagonal.iter().map(|d| 2.0 * d),
        ));
        let gamma_rows = vehicle
            .effectiveness()
            .transpose()
            .iter()
            .copied()
            .collect();
        Ok(Self {
            conic,
            active: active_set_for(vehicle, settings, &hessian, gamma_rows),
            layout,
            c: vec![0.0; 2 * n],
            diagonal,
            smoothing: lambda,
        })
    }

    /// Rebuilds `C` in place on one call's bounds (one per rotor).
    pub fn set_bounds(&mut self, vehicle: &TiltRotorVehicle, bounds: &[RotorBounds]) {
        self.layout
            .write(&mut self.conic, self.active.as_mut(), vehicle, bounds);
    }

    pub fn solve(&mut self, u: &[f64; 6], previous: &[f64]) -> Outcome<'_> {
        let lambda = self.smoothing;
        for (c, p) in self.c.iter_mut().zip(previous) {
            *c = -2.0 * lambda * p;
        }
        if let Some(ran) = run_active_set(self.active.as_mut(), &self.c, u) {
            return active_outcome(self.active.as_ref(), ran);
        }
        if self.smoothing > 0.0 {
            let lambda = self.smoothing;
            self.conic.set_q(previous.iter().map(|x| -2.0 * lambda * x));
        }
        self.conic.set_b_head(u.iter().copied());
        self.conic.solve()
    }

    /// The objective `xᵀ D x − 2λ x_prevᵀ x` at `x`.
    pub fn objective(&self, x: &[f64], previous: &[f64]) -> f64 {
        x.iter()
            .zip(&self.diagonal)
            .zip(previous)
            .map(|((x, d), p)| d * x * x - 2.0 * self.smoothing * p * x)
            .sum()
    }
}

/// Commands up to this multiple of the vehicle's reach go to the fallback's active set.
const ACTIVE_SET_REACH: f64 = 100.0;

/// The bounded fallback and the relaxed allocator: min `|W (Γ x − u)|² + ρ Σ w_i |f_i|²
/// (+ λ |x − x_prev|²)` s.t. `x ∈ C`, as Clarabel's `½ xᵀ P x + qᵀ x` with
/// `P = 2 (Γᵀ W² Γ + ρ diag(w) + λ I)` and `q = −2 Γᵀ W² u − 2λ x_prev` (the objective less
/// the constants `|W u|² + λ |x_prev|²`). Per command only `q` changes.
///
/// For huge commands `q` dwarfs `P` and the interior-point method stalls, so the whole
/// objective is divided by `scale ≥ 1` (same minimiser): `P/scale`, `q/scale`.
#[derive(Debug)]
pub(crate) struct RelaxedProblem {
    conic: Conic,
    active: Option<Polyhedral>,
    layout: SetLayout,
    /// The active set's linear term `q`, unscaled.
    c: Vec<f64>,
    /// The largest component of any wrench the vehicle can produce.
    reach: f64,
    /// `P`, dense, for the objective.
    hessian: DMatrix<f64>,
    /// Rows of `−2 Γᵀ W²`, so that `q = −2 Γᵀ W² u − 2λ x_prev`.
    q_of_u: Vec<[f64; 6]>,
    smoothing: f64,
    p: CscMatrix<f64>,
    p_scaled: CscMatrix<f64>,
    /// `|q|∞` above which the objective is scaled down: what `P` gives at the largest thrust.
    q_reference: f64,
    /// `1/scale` of the last solve.
    p_factor: f64,
    /// The last `q` as `σ q_unit`, `σ = max(1, |u|∞)`: `q_unit` cannot overflow.
    q_unit: Vec<f64>,
    sigma: f64,
}

impl RelaxedProblem {
    pub fn new(vehicle: &TiltRotorVehicle, settings: &TiltSettings) -> Result<Self, TiltError> {
        let n = vehicle.len();
        let gamma = vehicle.effectiveness();
        let w2 = DMatrix::from_diagonal(&nalgebra::DVector::from_iterator(
            6,
            settings.wrench_weights.iter().map(|w| w * w),
        ));
        let lambda = settings.smoothing;
        let penalty = nalgebra::DVector::from_iterator(
            2 * n,
            (0..2 * n).map(|j| settings.regularization * settings.rotor_weight(j / 2) + lambda),
        );
        let hessian = (gamma.transpose() * &w2 * gamma + DMatrix::from_diagonal(&penalty)) * 2.0;
        let q_of_u = gamma.transpose() * &w2 * -2.0;
        let q_of_u: Vec<[f64; 6]> = q_of_u
            .row_iter()
            .map(|row| {
                let mut r = [0.0; 6];
                for (slot, v) in r.iter_mut().zip(row.iter()) {
                    *slot = *v;
                }
                r
            })
            .collect();
        // Over C, |x_j| ≤ t_j, |u/σ| ≤ 1 and |x_prev/σ| ≤ t: this bounds both terms of the
        // objective, entries of P and q included.
        let limits = variable_limits(vehicle);
        let quadratic: f64 = hessian
            .column_iter()
            .zip(&limits)
            .map(|(column, tj)| {
                tj * column
                    .iter()
                    .zip(&limits)
                    .map(|(h, t)| h.abs() * t)
                    .sum::<f64>()
            })
            .sum();
        let linear: f64 = q_of_u
            .iter()
            .zip(&limits)
            .map(|(row, t)| t * (row.iter().map(|v| v.abs()).sum::<f64>() + 2.0 * lambda * t))
            .sum();
        check_bound(
            "fallback objective bound ½ tᵀ|P|t + tᵀ|q|",
            0.5 * quadratic + linear,
        )?;
        let largest_thrust = limits.iter().fold(0.0, |m: f64, t| m.max(*t));
        let q_reference = hessian.amax() * largest_thrust;
        if !q_reference.is_normal() {
            return Err(TiltError::invalid(
                "fallback scale |P|max T_max",
                q_reference,
                "finite, positive and normal: weights too small for this vehicle's thrusts",
            ));
        }
        // Upper triangle, dense: the pattern is fixed whatever the values.
        let upper: Vec<Vec<(usize, f64)>> = hessian
            .column_iter()
            .enumerate()
            .map(|(j, column)| column.iter().copied().take(j + 1).enumerate().collect())
            .collect();
        let p = csc(2 * n, &upper);
        let mut columns = vec![Vec::new(); 2 * n];
        let (mut b, mut cones) = (Vec::new(), Vec::new());
        let layout = thrust_set_rows(
            vehicle,
            settings.thrust_set,
            0,
            &mut columns,
            &mut b,
            &mut cones,
        );
        let a = csc(b.len(), &columns);
        let mut layout = layout.locate(&a);
        let mut conic = Conic::new(&p, &a, &b, &cones, settings.clarabel()?, 0)?;
        // Clarabel equilibrates an updated `P` in one pass, set-up's in several: the last
        // bits differ. Written through the update once now, `P` holds the same bits in a
        // fresh program as after any rescaling and back, so a result does not depend on
        // the commands before it. The same for `C` (`A` and `b`) and per-call bounds.
        conic.set_p(&p);
        layout.write_own(&mut conic, vehicle);
        Ok(Self {
            conic,
            active: active_set_for(vehicle, settings, &hessian, Vec::new()),
            layout,
            c: vec![0.0; 2 * n],
            reach: vehicle.max_wrench().iter().fold(0.0f64, |m, r| m.max(*r)),
            hessian,
            q_of_u,
            smoothing: lambda,
            p_scaled: p.clone(),
            p,
            q_reference,
            p_factor: 1.0,
            q_unit: vec![0.0; 2 * n],
            sigma: 1.0,
        })
    }

    /// Rebuilds `C` in place on one call's bounds (one per rotor).
    pub fn set_bounds(&mut self, vehicle: &TiltRotorVehicle, bounds: &[RotorBounds]) {
        self.layout
            .write(&mut self.conic, self.active.as_mut(), vehicle, bounds);
    }

    pub fn solve(&mut self, u: &[f64; 6], previous: &[f64]) -> Outcome<'_> {
        let sigma = u.iter().fold(1.0f64, |m, x| m.max(x.abs()));
        let unit = u.map(|x| x / sigma);
        let lambda = self.smoothing;
        for (qj, (row, p)) in self.q_unit.iter_mut().zip(self.q_of_u.iter().zip(previous)) {
            let tracking: f64 = row.iter().zip(&unit).map(|(a, b)| a * b).sum();
            *qj = tracking - 2.0 * lambda * (p / sigma);
        }
        self.sigma = sigma;
        for (c, q) in self.c.iter_mut().zip(&self.q_unit) {
            *c = sigma * q;
        }
        // The dual method's x = x_free − H⁻¹ Aᵀ λ carries rounding of order ε |x_free|, and
        // |x_free| grows with |u|: far beyond reach Clarabel, which rescales, solves.
        let moderate = sigma <= ACTIVE_SET_REACH * self.reach;
        if let Some(ran) = run_active_set(self.active.as_mut().filter(|_| moderate), &self.c, &[]) {
            return active_outcome(self.active.as_ref(), ran);
        }
        // q / scale = (σ / scale) q_unit with scale = max(1, σ |q_unit|∞ / q_reference),
        // written so that neither factor overflows.
        let largest = self.q_unit.iter().fold(0.0f64, |m, q| m.max(q.abs()));
        let q_factor = if largest * sigma <= self.q_reference {
            sigma
        } else {
            self.q_reference / largest
        };
        let p_factor = q_factor / sigma;
        if p_factor != self.p_factor {
            for (scaled, base) in self.p_scaled.nzval.iter_mut().zip(&self.p.nzval) {
                *scaled = base * p_factor;
            }
            self.conic.set_p(&self.p_scaled);
            self.p_factor = p_factor;
        }
        self.conic.set_q(self.q_unit.iter().map(|q| q * q_factor));
        self.conic.solve()
    }

    /// The objective `½ xᵀ P x + qᵀ x` at `x`, with `q` of the last solve, unscaled. Finite
    /// over `C` unless `|u|` nears `f64::MAX` (then ±inf, never NaN: the quadratic term is
    /// bounded at construction).
    pub fn objective(&self, x: &[f64]) -> f64 {
        let quadratic: f64 = self
            .hessian
            .column_iter()
            .zip(x)
            .map(|(column, xj)| xj * column.iter().zip(x).map(|(h, xi)| h * xi).sum::<f64>())
            .sum();
        let linear: f64 = self.q_unit.iter().zip(x).map(|(q, x)| q * x).sum();
        0.5 * quadratic + self.sigma * linear
    }
}
