//! The exact lexicographic optimum, on Clarabel: thrust first, then as much of the roll/
//! pitch torque as can be had in its commanded direction, then yaw.
//!
//! 1. `T* = argmin |T − T̂|`: with box bounds the thrust range is `[Σ min(a_Ti l_i, a_Ti
//!    h_i), Σ max(…)]`, so `T*` is `T̂` clamped to it (closed form, no program);
//! 2. with `T = T*` held, the largest `λ ∈ [0, 1]` with `(L, M) = λ (L̂, M̂)` (one LP). If
//!    no `λ` is feasible (a fault can make `(0, 0)` unattainable at `T*`), or the command
//!    has no roll/pitch part, the closest `(L, M)` in the ∞-norm is taken instead (one LP);
//! 3. with `T` and `(L, M)` held, the least `|N − N̂|` (one LP in epigraph form), skipped
//!    when the stage-2 solution already meets `N̂`.
//!
//! Each program is built once, with an explicit sparsity pattern (entries that are zero
//! today stay in it) and presolve off, so every call only rewrites `b` and the one column
//! of `A` that carries the command; inputs are scaled to `[0, 1]` by the vehicle's bounds
//! and rows to their attainable range, so the solver sees O(1) data. A held value is held
//! to within `HOLD` of its row's range (a band, not an equality, so that a later stage
//! always has an interior and an earlier stage's solver tolerance cannot make it
//! infeasible). The answer is then polished: the axes a stage met are made exact to
//! rounding by a least-norm step of the inputs strictly inside their bounds, so the result
//! flags (at 1e-9 of the reach) tell produced from limited as for the exact methods.

use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettings, DefaultSettingsBuilder, DefaultSolver, IPSolver, SolverStatus, SupportedConeT,
};

use crate::allocate::Law;
use crate::error::MultirotorError;
use crate::method::{Method, Setting, Spec};
use crate::rank::{prioritized_inverse, PrioritizedInverse};
use crate::vehicle::{Multirotor, MAX_ROTORS};
use crate::wls::{cholesky_solve, columns, Square};

/// Relative width of the band a held stage value is kept in.
pub const HOLD: f64 = 1e-8;
/// A stage value within this (relative) distance of its target met it; an input this close
/// to a bound is on it (the interior-point solutions are accurate to about `HOLD`).
const SNAP: f64 = 1e-7;

/// Why a prioritised allocator could not be built or could not solve.
#[derive(Debug, Clone, PartialEq)]
pub enum PrioritizedError {
    /// Clarabel refused the problem at set-up (message from Clarabel).
    Setup(String),
    /// Clarabel did not solve a stage (`stage` 2 or 3) to even reduced accuracy.
    Solver {
        /// The stage that failed.
        stage: u8,
        /// Clarabel's status, as text.
        status: String,
    },
}

/// The outcome of one prioritised allocation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PrioritizedOutcome {
    /// The inputs (inside the bounds).
    pub u: [f64; MAX_ROTORS],
    /// `λ` of stage 2 (`1` when the whole roll/pitch torque is produced; `0` when the
    /// closest-torque fallback was used).
    pub lambda: f64,
    /// `true` when stage 2 took the closest-torque form (no `λ` feasible, or `(L̂, M̂) = 0`).
    pub fallback: bool,
    /// Linear programs solved for this call (1 to 3).
    pub programs: u8,
}

/// How a wrench row enters its program.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Kind {
    /// `w_r(x) + c e = held_r` (zero cone; `c` rewritten per call).
    Equal,
    /// `sign · w_r(x) ≤ sign · held_r + HOLD`.
    Band,
    /// `sign · w_r(x) − e ≤ sign · held_r` (`e ≥ |w_r(x) − held_r|` with both signs).
    Epigraph,
}

/// One row of a stage program, `A_k (x, e) + s_k = b_k` with `s_k` in the row's cone.
#[derive(Debug, Clone, Copy)]
enum Row {
    /// `sign · w_r(x)`: wrench row `r` scaled to its range (`w(x) = (A u − base) / σ`).
    Wrench { r: usize, sign: f64, kind: Kind },
    /// `sign · x_i ≤ ` the bound (`+` upper, `−` lower).
    Input { i: usize, sign: f64 },
    /// `sign · e ≤ ` (1 for `+`, 0 for `−`): `λ ∈ [0, 1]`.
    Extra { sign: f64 },
}

/// A linear program over `x ∈ ℝⁿ` (the scaled inputs) and one extra variable `e`, built
/// once; `b` and the `e` column are rewritten per call.
struct Program {
    solver: DefaultSolver<f64>,
    rows: Vec<Row>,
    /// CSC values (pattern fixed at build).
    values: Vec<f64>,
    /// Per row, the index in `values` of its `e` entry.
    extra_index: Vec<Option<usize>>,
    b: Vec<f64>,
}

impl core::fmt::Debug for Program {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.debug_struct("Program")
            .field("rows", &self.rows.len())
            .finish()
    }
}

fn settings() -> Result<DefaultSettings<f64>, PrioritizedError> {
    DefaultSettingsBuilder::default()
        .verbose(false)
        .presolve_enable(false)
        .input_sparse_dropzeros(false)
        .build()
        .map_err(|e| PrioritizedError::Setup(format!("Clarabel settings: {e}")))
}

impl Program {
    /// The program `minimise sense · e` over `rows` (equality rows first), for the
    /// scaled effectiveness columns `scaled`.
    fn new(scaled: &[[f64; 4]], rows: Vec<Row>, sense: f64) -> Result<Self, PrioritizedError> {
        let n = scaled.len();
        let equalities = rows
            .iter()
            .take_while(|row| {
                matches!(
                    row,
                    Row::Wrench {
                        kind: Kind::Equal,
                        ..
                    }
                )
            })
            .count();
        let mut colptr = vec![0];
        let (mut rowval, mut values) = (Vec::new(), Vec::new());
        for (i, column) in scaled.iter().enumerate() {
            for (k, row) in rows.iter().enumerate() {
                let value = match *row {
                    Row::Wrench { r, sign, .. } => sign * column.get(r).copied().unwrap_or(0.0),
                    Row::Input { i: j, sign } if j == i => sign,
                    _ => continue,
                };
                rowval.push(k);
                values.push(value);
            }
            colptr.push(rowval.len());
        }
        let mut extra_index = vec![None; rows.len()];
        for ((k, row), slot) in rows.iter().enumerate().zip(extra_index.iter_mut()) {
            let value = match *row {
                Row::Wrench {
                    kind: Kind::Equal, ..
                } => 0.0,
                Row::Wrench {
                    kind: Kind::Epigraph,
                    ..
                } => -1.0,
                Row::Extra { sign } => sign,
                Row::Wrench {
                    kind: Kind::Band, ..
                }
                | Row::Input { .. } => continue,
            };
            *slot = Some(values.len());
            rowval.push(k);
            values.push(value);
        }
        colptr.push(rowval.len());
        let a = CscMatrix::new(rows.len(), n + 1, colptr, rowval, values.clone());
        let p = CscMatrix::new(n + 1, n + 1, vec![0; n + 2], vec![], vec![]);
        let mut q = vec![0.0; n + 1];
        if let Some(last) = q.last_mut() {
            *last = sense;
        }
        let b = vec![0.0; rows.len()];
        let cones = [
            SupportedConeT::ZeroConeT(equalities),
            SupportedConeT::NonnegativeConeT(rows.len() - equalities),
        ];
        let solver = DefaultSolver::new(&p, &q, &a, &b, &cones, settings()?)
            .map_err(|e| PrioritizedError::Setup(e.to_string()))?;
        if !solver.is_data_update_allowed() {
            return Err(PrioritizedError::Setup(
                "Clarabel does not allow data updates on this problem".into(),
            ));
        }
        Ok(Self {
            solver,
            rows,
            values,
            extra_index,
            b,
        })
    }

    /// Solves with the held (scaled) wrench `held`, the equality rows' `e` coefficients
    /// `coupling` (per wrench row), and scaled input bounds `[xl, xu]`; writes `x` and
    /// returns `e`.
    fn solve(
        &mut self,
        held: &[f64; 4],
        coupling: &[f64; 4],
        xl: &[f64; MAX_ROTORS],
        xu: &[f64; MAX_ROTORS],
        x: &mut [f64; MAX_ROTORS],
    ) -> Result<f64, SolverStatus> {
        let at = |a: &[f64], i: usize| a.get(i).copied().unwrap_or(0.0);
        for ((row, b), index) in self
            .rows
            .iter()
            .zip(self.b.iter_mut())
            .zip(&self.extra_index)
        {
            *b = match *row {
                Row::Wrench { r, sign, kind } => {
                    let value = sign * at(held, r);
                    match kind {
                        Kind::Equal => {
                            if let Some(v) = index.and_then(|k| self.values.get_mut(k)) {
                                *v = at(coupling, r);
                            }
                            value
                        }
                        Kind::Band => value + HOLD,
                        Kind::Epigraph => value,
                    }
                }
                Row::Input { i, sign } if sign > 0.0 => at(xu, i),
                Row::Input { i, .. } => -at(xl, i),
                Row::Extra { sign } => {
                    if sign > 0.0 {
                        1.0
                    } else {
                        0.0
                    }
                }
            };
        }
        if self.solver.update_A(&self.values).is_err() || self.solver.update_b(&self.b).is_err() {
            return Err(SolverStatus::NumericalError);
        }
        self.solver.solve();
        let solution = &self.solver.solution;
        match solution.status {
            SolverStatus::Solved | SolverStatus::AlmostSolved => {}
            status => return Err(status),
        }
        for (slot, &value) in x.iter_mut().zip(&solution.x) {
            *slot = value;
        }
        Ok(solution.x.last().copied().unwrap_or(0.0))
    }
}

/// The prioritised allocator's programs for one vehicle.
#[derive(Debug)]
pub struct PrioritizedProblem {
    n: usize,
    columns: [[f64; 4]; MAX_ROTORS],
    /// The vehicle's bounds define the scaling `u = lower + span · x`.
    lower: [f64; MAX_ROTORS],
    span: [f64; MAX_ROTORS],
    /// Each wrench row's range `Σ |a_ri| span_i` (1 where that is 0).
    row_scale: [f64; 4],
    /// Stage 2: maximise `λ ∈ [0, 1]` with `T` held and `(L, M) = λ (L̂, M̂)`.
    direction: Program,
    /// Stage 2 fallback: minimise `e ≥ |L − L̂|, |M − M̂|` (scaled) with `T` held.
    closest: Program,
    /// Stage 3: minimise `e ≥ |N − N̂|` (scaled) with `T, L, M` held.
    yaw: Program,
}

/// Each input's upper and lower bound rows.
fn input_rows(n: usize) -> impl Iterator<Item = Row> {
    (0..n).flat_map(|i| [Row::Input { i, sign: 1.0 }, Row::Input { i, sign: -1.0 }])
}

/// Both signs of wrench row `r` as `kind`.
fn both(r: usize, kind: Kind) -> [Row; 2] {
    [
        Row::Wrench { r, sign: 1.0, kind },
        Row::Wrench {
            r,
            sign: -1.0,
            kind,
        },
    ]
}

fn failed(stage: u8) -> impl Fn(SolverStatus) -> PrioritizedError {
    move |status| PrioritizedError::Solver {
        stage,
        status: format!("{status:?}"),
    }
}

impl PrioritizedProblem {
    /// Builds the three programs for the vehicle with effectiveness columns `columns`
    /// (`[T, L, M, N]` per unit of `u_i`) and bounds `lower ≤ u ≤ upper` (finite, `lower
    /// ≤ upper`, at most `MAX_ROTORS` inputs: the caller checks).
    pub fn new(
        columns: &[[f64; 4]],
        lower: &[f64],
        upper: &[f64],
    ) -> Result<Self, PrioritizedError> {
        let n = columns.len().min(MAX_ROTORS);
        let mut cols = [[0.0; 4]; MAX_ROTORS];
        let mut lo = [0.0; MAX_ROTORS];
        let mut span = [1.0; MAX_ROTORS];
        for (((c, l), s), ((&column, &a), &b)) in cols
            .iter_mut()
            .zip(lo.iter_mut())
            .zip(span.iter_mut())
            .zip(columns.iter().zip(lower).zip(upper))
        {
            *c = column;
            *l = a;
            *s = if b > a { b - a } else { 1.0 };
        }
        let mut row_scale = [1.0; 4];
        for (r, scale) in row_scale.iter_mut().enumerate() {
            let s: f64 = cols
                .iter()
                .zip(&span)
                .take(n)
                .map(|(c, s)| c.get(r).copied().unwrap_or(0.0).abs() * s)
                .sum();
            if s > 0.0 {
                *scale = s;
            }
        }
        let scaled: Vec<[f64; 4]> = cols
            .iter()
            .zip(&span)
            .take(n)
            .map(|(c, s)| {
                core::array::from_fn(|r| {
                    c.get(r).copied().unwrap_or(0.0) * s / row_scale.get(r).copied().unwrap_or(1.0)
                })
            })
            .collect();

        let mut rows = vec![
            Row::Wrench {
                r: 1,
                sign: 1.0,
                kind: Kind::Equal,
            },
            Row::Wrench {
                r: 2,
                sign: 1.0,
                kind: Kind::Equal,
            },
        ];
        rows.extend(both(0, Kind::Band));
        rows.extend(input_rows(n));
        rows.extend([Row::Extra { sign: 1.0 }, Row::Extra { sign: -1.0 }]);
        let direction = Program::new(&scaled, rows, -1.0)?;

        let mut rows: Vec<Row> = both(0, Kind::Band).into();
        rows.extend(both(1, Kind::Epigraph));
        rows.extend(both(2, Kind::Epigraph));
        rows.extend(input_rows(n));
        let closest = Program::new(&scaled, rows, 1.0)?;

        let mut rows: Vec<Row> = both(0, Kind::Band).into();
        rows.extend(both(1, Kind::Band));
        rows.extend(both(2, Kind::Band));
        rows.extend(both(3, Kind::Epigraph));
        rows.extend(input_rows(n));
        let yaw = Program::new(&scaled, rows, 1.0)?;

        Ok(Self {
            n,
            columns: cols,
            lower: lo,
            span,
            row_scale,
            direction,
            closest,
            yaw,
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

    /// The wrench `A u`.
    pub fn wrench(&self, u: &[f64]) -> [f64; 4] {
        core::array::from_fn(|r| {
            self.columns
                .iter()
                .zip(u)
                .take(self.n)
                .map(|(c, x)| c.get(r).copied().unwrap_or(0.0) * x)
                .sum()
        })
    }

    /// The lexicographic optimum for command `v` within `[lower, upper]` (length `n`,
    /// finite, `lower ≤ upper`: the caller checks).
    pub fn solve(
        &mut self,
        v: &[f64; 4],
        lower: &[f64],
        upper: &[f64],
    ) -> Result<PrioritizedOutcome, PrioritizedError> {
        let n = self.n;
        let base = self.wrench(&self.lower);
        let scale = self.row_scale;
        let to_scaled = |r: usize, w: f64| {
            (w - base.get(r).copied().unwrap_or(0.0)) / scale.get(r).copied().unwrap_or(1.0)
        };
        let mut xl = [0.0; MAX_ROTORS];
        let mut xu = [0.0; MAX_ROTORS];
        for ((((a, b), (&l, &h)), &l0), &s) in xl
            .iter_mut()
            .zip(xu.iter_mut())
            .zip(lower.iter().zip(upper))
            .zip(&self.lower)
            .zip(&self.span)
        {
            *a = (l - l0) / s;
            *b = (h - l0) / s;
        }

        // Stage 1 in closed form: the thrust range of the box, and T̂ clamped to it.
        let (t_lo, t_hi) = self
            .columns
            .iter()
            .zip(lower.iter().zip(upper))
            .take(n)
            .fold((0.0, 0.0), |(lo, hi), (c, (&l, &h))| {
                let (p, q) = (c[0] * l, c[0] * h);
                (lo + p.min(q), hi + p.max(q))
            });
        let t_held = to_scaled(0, v[0].max(t_lo).min(t_hi));

        // Stage 2.
        let mut x = [0.0; MAX_ROTORS];
        let mut programs = 1;
        let (lh, mh) = (v[1] / scale[1], v[2] / scale[2]);
        let direction = if lh != 0.0 || mh != 0.0 {
            let held = [t_held, -base[1] / scale[1], -base[2] / scale[2], 0.0];
            self.direction
                .solve(&held, &[0.0, -lh, -mh, 0.0], &xl, &xu, &mut x)
                .ok()
        } else {
            None
        };
        let (lm_held, lambda, fallback) = match direction {
            Some(lambda) => {
                // Within the solver's tolerance of 1 is the whole torque.
                let lambda = if lambda >= 1.0 - SNAP {
                    1.0
                } else {
                    lambda.max(0.0)
                };
                (
                    [to_scaled(1, lambda * v[1]), to_scaled(2, lambda * v[2])],
                    lambda,
                    false,
                )
            }
            None => {
                programs += usize::from(lh != 0.0 || mh != 0.0);
                let held = [t_held, to_scaled(1, v[1]), to_scaled(2, v[2]), 0.0];
                self.closest
                    .solve(&held, &[0.0; 4], &xl, &xu, &mut x)
                    .map_err(failed(2))?;
                let w = self.scaled_wrench(&x);
                ([w[1], w[2]], 0.0, true)
            }
        };

        // Stage 3, unless stage 2's solution already meets N̂.
        let n_target = to_scaled(3, v[3]);
        if (self.scaled_wrench(&x)[3] - n_target).abs() > HOLD {
            programs += 1;
            let held = [t_held, lm_held[0], lm_held[1], n_target];
            self.yaw
                .solve(&held, &[0.0; 4], &xl, &xu, &mut x)
                .map_err(failed(3))?;
        }

        // What to polish: the rows a stage met exactly (thrust always; (L, M) when λ = 1,
        // else their direction; yaw when met); a limited axis floats.
        let w = self.scaled_wrench(&x);
        let met = |value: f64, target: f64| (value - target).abs() <= SNAP;
        let (l_cmd, m_cmd) = (to_scaled(1, v[1]), to_scaled(2, v[2]));
        let mut rows = [([0.0; 4], 0.0); 4];
        let mut k = 0;
        let mut push = |c: [f64; 4], t: f64| {
            if let Some(slot) = rows.get_mut(k) {
                *slot = (c, t);
                k += 1;
            }
        };
        push([1.0, 0.0, 0.0, 0.0], t_held);
        if fallback || lambda == 1.0 {
            let (lt, mt) = if fallback {
                (l_cmd, m_cmd)
            } else {
                (lm_held[0], lm_held[1])
            };
            if !fallback || met(w[1], lt) {
                push([0.0, 1.0, 0.0, 0.0], lt);
            }
            if !fallback || met(w[2], mt) {
                push([0.0, 0.0, 1.0, 0.0], mt);
            }
        } else {
            // L̂ M − M̂ L = 0 with L = base_L + σ_L w_L (and M alike), normalised.
            let c = [0.0, -v[2] * scale[1], v[1] * scale[2], 0.0];
            let norm = c
                .iter()
                .map(|x| x * x)
                .sum::<f64>()
                .sqrt()
                .max(f64::MIN_POSITIVE);
            push(
                c.map(|x| x / norm),
                (v[2] * base[1] - v[1] * base[2]) / norm,
            );
        }
        if met(w[3], n_target) {
            push([0.0, 0.0, 0.0, 1.0], n_target);
        }
        self.polish(&mut x, rows.get(..k).unwrap_or(&[]), &xl, &xu);

        let mut u = [0.0; MAX_ROTORS];
        for (((slot, &xi), (&l0, &s)), (&l, &h)) in u
            .iter_mut()
            .zip(&x)
            .zip(self.lower.iter().zip(&self.span))
            .zip(lower.iter().zip(upper))
        {
            *slot = (l0 + s * xi).max(l).min(h);
        }
        Ok(PrioritizedOutcome {
            u,
            lambda,
            fallback,
            programs: u8::try_from(programs).unwrap_or(u8::MAX),
        })
    }

    /// Moves the inputs strictly inside their bounds by the least-norm step that makes
    /// every `(c, t)` of `rows` hold, `c · w(x) = t` (inputs within `SNAP` of a bound are
    /// put on it first); kept only if it stays inside and reduces the residual. An
    /// interior-point answer is accurate to ~1e-8; this makes the axes it met exact to
    /// rounding, as the exact methods are.
    fn polish(
        &self,
        x: &mut [f64; MAX_ROTORS],
        rows: &[([f64; 4], f64)],
        xl: &[f64; MAX_ROTORS],
        xu: &[f64; MAX_ROTORS],
    ) {
        let n = self.n;
        let k = rows.len();
        let mut trial = *x;
        let mut free = [false; MAX_ROTORS];
        for (((xi, f), &l), &h) in trial
            .iter_mut()
            .zip(free.iter_mut())
            .zip(xl)
            .zip(xu)
            .take(n)
        {
            if *xi <= l + SNAP {
                *xi = l;
            } else if *xi >= h - SNAP {
                *xi = h;
            } else {
                *f = true;
            }
        }
        let dot4 = |a: &[f64; 4], b: &[f64; 4]| a.iter().zip(b).map(|(p, q)| p * q).sum::<f64>();
        let residual = |x: &[f64; MAX_ROTORS]| -> [f64; 4] {
            let w = self.scaled_wrench(x);
            let mut r = [0.0; 4];
            for (slot, (c, t)) in r.iter_mut().zip(rows) {
                *slot = t - dot4(c, &w);
            }
            r
        };
        let size = |r: &[f64; 4]| r.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
        let before = size(&residual(x));
        let r = residual(&trial);
        // Row i of the polish system over input j: c_i · (scaled column j).
        let entry = |i: usize, j: usize| -> f64 {
            let c = self.columns.get(j).copied().unwrap_or([0.0; 4]);
            let s = self.span.get(j).copied().unwrap_or(1.0);
            let scaled: [f64; 4] = core::array::from_fn(|q| {
                c.get(q).copied().unwrap_or(0.0) * s / self.row_scale.get(q).copied().unwrap_or(1.0)
            });
            rows.get(i).map_or(0.0, |(ci, _)| dot4(ci, &scaled))
        };
        // (G_F G_Fᵀ + εI) y = r, δ_F = G_Fᵀ y.
        let mut gram: Square = [[0.0; MAX_ROTORS]; MAX_ROTORS];
        for (i, row) in gram.iter_mut().enumerate().take(k) {
            for (q, slot) in row.iter_mut().enumerate().take(k) {
                *slot = (0..n)
                    .filter(|&j| free.get(j).copied().unwrap_or(false))
                    .map(|j| entry(i, j) * entry(q, j))
                    .sum();
                if i == q {
                    *slot += 1e-12;
                }
            }
        }
        let mut y = [0.0; MAX_ROTORS];
        y.iter_mut().zip(&r).for_each(|(d, s)| *d = *s);
        if cholesky_solve(&mut gram, &mut y, k).is_err() {
            return;
        }
        for (j, ((xi, &f), (&l, &h))) in trial
            .iter_mut()
            .zip(&free)
            .zip(xl.iter().zip(xu))
            .enumerate()
            .take(n)
        {
            if f {
                *xi += y
                    .iter()
                    .take(k)
                    .enumerate()
                    .map(|(i, yi)| yi * entry(i, j))
                    .sum::<f64>();
                if !(l..=h).contains(xi) {
                    return;
                }
            }
        }
        if size(&residual(&trial)) <= before {
            *x = trial;
        }
    }

    /// `w(x) = (A u(x) − base) / σ` for scaled inputs `x`.
    fn scaled_wrench(&self, x: &[f64; MAX_ROTORS]) -> [f64; 4] {
        core::array::from_fn(|r| {
            let scale = self.row_scale.get(r).copied().unwrap_or(1.0);
            self.columns
                .iter()
                .zip(x)
                .zip(&self.span)
                .take(self.n)
                .map(|((c, xi), s)| c.get(r).copied().unwrap_or(0.0) * s * xi)
                .sum::<f64>()
                / scale
        })
    }
}

/// `Prioritized`: the exact lexicographic optimum (see the module), the yardstick of the
/// other methods.
///
/// When `A⁺ v` (the [`PseudoInverse`](crate::PseudoInverse) gains) lies inside the bounds
/// on a full-rank `A`, the command is produced exactly, every stage's optimum is zero and
/// that `u` is returned without a program; otherwise the stages run.
#[derive(Debug)]
pub struct Prioritized {
    nominal: Multirotor,
    vehicle: Multirotor,
    inverse: PrioritizedInverse,
    problem: PrioritizedProblem,
    last: Option<PrioritizedOutcome>,
}

fn setup_failed(_: PrioritizedError) -> MultirotorError {
    MultirotorError::SolverFailed {
        method: "Prioritized",
        reason: "Clarabel refused the program at set-up",
    }
}

fn programs_for(vehicle: &Multirotor) -> Result<PrioritizedProblem, MultirotorError> {
    let cols = columns(vehicle);
    PrioritizedProblem::new(
        cols.get(..vehicle.n()).unwrap_or(&[]),
        vehicle.lower(),
        vehicle.upper(),
    )
    .map_err(setup_failed)
}

impl Prioritized {
    /// The allocator for `vehicle` (its three programs are built here, once).
    pub fn new(vehicle: &Multirotor) -> Result<Self, MultirotorError> {
        Ok(Self {
            nominal: *vehicle,
            vehicle: *vehicle,
            inverse: prioritized_inverse(vehicle),
            problem: programs_for(vehicle)?,
            last: None,
        })
    }

    /// How the last call went: `None` when it took the pseudo-inverse (no program) or
    /// before the first call; else `λ`, whether the closest-torque fallback ran, and how
    /// many programs were solved.
    pub fn last_outcome(&self) -> Option<PrioritizedOutcome> {
        self.last
    }

    /// The stages alone, without the pseudo-inverse shortcut (for tests and benchmarks).
    pub fn solve_programs(
        &mut self,
        command: &[f64; 4],
        lower: &[f64],
        upper: &[f64],
    ) -> Result<PrioritizedOutcome, MultirotorError> {
        self.problem
            .solve(command, lower, upper)
            .map_err(|e| match e {
                PrioritizedError::Solver { stage: 2, .. } => MultirotorError::SolverFailed {
                    method: "Prioritized",
                    reason: "Clarabel did not solve the roll/pitch stage",
                },
                PrioritizedError::Solver { .. } => MultirotorError::SolverFailed {
                    method: "Prioritized",
                    reason: "Clarabel did not solve the yaw stage",
                },
                PrioritizedError::Setup(_) => setup_failed(e),
            })
    }
}

impl Law for Prioritized {
    fn vehicle(&self) -> &Multirotor {
        &self.vehicle
    }
    fn nominal(&self) -> &Multirotor {
        &self.nominal
    }
    fn refit(&mut self, vehicle: Multirotor) -> Result<(), MultirotorError> {
        self.problem = programs_for(&vehicle)?;
        self.inverse = prioritized_inverse(&vehicle);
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
        if !self.inverse.lost.iter().any(|&l| l) {
            let mut inside = true;
            for ((x, gains), (&l, &h)) in u
                .iter_mut()
                .zip(&self.inverse.gains)
                .zip(lower.iter().zip(upper))
            {
                *x = gains.iter().zip(command).map(|(g, v)| g * v).sum();
                inside &= l <= *x && *x <= h;
            }
            if inside {
                self.last = None;
                return Ok(());
            }
        }
        let outcome = self.solve_programs(command, lower, upper)?;
        u.iter_mut().zip(&outcome.u).for_each(|(d, s)| *d = *s);
        self.last = Some(outcome);
        Ok(())
    }
}

impl Method for Prioritized {
    const SETTINGS: &'static [Spec] = &[];
    fn build(vehicle: &Multirotor, _settings: &[Setting]) -> Result<Self, MultirotorError> {
        Self::new(vehicle)
    }
    fn settings(&self) -> Vec<Setting> {
        Vec::new()
    }
}
