//! PISO step (Issa 1986, J. Comput. Phys. 62): implicit momentum predictor
//! with the old pressure, then `correctors` pressure solves, each followed by
//! an explicit velocity correction.
//!
//! The correctors solve for the pressure itself, not an increment: with
//! û = H(u)/a_P (H the neighbour and source part of the momentum equation,
//! evaluated with the latest velocity) the velocity `u = û − (g/a_P) Δp`
//! is inserted into continuity (see `pressure.rs`). After the last corrector
//! the face fluxes satisfy the discrete continuity to the pressure tolerance,
//! which is what makes the global mass balance close.

use crate::cg;
use crate::error::GasError;
use crate::pressure::Consistency;
use crate::solver::{GasSolver, StepReport, MOMENTUM_MAX_SWEEPS};

impl GasSolver {
    pub(crate) fn piso_step(&mut self, correctors: usize) -> Result<StepReport, GasError> {
        let t_new = self.time + self.params.dt;
        let mut report = StepReport { outer_iterations: 1, ..StepReport::default() };

        self.flow.begin_step(&self.topo, &self.fields, &self.params.boundaries, t_new);
        for d in 0..3 {
            self.mom[d].assemble(d, &self.topo, self.phys, &self.fields, &self.flow);
            let (sweeps, res) = self.mom[d].solve(
                d,
                &self.topo,
                &mut self.flow.u[d],
                &self.p,
                &self.p_out,
                self.params.momentum_tolerance,
                MOMENTUM_MAX_SWEEPS,
            );
            report.momentum_sweeps = report.momentum_sweeps.max(sweeps);
            report.momentum_residual = report.momentum_residual.max(res);
        }
        self.pres.assemble_matrix(&self.topo, &self.mom, &self.flow, Consistency::Piso);
        self.p.iter_mut().for_each(|p| *p -= self.p_ref);
        let outcome = self.piso_correctors(correctors, &mut report);
        self.p.iter_mut().for_each(|p| *p += self.p_ref);
        outcome?;
        self.flow.update_fluxes(&self.topo);
        report.continuity_error = self.flow.continuity_error(&self.topo, &self.fields, self.params.dt, &mut self.imbalance);
        report.courant = self.flow.courant(&self.topo, self.params.dt);
        Ok(report)
    }

    /// The corrector loop, on pressures relative to `p_ref`.
    fn piso_correctors(&mut self, correctors: usize, report: &mut StepReport) -> Result<(), GasError> {
        let singular = !self.topo.has_dirichlet;
        for _ in 0..correctors {
            for d in 0..3 {
                self.mom[d].h_over_ap(d, &self.topo, &self.flow.u[d]);
            }
            let uhat = [&self.mom[0].work[..], &self.mom[1].work[..], &self.mom[2].work[..]];
            self.pres.assemble_rhs(&self.topo, &self.flow, uhat, &self.fields, self.params.dt, &self.p_out_rel);
            let out = cg::solve(
                &self.pres.mat,
                &mut self.pres.rhs,
                &mut self.p,
                self.pres.gross,
                self.params.pressure_tolerance,
                self.params.pressure_max_iter,
                singular,
                self.precond,
                &mut self.pres.ws,
                "pressure",
            )?;
            report.pressure_iterations += out.iterations;
            report.pressure_residual = out.residual;
            self.pres.correct(&self.topo, &mut self.flow, uhat, &self.p, &self.p_out_rel);
        }
        Ok(())
    }
}
