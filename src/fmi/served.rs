//! The models this library serves through FMI, found by their instantiation token (the FMI 2
//! GUID). The token in modelDescription.xml must match, or instantiation fails with a log line:
//! an FMU archive whose XML and binary come from different builds is refused.
//!
//! Serving an apparatus is one entry of [`SERVED`]: its variables come from the apparatus's
//! tables ([`super::apparatus_model`]), its modelDescription XMLs from [`super::xml`].

use super::apparatus_model::ApparatusFmu;
use super::model::CoSimModel;
use crate::lbox::LboxApparatus;

/// `modelIdentifier` of the L-box FMU (fmu.md).
pub const MODEL_IDENTIFIER: &str = "SccLBox";

/// Instantiation token (FMI 2 GUID) of the L-box FMU, as in modelDescription/fmi2.xml and
/// fmi3.xml. Change it whenever the variables change, so stale archives are refused.
pub const LBOX_TOKEN: &str = "{5c1b3a52-7e0f-4a4e-9d2b-3f6c0a8e1d47}";

/// A model the library can instantiate, and what its modelDescription says of it.
pub struct ServedModel {
    /// `modelIdentifier` (and `modelName`): the archive's and the binary's name.
    pub identifier: &'static str,
    /// Instantiation token / GUID, with braces, as in modelDescription.xml.
    pub token: &'static str,
    /// The apparatus served ([`crate::apparatus::Apparatus::NAME`]).
    pub apparatus: &'static str,
    /// The model description's `description`.
    pub description: &'static str,
    /// `DefaultExperiment`: start, stop and step, s.
    pub default_experiment: (f64, f64, f64),
    /// Makes a fresh model with start values.
    pub factory: fn() -> Box<dyn CoSimModel>,
}

/// Every model served.
pub const SERVED: &[ServedModel] = &[ServedModel {
    identifier: MODEL_IDENTIFIER,
    token: LBOX_TOKEN,
    apparatus: "lbox",
    description: "SPH simulation of the L-box test of self-compacting concrete (AL-Rubaye, Ch. 7), \
                  with the gate lifted over a finite time",
    default_experiment: (0.0, 5.0, 0.05),
    factory: ApparatusFmu::<LboxApparatus>::factory,
}];

/// Token of the exact test model (unit tests only).
#[cfg(test)]
pub const TEST_TOKEN: &str = "{00000000-0000-4000-8000-00000000dec0}";

/// The served model with `token`, if the library serves it.
pub fn model(token: &str) -> Option<&'static ServedModel> {
    SERVED.iter().find(|m| m.token == token)
}

/// The factory for `token`, if the library serves it.
pub fn find(token: &str) -> Option<fn() -> Box<dyn CoSimModel>> {
    #[cfg(test)]
    if token == TEST_TOKEN {
        return Some(super::instance::test_model::factory);
    }
    model(token).map(|m| m.factory)
}

/// The value reference of variable `name` of the model `identifier` (tests and tools address
/// variables by name, so a renumbering cannot go unnoticed).
pub fn value_reference(identifier: &str, name: &str) -> Option<u32> {
    let m = SERVED.iter().find(|m| m.identifier == identifier)?;
    let model = (m.factory)();
    model.variables().iter().find(|v| v.name == name).map(|v| v.vr)
}
