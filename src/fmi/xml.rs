//! Writes the modelDescription.xml of a served model (FMI 2.0 or 3.0) from its variable table,
//! so the reviewed XML sources in `modelDescription/` are the table's output: `scc-fmu
//! --describe` regenerates them, and a test fails when a committed one is stale.

use super::instance::LOG_CATEGORIES;
use super::model::{Causality, CoSimModel, Value, VarType, Variable};
use super::served::ServedModel;
use std::fmt::Write;

/// The FMI version of a model description.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FmiVersion {
    /// FMI 2.0.
    Two,
    /// FMI 3.0.
    Three,
}

/// The SI base units of each unit the tables use, and the FMI 3 declared type that carries it.
const UNITS: &[(&str, &str, &str)] = &[
    ("s", r#"s="1""#, "Time"),
    ("Pa", r#"kg="1" m="-1" s="-2""#, "Stress"),
    ("Pa.s", r#"kg="1" m="-1" s="-1""#, "Viscosity"),
    ("kg/m3", r#"kg="1" m="-3""#, "Density"),
    ("m", r#"m="1""#, "Length"),
    ("N.s/m", r#"kg="1" s="-1""#, "FrictionCoefficient"),
    ("J", r#"kg="1" m="2" s="-2""#, "Energy"),
];

fn unit(name: &str) -> &'static (&'static str, &'static str, &'static str) {
    UNITS.iter().find(|u| u.0 == name).unwrap_or_else(|| panic!("unit {name} has no definition"))
}

fn escape(text: &str) -> String {
    text.replace('&', "&amp;").replace('<', "&lt;").replace('"', "&quot;")
}

fn start(value: Value) -> String {
    match value {
        Value::Real(v) => format!("{v}"),
        Value::Integer(v) => v.to_string(),
        Value::Boolean(v) => v.to_string(),
    }
}

/// The model description of `model` in `version`. Panics only on a table that names a unit
/// without a definition here, which the tests of every served model catch.
pub fn model_description(model: &ServedModel, version: FmiVersion) -> String {
    let fresh = (model.factory)();
    let fmi3 = version == FmiVersion::Three;
    let mut x = header(model, fmi3);
    x.push_str(&units_and_categories(fresh.variables(), fmi3));
    let (t0, t1, h) = model.default_experiment;
    let _ =
        writeln!(x, r#"  <DefaultExperiment startTime="{t0}" stopTime="{t1}" stepSize="{h}"/>"#);
    x.push_str(&model_variables(fresh.as_ref(), fmi3));
    x.push_str(&model_structure(fresh.as_ref(), fmi3));
    x.push_str("</fmiModelDescription>\n");
    x
}

/// The XML declaration, the comment, the root element's attributes and the capabilities.
fn header(model: &ServedModel, fmi3: bool) -> String {
    let mut x = String::new();
    let id = model.identifier;
    let (what, token_attr) = if fmi3 { ("3.0", "instantiationToken") } else { ("2.0", "guid") };
    let _ = writeln!(x, r#"<?xml version="1.0" encoding="UTF-8"?>"#);
    // An XML comment may not hold two hyphens in a row, so the flag is named, not spelled.
    let _ = writeln!(
        x,
        "<!-- The FMI {what} model description of the {id} FMU (docs/contracts/fmu.md), written by\n     \
         `scc-fmu` (its describe option) from the tables of the `{}` apparatus; reviewed and\n     \
         committed. A test fails when this file differs from what the tables give.{} -->",
        model.apparatus,
        if fmi3 {
            "\n     Units are given through declared types (TypeDefinitions), which the standard makes\n     \
             equivalent to a unit attribute: the `fmi` crate 0.8.0 (fmi-schema 0.8.0) refuses a unit\n     \
             attribute on a Float64 variable (docs/FMU.md, \"A second importer\")."
        } else {
            ""
        }
    );
    let _ = writeln!(
        x,
        r#"<fmiModelDescription fmiVersion="{what}" modelName="{id}" {token_attr}="{}""#,
        model.token()
    );
    let _ = writeln!(x, r#"  description="{}""#, escape(model.description));
    let _ = write!(
        x,
        r#"  author="libscc" version="{}" generationTool="libscc scc-fmu" variableNamingConvention="flat""#,
        env!("CARGO_PKG_VERSION")
    );
    x.push_str(if fmi3 { ">\n" } else { " numberOfEventIndicators=\"0\">\n" });
    if fmi3 {
        let _ = writeln!(
            x,
            r#"  <CoSimulation modelIdentifier="{id}" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true"
    canBeInstantiatedOnlyOncePerProcess="false" canGetAndSetFMUState="true" canSerializeFMUState="true"
    providesDirectionalDerivatives="false" providesAdjointDerivatives="false" hasEventMode="false"
    canReturnEarlyAfterIntermediateUpdate="true" providesIntermediateUpdate="true" maxOutputDerivativeOrder="0"/>"#
        );
    } else {
        let _ = writeln!(
            x,
            r#"  <CoSimulation modelIdentifier="{id}" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true"
    canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false"
    canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>"#
        );
    }
    x
}

/// Unit definitions (each unit the variables use, in order of first use), FMI 3's declared
/// types for them, and the log categories.
fn units_and_categories(variables: &[Variable], fmi3: bool) -> String {
    let mut units: Vec<&str> = Vec::new();
    for v in variables.iter().filter(|v| !v.unit.is_empty()) {
        if !units.contains(&v.unit) {
            units.push(v.unit);
        }
    }
    let mut x = String::from("  <UnitDefinitions>\n");
    for u in &units {
        let _ = writeln!(x, r#"    <Unit name="{u}"><BaseUnit {}/></Unit>"#, unit(u).1);
    }
    x.push_str("  </UnitDefinitions>\n");
    if fmi3 {
        x.push_str("  <TypeDefinitions>\n");
        for u in &units {
            let _ = writeln!(x, r#"    <Float64Type name="{}" unit="{u}"/>"#, unit(u).2);
        }
        x.push_str("  </TypeDefinitions>\n");
    }
    x.push_str("  <LogCategories>\n");
    for (name, description) in LOG_CATEGORIES {
        let _ =
            writeln!(x, r#"    <Category name="{name}" description="{}"/>"#, escape(description));
    }
    x.push_str("  </LogCategories>\n");
    x
}

/// The variables by value reference, with the start values of a fresh model; FMI 3 adds the
/// arrays.
fn model_variables(model: &dyn CoSimModel, fmi3: bool) -> String {
    let variables = model.variables();
    let mut x = String::from("  <ModelVariables>\n");
    for (index, v) in variables.iter().enumerate() {
        if fmi3 {
            x.push_str(&variable_fmi3(v, model));
        } else {
            let _ = writeln!(x, "    <!-- index {} -->", index + 1);
            x.push_str(&variable_fmi2(v, model));
        }
    }
    if fmi3 {
        for a in model.arrays() {
            let first = variables.iter().find(|v| v.vr == a.elements[0]).expect("array element");
            let _ = writeln!(
                x,
                r#"    <{t} name="{}" valueReference="{}" description="{}" causality="output" variability="{}"><Dimension start="{}"/></{t}>"#,
                a.name,
                a.vr,
                escape(a.description),
                first.variability.name(),
                a.elements.len(),
                t = fmi3_type(first.var_type),
            );
        }
    }
    x.push_str("  </ModelVariables>\n");
    x
}

/// Outputs and initial unknowns: FMI 2 by index, FMI 3 by value reference (arrays too).
fn model_structure(model: &dyn CoSimModel, fmi3: bool) -> String {
    let outputs: Vec<(usize, u32)> = model
        .variables()
        .iter()
        .enumerate()
        .filter(|(_, v)| v.causality == Causality::Output)
        .map(|(i, v)| (i + 1, v.vr))
        .chain(if fmi3 { model.arrays().iter().map(|a| (0, a.vr)).collect() } else { Vec::new() })
        .collect();
    let mut x = String::from("  <ModelStructure>\n");
    if fmi3 {
        for kind in ["Output", "InitialUnknown"] {
            for (_, vr) in &outputs {
                let _ = writeln!(x, r#"    <{kind} valueReference="{vr}"/>"#);
            }
        }
    } else {
        for kind in ["Outputs", "InitialUnknowns"] {
            let _ = writeln!(x, "    <{kind}>");
            for (index, _) in &outputs {
                let _ = writeln!(x, r#"      <Unknown index="{index}"/>"#);
            }
            let _ = writeln!(x, "    </{kind}>");
        }
    }
    x.push_str("  </ModelStructure>\n");
    x
}

fn fmi3_type(t: VarType) -> &'static str {
    match t {
        VarType::Real => "Float64",
        VarType::Integer => "Int32",
        VarType::Boolean => "Boolean",
    }
}

fn has_start(v: &Variable) -> bool {
    matches!(v.causality, Causality::Parameter | Causality::Input)
}

fn variable_fmi2(v: &Variable, model: &dyn CoSimModel) -> String {
    let t = match v.var_type {
        VarType::Real => "Real",
        VarType::Integer => "Integer",
        VarType::Boolean => "Boolean",
    };
    let mut attrs = String::new();
    if has_start(v) {
        let _ = write!(attrs, r#" start="{}""#, start(model.get(v.vr)));
    }
    if !v.unit.is_empty() {
        let _ = write!(attrs, r#" unit="{}""#, v.unit);
    }
    format!(
        "    <ScalarVariable name=\"{}\" valueReference=\"{}\" description=\"{}\" causality=\"{}\" \
         variability=\"{}\"><{t}{attrs}/></ScalarVariable>\n",
        v.name,
        v.vr,
        escape(v.description),
        v.causality.name(),
        v.variability.name(),
    )
}

fn variable_fmi3(v: &Variable, model: &dyn CoSimModel) -> String {
    let mut attrs = String::new();
    if has_start(v) {
        let _ = write!(attrs, r#" start="{}""#, start(model.get(v.vr)));
    }
    if !v.unit.is_empty() {
        let _ = write!(attrs, r#" declaredType="{}""#, unit(v.unit).2);
    }
    format!(
        "    <{} name=\"{}\" valueReference=\"{}\" description=\"{}\" causality=\"{}\" \
         variability=\"{}\"{attrs}/>\n",
        fmi3_type(v.var_type),
        v.name,
        v.vr,
        escape(v.description),
        v.causality.name(),
        v.variability.name(),
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fmi::{description, served};

    /// The committed XML of each served model is exactly what its tables give, and parses
    /// into a description that agrees with the binary (the check `scc-fmu` makes).
    #[test]
    fn the_committed_model_descriptions_are_the_tables_output() {
        let categories: Vec<&str> = LOG_CATEGORIES.iter().map(|(c, _)| *c).collect();
        for model in served::SERVED {
            for (version, file) in
                [(FmiVersion::Two, model.xml_file(2)), (FmiVersion::Three, model.xml_file(3))]
            {
                let path = format!("{}/modelDescription/{file}", env!("CARGO_MANIFEST_DIR"));
                let committed = std::fs::read_to_string(&path).unwrap();
                let written = model_description(model, version);
                assert!(
                    committed == written,
                    "{file} is stale: run `cargo run --release --bin scc-fmu -- --describe modelDescription` and \
                     review the diff"
                );
                for comment in written.split("<!--").skip(1) {
                    let text = comment.split("-->").next().unwrap();
                    assert!(!text.contains("--"), "{file}: '--' in an XML comment: {text}");
                }
                let desc = description::parse(&written).unwrap();
                let fresh = (model.factory)();
                let problems = description::check(
                    &desc,
                    model.token(),
                    model.identifier,
                    fresh.variables(),
                    fresh.arrays(),
                    &categories,
                );
                assert!(problems.is_empty(), "{file}:\n{}", problems.join("\n"));
            }
        }
    }

    #[test]
    fn every_contract_name_of_fmu_md_is_served() {
        let spec = include_str!(concat!(env!("CARGO_MANIFEST_DIR"), "/docs/contracts/fmu.md"));
        let table = spec.split("## Variables").nth(1).unwrap().split("##").next().unwrap();
        let lbox = (served::SERVED[0].factory)();
        for line in table
            .lines()
            .filter(|l| l.starts_with("| ") && !l.starts_with("| name") && !l.starts_with("|---"))
        {
            let names = line.split('|').nth(1).unwrap();
            for name in names.split(',').map(str::trim).filter(|n| !n.is_empty()) {
                assert!(
                    lbox.variables().iter().any(|v| v.name == name),
                    "contract variable {name} not served"
                );
            }
        }
    }
}
