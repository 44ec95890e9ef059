//! A dense dual active-set solver for the polytope programs: `min ½ xᵀ H x + cᵀ x` subject
//! to `E x = e` (the rows of `Γ`, or none) and `a_kᵀ x ≤ b_k`, each `a_k` on one rotor's two
//! variables. The dual method of Goldfarb & Idnani (*A numerically stable dual method for
//! solving strictly convex quadratic programs*, Math. Programming 27, 1983) in the form of
//! DAQP (Arnström, Bemporad & Axehill, *A dual active-set solver for embedded quadratic
//! programming using recursive LDLᵀ updates*, IEEE TAC 67(8), 2022, Algorithm 1): the
//! multipliers `λ ≥ 0` of a working set `W` stay dual feasible, the most violated constraint
//! joins `W`, a blocking multiplier leaves it, and a constraint dependent on `W` is added
//! along the null-space direction, which proves infeasibility when nothing blocks.
//!
//! Everything is sized at construction: a solve allocates nothing. `G = A_W H⁻¹ A_Wᵀ`
//! depends on `W` only, not on the command, so its Cholesky factor (updated by one row on
//! an addition, by a rank-one update on a removal) carries over to the next call, whose
//! working set starts as the last optimal one: in a control loop it rarely changes.

use crate::sets::HalfPlane;

/// One inequality `a · (x[var], x[var + 1]) ≤ b`, `|a| = 1`.
#[derive(Debug, Clone, Copy)]
struct Row {
    var: usize,
    a: [f64; 2],
    b: f64,
}

impl Row {
    /// The half-plane on variables `var, var + 1`, normalised.
    fn new(var: usize, (a, b): &HalfPlane) -> Self {
        let norm = a[0].hypot(a[1]);
        Self {
            var,
            a: [a[0] / norm, a[1] / norm],
            b: b / norm,
        }
    }
}

/// How a solve ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum ActiveSetStatus {
    /// `x` is the optimum (every constraint within the feasibility tolerance).
    Optimal,
    /// No `x` satisfies the constraints: a dependent violated constraint had no blocking
    /// multiplier (the dual is unbounded).
    Infeasible,
    /// Iteration cap, a non-finite value or a numerically dependent working set: the
    /// caller falls back to Clarabel.
    Failed,
}

/// Pivot `g_jj − |l|²` below `SINGULAR · g_jj`: the added row counts as dependent on `W`
/// (at 1e-11 near-dependent vertices of the octocopter's polytope made `G` so ill-conditioned
/// that the method cycled).
const SINGULAR: f64 = 1e-9;
/// Entries of `r = G⁻¹ A_W H⁻¹ a_j` below `DEPENDENT · |r|∞` count as zero.
const DEPENDENT: f64 = 1e-9;
/// Consecutive dependent additions of the same row beyond which a solve counts as cycling.
const CYCLE: u32 = 3;
/// Feasibility tolerance, relative to the largest thrust (rows have unit normals).
const FEASIBILITY: f64 = 1e-11;

/// The solver's data (fixed) and state (the working set and its factor).
#[derive(Debug, Clone)]
pub(crate) struct ActiveSet {
    dim: usize,
    /// `H` and `H⁻¹`, row-major, symmetric.
    hessian: Vec<f64>,
    hinv: Vec<f64>,
    /// Equality rows, row-major `me × dim`.
    eq: Vec<f64>,
    me: usize,
    eq_rhs: Vec<f64>,
    rows: Vec<Row>,
    in_w: Vec<bool>,
    tol: f64,
    max_iter: u32,
    /// Per call: `−H⁻¹ c`, and the iterate.
    x_free: Vec<f64>,
    x: Vec<f64>,
    /// Working set: constraint ids (`< me`: equality, else inequality `id − me`), equalities
    /// first; `H⁻¹ a` of each (row-major, `dim` wide); the lower Cholesky factor of `G`
    /// (stride `dim`); the multipliers.
    w: Vec<usize>,
    h: Vec<f64>,
    chol: Vec<f64>,
    lambda: Vec<f64>,
    lambda_star: Vec<f64>,
    scratch: Vec<f64>,
    hj: Vec<f64>,
    /// The linear term of this call.
    c: Vec<f64>,
    /// False when the equalities alone are dependent: every solve fails.
    healthy: bool,
    /// Whether `W` changed since its factor was last computed from scratch.
    updated: bool,
    /// Whether rows of `W` or `H` changed since: its factor is out of date.
    stale: bool,
}

fn at(v: &[f64], i: usize) -> f64 {
    v.get(i).copied().unwrap_or(0.0)
}

fn put(v: &mut [f64], i: usize, value: f64) {
    if let Some(slot) = v.get_mut(i) {
        *slot = value;
    }
}

impl ActiveSet {
    /// `hinv = H⁻¹` (`dim × dim`, row-major), `equalities` (`me × dim`, row-major), the
    /// half-planes of each rotor in order (rotor `i` on variables `2i, 2i + 1`) and the
    /// scale of the variables for the feasibility tolerance.
    pub fn new(
        hessian: Vec<f64>,
        hinv: Vec<f64>,
        equalities: Vec<f64>,
        planes: &[Vec<HalfPlane>],
        scale: f64,
    ) -> Self {
        let dim = 2 * planes.len();
        let me = equalities.len() / dim.max(1);
        let rows: Vec<Row> = planes
            .iter()
            .enumerate()
            .flat_map(|(i, p)| p.iter().map(move |plane| Row::new(2 * i, plane)))
            .collect();
        let mut solver = Self {
            dim,
            hessian,
            hinv,
            eq: equalities,
            me,
            eq_rhs: vec![0.0; me],
            in_w: vec![false; rows.len()],
            rows,
            tol: FEASIBILITY * scale.max(1.0),
            max_iter: u32::try_from(10 * dim + 50).unwrap_or(u32::MAX),
            x_free: vec![0.0; dim],
            x: vec![0.0; dim],
            w: Vec::with_capacity(dim + 1),
            h: vec![0.0; dim * (dim + 1)],
            chol: vec![0.0; dim * dim],
            lambda: vec![0.0; dim + 1],
            lambda_star: vec![0.0; dim + 1],
            scratch: vec![0.0; dim + 1],
            hj: vec![0.0; dim],
            c: vec![0.0; dim],
            healthy: true,
            updated: false,
            stale: false,
        };
        solver.reset();
        solver
    }

    /// The working set back to the equalities alone.
    fn reset(&mut self) {
        self.w.clear();
        self.in_w.iter_mut().for_each(|b| *b = false);
        self.healthy = (0..self.me).all(|id| self.add(id));
        self.updated = false;
    }

    /// Factors `G` afresh for the same working set, in a canonical order (equalities, then
    /// inequalities by index): rounding no longer depends on the path that led to `W`, and
    /// updates do not accumulate error over calls. False if a row turned out dependent.
    fn refactor(&mut self) -> bool {
        // The flags still mark the inequalities of W.
        self.w.clear();
        self.updated = false;
        if !(0..self.me).all(|id| self.add(id)) {
            return false;
        }
        for k in 0..self.rows.len() {
            if self.in_w.get(k).copied().unwrap_or(false) && !self.add(self.me + k) {
                return false;
            }
        }
        true
    }

    /// `aᵀ v` for constraint `id`.
    fn dot(&self, id: usize, v: &[f64]) -> f64 {
        if id < self.me {
            let row = self
                .eq
                .get(id * self.dim..(id + 1) * self.dim)
                .unwrap_or(&[]);
            row.iter().zip(v).map(|(a, b)| a * b).sum()
        } else {
            self.rows
                .get(id - self.me)
                .map_or(0.0, |r| r.a[0] * at(v, r.var) + r.a[1] * at(v, r.var + 1))
        }
    }

    fn rhs(&self, id: usize) -> f64 {
        if id < self.me {
            at(&self.eq_rhs, id)
        } else {
            self.rows.get(id - self.me).map_or(0.0, |r| r.b)
        }
    }

    /// `hj = H⁻¹ a` for constraint `id`.
    fn load_hinv_a(&mut self, id: usize) {
        let dim = self.dim;
        let (hinv, hj) = (&self.hinv, &mut self.hj);
        if id < self.me {
            let row = self.eq.get(id * dim..(id + 1) * dim).unwrap_or(&[]);
            for (out, hrow) in hj.iter_mut().zip(hinv.chunks_exact(dim)) {
                *out = hrow.iter().zip(row).map(|(a, b)| a * b).sum();
            }
        } else if let Some(r) = self.rows.get(id - self.me) {
            for (out, hrow) in hj.iter_mut().zip(hinv.chunks_exact(dim)) {
                *out = r.a[0] * at(hrow, r.var) + r.a[1] * at(hrow, r.var + 1);
            }
        }
    }

    /// Appends constraint `id` to `W` if independent of it (true), with multiplier 0;
    /// otherwise leaves `W` unchanged and `scratch` holds `r = G⁻¹ A_W H⁻¹ a` (false).
    fn add(&mut self, id: usize) -> bool {
        let (dim, k) = (self.dim, self.w.len());
        self.load_hinv_a(id);
        // l = L⁻¹ g, g_p = a_pᵀ H⁻¹ a.
        let mut norm2 = 0.0;
        for p in 0..k {
            let g = self.dot(at_id(&self.w, p), &self.hj);
            let mut s = g;
            for q in 0..p {
                s -= at(&self.chol, p * dim + q) * at(&self.scratch, q);
            }
            let l = s / at(&self.chol, p * dim + p);
            put(&mut self.scratch, p, l);
            norm2 += l * l;
        }
        let gjj = self.dot(id, &self.hj);
        let pivot2 = gjj - norm2;
        if pivot2.is_finite() && pivot2 > SINGULAR * gjj && k < dim {
            let row = self.chol.get_mut(k * dim..(k + 1) * dim).unwrap_or(&mut []);
            for (slot, l) in row.iter_mut().zip(&self.scratch).take(k) {
                *slot = *l;
            }
            put(&mut self.chol, k * dim + k, pivot2.sqrt());
            let dst = self.h.get_mut(k * dim..(k + 1) * dim).unwrap_or(&mut []);
            dst.copy_from_slice(self.hj.get(..dst.len()).unwrap_or(&[]));
            self.w.push(id);
            put(&mut self.lambda, k, 0.0);
            if let Some(flag) = id.checked_sub(self.me).and_then(|i| self.in_w.get_mut(i)) {
                *flag = true;
            }
            true
        } else {
            // r = L⁻ᵀ l.
            self.back_solve_scratch(k);
            false
        }
    }

    /// `scratch[..k] ← L⁻ᵀ scratch[..k]`.
    fn back_solve_scratch(&mut self, k: usize) {
        let dim = self.dim;
        for p in (0..k).rev() {
            let mut s = at(&self.scratch, p);
            for q in p + 1..k {
                s -= at(&self.chol, q * dim + p) * at(&self.scratch, q);
            }
            put(&mut self.scratch, p, s / at(&self.chol, p * dim + p));
        }
    }

    /// Removes the working-set entry at position `pos`: rank-one update of the trailing
    /// factor by its column, then the rows and columns after it move up by one.
    fn remove(&mut self, pos: usize) {
        let (dim, k) = (self.dim, self.w.len());
        if pos >= k {
            return;
        }
        // T' T'ᵀ = T Tᵀ + v vᵀ on the trailing block, v = L[pos+1.., pos].
        for i in pos + 1..k {
            put(&mut self.scratch, i, at(&self.chol, i * dim + pos));
        }
        for i in pos + 1..k {
            let lii = at(&self.chol, i * dim + i);
            let vi = at(&self.scratch, i);
            let r = lii.hypot(vi);
            let (c, s) = (r / lii, vi / lii);
            put(&mut self.chol, i * dim + i, r);
            for m in i + 1..k {
                let lmi = (at(&self.chol, m * dim + i) + s * at(&self.scratch, m)) / c;
                put(&mut self.chol, m * dim + i, lmi);
                let vm = c * at(&self.scratch, m) - s * lmi;
                put(&mut self.scratch, m, vm);
            }
        }
        for i in pos + 1..k {
            for j in 0..=i {
                let v = at(&self.chol, i * dim + j);
                if j < pos {
                    put(&mut self.chol, (i - 1) * dim + j, v);
                } else if j > pos {
                    put(&mut self.chol, (i - 1) * dim + j - 1, v);
                }
            }
        }
        self.h.copy_within((pos + 1) * dim..k * dim, pos * dim);
        self.lambda.copy_within(pos + 1..k, pos);
        let id = self.w.remove(pos);
        if let Some(flag) = id.checked_sub(self.me).and_then(|i| self.in_w.get_mut(i)) {
            *flag = false;
        }
    }

    /// `λ* = −G⁻¹ d_W`, `d = b − A x_free`.
    fn dual_solve(&mut self) {
        let (dim, k) = (self.dim, self.w.len());
        for p in 0..k {
            let id = at_id(&self.w, p);
            let d = self.rhs(id) - self.dot(id, &self.x_free);
            let mut s = -d;
            for q in 0..p {
                s -= at(&self.chol, p * dim + q) * at(&self.lambda_star, q);
            }
            put(&mut self.lambda_star, p, s / at(&self.chol, p * dim + p));
        }
        for p in (0..k).rev() {
            let mut s = at(&self.lambda_star, p);
            for q in p + 1..k {
                s -= at(&self.chol, q * dim + p) * at(&self.lambda_star, q);
            }
            put(&mut self.lambda_star, p, s / at(&self.chol, p * dim + p));
        }
    }

    /// `x = x_free − Σ λ_p H⁻¹ a_p`.
    fn primal(&mut self) {
        self.x.copy_from_slice(&self.x_free);
        for (lambda, h) in self
            .lambda
            .iter()
            .zip(self.h.chunks_exact(self.dim))
            .take(self.w.len())
        {
            for (x, h) in self.x.iter_mut().zip(h) {
                *x -= lambda * h;
            }
        }
    }

    /// One step of iterative refinement of `(x, λ_W)` on the KKT system of `W`:
    /// `r₁ = H x + c + A_Wᵀ λ`, `r₂ = A_W x − b_W`; `Δλ = G⁻¹ (r₂ − A_W H⁻¹ r₁)`,
    /// `Δx = −H⁻¹ (r₁ + A_Wᵀ Δλ)`.
    fn refine(&mut self) {
        let (dim, k) = (self.dim, self.w.len());
        // r₁ into hj: H x + c + Σ λ_p a_p (a_p = H h_p, so Σ λ_p H h_p).
        for ((r, hrow), c) in self
            .hj
            .iter_mut()
            .zip(self.hessian.chunks_exact(dim))
            .zip(&self.c)
        {
            *r = hrow.iter().zip(&self.x).map(|(a, b)| a * b).sum::<f64>() + c;
        }
        for p in 0..k {
            let (id, l) = (at_id(&self.w, p), at(&self.lambda, p));
            if id < self.me {
                let row = self.eq.get(id * dim..(id + 1) * dim).unwrap_or(&[]);
                for (r, a) in self.hj.iter_mut().zip(row) {
                    *r += l * a;
                }
            } else if let Some(row) = self.rows.get(id - self.me) {
                let (var, a) = (row.var, row.a);
                let (r0, r1) = (at(&self.hj, var), at(&self.hj, var + 1));
                put(&mut self.hj, var, r0 + l * a[0]);
                put(&mut self.hj, var + 1, r1 + l * a[1]);
            }
        }
        let mut rhs_ok = true;
        for p in 0..k {
            let id = at_id(&self.w, p);
            // a_pᵀ H⁻¹ r₁ = h_pᵀ r₁ (H⁻¹ symmetric).
            let h = self.h.get(p * dim..(p + 1) * dim).unwrap_or(&[]);
            let apt: f64 = h.iter().zip(&self.hj).map(|(a, b)| a * b).sum();
            let r2 = self.dot(id, &self.x) - self.rhs(id);
            let v = r2 - apt;
            rhs_ok &= v.is_finite();
            put(&mut self.scratch, p, v);
        }
        if !rhs_ok {
            return;
        }
        // Δλ = G⁻¹ rhs.
        for p in 0..k {
            let mut s = at(&self.scratch, p);
            for q in 0..p {
                s -= at(&self.chol, p * dim + q) * at(&self.scratch, q);
            }
            put(&mut self.scratch, p, s / at(&self.chol, p * dim + p));
        }
        self.back_solve_scratch(k);
        // Δx = −H⁻¹ r₁ − Σ Δλ_p h_p.
        for (x, hrow) in self.x.iter_mut().zip(self.hinv.chunks_exact(dim)) {
            *x -= hrow.iter().zip(&self.hj).map(|(a, b)| a * b).sum::<f64>();
        }
        for p in 0..k {
            let dl = at(&self.scratch, p);
            let l = at(&self.lambda, p);
            put(&mut self.lambda, p, l + dl);
            let h = self.h.get(p * dim..(p + 1) * dim).unwrap_or(&[]);
            for (x, h) in self.x.iter_mut().zip(h) {
                *x -= dl * h;
            }
        }
    }

    /// The most violated inequality outside `W`, if any beyond the tolerance.
    fn most_violated(&self) -> Option<usize> {
        let mut worst = (self.tol, None);
        for (k, (r, inside)) in self.rows.iter().zip(&self.in_w).enumerate() {
            let v = r.a[0] * at(&self.x, r.var) + r.a[1] * at(&self.x, r.var + 1) - r.b;
            if !inside && v > worst.0 {
                worst = (v, Some(k));
            }
        }
        worst.1
    }

    /// Minimises with the linear term `c` and equality right-hand side `e` (ignored without
    /// equalities), from the last call's working set. The iterate is [`x`](Self::x).
    pub fn solve(&mut self, c: &[f64], e: &[f64]) -> (ActiveSetStatus, u32) {
        for (slot, v) in self.eq_rhs.iter_mut().zip(e) {
            *slot = *v;
        }
        for (slot, v) in self.c.iter_mut().zip(c) {
            *slot = *v;
        }
        for (x, hrow) in self.x_free.iter_mut().zip(self.hinv.chunks_exact(self.dim)) {
            *x = -hrow.iter().zip(c).map(|(a, b)| a * b).sum::<f64>();
        }
        if !self.healthy || !self.x_free.iter().all(|v| v.is_finite()) {
            return (ActiveSetStatus::Failed, 0);
        }
        if std::mem::take(&mut self.stale) && !self.refactor() {
            self.reset();
        }
        self.lambda.iter_mut().for_each(|l| *l = 0.0);
        let status = self.iterate();
        if status.0 == ActiveSetStatus::Failed {
            self.reset();
        }
        status
    }

    fn iterate(&mut self) -> (ActiveSetStatus, u32) {
        let me = self.me;
        let mut iterations = 0;
        // Consecutive dependent additions of the same row: on a degenerate vertex (three
        // rows of one rotor through nearly one point) the swaps cycle without progress.
        let mut repeats = (usize::MAX, 0u32);
        loop {
            iterations += 1;
            if iterations > self.max_iter {
                return (ActiveSetStatus::Failed, iterations);
            }
            let k = self.w.len();
            self.dual_solve();
            // The nearest multiplier to cross zero on the way from λ to λ*.
            let mut block: Option<(usize, f64)> = None;
            for p in me..k {
                let (l, ls) = (at(&self.lambda, p), at(&self.lambda_star, p));
                if ls < 0.0 {
                    let alpha = l / (l - ls);
                    if block.is_none_or(|(_, a)| alpha < a) {
                        block = Some((p, alpha));
                    }
                }
            }
            if let Some((pos, alpha)) = block {
                for (l, ls) in self.lambda.iter_mut().zip(&self.lambda_star).take(k) {
                    *l += alpha * (ls - *l);
                }
                self.remove(pos);
                self.updated = true;
                continue;
            }
            let (lambda, star) = (&mut self.lambda, &self.lambda_star);
            lambda
                .get_mut(..k)
                .unwrap_or(&mut [])
                .copy_from_slice(star.get(..k).unwrap_or(&[]));
            self.primal();
            if !self.x.iter().all(|v| v.is_finite()) {
                return (ActiveSetStatus::Failed, iterations);
            }
            let Some(j) = self.most_violated() else {
                if !self.updated {
                    // H is ill-conditioned in the fallback (ρ ~ 1e-6 in Γ's null space):
                    // two refinement steps on the KKT residual recover the digits H⁻¹ lost.
                    self.refine();
                    self.refine();
                    if self.x.iter().all(|v| v.is_finite()) {
                        return (ActiveSetStatus::Optimal, iterations);
                    }
                    return (ActiveSetStatus::Failed, iterations);
                }
                // Once more from a fresh factor of the final W.
                if !self.refactor() {
                    return (ActiveSetStatus::Failed, iterations);
                }
                continue;
            };
            self.updated = true;
            if self.add(me + j) {
                continue;
            }
            repeats = if repeats.0 == j {
                (j, repeats.1 + 1)
            } else {
                (j, 1)
            };
            if repeats.1 > CYCLE {
                return (ActiveSetStatus::Failed, iterations);
            }
            // Dependent: λ_W − t r, λ_j = t keeps x and raises the dual objective; the
            // first inequality multiplier to reach zero leaves W.
            // Entries of r at rounding level are zeros: removing their row would leave the
            // new one dependent.
            let r_max = self
                .scratch
                .iter()
                .take(k)
                .fold(0.0f64, |m, r| m.max(r.abs()));
            let mut block: Option<(usize, f64)> = None;
            for p in me..k {
                let r = at(&self.scratch, p);
                if r > DEPENDENT * r_max {
                    let t = at(&self.lambda, p) / r;
                    if block.is_none_or(|(_, a)| t < a) {
                        block = Some((p, t));
                    }
                }
            }
            let Some((pos, t)) = block else {
                return (ActiveSetStatus::Infeasible, iterations);
            };
            for (l, r) in self.lambda.iter_mut().zip(&self.scratch).take(k) {
                *l -= t * r;
            }
            self.remove(pos);
            // Independent now, barring rounding; if not, the next iteration picks it again.
            if self.add(me + j) {
                put(&mut self.lambda, self.w.len() - 1, t);
            }
        }
    }

    /// Rewrites the inequalities (as many, in the order given to [`new`](Self::new)) for a
    /// call's bounds. The working set stays, refactored (so the next call warm-starts from
    /// it), or is dropped if it no longer factors.
    pub fn set_planes(&mut self, planes: &[HalfPlane]) {
        for (row, plane) in self.rows.iter_mut().zip(planes) {
            *row = Row::new(row.var, plane);
        }
        if !self.refactor() {
            self.reset();
        }
    }

    /// Rewrites inequality `k` as `a · (x[var], x[var + 1]) ≤ b` on the same rotor
    /// (`a ≠ 0`, normalised here); false, and nothing changed, if not finite. A row of `W`
    /// stays in it: the next solve refactors (or drops `W` if it no longer factors).
    pub fn set_row(&mut self, k: usize, a: [f64; 2], b: f64) -> bool {
        let norm = a[0].hypot(a[1]);
        let Some(row) = self.rows.get_mut(k) else {
            return false;
        };
        let new = [a[0] / norm, a[1] / norm, b / norm];
        if !(norm > 0.0 && new.iter().all(|v| v.is_finite())) {
            return false;
        }
        (row.a, row.b) = ([new[0], new[1]], new[2]);
        self.stale |= self.in_w.get(k).copied().unwrap_or(false);
        true
    }

    /// Replaces `H` and `H⁻¹` (same size, row-major, symmetric); the working set stays, and
    /// the next solve refactors it.
    pub fn set_hessian(&mut self, hessian: &[f64], hinv: &[f64]) {
        for (dst, src) in [(&mut self.hessian, hessian), (&mut self.hinv, hinv)] {
            dst.iter_mut().zip(src).for_each(|(d, s)| *d = *s);
        }
        self.stale = true;
    }

    /// Caps the iterations of a solve at `cap` (`10 dim + 50` from [`new`](Self::new)).
    pub fn cap_iterations(&mut self, cap: u32) {
        self.max_iter = cap;
    }

    /// `H` and `H⁻¹` as given to [`new`](Self::new) or [`set_hessian`](Self::set_hessian).
    pub fn hessian(&self) -> (&[f64], &[f64]) {
        (&self.hessian, &self.hinv)
    }

    /// Each inequality of `W` at the last iterate, with its multiplier.
    pub fn active_rows(&self) -> impl Iterator<Item = (usize, f64)> + '_ {
        let me = self.me;
        self.w
            .iter()
            .zip(&self.lambda)
            .filter_map(move |(id, l)| id.checked_sub(me).map(|k| (k, *l)))
    }

    /// The last iterate: the optimum after [`ActiveSetStatus::Optimal`].
    pub fn x(&self) -> &[f64] {
        &self.x
    }
}

fn at_id(w: &[usize], p: usize) -> usize {
    w.get(p).copied().unwrap_or(usize::MAX)
}

#[cfg(test)]
#[allow(clippy::indexing_slicing)]
mod tests {
    use super::*;

    /// min ½|x|² − x₀ − x₁ s.t. x₀ + x₁ ≤ 1 (on one rotor): x = (½, ½).
    #[test]
    fn projection_onto_a_half_plane() {
        let planes = vec![vec![([1.0, 1.0], 1.0)]];
        let mut s = ActiveSet::new(
            vec![1.0, 0.0, 0.0, 1.0],
            vec![1.0, 0.0, 0.0, 1.0],
            Vec::new(),
            &planes,
            1.0,
        );
        let (status, _) = s.solve(&[-1.0, -1.0], &[]);
        assert_eq!(status, ActiveSetStatus::Optimal);
        assert!((s.x()[0] - 0.5).abs() < 1e-14 && (s.x()[1] - 0.5).abs() < 1e-14);
    }

    /// x₀ ≥ 1 and x₀ ≤ 0: infeasible.
    #[test]
    fn contradictory_rows_are_infeasible() {
        let planes = vec![vec![([-1.0, 0.0], -1.0), ([1.0, 0.0], 0.0)]];
        let mut s = ActiveSet::new(
            vec![1.0, 0.0, 0.0, 1.0],
            vec![1.0, 0.0, 0.0, 1.0],
            Vec::new(),
            &planes,
            1.0,
        );
        assert_eq!(s.solve(&[0.0, 0.0], &[]).0, ActiveSetStatus::Infeasible);
        // The state recovers: a feasible call afterwards.
        let planes = vec![vec![([-1.0, 0.0], -1.0)]];
        let mut s = ActiveSet::new(
            vec![1.0, 0.0, 0.0, 1.0],
            vec![1.0, 0.0, 0.0, 1.0],
            Vec::new(),
            &planes,
            1.0,
        );
        assert_eq!(s.solve(&[0.0, 0.0], &[]).0, ActiveSetStatus::Optimal);
        assert!((s.x()[0] - 1.0).abs() < 1e-14);
    }

    /// Equality x₀ + x₁ = 2 with x₀ ≤ ½: x = (½, 3/2); then the warm set is dropped when
    /// the bound no longer binds.
    #[test]
    fn equality_and_warm_start() {
        let planes = vec![vec![([1.0, 0.0], 0.5)]];
        let mut s = ActiveSet::new(
            vec![1.0, 0.0, 0.0, 1.0],
            vec![1.0, 0.0, 0.0, 1.0],
            vec![1.0, 1.0],
            &planes,
            1.0,
        );
        assert_eq!(s.solve(&[0.0, 0.0], &[2.0]).0, ActiveSetStatus::Optimal);
        assert!((s.x()[0] - 0.5).abs() < 1e-14 && (s.x()[1] - 1.5).abs() < 1e-14);
        assert_eq!(s.w.len(), 2);
        assert_eq!(s.solve(&[0.0, 0.0], &[0.0]).0, ActiveSetStatus::Optimal);
        assert!(s.x()[0].abs() < 1e-14 && s.x()[1].abs() < 1e-14);
        assert_eq!(s.w.len(), 1);
    }
}
