//! The models this library serves through FMI, found by their instantiation token (the FMI 2
//! GUID). The token in modelDescription.xml must match, or instantiation fails with a log line:
//! an FMU archive whose XML and binary come from different builds is refused.
//!
//! Serving an apparatus is one entry of [`SERVED`]: its variables come from the apparatus's
//! tables ([`super::apparatus_model`]), its modelDescription XMLs from [`super::xml`].

use super::apparatus_model::ApparatusFmu;
use super::model::CoSimModel;
use crate::lbox::LboxApparatus;
use crate::slump::SlumpApparatus;
use std::collections::HashMap;
use std::sync::{Mutex, OnceLock};

/// `modelIdentifier` of the L-box FMU (fmu.md).
pub const MODEL_IDENTIFIER: &str = "SccLBox";
/// `modelIdentifier` of the slump-flow FMU (fmu.md "The slump-flow FMU").
pub const SLUMP_MODEL_IDENTIFIER: &str = "SccSlumpFlow";

/// A model the library can instantiate, and what its modelDescription says of it.
pub struct ServedModel {
    /// `modelIdentifier` (and `modelName`): the archive's and the binary's name.
    pub identifier: &'static str,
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
pub const SERVED: &[ServedModel] = &[
    ServedModel {
        identifier: MODEL_IDENTIFIER,
        apparatus: "lbox",
        description: "SPH simulation of the L-box test of self-compacting concrete (AL-Rubaye, \
                      Ch. 7), with the gate lifted over a finite time",
        default_experiment: (0.0, 5.0, 0.05),
        factory: ApparatusFmu::<LboxApparatus>::factory,
    },
    ServedModel {
        identifier: SLUMP_MODEL_IDENTIFIER,
        apparatus: "slump-flow",
        description: "SPH simulation of the slump-flow test (EN 12350-8) and the J-ring \
                      (EN 12350-12) of self-compacting concrete, with the cone lifted over a \
                      finite time",
        default_experiment: (0.0, 10.0, 0.1),
        factory: ApparatusFmu::<SlumpApparatus>::factory,
    },
];

/// Token of the exact test model (unit tests only).
#[cfg(test)]
pub const TEST_TOKEN: &str = "{00000000-0000-4000-8000-00000000dec0}";

impl ServedModel {
    /// The model-description source of FMI `version` (2 or 3) under `modelDescription/`:
    /// `fmi2.xml`, `fmi3.xml` for the L-box (the first served model), `<identifier>-fmi2.xml`
    /// for the others.
    pub fn xml_file(&self, version: u32) -> String {
        if self.identifier == MODEL_IDENTIFIER {
            format!("fmi{version}.xml")
        } else {
            format!("{}-fmi{version}.xml", self.identifier)
        }
    }

    /// Instantiation token (FMI 2 GUID), with braces, as in modelDescription.xml: a digest of
    /// the model's identifier and variable table (names, value references, types,
    /// causalities, units), so it changes by itself whenever the variables do and an archive
    /// whose XML predates the binary is refused at instantiation.
    pub fn token(&self) -> &'static str {
        static TOKENS: OnceLock<Mutex<HashMap<&'static str, &'static str>>> = OnceLock::new();
        let mut all =
            TOKENS.get_or_init(Default::default).lock().unwrap_or_else(|e| e.into_inner());
        all.entry(self.identifier).or_insert_with(|| {
            let mut table = format!("{}|{}", self.identifier, self.apparatus);
            let model = (self.factory)();
            for v in model.variables() {
                table += &format!(
                    "|{}:{}:{:?}:{:?}:{:?}:{}",
                    v.name, v.vr, v.var_type, v.causality, v.variability, v.unit
                );
            }
            for a in model.arrays() {
                table += &format!("|{}:{}:{:?}", a.name, a.vr, a.elements);
            }
            // 128 bits from four CRC-32s of differently seeded hashers, laid out as a version-4
            // UUID (the version and variant nibbles forced).
            let word = |seed: u32| {
                let mut h = crc32fast::Hasher::new_with_initial(seed);
                h.update(table.as_bytes());
                h.finalize()
            };
            let [a, b, c, d] = [word(1), word(2), word(3), word(4)];
            let token = format!(
                "{{{a:08x}-{:04x}-4{:03x}-{:04x}-{:04x}{d:08x}}}",
                b >> 16,
                b & 0xfff,
                (c >> 16) & 0x3fff | 0x8000,
                c & 0xffff
            );
            Box::leak(token.into_boxed_str())
        })
    }
}

/// The served model with `token`, if the library serves it.
pub fn model(token: &str) -> Option<&'static ServedModel> {
    SERVED.iter().find(|m| m.token() == token)
}

/// Instantiation token of the L-box FMU ([`ServedModel::token`]).
pub fn lbox_token() -> &'static str {
    SERVED[0].token()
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
