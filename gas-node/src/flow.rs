//! Gas state on the staggered faces: interstitial velocity, superficial flux,
//! face voidage, and the per-step setting of boundary-face values.

use crate::boundary::{Boundary, SideKind};
use crate::fields::{at_face, ParticleFields};
use crate::topology::{Role, Topology};

/// Face fields of the three velocity components (index = component axis).
pub(crate) struct Flow {
    /// Interstitial velocity `u` on the faces \[m/s\].
    pub u: [Vec<f64>; 3],
    /// `u` at the start of the step (u^n).
    pub u_old: [Vec<f64>; 3],
    /// Superficial volumetric flux `ε_f u_f A` along +axis \[m³/s\].
    pub phi: [Vec<f64>; 3],
    /// Face voidage ε_f^{n+1}, linear interpolation of the two cells.
    pub eps: [Vec<f64>; 3],
}

impl Flow {
    pub fn new(topo: &Topology) -> Flow {
        let nf = |d: usize| topo.grid.n_faces(d);
        let zeros = || [vec![0.0; nf(0)], vec![0.0; nf(1)], vec![0.0; nf(2)]];
        let mut eps = zeros();
        for e in eps.iter_mut() {
            e.fill(1.0);
        }
        Flow {
            u: zeros(),
            u_old: zeros(),
            phi: zeros(),
            eps,
        }
    }

    /// Start of a step: store u^n, interpolate ε^{n+1} to the faces, and set the
    /// velocity and flux of the fixed faces at time `t_new` (backward Euler
    /// evaluates boundary values at the new time level).
    pub fn begin_step(
        &mut self,
        topo: &Topology,
        fields: &ParticleFields,
        boundaries: &[Boundary; 6],
        t_new: f64,
    ) {
        let inlet = boundaries.each_ref().map(|b| match b {
            Boundary::VelocityInlet { normal_superficial } => normal_superficial.value(t_new),
            _ => 0.0,
        });
        for d in 0..3 {
            let st = &topo.comps[d];
            let area = topo.grid.face_area(d);
            self.u_old[d].copy_from_slice(&self.u[d]);
            for f in 0..st.role.len() {
                self.eps[d][f] = at_face(st.lo[f], st.hi[f], |c| fields.eps[c]);
            }
            for f in 0..st.role.len() {
                match st.role[f] {
                    Role::Copy(m) => self.eps[d][f] = self.eps[d][m],
                    Role::Fixed(side) => {
                        // Inlet value is positive into the domain: +axis on a low
                        // face, −axis on a high face.
                        let sup = if topo.sides[side] == SideKind::Inlet {
                            if side % 2 == 0 {
                                inlet[side]
                            } else {
                                -inlet[side]
                            }
                        } else {
                            0.0
                        };
                        self.phi[d][f] = sup * area;
                        self.u[d][f] = sup / self.eps[d][f];
                    }
                    _ => {}
                }
            }
        }
    }

    /// Copies periodic master faces onto their duplicates.
    pub fn sync_copies(&mut self, topo: &Topology, d: usize) {
        let st = &topo.comps[d];
        for f in 0..st.role.len() {
            if let Role::Copy(m) = st.role[f] {
                self.u[d][f] = self.u[d][m];
            }
        }
    }

    /// Superficial fluxes of the solved faces from the current velocity.
    pub fn update_fluxes(&mut self, topo: &Topology) {
        for d in 0..3 {
            self.sync_copies(topo, d);
            let st = &topo.comps[d];
            let area = topo.grid.face_area(d);
            for f in 0..st.role.len() {
                if !matches!(st.role[f], Role::Fixed(_)) {
                    self.phi[d][f] = self.eps[d][f] * self.u[d][f] * area;
                }
            }
        }
    }

    /// Volumetric imbalance of each cell, `Σ_out φ + (ε^{n+1} − ε^n) V / dt`
    /// \[m³/s\], written to `out`; returns `max |imbalance| / scale` with scale
    /// the largest per-cell throughput `½ Σ|φ| + |Δε| V/dt` (so the measure is
    /// relative and stays meaningful in near-stagnant gas).
    pub fn continuity_error(
        &self,
        topo: &Topology,
        fields: &ParticleFields,
        dt: f64,
        out: &mut [f64],
    ) -> f64 {
        let g = &topo.grid;
        let v = g.cell_volume();
        let (mut worst, mut scale) = (0.0f64, 0.0f64);
        for c in 0..g.n_cells() {
            let faces = &topo.cell_faces[c];
            let de = (fields.eps[c] - fields.eps_old[c]) * v / dt;
            let (mut net, mut gross) = (de, 0.0);
            for d in 0..3 {
                let lo = self.phi[d][faces[2 * d]];
                let hi = self.phi[d][faces[2 * d + 1]];
                net += hi - lo;
                gross += 0.5 * (lo.abs() + hi.abs());
            }
            out[c] = net;
            worst = worst.max(net.abs());
            scale = scale.max(gross + de.abs());
        }
        if worst == 0.0 {
            0.0
        } else {
            worst / scale.max(f64::MIN_POSITIVE)
        }
    }

    /// Largest face Courant number `|u| dt / h`.
    pub fn courant(&self, topo: &Topology, dt: f64) -> f64 {
        let mut c = 0.0f64;
        for d in 0..3 {
            let h = topo.grid.spacing[d];
            for u in &self.u[d] {
                c = c.max(u.abs() * dt / h);
            }
        }
        c
    }
}
