//! Validation tests of the whole solver against closed-form references
//! (test-cards.md). Compiled for tests only.

pub(crate) mod common;
mod determinism;
mod fluid;
mod fluid_fields;
mod friction;
mod impact;
mod quiescence;
mod settling;
