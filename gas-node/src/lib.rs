//! Augur gas phase: finite-volume solver of the volume-averaged,
//! incompressible gas equations of CFD-DEM coupling, "model A" (pressure
//! shared by the phases; seed 003 eqs 13–16, Anderson & Jackson 1967):
//!
//!   ∂ε/∂t + ∇·(ε u) = 0
//!   ρ[∂(ε u)/∂t + ∇·(ε u u)] = −ε ∇p' + ∇·(ε μ ∇u) + K_sl (U_s − u) + S
//!
//! with u the interstitial gas velocity and p' = p − ρ g·(x − origin) the
//! modified pressure (the hydrostatic part ερg is absorbed into −ε∇p').
//!
//! Discretization: uniform Cartesian grid, staggered (MAC) velocities, backward
//! Euler, upwind convection, central diffusion, PISO (or SIMPLEC) coupling,
//! pressure by preconditioned conjugate gradients. Physics only: no transport,
//! no file I/O.
//!
//! Module map: `grid`, `boundary`, `schedule` (inputs); `topology` (static
//! connectivity); `fields` (DEM fields), `flow` (face state); `momentum`,
//! `pressure`, `cg` (discrete operators and solvers); `coupling` (PISO and
//! SIMPLEC steps); `solver` (public object), `output` (accessors).

// Index loops over several parallel arrays read more clearly than zips here.
#![allow(clippy::needless_range_loop)]

mod boundary;
mod cg;
mod coupling;
mod error;
mod fields;
mod flow;
mod grid;
mod momentum;
mod output;
mod pressure;
mod schedule;
mod solver;
mod stencil;
mod topology;

#[cfg(test)]
mod balance_tests;
#[cfg(test)]
mod test_support;
#[cfg(test)]
mod transient_tests;
#[cfg(test)]
mod validation_tests;

pub use boundary::{Boundary, XMAX, XMIN, YMAX, YMIN, ZMAX, ZMIN};
pub use error::GasError;
pub use fields::ParticleInput;
pub use grid::Grid;
pub use schedule::Schedule;
pub use solver::{Algorithm, GasParams, GasSolver, StepReport, MOMENTUM_MAX_SWEEPS};
