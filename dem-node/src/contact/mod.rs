//! Contact mechanics: the Hertz–Mindlin force law, the implicit integration of
//! its dampers and the per-pair tangential history it needs.

pub mod damping;
pub mod hertz_mindlin;
pub mod history;

pub use damping::{DamperContext, DamperRates};
pub use hertz_mindlin::{restitution_beta, ContactForce, HmCoeffs};
pub use history::PairHistory;
