//! The variables of the L-box FMU (fmu.md "Variables"): names are the contract, value
//! references are ours. modelDescription/fmi2.xml and fmi3.xml declare exactly these; a test
//! and the packaging tool check it.

use super::model::{ArrayVariable, Causality, VarType, Variable};

macro_rules! var {
    ($name:literal, $vr:literal, $t:ident, $c:ident, $unit:literal, $doc:literal) => {
        Variable {
            name: $name,
            vr: $vr,
            var_type: VarType::$t,
            causality: Causality::$c,
            unit: $unit,
            description: $doc,
        }
    };
}

/// Value references, named for the code that serves them.
pub mod vr {
    #![allow(missing_docs)]
    pub const TIME: u32 = 0;
    pub const GATE_LIFT_TIME: u32 = 1;
    pub const YIELD_STRESS: u32 = 2;
    pub const PLASTIC_VISCOSITY: u32 = 3;
    pub const DENSITY: u32 = 10;
    pub const PARTICLE_SPACING: u32 = 11;
    pub const DIMENSION: u32 = 12;
    pub const BARS: u32 = 13;
    pub const AGGREGATES: u32 = 14;
    pub const SEED: u32 = 15;
    pub const WALL_FRICTION: u32 = 16;
    pub const REGULARISATION: u32 = 17;
    pub const FLOW_FRONT: u32 = 20;
    pub const H1: u32 = 21;
    pub const H2: u32 = 22;
    pub const H2_H1: u32 = 23;
    pub const T200: u32 = 24;
    pub const T400: u32 = 25;
    pub const FLOW_STOPPED: u32 = 26;
    pub const VOLUME_ERROR: u32 = 27;
    pub const KINETIC_ENERGY: u32 = 28;
    pub const AGG_PASSED: [u32; 4] = [30, 31, 32, 33];
    pub const AGG_SECTION: [u32; 4] = [40, 41, 42, 43];
    pub const AGG_PASSED_ARRAY: u32 = 100;
    pub const AGG_SECTION_ARRAY: u32 = 101;
}

/// Every scalar variable of the L-box FMU.
pub const VARIABLES: &[Variable] = &[
    var!("time", 0, Real, Independent, "s", "Simulation time"),
    var!(
        "gate_lift_time",
        1,
        Real,
        Input,
        "s",
        "Time the gate takes to rise fully (0 = instantaneous)"
    ),
    var!("yield_stress", 2, Real, Input, "Pa", "Bingham yield stress tau_y"),
    var!("plastic_viscosity", 3, Real, Input, "Pa.s", "Bingham plastic viscosity eta"),
    var!("density", 10, Real, Parameter, "kg/m3", "Mix density"),
    var!(
        "particle_spacing",
        11,
        Real,
        Parameter,
        "m",
        "SPH initial spacing r0: the accuracy/speed knob"
    ),
    var!(
        "dimension",
        12,
        Integer,
        Parameter,
        "",
        "3: full 3D; 2: vertical mid-plane slice, no bars"
    ),
    var!("bars", 13, Integer, Parameter, "", "0, 2 (59 mm gaps) or 3 (41 mm gaps) 12 mm bars"),
    var!(
        "aggregates",
        14,
        Boolean,
        Parameter,
        "",
        "Track coarse aggregates >= 8 mm as discrete particles"
    ),
    var!("seed", 15, Integer, Parameter, "", "Seed of the random particle/aggregate placement"),
    var!(
        "wall_friction",
        16,
        Real,
        Parameter,
        "N.s/m",
        "Kinematic friction coefficient mix/steel c_f"
    ),
    var!("regularisation", 17, Real, Parameter, "s", "Papanastasiou exponent m of Eq. 3.5"),
    var!(
        "flow_front",
        20,
        Real,
        Output,
        "m",
        "Front position in the horizontal channel, from the gate"
    ),
    var!("H1", 21, Real, Output, "m", "Mean depth at the gate end"),
    var!("H2", 22, Real, Output, "m", "Mean depth at the far end of the channel"),
    var!("H2_H1", 23, Real, Output, "", "Passing ratio PL = H2/H1"),
    var!(
        "t200",
        24,
        Real,
        Output,
        "s",
        "Time the front reaches 200 mm from the gate; -1 until reached"
    ),
    var!(
        "t400",
        25,
        Real,
        Output,
        "s",
        "Time the front reaches 400 mm from the gate; -1 until reached"
    ),
    var!("flow_stopped", 26, Boolean, Output, "", "True once the flow has come to rest"),
    var!(
        "volume_error",
        27,
        Real,
        Output,
        "",
        "Relative change of fluid volume since release (health)"
    ),
    var!("kinetic_energy", 28, Real, Output, "J", "Kinetic energy of the fluid"),
    var!("agg_passed_ge20", 30, Integer, Output, "", "Aggregates >= 20 mm that passed the bars"),
    var!("agg_passed_16_20", 31, Integer, Output, "", "Aggregates 16-20 mm that passed the bars"),
    var!("agg_passed_12_16", 32, Integer, Output, "", "Aggregates 12-16 mm that passed the bars"),
    var!("agg_passed_8_12", 33, Integer, Output, "", "Aggregates 8-12 mm that passed the bars"),
    var!(
        "agg_section_ge20",
        40,
        Real,
        Output,
        "",
        "Mean count >= 20 mm cut by sections A-A and B-B"
    ),
    var!(
        "agg_section_16_20",
        41,
        Real,
        Output,
        "",
        "Mean count 16-20 mm cut by sections A-A and B-B"
    ),
    var!(
        "agg_section_12_16",
        42,
        Real,
        Output,
        "",
        "Mean count 12-16 mm cut by sections A-A and B-B"
    ),
    var!(
        "agg_section_8_12",
        43,
        Real,
        Output,
        "",
        "Mean count 8-12 mm cut by sections A-A and B-B"
    ),
];

/// FMI 3 array views of the aggregate counts (classes >= 20, 16-20, 12-16, 8-12 mm).
pub const ARRAYS: &[ArrayVariable] = &[
    ArrayVariable {
        name: "agg_passed",
        vr: vr::AGG_PASSED_ARRAY,
        elements: &vr::AGG_PASSED,
        description: "Aggregates per class that passed the bars",
    },
    ArrayVariable {
        name: "agg_section",
        vr: vr::AGG_SECTION_ARRAY,
        elements: &vr::AGG_SECTION,
        description: "Mean count per class cut by sections A-A and B-B",
    },
];

#[cfg(test)]
mod tests {
    use super::*;
    use std::collections::HashSet;

    #[test]
    fn value_references_and_names_are_unique_and_arrays_point_at_scalars() {
        let vrs: HashSet<u32> =
            VARIABLES.iter().map(|v| v.vr).chain(ARRAYS.iter().map(|a| a.vr)).collect();
        assert_eq!(vrs.len(), VARIABLES.len() + ARRAYS.len());
        let names: HashSet<&str> = VARIABLES.iter().map(|v| v.name).collect();
        assert_eq!(names.len(), VARIABLES.len());
        for a in ARRAYS {
            for e in a.elements {
                assert!(VARIABLES.iter().any(|v| v.vr == *e && v.causality == Causality::Output));
            }
        }
    }

    #[test]
    fn both_model_descriptions_declare_exactly_the_served_variables() {
        use crate::fmi::{description, instance::LOG_CATEGORIES, served};
        let categories: Vec<&str> = LOG_CATEGORIES.iter().map(|(c, _)| *c).collect();
        for file in ["fmi2.xml", "fmi3.xml"] {
            let path = format!("{}/modelDescription/{file}", env!("CARGO_MANIFEST_DIR"));
            let desc = description::parse(&std::fs::read_to_string(&path).unwrap()).unwrap();
            let problems = description::check(
                &desc,
                served::LBOX_TOKEN,
                served::MODEL_IDENTIFIER,
                VARIABLES,
                ARRAYS,
                &categories,
            );
            assert!(problems.is_empty(), "{file}:\n{}", problems.join("\n"));
        }
    }

    #[test]
    fn every_contract_name_of_fmu_md_is_served() {
        let spec = include_str!(concat!(env!("CARGO_MANIFEST_DIR"), "/docs/contracts/fmu.md"));
        let table = spec.split("## Variables").nth(1).unwrap().split("##").next().unwrap();
        for line in table
            .lines()
            .filter(|l| l.starts_with("| ") && !l.starts_with("| name") && !l.starts_with("|---"))
        {
            let names = line.split('|').nth(1).unwrap();
            for name in names.split(',').map(str::trim).filter(|n| !n.is_empty()) {
                assert!(
                    VARIABLES.iter().any(|v| v.name == name),
                    "contract variable {name} not served"
                );
            }
        }
    }
}
