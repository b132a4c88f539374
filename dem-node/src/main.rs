//! `dem-node`: adapts the `dem_node` physics library to the Augur protocol.
//! Started by the coupler (`dem-node run --case … --run-id … --out …`).

use anyhow::{Context, Result};
use coupler::case::{self, Case, DragLaw as CaseDrag, Insert};
use coupler::node::{self, NodeBehaviour};
use coupler::output::{write_particles_vtu, FieldData, PvdCollection};
use coupler::protocol::fields::{pack_dem, GasFields, DEM_TO_GAS_PER_CELL};
use coupler::protocol::{Handshake, Role, PROTOCOL_VERSION};
use coupler::transport::RunConfig;
use dem_node::{fill_box_lattice, ContactPair, CouplingGrid, Dem, DemParams, DragLaw, FluidProps, GasFrozen, Material, ParticleFields, Particles, PlaneWall, Vec3};
use std::path::PathBuf;

fn main() {
    node::node_main("dem-node", serve);
}

fn serve(case_path: &std::path::Path, run_id: &str, out: PathBuf) -> Result<()> {
    let case = case::load(case_path)?;
    let grid = case.coupling.as_ref().map(|c| CouplingGrid {
        origin: Vec3::from(c.grid.origin),
        spacing: Vec3::from(c.grid.spacing),
        cells: c.grid.cells,
    });
    let n_cells = case.coupling.as_ref().map(|c| c.grid.n_cells());
    let dem = Dem::new(params(&case), particles(&case)?, grid).context("setting up the DEM")?;
    eprintln!("dem-node: {} particles, dt = {} s, {} sub-steps per coupling step", dem.particles().len(), case.dem.dt, case.dem.substeps);
    let n = n_cells.unwrap_or(0);
    let mut node = DemNode {
        packed: Vec::new(),
        gas: GasFrozen { velocity: vec![Vec3::zeros(); n], pressure_gradient: vec![Vec3::zeros(); n] },
        unpack: GasFields::default(),
        pvd: PvdCollection::new(out.join("particles.pvd")),
        out,
        case,
        dem,
    };
    let coupled = node.case.gas.is_some();
    node::serve(Role::Dem, &RunConfig { run_id: run_id.into() }, n_cells, coupled, &mut node)?;
    Ok(())
}

fn params(c: &Case) -> DemParams {
    let d = &c.dem;
    let fluid = c.gas.as_ref().zip(c.coupling.as_ref()).map(|(g, cp)| FluidProps {
        density: g.density,
        viscosity: g.viscosity,
        drag: match cp.drag {
            CaseDrag::SchillerNaumann => DragLaw::SchillerNaumann,
            CaseDrag::DiFelice => DragLaw::DiFelice,
            CaseDrag::Gidaspow => DragLaw::Gidaspow,
        },
    });
    DemParams {
        dt: d.dt,
        gravity: Vec3::from(c.run.gravity),
        particle: Material { density: d.particle.density, young: d.particle.young, poisson: d.particle.poisson },
        wall: Material { density: d.particle.density, young: d.wall.young, poisson: d.wall.poisson },
        particle_particle: ContactPair { restitution: d.particle_particle.restitution, friction: d.particle_particle.friction },
        particle_wall: ContactPair { restitution: d.particle_wall.restitution, friction: d.particle_wall.friction },
        walls: d.walls.iter().map(|w| PlaneWall::new(Vec3::from(w.point), Vec3::from(w.normal))).collect(),
        domain_min: Vec3::from(d.domain_min),
        domain_max: Vec3::from(d.domain_max),
        fluid,
    }
}

fn particles(c: &Case) -> Result<Particles> {
    let p = &c.dem.particle;
    let mut all = Particles::new();
    for (k, ins) in c.dem.insert.iter().enumerate() {
        match ins {
            Insert::Single { position, velocity } => all.push(Vec3::from(*position), Vec3::from(*velocity), p.radius, p.density),
            Insert::BoxLattice { min, max, count, seed } => {
                let b = fill_box_lattice(Vec3::from(*min), Vec3::from(*max), *count, p.radius, p.density, *seed)
                    .with_context(|| format!("dem.insert[{k}]"))?;
                for i in 0..b.len() {
                    all.push(b.pos[i], b.vel[i], b.radius[i], p.density);
                }
            }
        }
    }
    Ok(all)
}

struct DemNode {
    /// The last accumulated particle fields, in the protocol's layout.
    packed: Vec<f64>,
    case: Case,
    dem: Dem,
    gas: GasFrozen,
    unpack: GasFields,
    out: PathBuf,
    pvd: PvdCollection,
}

impl NodeBehaviour for DemNode {
    fn accept(&mut self, hs: &Handshake) -> Result<(), String> {
        if hs.protocol_version != PROTOCOL_VERSION {
            return Err(format!("protocol version {} from the coupler, this dem-node speaks {PROTOCOL_VERSION}", hs.protocol_version));
        }
        let mine = self.case.coupling.as_ref().map(|c| c.grid.to_spec());
        if hs.grid != mine || hs.substeps != self.case.dem.substeps || hs.steps != self.case.run.steps {
            return Err("the coupler's handshake disagrees with this node's reading of the case file (grid, sub-steps or steps)".into());
        }
        Ok(())
    }

    fn monitor_names(&self) -> Vec<String> {
        let mut names: Vec<String> = ["p0_speed", "p0_z", "mean_vz", "mean_z", "kinetic_energy", "max_overlap_ratio", "contacts"].map(String::from).to_vec();
        if self.case.monitors.bed_window.is_some() {
            names.push("window_solid_fraction".into());
        }
        names
    }

    fn read_fields(&mut self, data: &[f64]) -> Result<(), String> {
        let n = self.gas.velocity.len();
        self.unpack.unpack_into(data, n)?;
        for i in 0..n {
            self.gas.velocity[i] = Vec3::from(self.unpack.velocity[i]);
            self.gas.pressure_gradient[i] = Vec3::from(self.unpack.pressure_gradient[i]);
        }
        Ok(())
    }

    fn advance(&mut self, step: u64, _time: f64) -> Result<Vec<f64>, String> {
        let gas = self.case.gas.is_some();
        for _ in 0..self.case.dem.substeps {
            let g = if gas { Some(&self.gas) } else { None };
            self.dem.step(g).map_err(|e| e.to_string())?;
        }
        self.dem.check_finite().map_err(|e| format!("step {step}: {e}"))?;
        if gas {
            // Accumulate (and check) the fields here, where a failure is this node's to report.
            let f = self.dem.try_particle_fields(Some(&self.gas)).map_err(|e| format!("step {step}: coupling fields: {e}"))?;
            pack(f, &mut self.packed);
        }
        let s = self.dem.stats();
        let p = self.dem.particles();
        let (v0, z0) = (p.vel.first().map_or(0.0, |v| v.norm()), p.pos.first().map_or(0.0, |x| x.z));
        let mut m = vec![v0, z0, s.mean_velocity.z, s.mean_height_z, s.kinetic_energy, s.max_overlap_ratio, s.n_contacts as f64];
        if let Some([lo, hi]) = self.case.monitors.bed_window {
            m.push(window_solid_fraction(p, &self.case, lo, hi));
        }
        Ok(m)
    }

    fn write_fields(&mut self, out: &mut [f64]) {
        if self.packed.len() != out.len() {
            // The initial fields (step 0), before any advance. An error here
            // (voidage ≤ 0 at insertion) leaves NaN in K_sl, which the gas node
            // refuses with the cell named.
            self.packed.resize(out.len(), 0.0);
            let f = self.dem.particle_fields(Some(&self.gas));
            pack(f, &mut self.packed);
        }
        out.copy_from_slice(&self.packed);
    }

    fn snapshot(&mut self, step: u64, time: f64) -> Result<(), String> {
        let p = self.dem.particles();
        let name = format!("particles_{step:06}.vtu");
        let pos: Vec<[f64; 3]> = p.pos.iter().map(|x| [x.x, x.y, x.z]).collect();
        let vel: Vec<[f64; 3]> = p.vel.iter().map(|x| [x.x, x.y, x.z]).collect();
        let ids: Vec<i64> = (0..p.len() as i64).collect();
        write_particles_vtu(
            &self.out.join(&name),
            &pos,
            &[("radius", FieldData::Scalar(&p.radius)), ("velocity", FieldData::Vector(&vel)), ("id", FieldData::Int(&ids))],
        )
        .map_err(|e| e.to_string())?;
        self.pvd.add(time, name).map_err(|e| e.to_string())
    }

    fn finish(&mut self) -> Result<(), String> {
        Ok(())
    }
}

/// Solid fraction of the slab lo < z < hi over the DEM domain's cross-section,
/// counting each particle whose centre lies in the slab (the same centroid
/// rule as the coupling voidage, independent of the grid).
fn window_solid_fraction(p: &Particles, case: &Case, lo: f64, hi: f64) -> f64 {
    let (a, b) = (case.dem.domain_min, case.dem.domain_max);
    let area = (b[0] - a[0]) * (b[1] - a[1]);
    let vol: f64 = (0..p.len()).filter(|&i| p.pos[i].z > lo && p.pos[i].z <= hi).map(|i| 4.0 / 3.0 * std::f64::consts::PI * p.radius[i].powi(3)).sum();
    vol / (area * (hi - lo))
}

/// Lay out the particle fields as the protocol's DEM → gas message.
fn pack(f: &ParticleFields, out: &mut Vec<f64>) {
    out.resize(DEM_TO_GAS_PER_CELL * f.voidage.len(), 0.0);
    pack_dem(out, &f.voidage, |i| f.particle_velocity[i].into(), &f.k_sl, |i| f.explicit_source[i].into());
}
