//! The L-box configuration as self-contained bytes (see [`crate::persist`]).

use crate::lbox::config::LboxConfig;
use crate::lbox::gate::LiftProfile;
use crate::lbox::geometry::{BarLayout, LboxGeometry};
use crate::persist::{Reader, Writer};
use crate::{Error, Result};

/// The configuration as bytes.
pub fn config_to_bytes(c: &LboxConfig) -> Vec<u8> {
    let mut w = Writer::default();
    let g = &c.geometry;
    for v in [
        g.hopper_length,
        g.width,
        g.hopper_height,
        g.channel_length,
        g.channel_height,
        g.fill_height,
        g.bar_diameter,
        g.bar_x,
        g.bar_clear_gap,
        c.yield_stress,
        c.plastic_viscosity,
        c.density,
        c.regularisation,
        c.gate_lift_time,
        c.wall_friction,
        c.spacing,
        c.end_time,
        c.wall_slip_yield_stress.unwrap_or(f64::NAN),
    ] {
        w.f64(v);
    }
    w.u8(g.bars.count() as u8);
    w.u8(matches!(c.gate_profile, LiftProfile::Smooth) as u8);
    w.u8(c.dimension as u8);
    w.u8(c.aggregates as u8);
    w.u8(c.stop_when_at_rest as u8);
    w.u64(c.seed);
    w.u64(c.max_particles as u64);
    w.0
}

/// A flag byte, which must be 0 or 1: any other value is corruption, not "false".
fn flag(r: &mut Reader, name: &str) -> Result<bool> {
    match r.u8()? {
        0 => Ok(false),
        1 => Ok(true),
        b => Err(Error::InvalidArgument(format!("configuration flag {name} is {b}, not 0 or 1"))),
    }
}

/// The configuration back from [`config_to_bytes`], validated.
pub fn config_from_bytes(bytes: &[u8]) -> Result<LboxConfig> {
    let mut r = Reader::new(bytes);
    let mut f = [0.0; 18];
    for v in f.iter_mut() {
        *v = r.f64()?;
    }
    let bars = BarLayout::from_count(r.u8()? as i64)?;
    let gate_profile =
        if flag(&mut r, "gate_profile")? { LiftProfile::Smooth } else { LiftProfile::Linear };
    let dimension = r.u8()? as u32;
    let aggregates = flag(&mut r, "aggregates")?;
    let stop_when_at_rest = flag(&mut r, "stop_when_at_rest")?;
    let seed = r.u64()?;
    let max_particles = usize::try_from(r.u64()?)
        .map_err(|_| Error::InvalidArgument("max_particles does not fit this machine".into()))?;
    if !r.is_done() {
        return Err(Error::InvalidArgument("configuration bytes have trailing data".into()));
    }
    let config = LboxConfig {
        geometry: LboxGeometry {
            hopper_length: f[0],
            width: f[1],
            hopper_height: f[2],
            channel_length: f[3],
            channel_height: f[4],
            fill_height: f[5],
            bars,
            bar_diameter: f[6],
            bar_x: f[7],
            bar_clear_gap: f[8],
        },
        yield_stress: f[9],
        plastic_viscosity: f[10],
        density: f[11],
        regularisation: f[12],
        gate_lift_time: f[13],
        gate_profile,
        wall_friction: f[14],
        wall_slip_yield_stress: (!f[17].is_nan()).then_some(f[17]),
        spacing: f[15],
        dimension,
        aggregates,
        seed,
        end_time: f[16],
        stop_when_at_rest,
        max_particles,
    };
    config.validate()?;
    Ok(config)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_configuration_round_trips_and_truncation_is_an_error() {
        let c = LboxConfig { yield_stress: 42.0, seed: 99, aggregates: true, ..Default::default() };
        assert_eq!(config_from_bytes(&config_to_bytes(&c)).unwrap(), c);
        let c = LboxConfig { wall_slip_yield_stress: Some(7.5), ..c };
        let bytes = config_to_bytes(&c);
        assert_eq!(config_from_bytes(&bytes).unwrap(), c);
        assert!(config_from_bytes(&bytes[..bytes.len() - 1]).is_err());
        let mut extra = bytes.clone();
        extra.push(0);
        assert!(config_from_bytes(&extra).is_err());
    }
}
