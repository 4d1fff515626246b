//! The slump-flow test (EN 12350-8, thesis §2.10.1.1) and the J-ring (EN 12350-12,
//! §2.10.2.1): the Abrams cone lifted off a steel plate, with or without the ring of rods, as
//! an apparatus over the SPH engine, and the rheology identified from a slump test.
//!
//! - [`geometry`]: the cone, the plate and the ring;
//! - [`config`]: what defines a run and what it reports;
//! - [`scene`]: the SPH scene on the quarter domain with its two mirror planes;
//! - [`measure`]: spread diameters, heights and the blocking step as the standards read them;
//! - [`tables`]: the settings and outputs (the FMU's variables);
//! - [`simulation`]: the [`SlumpApparatus`] and its run [`SlumpFlow`];
//! - [`fit`]: (tau_y, eta) from a measured spread and t500.

pub mod config;
pub mod fit;
pub mod geometry;
pub mod measure;
pub mod scene;
pub mod simulation;
pub mod tables;

pub use config::{SlumpConfig, SlumpObservation};
pub use simulation::{SlumpApparatus, SlumpFlow};
