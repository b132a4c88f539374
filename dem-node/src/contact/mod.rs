//! Contact mechanics: the Hertz–Mindlin force law and the per-pair tangential
//! history it needs.

pub mod hertz_mindlin;
pub mod history;

pub use hertz_mindlin::{restitution_beta, ContactForce, HmCoeffs};
pub use history::PairHistory;
