//! The declaration of what an apparatus serves: every output and every setting written once,
//! with its name, unit, description, causality and the function that reads (or writes) it.
//! The FMI variable table, the modelDescription XMLs, the CSV and JSON columns of the CLI and
//! the field check of the C struct are all derived from these tables, so a name has one
//! spelling everywhere.

use crate::{Error, Result};

/// Type of a served value (FMI 2 Real/Integer/Boolean = FMI 3 Float64/Int32/Boolean; C
/// double/int32_t/bool).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum VarType {
    /// 64-bit floating point.
    Real,
    /// 32-bit signed integer.
    Integer,
    /// Boolean.
    Boolean,
}

/// A value of one of the [`VarType`]s.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Value {
    /// A Real / Float64.
    Real(f64),
    /// An Integer / Int32.
    Integer(i32),
    /// A Boolean.
    Boolean(bool),
}

impl Value {
    /// The type of this value.
    pub fn var_type(&self) -> VarType {
        match self {
            Value::Real(_) => VarType::Real,
            Value::Integer(_) => VarType::Integer,
            Value::Boolean(_) => VarType::Boolean,
        }
    }

    /// The real number, or an error naming `name` (a setting of another type was given).
    pub fn real(self, name: &str) -> Result<f64> {
        match self {
            Value::Real(v) => Ok(v),
            _ => Err(Error::InvalidArgument(format!("{name} is a Real"))),
        }
    }

    /// The integer, or an error naming `name`.
    pub fn integer(self, name: &str) -> Result<i32> {
        match self {
            Value::Integer(v) => Ok(v),
            _ => Err(Error::InvalidArgument(format!("{name} is an Integer"))),
        }
    }

    /// The boolean, or an error naming `name`.
    pub fn boolean(self, name: &str) -> Result<bool> {
        match self {
            Value::Boolean(v) => Ok(v),
            _ => Err(Error::InvalidArgument(format!("{name} is a Boolean"))),
        }
    }

    /// The value as a CSV field: shortest round-trip decimal for reals, 0/1 for booleans.
    pub fn csv(self) -> String {
        match self {
            Value::Real(v) => format!("{v}"),
            Value::Integer(v) => v.to_string(),
            Value::Boolean(v) => (v as u8).to_string(),
        }
    }

    /// The value as JSON.
    pub fn json(self) -> serde_json::Value {
        match self {
            Value::Real(v) => serde_json::json!(v),
            Value::Integer(v) => serde_json::json!(v),
            Value::Boolean(v) => serde_json::json!(v),
        }
    }
}

/// How a value may change in time (FMI variability).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Variability {
    /// Changes continuously with time.
    Continuous,
    /// Changes only at instants (an arrival time, a count, a flag).
    Discrete,
    /// Fixed before the run starts.
    Fixed,
}

impl Variability {
    /// The name FMI gives it ("continuous", "discrete", "fixed").
    pub fn name(self) -> &'static str {
        match self {
            Variability::Continuous => "continuous",
            Variability::Discrete => "discrete",
            Variability::Fixed => "fixed",
        }
    }
}

/// What an entry of the tables is to a host (FMI causality).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Causality {
    /// The simulated time; read-only.
    Independent,
    /// Fixed before the run is built.
    Parameter,
    /// May be changed between communication points of a running simulation.
    Input,
    /// Measured by the apparatus.
    Output,
}

impl Causality {
    /// The name FMI gives it ("independent", "parameter", "input", "output").
    pub fn name(self) -> &'static str {
        match self {
            Causality::Independent => "independent",
            Causality::Parameter => "parameter",
            Causality::Input => "input",
            Causality::Output => "output",
        }
    }
}

/// One output of an apparatus (or its time), read from its observation `O`.
pub struct Output<O> {
    /// The one spelling of the output: FMU variable, CSV column, JSON key, C field (lower case).
    pub name: &'static str,
    /// Its number, stable across releases: the FMU value reference.
    pub id: u32,
    /// Type.
    pub var_type: VarType,
    /// [`Causality::Output`], or [`Causality::Independent`] for the time.
    pub causality: Causality,
    /// Variability.
    pub variability: Variability,
    /// Unit, as named in the FMU's unit definitions ("" for none).
    pub unit: &'static str,
    /// One line for a person.
    pub description: &'static str,
    /// How it is read.
    pub read: fn(&O) -> Value,
    /// The CSV column name it had before this table (kept for one release: the CLI's
    /// `--csv-names legacy`).
    pub legacy: Option<&'static str>,
}

impl<O> Output<O> {
    /// The simulated time, read by `read`: the first entry of every output table (the FMU's
    /// independent variable, value reference 0).
    pub const fn time(read: fn(&O) -> Value) -> Self {
        Output {
            name: "time",
            id: 0,
            var_type: VarType::Real,
            causality: Causality::Independent,
            variability: Variability::Continuous,
            unit: "s",
            description: "Simulation time",
            read,
            legacy: None,
        }
    }
}

/// One setting of an apparatus's configuration `C`: a parameter, or an input a master may
/// change during the run.
pub struct Setting<C> {
    /// Name (FMU variable).
    pub name: &'static str,
    /// FMU value reference.
    pub id: u32,
    /// Type.
    pub var_type: VarType,
    /// [`Causality::Parameter`] or [`Causality::Input`].
    pub causality: Causality,
    /// Unit ("" for none).
    pub unit: &'static str,
    /// One line for a person.
    pub description: &'static str,
    /// Reads it from a configuration.
    pub get: fn(&C) -> Value,
    /// Writes it, checking only that the value is of its type and converts (an integer seed
    /// is not negative); the range is checked once, by the apparatus's `validate`, after.
    pub set: fn(&mut C, Value) -> Result<()>,
}

/// A named group of outputs (an FMI 3 array; FMI 2 sees only its elements).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OutputArray {
    /// Name.
    pub name: &'static str,
    /// FMU value reference of the array.
    pub id: u32,
    /// The outputs that are its elements, by id, in order.
    pub elements: &'static [u32],
    /// One line for a person.
    pub description: &'static str,
}

/// Which names head the CLI's CSV columns.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum CsvNames {
    /// The table's names (the FMU's).
    #[default]
    Current,
    /// The names before the table, where an output had another (deprecated; one release).
    Legacy,
}

/// The CSV header of `outputs`.
pub fn csv_header<O>(outputs: &[Output<O>], names: CsvNames) -> String {
    let name = |o: &Output<O>| match names {
        CsvNames::Legacy => o.legacy.unwrap_or(o.name),
        CsvNames::Current => o.name,
    };
    outputs.iter().map(name).collect::<Vec<_>>().join(",")
}

/// One CSV row of `observation`.
pub fn csv_row<O>(outputs: &[Output<O>], observation: &O) -> String {
    outputs.iter().map(|o| (o.read)(observation).csv()).collect::<Vec<_>>().join(",")
}

/// `observation` as a JSON object keyed by the table's names.
pub fn json_object<O>(
    outputs: &[Output<O>],
    observation: &O,
) -> serde_json::Map<String, serde_json::Value> {
    outputs.iter().map(|o| (o.name.to_string(), (o.read)(observation).json())).collect()
}

/// The problems of a pair of tables: repeated names or ids, arrays pointing at no output.
pub fn check_tables<C, O>(
    settings: &[Setting<C>],
    outputs: &[Output<O>],
    arrays: &[OutputArray],
) -> Vec<String> {
    let mut problems = Vec::new();
    let mut names = std::collections::HashSet::new();
    let mut ids = std::collections::HashSet::new();
    let entries = settings
        .iter()
        .map(|s| (s.name, s.id))
        .chain(outputs.iter().map(|o| (o.name, o.id)))
        .chain(arrays.iter().map(|a| (a.name, a.id)));
    for (name, id) in entries {
        if !names.insert(name) {
            problems.push(format!("name {name} declared twice"));
        }
        if !ids.insert(id) {
            problems.push(format!("id {id} ({name}) declared twice"));
        }
    }
    for s in settings {
        if !matches!(s.causality, Causality::Parameter | Causality::Input) {
            problems.push(format!("setting {} is not a parameter or input", s.name));
        }
    }
    for a in arrays {
        for e in a.elements {
            if !outputs.iter().any(|o| o.id == *e && o.causality == Causality::Output) {
                problems.push(format!("array {} names {e}, which is no output", a.name));
            }
        }
    }
    problems
}

/// Declares a [`Setting`] in one line of an apparatus's table: name, id, type, causality,
/// unit, description, getter and setter.
macro_rules! setting {
    ($name:literal, $id:literal, $t:ident, $c:ident, $unit:literal, $doc:literal,
     get: $get:expr, set: $set:expr) => {
        $crate::apparatus::table::Setting {
            name: $name,
            id: $id,
            var_type: $crate::apparatus::table::VarType::$t,
            causality: $crate::apparatus::table::Causality::$c,
            unit: $unit,
            description: $doc,
            get: $get,
            set: $set,
        }
    };
}

pub(crate) use setting;

/// Declares an [`Output`] in one line of an apparatus's table (with an optional legacy CSV
/// name).
macro_rules! output {
    ($name:literal, $id:literal, $t:ident, $v:ident, $unit:literal, $doc:literal,
     $read:expr $(, legacy: $old:literal)?) => {
        $crate::apparatus::table::Output {
            name: $name,
            id: $id,
            var_type: $crate::apparatus::table::VarType::$t,
            causality: $crate::apparatus::table::Causality::Output,
            variability: $crate::apparatus::table::Variability::$v,
            unit: $unit,
            description: $doc,
            read: $read,
            legacy: $crate::apparatus::table::output!(@legacy $($old)?),
        }
    };
    (@legacy) => { None };
    (@legacy $old:literal) => { Some($old) };
}

pub(crate) use output;

/// Writes a real setting: only its type is the setter's to check; its range is
/// the apparatus's `validate`'s, which every interface calls after setting.
pub fn real(v: Value, name: &str, field: &mut f64) -> Result<()> {
    *field = v.real(name)?;
    Ok(())
}
