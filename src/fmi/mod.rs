//! FMI 2.0 and 3.0 Co-Simulation (contract: `docs/contracts/fmu.md`).
//!
//! [`instance`] holds what both versions share — the calling sequence, argument checks,
//! logging, FMU states — over a [`model::CoSimModel`], which [`apparatus_model`] implements
//! for any apparatus from its tables ([`served`] lists those served, [`xml`] writes their model
//! descriptions); [`fmi2`] and [`fmi3`] are thin C
//! adapters exporting every function of their standard from the same `libscc.so` as the C
//! ABI. No panic crosses into the importer: each entry point catches, logs and returns
//! fmi2Error / fmi3Error (or NULL from instantiation).

pub mod apparatus_model;
mod cabi;
pub mod description;
pub mod fmi2;
pub mod fmi3;
pub mod instance;
pub mod model;
pub mod served;
pub mod xml;
