//! Phase one of case parsing: the TOML text as written, every table closed to
//! unknown keys, every required value still optional so that phase two
//! ([`super::validate`]) can name a missing key by its full path.

use serde::Deserialize;

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawCase {
    pub case: Option<RawMeta>,
    pub run: Option<RawRun>,
    pub coupling: Option<RawCoupling>,
    pub gas: Option<RawGas>,
    pub dem: Option<RawDem>,
    pub verification: Option<RawVerification>,
    pub monitors: Option<RawMonitors>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawMonitors {
    /// [z_lo, z_hi]: pressure taps at these heights (gas) and the solid
    /// fraction of the particles whose centres lie between them (DEM).
    pub bed_window: Option<[f64; 2]>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawMeta {
    pub name: Option<String>,
    pub description: Option<String>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawRun {
    pub end_time: Option<f64>,
    /// Coupling interval: the fluid time step, and the report cadence of a DEM-only run.
    pub coupling_interval: Option<f64>,
    pub gravity: Option<[f64; 3]>,
    pub snapshot_every: Option<u64>,
    /// Seconds a process may take for one step before it counts as hung.
    pub step_timeout: Option<f64>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawCoupling {
    pub drag: Option<String>,
    pub grid: Option<RawGrid>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawGrid {
    pub origin: Option<[f64; 3]>,
    pub spacing: Option<[f64; 3]>,
    pub cells: Option<[i64; 3]>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawGas {
    pub solver: Option<String>,
    pub density: Option<f64>,
    pub viscosity: Option<f64>,
    pub algorithm: Option<String>,
    pub piso_correctors: Option<i64>,
    pub pressure_tolerance: Option<f64>,
    pub pressure_max_iter: Option<i64>,
    pub momentum_tolerance: Option<f64>,
    pub boundaries: Option<RawBoundaries>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawBoundaries {
    pub xmin: Option<RawBoundary>,
    pub xmax: Option<RawBoundary>,
    pub ymin: Option<RawBoundary>,
    pub ymax: Option<RawBoundary>,
    pub zmin: Option<RawBoundary>,
    pub zmax: Option<RawBoundary>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawBoundary {
    #[serde(rename = "type")]
    pub kind: Option<String>,
    /// velocity-inlet: constant superficial velocity normal to the face, m/s (into the domain).
    pub superficial_velocity: Option<f64>,
    /// velocity-inlet: linear ramp of the superficial velocity.
    pub ramp: Option<RawRamp>,
    /// velocity-inlet: piecewise-constant superficial velocity.
    pub steps: Option<RawSteps>,
    /// pressure-outlet: modified pressure at the face, Pa.
    pub pressure: Option<f64>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawRamp {
    pub from: Option<f64>,
    pub to: Option<f64>,
    pub t_start: Option<f64>,
    pub t_end: Option<f64>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawSteps {
    pub times: Option<Vec<f64>>,
    pub values: Option<Vec<f64>>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawDem {
    pub dt: Option<f64>,
    pub domain_min: Option<[f64; 3]>,
    pub domain_max: Option<[f64; 3]>,
    pub particle: Option<RawParticle>,
    pub wall: Option<RawWallMaterial>,
    pub particle_particle: Option<RawPair>,
    pub particle_wall: Option<RawPair>,
    pub walls: Option<Vec<RawPlane>>,
    pub insert: Option<Vec<RawInsert>>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawParticle {
    pub radius: Option<f64>,
    pub density: Option<f64>,
    pub young: Option<f64>,
    pub poisson: Option<f64>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawWallMaterial {
    pub young: Option<f64>,
    pub poisson: Option<f64>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawPair {
    pub restitution: Option<f64>,
    pub friction: Option<f64>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawPlane {
    pub point: Option<[f64; 3]>,
    pub normal: Option<[f64; 3]>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawInsert {
    pub kind: Option<String>,
    /// box-lattice: the box and the number of particles.
    pub min: Option<[f64; 3]>,
    pub max: Option<[f64; 3]>,
    pub count: Option<i64>,
    pub seed: Option<i64>,
    /// single: one particle.
    pub position: Option<[f64; 3]>,
    pub velocity: Option<[f64; 3]>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawVerification {
    pub kind: Option<String>,
    pub tolerance: Option<f64>,
    /// settling-sphere: times at which v(t) is compared with the reference ODE.
    pub check_times: Option<Vec<f64>>,
    /// ergun-bed: seconds at the end of each velocity step over which Δp is averaged.
    pub average_window: Option<f64>,
    /// fluidized-bed: the part of the ramp (fraction from its end) averaged for the plateau.
    pub plateau_fraction: Option<f64>,
}
