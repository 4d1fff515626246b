//! Reads a modelDescription.xml (FMI 2.0 or 3.0) and checks it against the variables the
//! binary serves, so that the reviewed XML source and the Rust code can never drift apart
//! (fmu.md). Used by the packaging tool before it writes an archive, and by the tests.

use quick_xml::Reader;
use quick_xml::events::{BytesStart, Event};

use super::model::{ArrayVariable, Causality, VarType, Variable};

/// One variable as the XML declares it.
#[derive(Debug, Clone, PartialEq)]
pub struct DeclaredVariable {
    /// `name`.
    pub name: String,
    /// `valueReference`.
    pub vr: u32,
    /// Type element (Real/Float64, Integer/Int32, Boolean); None for other types.
    pub var_type: Option<VarType>,
    /// `causality` ("local" when absent).
    pub causality: String,
    /// `unit`, if any: the variable's own, else that of its `declaredType`.
    pub unit: Option<String>,
    /// `start`, if any.
    pub start: Option<String>,
    /// FMI 3 `<Dimension start=..>` sizes (empty for scalars).
    pub dimensions: Vec<usize>,
}

/// What the checks need from a modelDescription.xml.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ModelDescription {
    /// `fmiVersion` ("2.0" or "3.0").
    pub fmi_version: String,
    /// FMI 2 `guid` or FMI 3 `instantiationToken`.
    pub token: String,
    /// `modelIdentifier` of the CoSimulation element.
    pub model_identifier: String,
    /// Declared log categories.
    pub log_categories: Vec<String>,
    /// Model variables in document order.
    pub variables: Vec<DeclaredVariable>,
    /// Value references listed as outputs in ModelStructure.
    pub outputs: Vec<u32>,
}

fn attr(e: &BytesStart, key: &str) -> Result<Option<String>, String> {
    for a in e.attributes() {
        let a = a.map_err(|err| err.to_string())?;
        if a.key.as_ref() == key {
            return Ok(Some(
                a.normalized_value(quick_xml::XmlVersion::Explicit1_0)
                    .map_err(|err| err.to_string())?
                    .into_owned(),
            ));
        }
    }
    Ok(None)
}

fn var_type_of(element: &str) -> Option<Option<VarType>> {
    match element {
        "Real" | "Float64" => Some(Some(VarType::Real)),
        "Integer" | "Int32" => Some(Some(VarType::Integer)),
        "Boolean" => Some(Some(VarType::Boolean)),
        "String" | "Enumeration" | "Float32" | "Int8" | "UInt8" | "Int16" | "UInt16" | "UInt32"
        | "Int64" | "UInt64" | "Binary" | "Clock" => Some(None),
        _ => None,
    }
}

/// Parses the parts of a modelDescription.xml the checks need.
pub fn parse(xml: &str) -> Result<ModelDescription, String> {
    let mut reader = Reader::from_str(xml);
    let mut desc = ModelDescription::default();
    let mut in_variables = false;
    let mut in_outputs = false;
    let mut open_fmi2_variable: Option<DeclaredVariable> = None;
    let mut open_fmi3_variable = false;
    // Units of the TypeDefinitions (name, unit): a variable with a `declaredType` and no
    // `unit` of its own has the type's unit (FMI 2.0 §2.2.3, FMI 3.0 §2.4.4).
    let mut type_units: Vec<(String, String)> = Vec::new();
    let unit_of = |e: &BytesStart, types: &[(String, String)]| -> Result<Option<String>, String> {
        if let Some(unit) = attr(e, "unit")? {
            return Ok(Some(unit));
        }
        let Some(declared) = attr(e, "declaredType")? else { return Ok(None) };
        // An unknown type yields no unit, which the check then reports against the binary's.
        Ok(types.iter().find(|(name, _)| *name == declared).map(|(_, unit)| unit.clone()))
    };
    loop {
        let event = reader
            .read_event()
            .map_err(|e| format!("XML error at {}: {e}", reader.buffer_position()))?;
        let (e, empty) = match &event {
            Event::Start(e) => (e.clone(), false),
            Event::Empty(e) => (e.clone(), true),
            Event::End(end) => {
                match end.name().as_ref() {
                    "ModelVariables" => in_variables = false,
                    "Outputs" => in_outputs = false,
                    "ScalarVariable" => {
                        if let Some(v) = open_fmi2_variable.take() {
                            desc.variables.push(v);
                        }
                    }
                    _ => {}
                }
                if open_fmi3_variable && var_type_of(end.name().as_ref()).is_some() {
                    open_fmi3_variable = false;
                }
                continue;
            }
            Event::Eof => break,
            _ => continue,
        };
        let name = e.name().as_ref().to_string();
        match name.as_str() {
            "fmiModelDescription" => {
                desc.fmi_version = attr(&e, "fmiVersion")?.unwrap_or_default();
                desc.token =
                    attr(&e, "guid")?.or(attr(&e, "instantiationToken")?).unwrap_or_default();
            }
            "CoSimulation" => {
                desc.model_identifier = attr(&e, "modelIdentifier")?.unwrap_or_default()
            }
            "Category" => desc.log_categories.push(attr(&e, "name")?.unwrap_or_default()),
            "SimpleType" | "Float64Type" | "Float32Type" | "Real" if !in_variables => {
                // FMI 3 types carry their name; an FMI 2 <Real> sits inside a named <SimpleType>.
                if let Some(name) = attr(&e, "name")? {
                    type_units.push((name, attr(&e, "unit")?.unwrap_or_default()));
                } else if let Some(last) = type_units.last_mut() {
                    last.1 = attr(&e, "unit")?.unwrap_or_default();
                }
            }
            "ModelVariables" => in_variables = !empty,
            "Outputs" => in_outputs = !empty,
            "Unknown" if in_outputs => {
                // FMI 2 lists outputs by 1-based index into ModelVariables.
                let index: usize = attr(&e, "index")?
                    .and_then(|i| i.parse().ok())
                    .ok_or("Unknown without index")?;
                let v = desc
                    .variables
                    .get(index.wrapping_sub(1))
                    .ok_or(format!("output index {index} out of range"))?;
                desc.outputs.push(v.vr);
            }
            "Output" => {
                let vr = attr(&e, "valueReference")?
                    .and_then(|v| v.parse().ok())
                    .ok_or("Output without valueReference")?;
                desc.outputs.push(vr);
            }
            "ScalarVariable" if in_variables => {
                open_fmi2_variable = Some(declared(&e, None)?);
            }
            "Dimension" if open_fmi3_variable => {
                let size = attr(&e, "start")?
                    .and_then(|s| s.parse().ok())
                    .ok_or("Dimension without start")?;
                if let Some(v) = desc.variables.last_mut() {
                    v.dimensions.push(size);
                }
            }
            other if in_variables => {
                if let Some(var_type) = var_type_of(other) {
                    if let Some(v) = open_fmi2_variable.as_mut() {
                        v.var_type = var_type;
                        v.unit = unit_of(&e, &type_units)?;
                        v.start = attr(&e, "start")?;
                    } else {
                        let mut v = declared(&e, var_type)?;
                        v.unit = unit_of(&e, &type_units)?;
                        v.start = attr(&e, "start")?;
                        desc.variables.push(v);
                        open_fmi3_variable = !empty;
                    }
                }
            }
            _ => {}
        }
    }
    Ok(desc)
}

fn declared(e: &BytesStart, var_type: Option<VarType>) -> Result<DeclaredVariable, String> {
    let name = attr(e, "name")?.ok_or("variable without name")?;
    let vr = attr(e, "valueReference")?
        .and_then(|v| v.parse().ok())
        .ok_or(format!("variable {name} without a valid valueReference"))?;
    Ok(DeclaredVariable {
        name,
        vr,
        var_type,
        causality: attr(e, "causality")?.unwrap_or_else(|| "local".to_string()),
        unit: None,
        start: None,
        dimensions: Vec::new(),
    })
}

/// Every disagreement between the XML and what the binary serves; empty when they agree.
pub fn check(
    desc: &ModelDescription,
    token: &str,
    model_identifier: &str,
    variables: &[Variable],
    arrays: &[ArrayVariable],
    log_categories: &[&str],
) -> Vec<String> {
    let mut problems = Vec::new();
    if desc.token != token {
        problems.push(format!("token {} differs from the binary's {token}", desc.token));
    }
    if desc.model_identifier != model_identifier {
        problems
            .push(format!("modelIdentifier {} is not {model_identifier}", desc.model_identifier));
    }
    for c in log_categories {
        if !desc.log_categories.iter().any(|d| d == c) {
            problems.push(format!("log category {c} is not declared"));
        }
    }
    for d in &desc.log_categories {
        if !log_categories.contains(&d.as_str()) {
            problems.push(format!("declared log category {d} is not served"));
        }
    }
    let fmi3 = desc.fmi_version.starts_with('3');
    for v in variables {
        let Some(d) = desc.variables.iter().find(|d| d.name == v.name) else {
            problems.push(format!("variable {} (vr {}) is missing from the XML", v.name, v.vr));
            continue;
        };
        if d.vr != v.vr {
            problems.push(format!("{}: XML vr {} but the binary serves vr {}", v.name, d.vr, v.vr));
        }
        if d.var_type != Some(v.var_type) {
            problems.push(format!(
                "{}: XML type {:?} but the binary serves {:?}",
                v.name, d.var_type, v.var_type
            ));
        }
        if d.causality != v.causality.name() {
            problems.push(format!(
                "{}: XML causality {} but the binary serves {:?}",
                v.name, d.causality, v.causality
            ));
        }
        if d.unit.as_deref().unwrap_or("") != v.unit {
            problems.push(format!(
                "{}: XML unit {:?} but the binary serves {:?}",
                v.name, d.unit, v.unit
            ));
        }
        if v.causality == Causality::Output && !desc.outputs.contains(&v.vr) {
            problems.push(format!("output {} is not listed in ModelStructure", v.name));
        }
    }
    if fmi3 {
        for a in arrays {
            match desc.variables.iter().find(|d| d.name == a.name) {
                None => problems.push(format!("array {} is missing from the XML", a.name)),
                Some(d) => {
                    if d.vr != a.vr || d.dimensions != [a.elements.len()] {
                        problems.push(format!(
                            "array {}: XML vr {} dims {:?}, binary vr {} of {} elements",
                            a.name,
                            d.vr,
                            d.dimensions,
                            a.vr,
                            a.elements.len()
                        ));
                    }
                }
            }
        }
    }
    for d in &desc.variables {
        let served = variables.iter().any(|v| v.name == d.name)
            || (fmi3 && arrays.iter().any(|a| a.name == d.name));
        if !served {
            problems
                .push(format!("XML variable {} (vr {}) is not served by the binary", d.name, d.vr));
        }
    }
    problems
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fmi::instance::test_model::VARS;

    const FMI2: &str = r#"<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="Decay" guid="{g}">
  <CoSimulation modelIdentifier="Decay"/>
  <LogCategories><Category name="logEvents"/></LogCategories>
  <ModelVariables>
    <ScalarVariable name="time" valueReference="0" causality="independent" variability="continuous"><Real unit="s"/></ScalarVariable>
    <ScalarVariable name="k" valueReference="1" causality="input"><Real start="1" unit="1/s"/></ScalarVariable>
    <ScalarVariable name="x0" valueReference="2" causality="parameter" variability="fixed"><Real start="1"/></ScalarVariable>
    <ScalarVariable name="x" valueReference="3" causality="output"><Real/></ScalarVariable>
    <ScalarVariable name="steps" valueReference="4" causality="output" variability="discrete"><Integer/></ScalarVariable>
    <ScalarVariable name="low" valueReference="5" causality="output" variability="discrete"><Boolean/></ScalarVariable>
  </ModelVariables>
  <ModelStructure><Outputs><Unknown index="4"/><Unknown index="5"/><Unknown index="6"/></Outputs></ModelStructure>
</fmiModelDescription>"#;

    #[test]
    fn a_matching_fmi2_description_has_no_problems() {
        let desc = parse(FMI2).unwrap();
        assert_eq!(desc.variables.len(), 6);
        assert_eq!(desc.outputs, vec![3, 4, 5]);
        assert_eq!(check(&desc, "{g}", "Decay", VARS, &[], &["logEvents"]), Vec::<String>::new());
    }

    #[test]
    fn every_kind_of_drift_is_reported() {
        let drifted = FMI2
            .replace(r#"name="k" valueReference="1""#, r#"name="k" valueReference="9""#)
            .replace(r#"<Integer/>"#, r#"<Real/>"#)
            .replace(r#"<Unknown index="6"/>"#, "");
        let problems =
            check(&parse(&drifted).unwrap(), "{other}", "Decay", VARS, &[], &["logEvents"]);
        let text = problems.join("\n");
        for needle in ["token", "k: XML vr 9", "steps: XML type", "output low is not listed"] {
            assert!(text.contains(needle), "missing '{needle}' in:\n{text}");
        }
    }

    #[test]
    fn fmi3_arrays_and_outputs_are_read() {
        let xml = r#"<fmiModelDescription fmiVersion="3.0" instantiationToken="{t}">
  <CoSimulation modelIdentifier="M"/>
  <ModelVariables>
    <Float64 name="time" valueReference="0" causality="independent" variability="continuous"/>
    <Int32 name="counts" valueReference="100" causality="output" variability="discrete"><Dimension start="4"/></Int32>
  </ModelVariables>
  <ModelStructure><Output valueReference="100"/></ModelStructure>
</fmiModelDescription>"#;
        let desc = parse(xml).unwrap();
        assert_eq!(desc.token, "{t}");
        assert_eq!(desc.variables[1].dimensions, vec![4]);
        assert_eq!(desc.variables[1].var_type, Some(VarType::Integer));
        assert_eq!(desc.outputs, vec![100]);
    }

    #[test]
    fn a_unit_comes_from_the_declared_type_unless_the_variable_has_its_own() {
        let xml = r#"<fmiModelDescription fmiVersion="3.0" instantiationToken="{t}">
  <TypeDefinitions><Float64Type name="Time" unit="s"/><Float64Type name="Stress" unit="Pa"/></TypeDefinitions>
  <ModelVariables>
    <Float64 name="time" valueReference="0" causality="independent" declaredType="Time"/>
    <Float64 name="tau" valueReference="1" causality="input" declaredType="Stress" unit="kPa"/>
    <Float64 name="ratio" valueReference="2" causality="output"/>
  </ModelVariables>
</fmiModelDescription>"#;
        let units: Vec<_> = parse(xml).unwrap().variables.into_iter().map(|v| v.unit).collect();
        assert_eq!(units, [Some("s".into()), Some("kPa".into()), None]);
        let fmi2 = FMI2
            .replace("<ModelVariables>", r#"<TypeDefinitions><SimpleType name="Rate"><Real unit="1/s"/></SimpleType></TypeDefinitions><ModelVariables>"#)
            .replace(r#"<Real start="1" unit="1/s"/>"#, r#"<Real start="1" declaredType="Rate"/>"#);
        let desc = parse(&fmi2).unwrap();
        assert_eq!(desc.variables[1].unit.as_deref(), Some("1/s"));
        assert_eq!(check(&desc, "{g}", "Decay", VARS, &[], &["logEvents"]), Vec::<String>::new());
    }
}
