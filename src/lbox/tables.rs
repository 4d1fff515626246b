//! Every setting and output of the L-box, declared once (fmu.md "Variables": the names are the
//! contract; the ids are the FMU value references). The FMU's variables and modelDescription
//! XMLs, the CLI's CSV and JSON columns and the check of the C struct `SccLboxObservation`
//! come from these tables.

use crate::Error;
use crate::apparatus::Dimension;
use crate::apparatus::table::Output;
use crate::apparatus::table::{OutputArray, Setting, Value, output, real, setting};
use crate::lbox::config::{LboxConfig, LboxObservation};
use crate::lbox::geometry::{BarLayout, LboxGeometry};

/// Parameters and inputs.
pub const SETTINGS: &[Setting<LboxConfig>] = &[
    setting!("gate_lift_time", 1, Real, Input, "s",
        "Time the gate takes to rise fully (0 = instantaneous)",
        get: |c| Value::Real(c.gate_lift_time),
        set: |c, v| real(v, "gate_lift_time", &mut c.gate_lift_time)),
    setting!("yield_stress", 2, Real, Input, "Pa", "Bingham yield stress tau_y",
        get: |c| Value::Real(c.yield_stress),
        set: |c, v| real(v, "yield_stress", &mut c.yield_stress)),
    setting!("plastic_viscosity", 3, Real, Input, "Pa.s", "Bingham plastic viscosity eta",
        get: |c| Value::Real(c.plastic_viscosity),
        set: |c, v| real(v, "plastic_viscosity", &mut c.plastic_viscosity)),
    setting!("density", 10, Real, Parameter, "kg/m3", "Mix density",
        get: |c| Value::Real(c.density),
        set: |c, v| real(v, "density", &mut c.density)),
    setting!("particle_spacing", 11, Real, Parameter, "m",
        "SPH initial spacing r0: the accuracy/speed knob",
        get: |c| Value::Real(c.spacing),
        set: |c, v| real(v, "particle_spacing", &mut c.spacing)),
    setting!("dimension", 12, Integer, Parameter, "",
    "3: full 3D; 2: vertical mid-plane slice, no bars",
    get: |c| Value::Integer(c.dimension.count() as i32),
    set: |c, v| {
        c.dimension = Dimension::from_count(v.integer("dimension")? as i64)?;
        Ok(())
    }),
    setting!("bars", 13, Integer, Parameter, "",
    "0, 2 (59 mm gaps) or 3 (41 mm gaps) 12 mm bars",
    get: |c| Value::Integer(c.geometry.bars.count() as i32),
    set: |c, v| {
        let bars = BarLayout::from_count(v.integer("bars")? as i64)?;
        c.geometry =
            LboxGeometry { bars, bar_clear_gap: bars.standard_clear_gap(), ..c.geometry.clone() };
        Ok(())
    }),
    setting!("aggregates", 14, Boolean, Parameter, "",
    "Track coarse aggregates >= 8 mm as discrete particles",
    get: |c| Value::Boolean(c.aggregates),
    set: |c, v| {
        c.aggregates = v.boolean("aggregates")?;
        Ok(())
    }),
    setting!("seed", 15, Integer, Parameter, "",
    "Seed of the random particle/aggregate placement",
    get: |c| Value::Integer(c.seed as i32),
    set: |c, v| {
        let seed = v.integer("seed")?;
        if seed < 0 {
            return Err(Error::InvalidArgument(format!("seed must not be negative, got {seed}")));
        }
        c.seed = seed as u64;
        Ok(())
    }),
    setting!("wall_friction", 16, Real, Parameter, "N.s/m",
        "Kinematic friction coefficient mix/steel c_f",
        get: |c| Value::Real(c.wall_friction),
        set: |c, v| real(v, "wall_friction", &mut c.wall_friction)),
    setting!("regularisation", 17, Real, Parameter, "s", "Papanastasiou exponent m of Eq. 3.5",
        get: |c| Value::Real(c.regularisation),
        set: |c, v| real(v, "regularisation", &mut c.regularisation)),
];

/// The time and the outputs, in the order of the CSV columns.
pub const OUTPUTS: &[Output<LboxObservation>] = &[
    Output { legacy: Some("time_s"), ..Output::time(|o| Value::Real(o.time)) },
    output!("flow_front", 20, Real, Continuous, "m",
        "Front position in the horizontal channel, from the gate",
        |o| Value::Real(o.flow_front), legacy: "flow_front_m"),
    output!("H1", 21, Real, Continuous, "m", "Mean depth at the gate end",
        |o| Value::Real(o.h1), legacy: "h1_m"),
    output!("H2", 22, Real, Continuous, "m", "Mean depth at the far end of the channel",
        |o| Value::Real(o.h2), legacy: "h2_m"),
    output!("H2_H1", 23, Real, Continuous, "", "Passing ratio PL = H2/H1",
        |o| Value::Real(o.h2_h1), legacy: "h2_h1"),
    output!("t200", 24, Real, Discrete, "s",
        "Time the front reaches 200 mm from the gate; -1 until reached",
        |o| Value::Real(o.t200), legacy: "t200_s"),
    output!("t400", 25, Real, Discrete, "s",
        "Time the front reaches 400 mm from the gate; -1 until reached",
        |o| Value::Real(o.t400), legacy: "t400_s"),
    output!("flow_stopped", 26, Boolean, Discrete, "", "True once the flow has come to rest",
        |o| Value::Boolean(o.stopped), legacy: "stopped"),
    output!("agg_passed_ge20", 30, Integer, Discrete, "",
        "Aggregates >= 20 mm that passed the bars",
        |o| Value::Integer(o.agg_passed[0] as i32), legacy: "agg_passed_ge_20"),
    output!(
        "agg_passed_16_20",
        31,
        Integer,
        Discrete,
        "",
        "Aggregates 16-20 mm that passed the bars",
        |o| Value::Integer(o.agg_passed[1] as i32)
    ),
    output!(
        "agg_passed_12_16",
        32,
        Integer,
        Discrete,
        "",
        "Aggregates 12-16 mm that passed the bars",
        |o| Value::Integer(o.agg_passed[2] as i32)
    ),
    output!(
        "agg_passed_8_12",
        33,
        Integer,
        Discrete,
        "",
        "Aggregates 8-12 mm that passed the bars",
        |o| Value::Integer(o.agg_passed[3] as i32)
    ),
    output!("agg_section_ge20", 40, Real, Continuous, "",
        "Mean count >= 20 mm cut by sections A-A and B-B",
        |o| Value::Real(o.agg_section[0]), legacy: "agg_section_ge_20"),
    output!(
        "agg_section_16_20",
        41,
        Real,
        Continuous,
        "",
        "Mean count 16-20 mm cut by sections A-A and B-B",
        |o| Value::Real(o.agg_section[1])
    ),
    output!(
        "agg_section_12_16",
        42,
        Real,
        Continuous,
        "",
        "Mean count 12-16 mm cut by sections A-A and B-B",
        |o| Value::Real(o.agg_section[2])
    ),
    output!(
        "agg_section_8_12",
        43,
        Real,
        Continuous,
        "",
        "Mean count 8-12 mm cut by sections A-A and B-B",
        |o| Value::Real(o.agg_section[3])
    ),
    output!("kinetic_energy", 28, Real, Continuous, "J", "Kinetic energy of the fluid",
        |o| Value::Real(o.kinetic_energy), legacy: "kinetic_energy_j"),
    output!(
        "volume_error",
        27,
        Real,
        Continuous,
        "",
        "Relative change of fluid volume since release (health)",
        |o| Value::Real(o.volume_error)
    ),
    output!(
        "gate_open_fraction",
        29,
        Real,
        Continuous,
        "",
        "Fraction of the opening the gate has cleared (0 closed, 1 open)",
        |o| Value::Real(o.gate_open_fraction)
    ),
];

/// FMI 3 array views of the aggregate counts (classes >= 20, 16-20, 12-16, 8-12 mm).
pub const ARRAYS: &[OutputArray] = &[
    OutputArray {
        name: "agg_passed",
        id: 100,
        elements: &[30, 31, 32, 33],
        description: "Aggregates per class that passed the bars",
    },
    OutputArray {
        name: "agg_section",
        id: 101,
        elements: &[40, 41, 42, 43],
        description: "Mean count per class cut by sections A-A and B-B",
    },
];

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_tables_are_consistent() {
        let problems = crate::apparatus::table::check_tables(SETTINGS, OUTPUTS, ARRAYS);
        assert!(problems.is_empty(), "{problems:?}");
    }

    #[test]
    fn every_setting_reads_back_what_it_wrote() {
        let mut c = LboxConfig::default();
        for s in SETTINGS {
            let v = (s.get)(&c);
            (s.set)(&mut c, v).unwrap();
            assert_eq!((s.get)(&c), v, "{}", s.name);
            let wrong = match v {
                Value::Real(_) => Value::Boolean(true),
                _ => Value::Real(1.0),
            };
            assert!((s.set)(&mut c, wrong).is_err(), "{} takes a value of another type", s.name);
        }
        assert_eq!(c, LboxConfig::default());
    }
}
