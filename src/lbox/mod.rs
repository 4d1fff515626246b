//! The L-box test of EN 12350-10 / EFNARC as simulated in thesis Chapter 7: one
//! [`crate::apparatus::Apparatus`] over the SPH engine.
//!
//! The scene and its measurements are defined in `docs/contracts/lbox.md`: the apparatus
//! geometry and bar layouts ([`geometry`]), the configuration ([`config`]), the SPH scene
//! ([`scene`]), the gate motion ([`gate`]), the coarse-aggregate classes of §7.4.2
//! ([`aggregates`]) and their tracking ([`tracking`]), the measurements a technician takes —
//! flow front, t200/t400, H1, H2, section counts — from particle positions ([`measure`],
//! [`stop`]), the settings and outputs served ([`tables`]), and the apparatus that ties them
//! to the engine ([`simulation`]). [`validation`], [`mixes`], [`plots`] and [`vtk`] compare,
//! name and draw runs.

pub mod aggregates;
pub mod config;
pub mod gate;
pub mod geometry;
pub mod measure;
pub mod mixes;
pub mod plots;
pub mod scene;
pub mod simulation;
pub mod stop;
pub mod tables;
pub mod tracking;
pub mod validation;
pub mod vtk;

pub use simulation::{Lbox, LboxApparatus};
