//! The L-box test of EN 12350-10 / EFNARC as simulated in thesis Chapter 7.
//!
//! The scene and its measurements are defined in `docs/contracts/lbox.md`. This module holds the
//! parts that do not depend on the flow solver: the apparatus geometry and bar layouts
//! ([`geometry`]), the gate motion ([`gate`]), the coarse-aggregate classes of §7.4.2
//! ([`aggregates`]), and the measurements a technician takes — flow front, t200/t400, H1, H2,
//! section counts — computed from particle positions ([`measure`], [`stop`]).

pub mod aggregates;
pub mod config;
pub mod gate;
pub mod geometry;
pub mod measure;
pub mod mixes;
pub mod persist;
pub mod plots;
pub mod scene;
pub mod simulation;
pub mod stop;
pub mod tracking;
pub mod validation;
pub mod vtk;
