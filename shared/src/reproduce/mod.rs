//! The paper's section IV as one command (`dammp reproduce`): the presets it runs at
//! and the results it reports.

pub mod preset;
pub mod results;

pub use preset::{size_label, AeSpec, ReproducePreset};
pub use results::*;
