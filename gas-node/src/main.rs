//! `gas-node`: adapts the `gas_node` finite-volume library to the Augur
//! protocol. Started by the coupler (`gas-node run --case … --run-id … --out …`).

use anyhow::{Context, Result};
use coupler::case::{self, Boundary as CaseBoundary, Case, Schedule as CaseSchedule};
use coupler::node::{self, NodeBehaviour};
use coupler::output::{write_grid_vtu, FieldData, PvdCollection};
use coupler::protocol::fields::{DemFields, GasFields};
use coupler::protocol::{GridSpec, Handshake, Role, PROTOCOL_VERSION};
use coupler::transport::RunConfig;
use gas_node::{Algorithm, Boundary, GasParams, GasSolver, Grid, ParticleInput, Schedule};
use std::path::PathBuf;

fn main() {
    node::node_main("gas-node", serve);
}

fn serve(case_path: &std::path::Path, run_id: &str, out: PathBuf) -> Result<()> {
    let case = case::load(case_path)?;
    let (gas, coupling) = match (&case.gas, &case.coupling) {
        (Some(g), Some(c)) => (g, c),
        _ => anyhow::bail!("case {} has no [gas] section: nothing for a gas node to do", case.name),
    };
    let schedule = |s: &CaseSchedule| match s {
        CaseSchedule::Constant(v) => Schedule::Constant(*v),
        CaseSchedule::Ramp { from, to, t_start, t_end } => Schedule::Ramp { from: *from, to: *to, t0: *t_start, t1: *t_end },
        CaseSchedule::Steps { times, values } => Schedule::Steps { times: times.clone(), values: values.clone() },
    };
    let boundaries: [Boundary; 6] = std::array::from_fn(|i| match &gas.boundaries[i] {
        CaseBoundary::Wall => Boundary::Wall,
        CaseBoundary::Slip => Boundary::Slip,
        CaseBoundary::VelocityInlet(s) => Boundary::VelocityInlet { normal_superficial: schedule(s) },
        CaseBoundary::PressureOutlet(p) => Boundary::PressureOutlet { p: *p },
    });
    let coupler::case::Algorithm::Piso { correctors } = gas.algorithm;
    let g = &coupling.grid;
    let params = GasParams {
        density: gas.density,
        viscosity: gas.viscosity,
        gravity: case.run.gravity,
        dt: case.run.coupling_interval,
        grid: Grid { origin: g.origin, spacing: g.spacing, cells: g.cells },
        boundaries,
        algorithm: Algorithm::Piso { correctors },
        pressure_tolerance: gas.pressure_tolerance,
        pressure_max_iter: gas.pressure_max_iter,
        momentum_tolerance: gas.momentum_tolerance,
    };
    let solver = GasSolver::new(params).context("setting up the gas solver")?;
    let n = g.n_cells();
    eprintln!("gas-node: {} cells ({} × {} × {}), dt = {} s", n, g.cells[0], g.cells[1], g.cells[2], case.run.coupling_interval);
    let mut node = GasNode {
        spec: g.to_spec(),
        inlet: gas.inlet().map(|(f, s)| (f, s.clone())),
        outlet: gas.outlet(),
        solver,
        dem: DemFields::empty(n),
        out_fields: GasFields::quiescent(n, [0.0; 3]),
        pvd: PvdCollection::new(out.join("fields.pvd")),
        out,
        time: 0.0,
        case: case.clone(),
    };
    node::serve(Role::Gas, &RunConfig { run_id: run_id.into() }, Some(n), true, &mut node)?;
    Ok(())
}

struct GasNode {
    case: Case,
    spec: GridSpec,
    inlet: Option<(usize, CaseSchedule)>,
    outlet: Option<usize>,
    solver: GasSolver,
    dem: DemFields,
    out_fields: GasFields,
    out: PathBuf,
    pvd: PvdCollection,
    time: f64,
}

impl NodeBehaviour for GasNode {
    fn accept(&mut self, hs: &Handshake) -> Result<(), String> {
        if hs.protocol_version != PROTOCOL_VERSION {
            return Err(format!("protocol version {} from the coupler, this gas-node speaks {PROTOCOL_VERSION}", hs.protocol_version));
        }
        if hs.grid.as_ref() != Some(&self.spec) || hs.steps != self.case.run.steps || hs.dt_fluid != self.case.run.coupling_interval {
            return Err("the coupler's handshake disagrees with this node's reading of the case file (grid, steps or Δt)".into());
        }
        Ok(())
    }

    fn monitor_names(&self) -> Vec<String> {
        let mut names: Vec<String> = ["inlet_velocity", "p_inlet", "p_outlet", "dp", "pressure_iterations", "pressure_residual", "continuity_error"].map(String::from).to_vec();
        if self.case.monitors.bed_window.is_some() {
            names.extend(["p_lo".to_string(), "p_hi".to_string()]);
        }
        names
    }

    fn read_fields(&mut self, data: &[f64]) -> Result<(), String> {
        self.dem.unpack_into(data, self.spec.n_cells())?;
        self.solver
            .set_particles(ParticleInput {
                voidage: &self.dem.voidage,
                particle_velocity: &self.dem.particle_velocity,
                k_sl: &self.dem.k_sl,
                explicit_source: &self.dem.explicit_source,
            })
            .map_err(|e| e.to_string())
    }

    fn advance(&mut self, step: u64, time: f64) -> Result<Vec<f64>, String> {
        let r = self.solver.step().map_err(|e| e.to_string())?;
        self.solver.check_finite().map_err(|e| format!("step {step}: {e}"))?;
        self.time = time;
        // Pressure drop measured between the inlet face and the outlet face
        // (modified pressure: the gas's own hydrostatic part is excluded).
        let (fi, fo) = (self.inlet.as_ref().map(|x| x.0).unwrap_or(4), self.outlet.unwrap_or(5));
        let (pi, po) = (self.solver.face_mean_pressure(fi), self.solver.face_mean_pressure(fo));
        let u_in = self.inlet.as_ref().map(|(_, s)| s.value(time)).unwrap_or(0.0);
        let mut m = vec![u_in, pi, po, pi - po, r.pressure_iterations as f64, r.pressure_residual, r.continuity_error];
        if let Some([lo, hi]) = self.case.monitors.bed_window {
            m.push(layer_pressure_at(&self.spec, self.solver.modified_pressure(), lo));
            m.push(layer_pressure_at(&self.spec, self.solver.modified_pressure(), hi));
        }
        Ok(m)
    }

    fn write_fields(&mut self, out: &mut [f64]) {
        let f = &mut self.out_fields;
        self.solver.cell_velocity(&mut f.velocity);
        self.solver.cell_pressure(&mut f.pressure);
        self.solver.cell_pressure_gradient(&mut f.pressure_gradient);
        f.pack(out);
    }

    fn snapshot(&mut self, step: u64, time: f64) -> Result<(), String> {
        let f = &mut self.out_fields;
        self.solver.cell_velocity(&mut f.velocity);
        let name = format!("fields_{step:06}.vtu");
        write_grid_vtu(
            &self.out.join(&name),
            &self.spec,
            &[
                ("voidage", FieldData::Scalar(&self.dem.voidage)),
                ("velocity", FieldData::Vector(&f.velocity)),
                ("pressure", FieldData::Scalar(self.solver.modified_pressure())),
                ("k_sl", FieldData::Scalar(&self.dem.k_sl)),
                ("particle_velocity", FieldData::Vector(&self.dem.particle_velocity)),
            ],
        )
        .map_err(|e| e.to_string())?;
        self.pvd.add(time, name).map_err(|e| e.to_string())
    }

    fn finish(&mut self) -> Result<(), String> {
        Ok(())
    }
}

/// Lateral mean of the cell pressure `p` at height `z`, linear between the
/// centres of the cell layers (a pressure tap across the whole section);
/// clamped to the first and last layer centre.
fn layer_pressure_at(g: &GridSpec, p: &[f64], z: f64) -> f64 {
    let [nx, ny, nz] = g.cells;
    let layer = |k: usize| p[k * nx * ny..(k + 1) * nx * ny].iter().sum::<f64>() / (nx * ny) as f64;
    let s = ((z - g.origin[2]) / g.spacing[2] - 0.5).clamp(0.0, (nz - 1) as f64);
    let k = (s.floor() as usize).min(nz.saturating_sub(2));
    if nz == 1 {
        return layer(0);
    }
    let w = s - k as f64;
    (1.0 - w) * layer(k) + w * layer(k + 1)
}
