//! Preconditioned conjugate gradients for the symmetric 7-point pressure
//! matrix.
//!
//! The matrix is stored as a diagonal plus, per cell, six off-diagonal
//! couplings `T ≥ 0` to the neighbour cells of the topology (row c of A is
//! `diag_c x_c − Σ T x_nb`). The pressure matrix is symmetric positive
//! definite when some face fixes the pressure and positive semi-definite with
//! the constants as null space otherwise ("all Neumann": walls, inlets,
//! periodic faces only). In that case the right-hand side is projected onto
//! the range (zero sum), CG is run as usual (it converges for consistent
//! singular systems with an SPD preconditioner, Kaasschieter 1988, BIT 28),
//! and the solution's mean is set to zero.

use crate::error::GasError;
use crate::topology::NONE;

/// Symmetric 7-point matrix on the cell lattice. Absent neighbours point at
/// the cell itself with a zero coupling, so the kernels need no branch on
/// "is there a neighbour".
pub(crate) struct StencilMatrix {
    pub diag: Vec<f64>,
    pub off: Vec<[f64; 6]>,
    pub nb: Vec<[usize; 6]>,
}

/// Preconditioner choice.
///
/// - `Jacobi`: M = D.
/// - `SymmetricGaussSeidel`: M = (D+L) D⁻¹ (D+Lᵀ), roughly half the
///   iterations of Jacobi on Poisson-type matrices.
/// - `IncompleteCholesky`: the same form with the diagonal of the zero-fill
///   incomplete Cholesky factorization, P_c = A_cc − Σ_{k<c} A_ck² / P_k
///   (Meijerink & van der Vorst 1977, Math. Comp. 31; exists for M-matrices,
///   which the pressure matrix is). Same cost per application as SGS and
///   fewer iterations; the default.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Preconditioner {
    #[allow(dead_code)]
    Jacobi,
    #[allow(dead_code)]
    SymmetricGaussSeidel,
    IncompleteCholesky,
}

/// Iterations and final relative residual `‖b − A x‖ / R` (see [`solve`]).
#[derive(Clone, Copy, Debug)]
pub(crate) struct CgOutcome {
    pub iterations: usize,
    pub residual: f64,
}

/// Work vectors, allocated once.
pub(crate) struct CgWorkspace {
    r: Vec<f64>,
    z: Vec<f64>,
    p: Vec<f64>,
    q: Vec<f64>,
    /// Inverse of the preconditioner's diagonal.
    inv_pd: Vec<f64>,
    /// Couplings split by neighbour numbering (lower / higher than the cell,
    /// zero elsewhere), so that the triangular sweeps run without branches.
    lower: Vec<[f64; 6]>,
    upper: Vec<[f64; 6]>,
}

impl CgWorkspace {
    pub fn new(n: usize) -> Self {
        let z = || vec![0.0; n];
        let s = || vec![[0.0; 6]; n];
        CgWorkspace { r: z(), z: z(), p: z(), q: z(), inv_pd: z(), lower: s(), upper: s() }
    }
}

impl StencilMatrix {
    /// Matrix with zero entries on the connectivity `nb` (`NONE` = no neighbour).
    pub fn new(nb: Vec<[usize; 6]>) -> Self {
        let n = nb.len();
        let nb = nb.iter().enumerate().map(|(c, s)| s.map(|m| if m == NONE { c } else { m })).collect();
        StencilMatrix { diag: vec![0.0; n], off: vec![[0.0; 6]; n], nb }
    }

    /// y = A x.
    pub fn apply(&self, x: &[f64], y: &mut [f64]) {
        for c in 0..x.len() {
            let (nb, off) = (&self.nb[c], &self.off[c]);
            let mut s = self.diag[c] * x[c];
            for k in 0..6 {
                s -= off[k] * x[nb[k]];
            }
            y[c] = s;
        }
    }

    /// Inverse preconditioner diagonal for `kind` into `inv_pd`, and the
    /// lower/upper split of the couplings.
    fn factor(&self, kind: Preconditioner, inv_pd: &mut [f64], lower: &mut [[f64; 6]], upper: &mut [[f64; 6]]) {
        for c in 0..self.diag.len() {
            for k in 0..6 {
                let m = self.nb[c][k];
                lower[c][k] = if m < c { self.off[c][k] } else { 0.0 };
                upper[c][k] = if m > c { self.off[c][k] } else { 0.0 };
            }
            let mut pd = self.diag[c];
            if kind == Preconditioner::IncompleteCholesky {
                for k in 0..6 {
                    let m = self.nb[c][k];
                    if m < c {
                        pd -= self.off[c][k] * self.off[c][k] * inv_pd[m];
                    }
                }
                // A singular (all-Neumann) matrix can drive the last pivot to
                // zero; fall back to the plain diagonal there.
                if !(pd > 1e-12 * self.diag[c]) {
                    pd = self.diag[c];
                }
            }
            inv_pd[c] = 1.0 / pd;
        }
    }

    /// z = M⁻¹ r.
    fn precondition(&self, kind: Preconditioner, ws: (&[f64], &[[f64; 6]], &[[f64; 6]]), r: &[f64], z: &mut [f64]) {
        let (inv_pd, lower, upper) = ws;
        if kind == Preconditioner::Jacobi {
            for c in 0..r.len() {
                z[c] = r[c] * inv_pd[c];
            }
            return;
        }
        // Forward: (P + L) y = r, L = couplings to lower-numbered cells.
        // Entries of z not yet written in this sweep are multiplied by zero;
        // z holds finite values from the previous application or start-up.
        for c in 0..r.len() {
            let (nb, off) = (&self.nb[c], &lower[c]);
            let mut s = r[c];
            for k in 0..6 {
                s += off[k] * z[nb[k]];
            }
            z[c] = s * inv_pd[c];
        }
        // Backward: (P + Lᵀ) z = P y.
        for c in (0..r.len()).rev() {
            let (nb, off) = (&self.nb[c], &upper[c]);
            let mut s = 0.0;
            for k in 0..6 {
                s += off[k] * z[nb[k]];
            }
            z[c] += s * inv_pd[c];
        }
    }
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

fn remove_mean(x: &mut [f64]) {
    let m = x.iter().sum::<f64>() / x.len() as f64;
    x.iter_mut().for_each(|v| *v -= m);
}

/// Solves `A x = b` from the initial guess in `x` until `‖b − A x‖ ≤ tol R`,
/// `R = max(‖b‖, reference)`: `reference` is the norm of the gross terms that
/// make up `b` (pass 0 to use ‖b‖ alone), so that a right-hand side whose
/// terms cancel (steady flow) does not ask for a residual below round-off.
/// `singular` selects the all-Neumann treatment (b projected to zero sum,
/// mean of x set to zero; `b` is modified). Errors with `NotConverged` after
/// `max_iter` iterations; `what` names the solve in that error.
#[allow(clippy::too_many_arguments)]
pub(crate) fn solve(
    a: &StencilMatrix,
    b: &mut [f64],
    x: &mut [f64],
    reference: f64,
    tol: f64,
    max_iter: usize,
    singular: bool,
    prec: Preconditioner,
    ws: &mut CgWorkspace,
    what: &'static str,
) -> Result<CgOutcome, GasError> {
    if singular {
        remove_mean(b);
    }
    let norm_b = dot(b, b).sqrt();
    if norm_b == 0.0 {
        // Homogeneous system: zero is the (zero-mean) solution.
        x.fill(0.0);
        return Ok(CgOutcome { iterations: 0, residual: 0.0 });
    }
    let CgWorkspace { r, z, p, q, inv_pd, lower, upper } = ws;
    a.factor(prec, inv_pd, lower, upper);
    a.apply(x, q);
    for c in 0..b.len() {
        r[c] = b[c] - q[c];
    }
    let norm_b = norm_b.max(reference);
    let mut res = dot(r, r).sqrt() / norm_b;
    let mut it = 0;
    if res > tol {
        a.precondition(prec, (inv_pd, lower, upper), r, z);
        p.copy_from_slice(z);
        let mut rz = dot(r, z);
        while it < max_iter {
            it += 1;
            a.apply(p, q);
            let pq = dot(p, q);
            if pq.is_nan() || pq <= 0.0 {
                // Breakdown: search direction in the null space or NaN; the
                // residual test below decides whether this is acceptable.
                break;
            }
            let alpha = rz / pq;
            for c in 0..b.len() {
                x[c] += alpha * p[c];
                r[c] -= alpha * q[c];
            }
            res = dot(r, r).sqrt() / norm_b;
            if res <= tol {
                break;
            }
            a.precondition(prec, (inv_pd, lower, upper), r, z);
            let rz_new = dot(r, z);
            let beta = rz_new / rz;
            rz = rz_new;
            for c in 0..b.len() {
                p[c] = z[c] + beta * p[c];
            }
        }
    }
    if singular {
        remove_mean(x);
    }
    if res <= tol {
        Ok(CgOutcome { iterations: it, residual: res })
    } else {
        Err(GasError::NotConverged { what, iterations: it, residual: res })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// 1D Dirichlet Poisson matrix −x_{i−1} + 2x_i − x_{i+1} on n cells.
    fn poisson_1d(n: usize) -> StencilMatrix {
        let nb = (0..n)
            .map(|i| {
                let mut s = [NONE; 6];
                if i > 0 {
                    s[0] = i - 1;
                }
                if i + 1 < n {
                    s[1] = i + 1;
                }
                s
            })
            .collect();
        let mut a = StencilMatrix::new(nb);
        for i in 0..n {
            a.diag[i] = 2.0;
            a.off[i] = [(i > 0) as u8 as f64, (i + 1 < n) as u8 as f64, 0.0, 0.0, 0.0, 0.0];
        }
        a
    }

    #[test]
    fn solves_manufactured_system_with_both_preconditioners() {
        let n = 50;
        let a = poisson_1d(n);
        let exact: Vec<f64> = (0..n).map(|i| (i as f64 * 0.3).sin() + 0.01 * i as f64).collect();
        let mut b0 = vec![0.0; n];
        a.apply(&exact, &mut b0);
        let mut iters = Vec::new();
        for prec in [Preconditioner::Jacobi, Preconditioner::SymmetricGaussSeidel, Preconditioner::IncompleteCholesky] {
            let mut b = b0.clone();
            let mut x = vec![0.0; n];
            let mut ws = CgWorkspace::new(n);
            let out = solve(&a, &mut b, &mut x, 0.0, 1e-12, 500, false, prec, &mut ws, "test").unwrap();
            let err = x.iter().zip(&exact).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
            assert!(err < 1e-8, "{prec:?}: max error {err}");
            assert!(out.residual <= 1e-12);
            iters.push(out.iterations);
        }
        assert!(iters[1] < iters[0], "SGS should need fewer iterations than Jacobi: {iters:?}");
        // In 1D the zero-fill factorization is the exact Cholesky factor.
        assert!(iters[2] <= 2, "IC(0) is exact for a tridiagonal matrix: {iters:?}");
    }

    #[test]
    fn singular_system_gets_zero_mean_solution() {
        // Pure Neumann 1D Laplacian: drop the boundary part of the diagonal.
        let n = 20;
        let mut a = poisson_1d(n);
        a.diag[0] = 1.0;
        a.diag[n - 1] = 1.0;
        let exact: Vec<f64> = (0..n).map(|i| (i as f64 * 0.2).cos()).collect();
        let mean = exact.iter().sum::<f64>() / n as f64;
        let mut b = vec![0.0; n];
        a.apply(&exact, &mut b);
        let mut x = vec![5.0; n];
        let mut ws = CgWorkspace::new(n);
        let sgs = Preconditioner::SymmetricGaussSeidel;
        solve(&a, &mut b.clone(), &mut x, 0.0, 1e-12, 500, true, sgs, &mut ws, "t").unwrap();
        let dev = x.iter().zip(&exact).map(|(a, b)| (a - (b - mean)).abs()).fold(0.0, f64::max);
        assert!(dev < 1e-9, "deviation from exact − mean: {dev}");
        // An incompatible right-hand side is projected onto the range: the
        // result solves A x = b − mean(b).
        b[3] += 1e-3;
        let mut bp = b.clone();
        solve(&a, &mut bp, &mut x, 0.0, 1e-12, 500, true, sgs, &mut ws, "t").unwrap();
        let mb = b.iter().sum::<f64>() / n as f64;
        let mut ax = vec![0.0; n];
        a.apply(&x, &mut ax);
        let res = ax.iter().zip(&b).map(|(l, r)| (l - (r - mb)).abs()).fold(0.0, f64::max);
        assert!(res < 1e-10, "residual of projected system {res}");
        assert!(x.iter().sum::<f64>().abs() < 1e-10);
    }

    #[test]
    fn reports_non_convergence() {
        let n = 100;
        let a = poisson_1d(n);
        let mut b = vec![1.0; n];
        let mut x = vec![0.0; n];
        let mut ws = CgWorkspace::new(n);
        let r = solve(&a, &mut b, &mut x, 0.0, 1e-14, 3, false, Preconditioner::Jacobi, &mut ws, "pressure");
        match r {
            Err(GasError::NotConverged { what, iterations, .. }) => {
                assert_eq!(what, "pressure");
                assert_eq!(iterations, 3);
            }
            other => panic!("expected NotConverged, got {other:?}"),
        }
    }
}
