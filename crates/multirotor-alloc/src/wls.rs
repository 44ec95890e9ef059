//! Weighted least squares with box constraints, by a primal active-set method.
//!
//! `min ‖W_v (A u − v)‖² + γ² ‖W_u (u − u_pref)‖²` subject to `lower ≤ u ≤ upper`, the
//! formulation of Paparazzi's and Indiflight's `wls_alloc` and of the Rust crate
//! `wls-alloc` (noidvan/wls-alloc, `src/setup.rs` for `W_u` and `γ`, `src/solver.rs` for the
//! active-set iteration), which follow Smeur, Höppener & de Wagter (2017) and Blaha's
//! ActiveSetCtlAlloc. Followed from their description; differences from that code:
//!
//! - double precision, and the equality-constrained subproblem is solved through the
//!   normal equations `H_FF z_F = c_F − H_FB u_B` (`H = AᵀW_v²A + γ²W_u²`, Cholesky)
//!   instead of an incrementally updated QR of the stacked matrix: with `γ` chosen by the
//!   rule below, `cond(H) ≲ 4·10⁵`, so squaring the condition number costs nothing in f64,
//!   and `H` is formed once per vehicle instead of factoring the stacked matrix per call;
//! - bound variables are masked (identity rows) rather than permuted, so the code needs
//!   no permutation bookkeeping;
//! - tolerances are relative to the problem's scale (wls-alloc uses an absolute `10⁻⁴`,
//!   right for its normalised `[0, 1]` inputs, not for `u = ω²` in rad²/s²);
//! - an input with `lower = upper` is pinned and never freed (wls-alloc would free and
//!   re-bind it on every iteration until `max_iter`).

use crate::allocate::Law;
use crate::error::MultirotorError;
use crate::method::{Kind, Method, Setting, Spec};
use crate::vehicle::{Multirotor, MAX_ROTORS};

/// `θ` of wls-alloc's `γ` rule (`γ ≥ √σ θ / max W_u`), the value its examples use.
pub const GAMMA_THETA: f64 = 2e-9;
/// Target condition number of wls-alloc's `γ` rule (`γ ≥ √(σ / κ)`), the value its
/// examples use.
pub const GAMMA_COND_BOUND: f64 = 4e5;
/// Smallest actuator weight after normalisation (wls-alloc's `MIN_DIAG_CLAMP`).
const MIN_WEIGHT: f64 = 1e-6;
/// Relative tolerance of the bound checks (of `|u|`) and of the multiplier signs (of the
/// gradient's scale).
const REL_TOL: f64 = 1e-11;

pub(crate) type Square = [[f64; MAX_ROTORS]; MAX_ROTORS];

/// The fixed part of a WLS problem: everything that depends on the vehicle and the
/// weights, not on the command.
#[derive(Debug, Clone)]
pub struct WlsProblem {
    n: usize,
    /// `H = AᵀW_v²A + γ²W_u²` (only the leading `n × n` block is used).
    hessian: Square,
    /// Row `i`: `W_v² a_i` (`a_i` the `i`-th column of `A`), so `c_i = (W_v² a_i)·v + …`.
    weighted_columns: [[f64; 4]; MAX_ROTORS],
    /// `γ² W_u,i² u_pref,i`, the regulariser's part of `c`.
    pull: [f64; MAX_ROTORS],
    /// The largest diagonal entry of `H`, the scale of the multiplier tolerance.
    hessian_scale: f64,
    /// The Cholesky factor of `H` itself: the subproblem with every input free, which is
    /// a cold start's first and the unsaturated command's only one, needs no factoring.
    full_factor: Square,
    gamma: f64,
    wu: [f64; MAX_ROTORS],
    max_iter: usize,
}

/// The warm state carried from one call to the next: the previous solution and working
/// set (`0` free, `+1` at its upper bound, `-1` at its lower bound).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WlsState {
    /// The last solution (`n` leading entries used).
    pub u: [f64; MAX_ROTORS],
    /// The last working set.
    pub working_set: [i8; MAX_ROTORS],
}

/// How one solve ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct WlsOutcome {
    /// Subproblems solved.
    pub iterations: usize,
    /// `true` when the KKT conditions hold; `false` when `max_iter` ran out first (the
    /// solution is then the last feasible iterate, never outside the bounds).
    pub converged: bool,
}

/// A subproblem's matrix was not positive definite (only possible with a user-given `γ`
/// so small that `H_FF` is numerically singular).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct SingularSubproblem;

impl WlsState {
    /// A cold state: every input free, at `start`.
    pub fn cold(start: &[f64]) -> Self {
        let mut u = [0.0; MAX_ROTORS];
        for (slot, &s) in u.iter_mut().zip(start) {
            *slot = s;
        }
        Self {
            u,
            working_set: [0; MAX_ROTORS],
        }
    }
}

/// `W_u` normalised by its minimum (clamped at `10⁻⁶`, as wls-alloc does).
fn normalised(wu: &[f64]) -> [f64; MAX_ROTORS] {
    let min = wu
        .iter()
        .copied()
        .fold(f64::INFINITY, f64::min)
        .max(MIN_WEIGHT);
    let mut out = [0.0; MAX_ROTORS];
    for (slot, &w) in out.iter_mut().zip(wu) {
        *slot = w / min;
    }
    out
}

/// wls-alloc's `γ`: `σ` is the Gershgorin bound of the largest eigenvalue of
/// `(W_v A)(W_v A)ᵀ`, and `γ = max(√(σ/κ), √σ θ / max W_u)`. Like wls-alloc's
/// `setup.rs`, the off-diagonal entry `(i, j)`, `i < j`, carries `w_v,i²` (its row's
/// weight) on both sides of the diagonal; the diagonal is exact.
pub fn default_gamma(columns: &[[f64; 4]], wv: &[f64; 4], wu_normalised_max: f64) -> f64 {
    let mut gram = [[0.0; 4]; 4];
    for (i, row) in gram.iter_mut().enumerate() {
        for (j, entry) in row.iter_mut().enumerate() {
            let (lo, hi) = (i.min(j), i.max(j));
            let dot: f64 = columns
                .iter()
                .map(|c| c.get(lo).copied().unwrap_or(0.0) * c.get(hi).copied().unwrap_or(0.0))
                .sum();
            let w = wv.get(lo).copied().unwrap_or(0.0);
            *entry = dot * w * w;
        }
    }
    let sigma = gram
        .iter()
        .enumerate()
        .map(|(i, row)| {
            row.iter()
                .enumerate()
                .map(|(j, &x)| if i == j { x } else { x.abs() })
                .sum::<f64>()
        })
        .fold(0.0, f64::max);
    (sigma / GAMMA_COND_BOUND)
        .sqrt()
        .max(sigma.sqrt() * GAMMA_THETA / wu_normalised_max)
}

impl WlsProblem {
    /// Builds the problem for the `n = columns.len()` inputs whose effectiveness columns
    /// are `columns` (`[T, L, M, N]` per unit of `u_i`).
    pub fn new(
        columns: &[[f64; 4]],
        wv: [f64; 4],
        wu: &[f64],
        u_pref: &[f64],
        gamma: Option<f64>,
        max_iter: usize,
    ) -> Result<Self, MultirotorError> {
        let n = columns.len();
        if n == 0 || n > MAX_ROTORS {
            return Err(MultirotorError::RotorCount { n });
        }
        for (name, got) in [("wu", wu.len()), ("u_pref", u_pref.len())] {
            if got != n {
                return Err(MultirotorError::LengthMismatch {
                    name,
                    expected: n,
                    got,
                });
            }
        }
        let positive = |x: &f64| x.is_finite() && *x > 0.0;
        if let Some((i, &w)) = wv.iter().enumerate().find(|(_, w)| !positive(w)) {
            return Err(MultirotorError::invalid("wv", Some(i), w, "finite and > 0"));
        }
        if let Some((i, &w)) = wu.iter().enumerate().find(|(_, w)| !positive(w)) {
            return Err(MultirotorError::invalid("wu", Some(i), w, "finite and > 0"));
        }
        if let Some((i, &p)) = u_pref.iter().enumerate().find(|(_, p)| !p.is_finite()) {
            return Err(MultirotorError::invalid("u_pref", Some(i), p, "finite"));
        }
        if max_iter == 0 {
            return Err(MultirotorError::invalid(
                "max_iter",
                None,
                0.0,
                "at least 1",
            ));
        }
        let wu = normalised(wu);
        let wu_max = wu.iter().copied().fold(0.0, f64::max);
        let gamma = match gamma {
            Some(g) if g.is_finite() && g > 0.0 => g,
            Some(g) => {
                return Err(MultirotorError::invalid(
                    "gamma",
                    None,
                    g,
                    "finite and > 0 (None for the default rule)",
                ))
            }
            None => default_gamma(columns, &wv, wu_max),
        };
        let wv2 = wv.map(|w| w * w);
        let mut weighted_columns = [[0.0; 4]; MAX_ROTORS];
        for (slot, column) in weighted_columns.iter_mut().zip(columns) {
            *slot = core::array::from_fn(|r| {
                column.get(r).copied().unwrap_or(0.0) * wv2.get(r).copied().unwrap_or(0.0)
            });
        }
        let mut hessian = [[0.0; MAX_ROTORS]; MAX_ROTORS];
        for (i, (row, wci)) in hessian.iter_mut().zip(&weighted_columns).enumerate() {
            for (j, (entry, cj)) in row.iter_mut().zip(columns).enumerate() {
                *entry = wci.iter().zip(cj).map(|(a, b)| a * b).sum();
                if i == j {
                    let w = wu.get(i).copied().unwrap_or(0.0);
                    *entry += gamma * gamma * w * w;
                }
            }
        }
        let mut pull = [0.0; MAX_ROTORS];
        for ((slot, &w), &p) in pull.iter_mut().zip(&wu).zip(u_pref) {
            *slot = gamma * gamma * w * w * p;
        }
        let hessian_scale = hessian
            .iter()
            .enumerate()
            .map(|(i, row)| row.get(i).copied().unwrap_or(0.0))
            .fold(0.0, f64::max);
        let mut full_factor = hessian;
        cholesky(&mut full_factor, n).map_err(|SingularSubproblem| {
            MultirotorError::invalid(
                "gamma",
                None,
                gamma,
                "large enough for A^T Wv^2 A + gamma^2 Wu^2 to be positive definite",
            )
        })?;
        Ok(Self {
            n,
            hessian,
            full_factor,
            weighted_columns,
            pull,
            hessian_scale,
            gamma,
            wu,
            max_iter,
        })
    }

    /// Number of inputs.
    pub fn len(&self) -> usize {
        self.n
    }

    /// Always `false` (a problem has at least one input).
    pub fn is_empty(&self) -> bool {
        self.n == 0
    }

    /// The regularisation weight `γ` in use (given or from the rule).
    pub fn gamma(&self) -> f64 {
        self.gamma
    }

    /// `W_u` after normalisation by its minimum.
    pub fn wu(&self) -> &[f64] {
        self.wu.get(..self.n).unwrap_or(&[])
    }

    /// The iteration limit.
    pub fn max_iter(&self) -> usize {
        self.max_iter
    }

    /// The cost's gradient half, `H u − c`, at `u` for the command whose `c` is given.
    fn gradient(&self, u: &[f64; MAX_ROTORS], c: &[f64; MAX_ROTORS]) -> [f64; MAX_ROTORS] {
        let mut g = [0.0; MAX_ROTORS];
        for ((slot, row), ci) in g.iter_mut().zip(&self.hessian).zip(c).take(self.n) {
            *slot = row
                .iter()
                .zip(u)
                .take(self.n)
                .map(|(h, x)| h * x)
                .sum::<f64>()
                - ci;
        }
        g
    }

    /// Solves for command `v` within `[lower, upper]` (each of length `n`, `lower ≤
    /// upper`, finite: the caller checks), continuing from `state` and leaving the
    /// solution and working set in it.
    pub fn solve(
        &self,
        v: &[f64; 4],
        lower: &[f64],
        upper: &[f64],
        state: &mut WlsState,
    ) -> Result<WlsOutcome, SingularSubproblem> {
        let n = self.n;
        // c = AᵀW_v² v + γ² W_u² u_pref.
        let mut c = [0.0; MAX_ROTORS];
        for ((slot, wc), p) in c.iter_mut().zip(&self.weighted_columns).zip(&self.pull) {
            *slot = wc.iter().zip(v).map(|(a, b)| a * b).sum::<f64>() + p;
        }
        let mut lo = [0.0; MAX_ROTORS];
        let mut hi = [0.0; MAX_ROTORS];
        for (((l, h), &a), &b) in lo.iter_mut().zip(hi.iter_mut()).zip(lower).zip(upper) {
            *l = a;
            *h = b;
        }
        let u_scale = lo
            .iter()
            .chain(&hi)
            .take(2 * MAX_ROTORS)
            .fold(0.0_f64, |m, x| m.max(x.abs()))
            .max(f64::MIN_POSITIVE);
        let u_tol = REL_TOL * u_scale;
        let g_tol = REL_TOL * self.hessian_scale * u_scale;

        // A feasible start on the previous working set; pinned inputs are bound for good.
        let ws = &mut state.working_set;
        let u = &mut state.u;
        for (((x, w), &l), &h) in u.iter_mut().zip(ws.iter_mut()).zip(&lo).zip(&hi).take(n) {
            if l >= h {
                *w = 1;
            }
            *x = match *w {
                0 => x.max(l).min(h),
                w if w > 0 => h,
                _ => l,
            };
            if !x.is_finite() {
                *x = 0.5 * (l + h);
                *w = 0;
            }
        }

        let mut iterations = 0;
        while iterations < self.max_iter {
            iterations += 1;
            let z = self.subproblem(&c, u, ws)?;
            // The free inputs that z pushes past a bound, and the longest step kept inside.
            let mut step = 1.0;
            let mut blocking = None;
            for (i, ((((&zi, &ui), &w), &l), &h)) in z
                .iter()
                .zip(u.iter())
                .zip(ws.iter())
                .zip(&lo)
                .zip(&hi)
                .take(n)
                .enumerate()
            {
                if w != 0 {
                    continue;
                }
                let (limit, side) = if zi > h + u_tol {
                    (h, 1)
                } else if zi < l - u_tol {
                    (l, -1)
                } else {
                    continue;
                };
                let alpha = ((limit - ui) / (zi - ui)).clamp(0.0, 1.0);
                if alpha < step || blocking.is_none() {
                    step = alpha;
                    blocking = Some((i, side, limit));
                }
            }
            match blocking {
                Some((i, side, limit)) => {
                    for ((x, &zi), &w) in u.iter_mut().zip(&z).zip(ws.iter()).take(n) {
                        if w == 0 {
                            *x += step * (zi - *x);
                        }
                    }
                    if let (Some(x), Some(w)) = (u.get_mut(i), ws.get_mut(i)) {
                        *x = limit;
                        *w = side;
                    }
                }
                None => {
                    for (((x, &zi), &w), (&l, &h)) in u
                        .iter_mut()
                        .zip(&z)
                        .zip(ws.iter())
                        .zip(lo.iter().zip(&hi))
                        .take(n)
                    {
                        if w == 0 {
                            *x = zi.max(l).min(h);
                        }
                    }
                    // Free the bound input whose multiplier has the wrong sign the most.
                    let g = self.gradient(u, &c);
                    let mut worst = g_tol;
                    let mut release = None;
                    for (i, ((&gi, &w), (&l, &h))) in g
                        .iter()
                        .zip(ws.iter())
                        .zip(lo.iter().zip(&hi))
                        .take(n)
                        .enumerate()
                    {
                        let violation = f64::from(w) * gi;
                        if w != 0 && l < h && violation > worst {
                            worst = violation;
                            release = Some(i);
                        }
                    }
                    match release.and_then(|i| ws.get_mut(i)) {
                        Some(w) => *w = 0,
                        None => {
                            return Ok(WlsOutcome {
                                iterations,
                                converged: true,
                            })
                        }
                    }
                }
            }
        }
        Ok(WlsOutcome {
            iterations,
            converged: false,
        })
    }

    /// The minimiser over the free inputs with the bound ones held: `H_FF z_F = c_F −
    /// H_FB u_B`, solved as one masked `n × n` system (identity rows for bound inputs).
    fn subproblem(
        &self,
        c: &[f64; MAX_ROTORS],
        u: &[f64; MAX_ROTORS],
        ws: &[i8; MAX_ROTORS],
    ) -> Result<[f64; MAX_ROTORS], SingularSubproblem> {
        let n = self.n;
        if ws.iter().take(n).all(|&w| w == 0) {
            let mut z = *c;
            substitute(&self.full_factor, &mut z, n);
            return Ok(z);
        }
        let mut m = [[0.0; MAX_ROTORS]; MAX_ROTORS];
        let mut rhs = [0.0; MAX_ROTORS];
        for (i, (((row, hrow), r), (&wi, &ci))) in m
            .iter_mut()
            .zip(&self.hessian)
            .zip(rhs.iter_mut())
            .zip(ws.iter().zip(c))
            .take(n)
            .enumerate()
        {
            if wi != 0 {
                if let Some(d) = row.get_mut(i) {
                    *d = 1.0;
                }
                *r = u.get(i).copied().unwrap_or(0.0);
                continue;
            }
            *r = ci;
            for ((entry, &h), (&wj, &uj)) in row.iter_mut().zip(hrow).zip(ws.iter().zip(u)).take(n)
            {
                if wj == 0 {
                    *entry = h;
                } else {
                    *r -= h * uj;
                }
            }
        }
        cholesky_solve(&mut m, &mut rhs, n)?;
        Ok(rhs)
    }
}

/// Solves `M x = b` in place for symmetric positive definite `M` (leading `n × n` block):
/// `M` becomes its Cholesky factor `L` (lower triangle), `b` becomes `x`.
pub(crate) fn cholesky_solve(
    m: &mut Square,
    b: &mut [f64; MAX_ROTORS],
    n: usize,
) -> Result<(), SingularSubproblem> {
    cholesky(m, n)?;
    substitute(m, b, n);
    Ok(())
}

/// Overwrites the leading `n × n` block of symmetric positive definite `m` with its
/// Cholesky factor `L` (lower triangle).
fn cholesky(m: &mut Square, n: usize) -> Result<(), SingularSubproblem> {
    for i in 0..n {
        let (done, rest) = m.split_at_mut(i);
        let Some(row_i) = rest.first_mut() else {
            return Err(SingularSubproblem);
        };
        for (j, row_j) in done.iter().enumerate() {
            let dot: f64 = row_i.iter().zip(row_j).take(j).map(|(a, b)| a * b).sum();
            let pivot = row_j.get(j).copied().unwrap_or(1.0);
            if let Some(x) = row_i.get_mut(j) {
                *x = (*x - dot) / pivot;
            }
        }
        let dot: f64 = row_i.iter().take(i).map(|a| a * a).sum();
        let Some(d) = row_i.get_mut(i) else {
            return Err(SingularSubproblem);
        };
        // A pivot this far below its diagonal means H_FF is numerically singular.
        let s = *d - dot;
        if s.is_nan() || s <= 1e-13 * *d {
            return Err(SingularSubproblem);
        }
        *d = s.sqrt();
    }
    Ok(())
}

/// Solves `L Lᵀ x = b` in place with the factor `m` from [`cholesky`].
fn substitute(m: &Square, b: &mut [f64; MAX_ROTORS], n: usize) {
    // L y = b.
    for i in 0..n {
        let (Some(row), Some(&bi)) = (m.get(i), b.get(i)) else {
            return;
        };
        let dot: f64 = row.iter().zip(b.iter()).take(i).map(|(a, x)| a * x).sum();
        let d = row.get(i).copied().unwrap_or(1.0);
        if let Some(x) = b.get_mut(i) {
            *x = (bi - dot) / d;
        }
    }
    // Lᵀ x = y.
    for i in (0..n).rev() {
        let dot: f64 = m
            .iter()
            .zip(b.iter())
            .take(n)
            .skip(i + 1)
            .map(|(row, x)| row.get(i).copied().unwrap_or(0.0) * x)
            .sum();
        let d = m.get(i).and_then(|row| row.get(i)).copied().unwrap_or(1.0);
        if let Some(x) = b.get_mut(i) {
            *x = (*x - dot) / d;
        }
    }
}

/// `WLS`: the weighted least-squares allocator with box constraints (see the module).
///
/// `u_pref` defaults to the vehicle's lower bounds (least effort) and `γ` to wls-alloc's
/// rule; the working set and solution of each call warm-start the next.
#[derive(Debug, Clone)]
pub struct Wls {
    nominal: Multirotor,
    vehicle: Multirotor,
    wv: [f64; 4],
    wu: [f64; MAX_ROTORS],
    u_pref: [f64; MAX_ROTORS],
    gamma: Option<f64>,
    u_pref_given: bool,
    problem: WlsProblem,
    state: WlsState,
    last: WlsOutcome,
}

/// The columns of `A`, `[T, L, M, N]` per rotor.
pub(crate) fn columns(vehicle: &Multirotor) -> [[f64; 4]; MAX_ROTORS] {
    let a = vehicle.effectiveness();
    core::array::from_fn(|j| {
        core::array::from_fn(|r| a.get(r).and_then(|row| row.get(j)).copied().unwrap_or(0.0))
    })
}

impl Wls {
    /// The allocator for `vehicle` with output weights `wv` (`[T, L, M, N]`), input
    /// weights `wu` (length `n`), preferred input `u_pref` (length `n`), `gamma` and the
    /// iteration limit `max_iter`; every setting is checked.
    pub fn new(
        vehicle: &Multirotor,
        wv: [f64; 4],
        wu: &[f64],
        u_pref: Option<&[f64]>,
        gamma: Option<f64>,
        max_iter: usize,
    ) -> Result<Self, MultirotorError> {
        let n = vehicle.n();
        let u_pref_given = u_pref.is_some();
        let u_pref = u_pref.unwrap_or(vehicle.lower());
        let cols = columns(vehicle);
        let problem = WlsProblem::new(
            cols.get(..n).unwrap_or(&[]),
            wv,
            wu,
            u_pref,
            gamma,
            max_iter,
        )?;
        let mut wu_store = [0.0; MAX_ROTORS];
        let mut pref_store = [0.0; MAX_ROTORS];
        wu_store.iter_mut().zip(wu).for_each(|(d, s)| *d = *s);
        pref_store.iter_mut().zip(u_pref).for_each(|(d, s)| *d = *s);
        let middle: [f64; MAX_ROTORS] = core::array::from_fn(|j| {
            let (l, h) = (vehicle.lower().get(j), vehicle.upper().get(j));
            0.5 * (l.copied().unwrap_or(0.0) + h.copied().unwrap_or(0.0))
        });
        Ok(Self {
            nominal: *vehicle,
            vehicle: *vehicle,
            wv,
            wu: wu_store,
            u_pref: pref_store,
            gamma,
            u_pref_given,
            problem,
            state: WlsState::cold(&middle),
            last: WlsOutcome {
                iterations: 0,
                converged: true,
            },
        })
    }

    /// `W_v`.
    pub fn wv(&self) -> [f64; 4] {
        self.wv
    }
    /// `W_u` as given (length `n`).
    pub fn wu(&self) -> &[f64] {
        self.wu.get(..self.vehicle.n()).unwrap_or(&[])
    }
    /// `u_pref` in use (length `n`).
    pub fn u_pref(&self) -> &[f64] {
        self.u_pref.get(..self.vehicle.n()).unwrap_or(&[])
    }
    /// `γ` as given (`None`: the rule's, see [`Wls::gamma_in_use`]).
    pub fn gamma(&self) -> Option<f64> {
        self.gamma
    }
    /// `γ` in use.
    pub fn gamma_in_use(&self) -> f64 {
        self.problem.gamma()
    }
    /// The iteration limit.
    pub fn max_iter(&self) -> usize {
        self.problem.max_iter()
    }
    /// How the last call ended (iterations, converged).
    pub fn last_outcome(&self) -> WlsOutcome {
        self.last
    }
    /// Forgets the warm start (every input free, at the middle of its bounds).
    pub fn reset(&mut self) {
        let n = self.vehicle.n();
        let middle: [f64; MAX_ROTORS] = core::array::from_fn(|j| {
            let (l, h) = (self.vehicle.lower().get(j), self.vehicle.upper().get(j));
            0.5 * (l.copied().unwrap_or(0.0) + h.copied().unwrap_or(0.0))
        });
        self.state = WlsState::cold(middle.get(..n).unwrap_or(&[]));
    }
}

impl Law for Wls {
    fn vehicle(&self) -> &Multirotor {
        &self.vehicle
    }
    fn nominal(&self) -> &Multirotor {
        &self.nominal
    }
    fn refit(&mut self, vehicle: Multirotor) -> Result<(), MultirotorError> {
        let n = vehicle.n();
        let cols = columns(&vehicle);
        self.problem = WlsProblem::new(
            cols.get(..n).unwrap_or(&[]),
            self.wv,
            self.wu.get(..n).unwrap_or(&[]),
            self.u_pref.get(..n).unwrap_or(&[]),
            self.gamma,
            self.problem.max_iter(),
        )?;
        self.vehicle = vehicle;
        Ok(())
    }
    fn solve(
        &mut self,
        command: &[f64; 4],
        lower: &[f64],
        upper: &[f64],
        u: &mut [f64],
    ) -> Result<(), MultirotorError> {
        let mut state = self.state;
        let outcome = self
            .problem
            .solve(command, lower, upper, &mut state)
            .map_err(|SingularSubproblem| MultirotorError::SolverFailed {
                method: "WLS",
                reason: "a subproblem is numerically singular (gamma too small)",
            })?;
        self.state = state;
        self.last = outcome;
        u.iter_mut().zip(&state.u).for_each(|(d, s)| *d = *s);
        Ok(())
    }
}

/// A vector setting's values, or an error naming it when absent.
fn required<'a>(name: &'static str, s: Option<&'a Setting>) -> Result<&'a [f64], MultirotorError> {
    match s {
        Some(Setting::Vector { values, len }) => Ok(values.get(..*len).unwrap_or(&[])),
        _ => Err(MultirotorError::invalid(
            name,
            None,
            f64::NAN,
            "given (it has no default)",
        )),
    }
}

impl Method for Wls {
    const SETTINGS: &'static [Spec] = &[
        Spec {
            name: "wv",
            kind: Kind::Vector,
            default: Setting::Unset,
        },
        Spec {
            name: "wu",
            kind: Kind::Vector,
            default: Setting::Unset,
        },
        Spec {
            name: "u_pref",
            kind: Kind::Vector,
            default: Setting::Unset,
        },
        Spec {
            name: "gamma",
            kind: Kind::Real,
            default: Setting::Unset,
        },
        Spec {
            name: "max_iter",
            kind: Kind::Integer,
            default: Setting::Integer(100),
        },
    ];

    fn build(vehicle: &Multirotor, settings: &[Setting]) -> Result<Self, MultirotorError> {
        let wv = required("wv", settings.first())?;
        let wv: [f64; 4] = wv.try_into().map_err(|_| MultirotorError::LengthMismatch {
            name: "wv",
            expected: 4,
            got: wv.len(),
        })?;
        let wu = required("wu", settings.get(1))?;
        let u_pref = match settings.get(2) {
            Some(Setting::Vector { values, len }) => Some(values.get(..*len).unwrap_or(&[])),
            _ => None,
        };
        let gamma = match settings.get(3) {
            Some(Setting::Real(g)) => Some(*g),
            _ => None,
        };
        let max_iter = match settings.get(4) {
            Some(Setting::Integer(i)) => usize::try_from(*i).unwrap_or(usize::MAX),
            _ => 100,
        };
        Self::new(vehicle, wv, wu, u_pref, gamma, max_iter)
    }

    fn settings(&self) -> Vec<Setting> {
        let vector = |v: &[f64]| Setting::vector(v).unwrap_or(Setting::Unset);
        vec![
            vector(&self.wv),
            vector(self.wu()),
            if self.u_pref_given {
                vector(self.u_pref())
            } else {
                Setting::Unset
            },
            self.gamma.map_or(Setting::Unset, Setting::Real),
            Setting::Integer(u32::try_from(self.max_iter()).unwrap_or(u32::MAX)),
        ]
    }
}
