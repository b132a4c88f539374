//! Phase two result: the validated case, in SI units, with physics choices as
//! enums. Every process reads the same file and takes its own section.

use std::path::PathBuf;

#[derive(Debug, Clone, PartialEq)]
pub struct Case {
    pub name: String,
    pub description: String,
    pub path: PathBuf,
    pub run: Run,
    /// Present exactly when a gas node takes part.
    pub coupling: Option<Coupling>,
    pub gas: Option<Gas>,
    pub dem: Dem,
    pub verification: Option<Verification>,
    pub monitors: Monitors,
}

/// Optional monitors every node computes when asked.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Monitors {
    /// Pressure taps at z_lo and z_hi (gas: `p_lo`, `p_hi`, lateral means of the
    /// modified pressure) and the particles' solid fraction between them (DEM:
    /// `window_solid_fraction`, from particle centres).
    pub bed_window: Option<[f64; 2]>,
}

#[derive(Debug, Clone, PartialEq)]
pub struct Run {
    pub end_time: f64,
    /// Coupling interval Δt_fluid (s); also the report cadence of a DEM-only run.
    pub coupling_interval: f64,
    /// Number of coupling steps, end_time / coupling_interval (an integer by validation).
    pub steps: u64,
    pub gravity: [f64; 3],
    /// Snapshot every this many coupling steps; 0 writes only the final state.
    pub snapshot_every: u64,
    /// Seconds one node may take for one coupling step before it counts as hung.
    pub step_timeout: f64,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DragLaw {
    SchillerNaumann,
    DiFelice,
    Gidaspow,
}

#[derive(Debug, Clone, PartialEq)]
pub struct Grid {
    pub origin: [f64; 3],
    pub spacing: [f64; 3],
    pub cells: [usize; 3],
}

impl Grid {
    pub fn n_cells(&self) -> usize {
        self.cells.iter().product()
    }
    pub fn max_corner(&self) -> [f64; 3] {
        std::array::from_fn(|a| self.origin[a] + self.spacing[a] * self.cells[a] as f64)
    }
    pub fn cross_section_area(&self, axis: usize) -> f64 {
        let e = std::array::from_fn::<f64, 3, _>(|a| self.spacing[a] * self.cells[a] as f64);
        e.iter().product::<f64>() / e[axis]
    }
    pub fn to_spec(&self) -> crate::protocol::GridSpec {
        crate::protocol::GridSpec {
            origin: self.origin,
            spacing: self.spacing,
            cells: self.cells,
            mask: Vec::new(),
        }
    }
}

#[derive(Debug, Clone, PartialEq)]
pub struct Coupling {
    pub drag: DragLaw,
    pub grid: Grid,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum GasSolverKind {
    Builtin,
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Algorithm {
    Piso { correctors: usize },
}

/// A superficial velocity as a function of time.
#[derive(Debug, Clone, PartialEq)]
pub enum Schedule {
    Constant(f64),
    Ramp { from: f64, to: f64, t_start: f64, t_end: f64 },
    Steps { times: Vec<f64>, values: Vec<f64> },
}

impl Schedule {
    pub fn value(&self, t: f64) -> f64 {
        match self {
            Schedule::Constant(v) => *v,
            Schedule::Ramp { from, to, t_start, t_end } => {
                let s = ((t - t_start) / (t_end - t_start)).clamp(0.0, 1.0);
                from + s * (to - from)
            }
            Schedule::Steps { times, values } => {
                let i = times.iter().rposition(|&ti| ti <= t).unwrap_or(0);
                values[i]
            }
        }
    }
}

#[derive(Debug, Clone, PartialEq)]
pub enum Boundary {
    Wall,
    Slip,
    VelocityInlet(Schedule),
    PressureOutlet(f64),
}

/// Face order used everywhere: xmin, xmax, ymin, ymax, zmin, zmax.
pub const FACE_NAMES: [&str; 6] = ["xmin", "xmax", "ymin", "ymax", "zmin", "zmax"];

#[derive(Debug, Clone, PartialEq)]
pub struct Gas {
    pub solver: GasSolverKind,
    pub density: f64,
    /// Dynamic viscosity μ, Pa s.
    pub viscosity: f64,
    pub algorithm: Algorithm,
    pub pressure_tolerance: f64,
    pub pressure_max_iter: usize,
    pub momentum_tolerance: f64,
    pub boundaries: [Boundary; 6],
}

impl Gas {
    /// The inlet face index and schedule, if the case has one.
    pub fn inlet(&self) -> Option<(usize, &Schedule)> {
        self.boundaries.iter().enumerate().find_map(|(i, b)| match b {
            Boundary::VelocityInlet(s) => Some((i, s)),
            _ => None,
        })
    }
    pub fn outlet(&self) -> Option<usize> {
        self.boundaries.iter().position(|b| matches!(b, Boundary::PressureOutlet(_)))
    }
}

#[derive(Debug, Clone, PartialEq)]
pub struct ParticleMaterial {
    pub radius: f64,
    pub density: f64,
    pub young: f64,
    pub poisson: f64,
}

impl ParticleMaterial {
    pub fn volume(&self) -> f64 {
        4.0 / 3.0 * std::f64::consts::PI * self.radius.powi(3)
    }
}

#[derive(Debug, Clone, PartialEq)]
pub struct WallMaterial {
    pub young: f64,
    pub poisson: f64,
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pair {
    pub restitution: f64,
    pub friction: f64,
}

#[derive(Debug, Clone, PartialEq)]
pub struct Plane {
    pub point: [f64; 3],
    /// Unit normal pointing into the particle region (normalised by validation).
    pub normal: [f64; 3],
}

#[derive(Debug, Clone, PartialEq)]
pub enum Insert {
    BoxLattice { min: [f64; 3], max: [f64; 3], count: usize, seed: u64 },
    Single { position: [f64; 3], velocity: [f64; 3] },
}

#[derive(Debug, Clone, PartialEq)]
pub struct Dem {
    pub dt: f64,
    /// Δt_fluid / Δt_dem (an integer by validation).
    pub substeps: u64,
    pub domain_min: [f64; 3],
    pub domain_max: [f64; 3],
    pub particle: ParticleMaterial,
    pub wall: WallMaterial,
    pub particle_particle: Pair,
    pub particle_wall: Pair,
    pub walls: Vec<Plane>,
    pub insert: Vec<Insert>,
}

impl Dem {
    pub fn particle_count(&self) -> usize {
        self.insert
            .iter()
            .map(|i| match i {
                Insert::BoxLattice { count, .. } => *count,
                Insert::Single { .. } => 1,
            })
            .sum()
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum VerificationKind {
    SettlingSphere,
    ErgunBed,
    FluidizedBed,
}

#[derive(Debug, Clone, PartialEq)]
pub struct Verification {
    pub kind: VerificationKind,
    /// Relative tolerance of the case's headline metric(s).
    pub tolerance: f64,
    pub check_times: Vec<f64>,
    pub average_window: f64,
    pub plateau_fraction: f64,
}
