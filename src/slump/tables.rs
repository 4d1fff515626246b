//! Every setting and output of the slump-flow test, declared once (fmu.md "The slump-flow
//! FMU": the names are the contract; the ids are the FMU value references). The FMU's
//! variables, its modelDescription XMLs and the CLI's columns come from these tables.

use crate::apparatus::Dimension;
use crate::apparatus::table::{Causality, Output, Setting, Value, VarType, Variability};
use crate::slump::config::{SlumpConfig, SlumpObservation};
use crate::{Error, Result};

macro_rules! setting {
    ($name:literal, $id:literal, $t:ident, $c:ident, $unit:literal, $doc:literal,
     get: $get:expr, set: $set:expr) => {
        Setting {
            name: $name,
            id: $id,
            var_type: VarType::$t,
            causality: Causality::$c,
            unit: $unit,
            description: $doc,
            get: $get,
            set: $set,
        }
    };
}

/// Writes a real setting; its range is [`SlumpConfig::validate`]'s.
fn real(v: Value, name: &str, field: &mut f64) -> Result<()> {
    *field = v.real(name)?;
    Ok(())
}

/// Parameters and inputs.
pub const SETTINGS: &[Setting<SlumpConfig>] = &[
    setting!("yield_stress", 1, Real, Input, "Pa", "Bingham yield stress tau_y",
        get: |c| Value::Real(c.yield_stress),
        set: |c, v| real(v, "yield_stress", &mut c.yield_stress)),
    setting!("plastic_viscosity", 2, Real, Input, "Pa.s", "Bingham plastic viscosity eta",
        get: |c| Value::Real(c.plastic_viscosity),
        set: |c, v| real(v, "plastic_viscosity", &mut c.plastic_viscosity)),
    setting!("cone_lift_time", 3, Real, Input, "s",
        "Time the cone takes to rise clear of the concrete (0 = removed at once)",
        get: |c| Value::Real(c.cone_lift_time),
        set: |c, v| real(v, "cone_lift_time", &mut c.cone_lift_time)),
    setting!("density", 10, Real, Parameter, "kg/m3", "Mix density",
        get: |c| Value::Real(c.density),
        set: |c, v| real(v, "density", &mut c.density)),
    setting!("particle_spacing", 11, Real, Parameter, "m",
        "SPH initial spacing r0: the accuracy/speed knob",
        get: |c| Value::Real(c.spacing),
        set: |c, v| real(v, "particle_spacing", &mut c.spacing)),
    setting!("j_ring", 12, Boolean, Parameter, "",
    "false: slump flow (EN 12350-8); true: J-ring (EN 12350-12)",
    get: |c| Value::Boolean(c.j_ring),
    set: |c, v| {
        c.j_ring = v.boolean("j_ring")?;
        Ok(())
    }),
    setting!("seed", 13, Integer, Parameter, "", "Seed of any random placement",
    get: |c| Value::Integer(c.seed as i32),
    set: |c, v| {
        let seed = v.integer("seed")?;
        if seed < 0 {
            return Err(Error::InvalidArgument(format!("seed must not be negative, got {seed}")));
        }
        c.seed = seed as u64;
        Ok(())
    }),
    setting!("dimension", 14, Integer, Parameter, "",
    "3: the test (quarter domain); 2: a plane slice through the axis, for quick checks",
    get: |c| Value::Integer(c.dimension.count() as i32),
    set: |c, v| {
        c.dimension = Dimension::from_count(v.integer("dimension")? as i64)?;
        Ok(())
    }),
    setting!("wall_friction", 15, Real, Parameter, "N.s/m",
        "Kinematic friction coefficient mix/steel c_f",
        get: |c| Value::Real(c.wall_friction),
        set: |c, v| real(v, "wall_friction", &mut c.wall_friction)),
    setting!("regularisation", 16, Real, Parameter, "s", "Papanastasiou exponent m of Eq. 3.5",
        get: |c| Value::Real(c.regularisation),
        set: |c, v| real(v, "regularisation", &mut c.regularisation)),
];

macro_rules! output {
    ($name:literal, $id:literal, $t:ident, $v:ident, $unit:literal, $doc:literal, $read:expr) => {
        Output {
            name: $name,
            id: $id,
            var_type: VarType::$t,
            causality: Causality::Output,
            variability: Variability::$v,
            unit: $unit,
            description: $doc,
            read: $read,
            legacy: None,
        }
    };
}

/// The time and the outputs, in the order of the CSV columns.
pub const OUTPUTS: &[Output<SlumpObservation>] = &[
    Output::time(|o| Value::Real(o.time)),
    output!(
        "spread",
        20,
        Real,
        Continuous,
        "m",
        "Mean of two perpendicular spread diameters (SF, or SF_J with the ring)",
        |o| Value::Real(o.spread)
    ),
    output!(
        "t500",
        21,
        Real,
        Discrete,
        "s",
        "Time from the start of the lift to a 500 mm spread (t500 or t500J); -1 until reached",
        |o| Value::Real(o.t500)
    ),
    output!(
        "flow_stopped",
        22,
        Boolean,
        Discrete,
        "",
        "True once the flow has come to rest",
        |o| Value::Boolean(o.flow_stopped)
    ),
    output!(
        "blocking_step",
        23,
        Real,
        Continuous,
        "m",
        "J-ring blocking step PJ (Eq. 2.3); 0 without the ring",
        |o| Value::Real(o.blocking_step)
    ),
    output!(
        "volume_error",
        24,
        Real,
        Continuous,
        "",
        "Relative change of fluid volume since release (health)",
        |o| Value::Real(o.volume_error)
    ),
    output!("diameter_x", 25, Real, Continuous, "m", "Spread diameter along x", |o| Value::Real(
        o.diameter_x
    )),
    output!("diameter_y", 26, Real, Continuous, "m", "Spread diameter along y", |o| Value::Real(
        o.diameter_y
    )),
    output!(
        "centre_height",
        27,
        Real,
        Continuous,
        "m",
        "Height of the concrete at the centre",
        |o| Value::Real(o.centre_height)
    ),
    output!("kinetic_energy", 28, Real, Continuous, "J", "Kinetic energy of the sample", |o| {
        Value::Real(o.kinetic_energy)
    }),
    output!(
        "spilled_fraction",
        29,
        Real,
        Continuous,
        "",
        "Concrete run off the plate, as a fraction of the sample",
        |o| Value::Real(o.spilled_fraction)
    ),
    output!(
        "cone_lift_fraction",
        30,
        Real,
        Continuous,
        "",
        "How far the cone has risen, as a fraction of its height (1: clear)",
        |o| Value::Real(o.cone_lift_fraction)
    ),
];

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_tables_are_consistent() {
        let problems = crate::apparatus::table::check_tables(SETTINGS, OUTPUTS, &[]);
        assert!(problems.is_empty(), "{problems:?}");
    }

    #[test]
    fn every_setting_reads_back_what_it_wrote() {
        let mut c = SlumpConfig::default();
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
        assert_eq!(c, SlumpConfig::default());
    }
}
