//! Discrete momentum equation of one velocity component on its staggered
//! control volumes.
//!
//! Equation (seed 003 eq 14 with gravity folded into the modified pressure
//! p' = p − ρ g·x, so that −ε∇p + ερg = −ε∇p'):
//!
//!   ρ[∂(εu)/∂t + ∇·(εuu)] = −ε∇p' + ∇·(εμ∇u) + K_sl (U_s − u) + S.
//!
//! Subtracting u × continuity gives the equivalent non-conservative form
//! ρε[∂u/∂t + u·∇u] that is discretized here: backward Euler with ε^{n+1} on
//! the time term, first-order upwind convection with mass fluxes lagged from
//! the previous step, central diffusion with ε μ taken at the control-volume
//! face, and the exchange coefficient K_sl implicit on the diagonal. This form
//! keeps the matrix an M-matrix for any ε(t) (a_P ≥ Σ a_nb + ρεV/dt), which the
//! conservative form does not when the staggered-volume continuity is only
//! satisfied by the lagged fluxes. Upwind convection is first order; it is
//! adequate for the slow, drag-dominated flows of packed and fluidized beds
//! (cell Péclet numbers are small there), and has no effect in fully
//! developed flow (Poiseuille test).
//!
//! The viscous term is ∇·(εμ∇u), the form specified for this solver; seed 003
//! eq 17 also has the transpose and dilatation parts of the stress, which
//! cancel for constant ε and are small against drag in beds.
//!
//! Validity: incompressible (Mach ≪ 1) Newtonian gas, constant ρ and μ;
//! first order in time and in convection.
//!
//! Result per unknown face: a_P u_P = Σ a_nb u_nb + b0 − g (p_hi − p_lo),
//! with g = ε_f A (twice that on an outlet face, whose pressure node lies
//! half a spacing away).

use crate::boundary::SideKind;
use crate::fields::{at_face, ParticleFields};
use crate::flow::Flow;
use crate::grid::third;
use crate::topology::{Link, Role, Topology, NONE};

/// Coefficients of one component's momentum equation (indexed by face).
pub(crate) struct MomentumSystem {
    pub ap: Vec<f64>,
    pub anb: Vec<[f64; 6]>,
    /// Source without the pressure force.
    pub b0: Vec<f64>,
    /// Pressure-force coefficient: force on the face = −g (p_hi − p_lo).
    pub g: Vec<f64>,
    /// Scratch: right-hand side with pressure, or H(u)/a_P in the correctors.
    pub work: Vec<f64>,
}

/// Physical constants the assembly needs.
#[derive(Clone, Copy)]
pub(crate) struct Physics {
    pub rho: f64,
    pub mu: f64,
    pub dt: f64,
}

impl MomentumSystem {
    pub fn new(n_faces: usize) -> Self {
        MomentumSystem {
            ap: vec![1.0; n_faces],
            anb: vec![[0.0; 6]; n_faces],
            b0: vec![0.0; n_faces],
            g: vec![0.0; n_faces],
            work: vec![0.0; n_faces],
        }
    }

    /// Assembles the coefficients of component `d` for every unknown face.
    pub fn assemble(
        &mut self,
        d: usize,
        topo: &Topology,
        ph: Physics,
        fields: &ParticleFields,
        flow: &Flow,
    ) {
        let g = &topo.grid;
        let st = &topo.comps[d];
        let h = g.spacing;
        let vol = g.cell_volume();
        let area_d = g.face_area(d);
        let eps = &fields.eps;
        for &f in &st.unknowns {
            let (lo, hi) = (st.lo[f], st.hi[f]);
            let eps_f = flow.eps[d][f];
            let k_f = at_face(lo, hi, |c| fields.k[c]);
            let us_f = at_face(lo, hi, |c| fields.us[c][d]);
            let s_f = at_face(lo, hi, |c| fields.s[c][d]);
            let unsteady = ph.rho * eps_f * vol / ph.dt;
            let mut ap = unsteady + k_f * vol;
            self.b0[f] = unsteady * flow.u_old[d][f] + k_f * vol * us_f + s_f * vol;
            let outlet = matches!(st.role[f], Role::Outlet(_));
            self.g[f] = eps_f * area_d * if outlet { 2.0 } else { 1.0 };
            let mut anb = [0.0; 6];
            for (slot, link) in st.links[f].iter().enumerate() {
                let a = slot / 2;
                let s: isize = if slot % 2 == 1 { 1 } else { -1 };
                let sf = s as f64;
                match *link {
                    Link::Nothing => {}
                    Link::Face(n) if a == d => {
                        // Control-volume face at the centre of the cell between f and n.
                        let c = if s > 0 { hi } else { lo };
                        let diff = ph.mu * eps[c] * area_d / h[d];
                        let flux = sf * ph.rho * 0.5 * (flow.phi[d][f] + flow.phi[d][n]);
                        anb[slot] = diff + (-flux).max(0.0);
                    }
                    Link::Face(n) => {
                        // Control-volume face on the cell edge between f and n:
                        // ε averaged over the (up to four) cells around the
                        // edge, i.e. the cells of f and of n; mass flux the mean
                        // of the fluxes through the a-faces of f's cells.
                        let area = h[d] * h[third(d, a)];
                        let (mut e_sum, mut e_n) = (0.0, 0.0);
                        let (mut q_sum, mut q_n) = (0.0, 0.0);
                        for c in [lo, hi, st.lo[n], st.hi[n]] {
                            if c != NONE {
                                e_sum += eps[c];
                                e_n += 1.0;
                            }
                        }
                        for c in [lo, hi] {
                            if c != NONE {
                                q_sum += flow.phi[a][topo.cell_faces[c][slot]];
                                q_n += 1.0;
                            }
                        }
                        let diff = ph.mu * (e_sum / e_n) * area / h[a];
                        let flux = sf * ph.rho * q_sum / q_n;
                        anb[slot] = diff + (-flux).max(0.0);
                    }
                    Link::Dirichlet0 => {
                        // Wall or inlet: tangential velocity 0 at h/2; an inlet
                        // also convects that zero value in.
                        let area = h[d] * h[third(d, a)];
                        let eps_b = at_face(lo, hi, |c| eps[c]);
                        ap += ph.mu * eps_b * area / (0.5 * h[a]);
                        let side = 2 * a + (s > 0) as usize;
                        if topo.sides[side] == SideKind::Inlet {
                            let (mut q_sum, mut q_n) = (0.0, 0.0);
                            for c in [lo, hi] {
                                if c != NONE {
                                    q_sum += flow.phi[a][topo.cell_faces[c][slot]];
                                    q_n += 1.0;
                                }
                            }
                            ap += (-sf * ph.rho * q_sum / q_n).max(0.0);
                        }
                    }
                }
            }
            self.ap[f] = ap + anb.iter().sum::<f64>();
            self.anb[f] = anb;
        }
    }

    /// Pressure difference `p_hi − p_lo` across face `f`, the outlet pressure
    /// standing in for the missing cell on an outlet face.
    #[inline]
    pub fn dp(topo: &Topology, d: usize, f: usize, p: &[f64], p_out: &[f64; 6]) -> f64 {
        let st = &topo.comps[d];
        match st.role[f] {
            Role::Outlet(side) => {
                if st.hi[f] == NONE {
                    p_out[side] - p[st.lo[f]]
                } else {
                    p[st.hi[f]] - p_out[side]
                }
            }
            _ => p[st.hi[f]] - p[st.lo[f]],
        }
    }

    /// Solves the predictor `a_P u = Σ a_nb u_nb + b0 − g Δp` by symmetric
    /// Gauss–Seidel sweeps until the L2 residual falls below `tol` times the
    /// norm of the right-hand side (or `max_sweeps`). Diagonal dominance
    /// (a_P > Σ a_nb) guarantees convergence. Returns (sweeps, relative residual).
    #[allow(clippy::too_many_arguments)]
    pub fn solve(
        &mut self,
        d: usize,
        topo: &Topology,
        u: &mut [f64],
        p: &[f64],
        p_out: &[f64; 6],
        tol: f64,
        max_sweeps: usize,
    ) -> (usize, f64) {
        let st = &topo.comps[d];
        let mut norm_b = 0.0;
        for &f in &st.unknowns {
            let b = self.b0[f] - self.g[f] * Self::dp(topo, d, f, p, p_out);
            self.work[f] = b;
            norm_b += b * b;
        }
        let norm_b = norm_b.sqrt();
        let mut rel = 0.0;
        for sweep in 1..=max_sweeps {
            let mut r2 = 0.0;
            for &f in st.unknowns.iter() {
                r2 += self.relax(f, st.nb[f], u).powi(2);
            }
            for &f in st.unknowns.iter().rev() {
                self.relax(f, st.nb[f], u);
            }
            rel = if norm_b > 0.0 {
                r2.sqrt() / norm_b
            } else {
                r2.sqrt()
            };
            if rel <= tol || r2 == 0.0 {
                return (sweep, rel);
            }
        }
        (max_sweeps, rel)
    }

    /// One Gauss–Seidel update of face `f`; returns the residual before it.
    #[inline]
    fn relax(&self, f: usize, nb: [usize; 6], u: &mut [f64]) -> f64 {
        let mut s = self.work[f];
        for k in 0..6 {
            if nb[k] != NONE {
                s += self.anb[f][k] * u[nb[k]];
            }
        }
        let r = s - self.ap[f] * u[f];
        u[f] += r / self.ap[f];
        r
    }

    /// PISO: û = (Σ a_nb u_nb + b0)/a_P from the current velocity, into `work`.
    pub fn h_over_ap(&mut self, d: usize, topo: &Topology, u: &[f64]) {
        let st = &topo.comps[d];
        for &f in &st.unknowns {
            let nb = st.nb[f];
            let mut s = self.b0[f];
            for k in 0..6 {
                if nb[k] != NONE {
                    s += self.anb[f][k] * u[nb[k]];
                }
            }
            self.work[f] = s / self.ap[f];
        }
    }

    /// Relative L2 residual of the full momentum equation at (u, p), used as
    /// the SIMPLEC outer-loop convergence measure.
    pub fn residual(
        &self,
        d: usize,
        topo: &Topology,
        u: &[f64],
        p: &[f64],
        p_out: &[f64; 6],
    ) -> f64 {
        let st = &topo.comps[d];
        let (mut r2, mut b2) = (0.0, 0.0);
        for &f in &st.unknowns {
            let b = self.b0[f] - self.g[f] * Self::dp(topo, d, f, p, p_out);
            let mut s = b;
            for k in 0..6 {
                if st.nb[f][k] != NONE {
                    s += self.anb[f][k] * u[st.nb[f][k]];
                }
            }
            r2 += (s - self.ap[f] * u[f]).powi(2);
            b2 += b * b + (self.ap[f] * u[f]).powi(2);
        }
        if b2 > 0.0 {
            (r2 / b2).sqrt()
        } else {
            0.0
        }
    }
}
