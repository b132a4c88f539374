//! Multigrid for the 7-point pressure matrix: a hierarchy of structured
//! aggregates (2 × 2 × 2 cells, fewer along an axis that has one cell),
//! Galerkin coarse operators A_c = ω Pᵀ A P with piecewise-constant P, and a
//! symmetric V-cycle (forward Gauss–Seidel before, backward after the coarse
//! correction), used as a preconditioner of conjugate gradients or alone.
//!
//! Why aggregation: the coarse matrices keep the 7-point structure on the
//! box lattice (aggregates are boxes), periodic wraps and blocked cells carry
//! over without special cases, and the Galerkin product is an O(N) sum
//! rebuilt every time the momentum diagonals change the fine matrix.
//! Piecewise-constant prolongation makes the Galerkin operator of a Laplacian
//! twice as stiff as the rediscretized one (each coarse face sums 2^(dim−1)
//! fine couplings over a doubled distance), so the coarse matrices are scaled
//! by ω = ½ (the "over-correction" of Braess 1995, Appl. Numer. Math. 17;
//! Blaheta 1988). Cost per V-cycle ≈ 3 fine matrix–vector products × 8/7.
//!
//! Validity: symmetric M-matrices (the pressure matrix); consistent singular
//! systems (all-Neumann) work because the coarse problems inherit the
//! constant null space and Gauss–Seidel converges on consistent systems.

use crate::stencil::StencilMatrix;
use crate::topology::NONE;

/// Scale of the Galerkin coarse operators (see the module documentation).
const COARSE_SCALE: f64 = 0.6;
/// A level with at most this many cells is solved by Gauss–Seidel sweeps.
const COARSEST: usize = 64;
/// Symmetric Gauss–Seidel sweeps on the coarsest level.
const COARSEST_SWEEPS: usize = 40;
/// Gauss–Seidel sweeps before (forward) and after (backward) each coarse
/// correction. Two sweeps flatten the iteration count (MG-CG 6, 7, 7 at
/// 12³, 24³, 48³ instead of 10, 11, 12) but cost more per step at every size
/// measured (3D cavity: 0.55 vs 0.34 µs per cell at 1e4 cells, 1.19 vs 1.12
/// at 1e6, `scripts/pressure-scaling`), so one it is.
const SMOOTH: usize = 1;

struct Level {
    a: StencilMatrix,
    /// Cell of the next coarser level each cell belongs to.
    parent: Vec<usize>,
    active: Vec<bool>,
    x: Vec<f64>,
    b: Vec<f64>,
    r: Vec<f64>,
}

/// The hierarchy below a fine matrix (the fine level itself is not stored).
pub(crate) struct Multigrid {
    /// levels[0] is the first coarse level.
    levels: Vec<Level>,
    /// Parent map and active flags of the fine level.
    fine_parent: Vec<usize>,
    fine_active: Vec<bool>,
    fine_r: Vec<f64>,
}

/// Neighbour lists of a box lattice in slot order (−x, +x, −y, +y, −z, +z),
/// wrapping on periodic axes, `NONE` where there is no distinct neighbour.
fn lattice_neighbours(dims: [usize; 3], periodic: [bool; 3]) -> Vec<[usize; 6]> {
    let n = dims[0] * dims[1] * dims[2];
    let index = |q: [usize; 3]| q[0] + dims[0] * (q[1] + dims[1] * q[2]);
    (0..n)
        .map(|c| {
            let ijk = [
                c % dims[0],
                (c / dims[0]) % dims[1],
                c / (dims[0] * dims[1]),
            ];
            std::array::from_fn(|slot| {
                let a = slot / 2;
                let m = ijk[a] as isize + if slot % 2 == 1 { 1 } else { -1 };
                let m = if m >= 0 && (m as usize) < dims[a] {
                    m as usize
                } else if periodic[a] {
                    m.rem_euclid(dims[a] as isize) as usize
                } else {
                    return NONE;
                };
                let mut q = ijk;
                q[a] = m;
                let nb = index(q);
                if nb == c {
                    NONE
                } else {
                    nb
                }
            })
        })
        .collect()
}

/// Aggregation of a box lattice: coarse dimensions and each cell's parent.
fn coarsen(dims: [usize; 3]) -> ([usize; 3], Vec<usize>) {
    let cd = dims.map(|n| n.div_ceil(2));
    let n = dims[0] * dims[1] * dims[2];
    let parent = (0..n)
        .map(|c| {
            let ijk = [
                c % dims[0],
                (c / dims[0]) % dims[1],
                c / (dims[0] * dims[1]),
            ];
            ijk[0] / 2 + cd[0] * (ijk[1] / 2 + cd[1] * (ijk[2] / 2))
        })
        .collect();
    (cd, parent)
}

impl Multigrid {
    /// Hierarchy for a fine lattice of `dims` cells (x fastest) with the
    /// given periodic axes and active (gas) cells; `None` when the fine level
    /// is already small enough to need no coarse levels.
    pub fn new(dims: [usize; 3], periodic: [bool; 3], active: &[bool]) -> Multigrid {
        let mut levels = Vec::new();
        let (mut d, mut act) = (dims, active.to_vec());
        let (mut cd, fine_parent) = coarsen(d);
        let mut parent = fine_parent.clone();
        while d.iter().product::<usize>() > COARSEST && cd != d {
            let nc: usize = cd.iter().product();
            let mut cact = vec![false; nc];
            for (c, &p) in parent.iter().enumerate() {
                cact[p] |= act[c];
            }
            let nb = lattice_neighbours(cd, periodic.map(|p| p));
            let (ccd, cparent) = coarsen(cd);
            levels.push(Level {
                a: StencilMatrix::new(nb),
                parent: cparent.clone(),
                active: cact.clone(),
                x: vec![0.0; nc],
                b: vec![0.0; nc],
                r: vec![0.0; nc],
            });
            d = cd;
            act = cact;
            cd = ccd;
            parent = cparent;
        }
        Multigrid {
            levels,
            fine_parent,
            fine_active: active.to_vec(),
            fine_r: vec![0.0; active.len()],
        }
    }

    /// Number of coarse levels.
    #[cfg(test)]
    pub fn depth(&self) -> usize {
        self.levels.len()
    }

    /// Recomputes every coarse operator from the fine matrix `fine`.
    pub fn update(&mut self, fine: &StencilMatrix) {
        if self.levels.is_empty() {
            return;
        }
        galerkin(
            fine,
            &self.fine_parent,
            &self.fine_active,
            &mut self.levels[0].a,
        );
        for l in 1..self.levels.len() {
            let (lo, hi) = self.levels.split_at_mut(l);
            let f = &lo[l - 1];
            galerkin(&f.a, &f.parent, &f.active, &mut hi[0].a);
        }
    }

    /// z = M⁻¹ r: one V-cycle on the fine matrix `a` from z = 0.
    pub fn apply(&mut self, a: &StencilMatrix, r: &[f64], z: &mut [f64]) {
        z.fill(0.0);
        self.cycle(a, r, z);
    }

    /// One V-cycle for A x = b improving `x` in place.
    pub fn cycle(&mut self, a: &StencilMatrix, b: &[f64], x: &mut [f64]) {
        if self.levels.is_empty() {
            for _ in 0..COARSEST_SWEEPS {
                gauss_seidel(a, b, x, false);
                gauss_seidel(a, b, x, true);
            }
            return;
        }
        for _ in 0..SMOOTH {
            gauss_seidel(a, b, x, false);
        }
        residual(a, b, x, &mut self.fine_r);
        restrict(
            &self.fine_r,
            &self.fine_parent,
            &self.fine_active,
            &mut self.levels[0].b,
        );
        vcycle(&mut self.levels, 0);
        prolong(&self.levels[0].x, &self.fine_parent, &self.fine_active, x);
        for _ in 0..SMOOTH {
            gauss_seidel(a, b, x, true);
        }
    }
}

fn vcycle(levels: &mut [Level], l: usize) {
    let (cur, rest) = levels[l..].split_first_mut().expect("level exists");
    cur.x.fill(0.0);
    if rest.is_empty() {
        for _ in 0..COARSEST_SWEEPS {
            gauss_seidel(&cur.a, &cur.b, &mut cur.x, false);
            gauss_seidel(&cur.a, &cur.b, &mut cur.x, true);
        }
        return;
    }
    for _ in 0..SMOOTH {
        gauss_seidel(&cur.a, &cur.b, &mut cur.x, false);
    }
    residual(&cur.a, &cur.b, &cur.x, &mut cur.r);
    restrict(&cur.r, &cur.parent, &cur.active, &mut rest[0].b);
    vcycle(levels, l + 1);
    let (cur, rest) = levels[l..].split_first_mut().expect("level exists");
    prolong(&rest[0].x, &cur.parent, &cur.active, &mut cur.x);
    for _ in 0..SMOOTH {
        gauss_seidel(&cur.a, &cur.b, &mut cur.x, true);
    }
}

/// A_c = ω Pᵀ A P over the active fine cells (inactive ones are identity rows
/// that must not leak into the coarse problem).
fn galerkin(fine: &StencilMatrix, parent: &[usize], active: &[bool], coarse: &mut StencilMatrix) {
    coarse.diag.fill(0.0);
    coarse.off.iter_mut().for_each(|o| *o = [0.0; 6]);
    for c in 0..fine.diag.len() {
        if !active[c] {
            continue;
        }
        let i = parent[c];
        coarse.diag[i] += fine.diag[c];
        for k in 0..6 {
            let m = fine.nb[c][k];
            let t = fine.off[c][k];
            if m == c || t == 0.0 || !active[m] {
                continue;
            }
            if parent[m] == i {
                coarse.diag[i] -= t;
            } else {
                coarse.off[i][k] += t;
            }
        }
    }
    for i in 0..coarse.diag.len() {
        if coarse.diag[i] == 0.0 {
            coarse.diag[i] = 1.0; // an aggregate with no gas cell
            continue;
        }
        coarse.diag[i] *= COARSE_SCALE;
        for k in 0..6 {
            coarse.off[i][k] *= COARSE_SCALE;
        }
    }
}

fn restrict(r: &[f64], parent: &[usize], active: &[bool], out: &mut [f64]) {
    out.fill(0.0);
    for c in 0..r.len() {
        if active[c] {
            out[parent[c]] += r[c];
        }
    }
}

fn prolong(xc: &[f64], parent: &[usize], active: &[bool], x: &mut [f64]) {
    for c in 0..x.len() {
        if active[c] {
            x[c] += xc[parent[c]];
        }
    }
}

fn residual(a: &StencilMatrix, b: &[f64], x: &[f64], r: &mut [f64]) {
    a.apply(x, r);
    for c in 0..b.len() {
        r[c] = b[c] - r[c];
    }
}

/// One Gauss–Seidel sweep, forward or backward in cell order.
fn gauss_seidel(a: &StencilMatrix, b: &[f64], x: &mut [f64], backward: bool) {
    let n = b.len();
    let mut relax = |c: usize| {
        let (nb, off) = (&a.nb[c], &a.off[c]);
        let mut s = b[c];
        for k in 0..6 {
            s += off[k] * x[nb[k]];
        }
        // A self-neighbour carries a zero coupling, so x[c] itself adds nothing.
        x[c] = s / a.diag[c];
    };
    if backward {
        (0..n).rev().for_each(&mut relax);
    } else {
        (0..n).for_each(&mut relax);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// 3D Dirichlet Poisson matrix on an n³ lattice (unit couplings, one
    /// extra unit on the diagonal per missing neighbour).
    fn poisson(dims: [usize; 3], periodic: [bool; 3]) -> StencilMatrix {
        let nb = lattice_neighbours(dims, periodic);
        let mut a = StencilMatrix::new(nb.clone());
        for c in 0..nb.len() {
            a.diag[c] = 6.0;
            for k in 0..6 {
                a.off[c][k] = if nb[c][k] == NONE { 0.0 } else { 1.0 };
            }
        }
        a
    }

    fn norm(x: &[f64]) -> f64 {
        x.iter().map(|v| v * v).sum::<f64>().sqrt()
    }

    #[test]
    fn v_cycles_alone_contract() {
        let mut rates = Vec::new();
        for n in [16, 32] {
            let dims = [n, n, n];
            let a = poisson(dims, [false; 3]);
            let cells = n * n * n;
            let mut mg = Multigrid::new(dims, [false; 3], &vec![true; cells]);
            mg.update(&a);
            assert!(mg.depth() >= 2);
            let b: Vec<f64> = (0..cells)
                .map(|c| ((c * 7919) % 101) as f64 - 50.0)
                .collect();
            let mut x = vec![0.0; cells];
            let mut r = vec![0.0; cells];
            let r0 = norm(&b);
            for _ in 0..10 {
                mg.cycle(&a, &b, &mut x);
            }
            residual(&a, &b, &x, &mut r);
            rates.push((norm(&r) / r0).powf(0.1));
        }
        // Aggregation V-cycles alone slow down as levels are added (one
        // reason CG acceleration is the default); they must still contract.
        eprintln!("V-cycle contraction per cycle at 16³, 32³: {rates:?}");
        assert!(rates[0] < 0.6 && rates[1] < 0.8, "{rates:?}");
    }

    #[test]
    fn preconditioned_cg_iterations_stay_nearly_flat_with_grid_size() {
        // O(N) cost per solve needs an iteration count that does not grow
        // with N; incomplete Cholesky grows like N^(1/3) for comparison.
        use crate::cg::{solve, CgWorkspace, Preconditioner};
        let mut its = Vec::new();
        for n in [12usize, 24, 48] {
            let dims = [n, n, n];
            let a = poisson(dims, [false; 3]);
            let cells = n * n * n;
            let mut ws = CgWorkspace::new(cells);
            ws.mg = Some(Multigrid::new(dims, [false; 3], &vec![true; cells]));
            let mut b: Vec<f64> = (0..cells)
                .map(|c| ((c * 7919) % 101) as f64 - 50.0)
                .collect();
            let mut x = vec![0.0; cells];
            let out = solve(
                &a,
                &mut b,
                &mut x,
                0.0,
                1e-8,
                500,
                false,
                Preconditioner::Multigrid,
                &mut ws,
                "t",
            )
            .unwrap();
            its.push(out.iterations);
        }
        eprintln!("MG-CG iterations at 12³, 24³, 48³: {its:?}");
        assert!(its[2] <= its[0] + 6, "{its:?}");
    }

    #[test]
    fn galerkin_of_a_periodic_lattice_keeps_the_null_space() {
        // All-periodic Laplacian (singular): coarse rows must sum to zero too.
        let dims = [8, 8, 8];
        let nb = lattice_neighbours(dims, [true; 3]);
        let mut a = StencilMatrix::new(nb);
        for c in 0..512 {
            a.diag[c] = 6.0;
            a.off[c] = [1.0; 6];
        }
        let mut mg = Multigrid::new(dims, [true; 3], &vec![true; 512]);
        mg.update(&a);
        for l in &mg.levels {
            for c in 0..l.a.diag.len() {
                let row: f64 = l.a.diag[c] - l.a.off[c].iter().sum::<f64>();
                assert!(row.abs() < 1e-12, "row sum {row}");
            }
        }
    }
}
