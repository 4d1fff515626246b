//! Motion of the L-box gate (lbox.md "Gate").
//!
//! The gate is a plate in the plane x = 0 closing the opening z in [0, channel_height]. It
//! starts to rise at t = 0 (the lab starts the clock there too) and its lower edge reaches the
//! top of the opening at t = `lift_time`. The thesis released the mix instantaneously; its
//! simulated t200/t400 came out 21-55 % short of the measurements (Table 7.4), which it blames
//! on the manual lift. Modelling the lift is the remedy.

use crate::Result;
use crate::error::check;
use crate::lbox::config::MIN_GATE_LIFT_TIME;

/// Shape of the lift: how the lower edge height grows with time.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum LiftProfile {
    /// Constant speed: z(t) = H t / T.
    Linear,
    /// Smoothstep z(t) = H (3 s^2 - 2 s^3), s = t / T: a hand accelerating and decelerating,
    /// with zero speed at both ends (no velocity jump for the boundary particles).
    Smooth,
}

/// Prescribed motion of the gate's lower edge.
///
/// The lift runs from height `start_height` at `start_time` to `opening_height` at
/// `lift_time`; a fresh gate starts from the floor at t = 0. [`GateMotion::retimed`] changes
/// the lift time of a gate already moving (an FMU input changed mid-lift): it continues from
/// where it is, never moving down.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GateMotion {
    /// Time at which the lower edge reaches the top of the opening, s (0: instantaneous).
    pub lift_time: f64,
    /// Height of the opening the gate clears, m.
    pub opening_height: f64,
    /// Lift profile.
    pub profile: LiftProfile,
    /// When the current lift segment started, s.
    pub start_time: f64,
    /// Edge height at `start_time`, m.
    pub start_height: f64,
}

impl GateMotion {
    /// A gate over an opening of `opening_height`, lifted in `lift_time` seconds.
    pub fn new(lift_time: f64, opening_height: f64, profile: LiftProfile) -> Result<Self> {
        check::non_negative("gate_lift_time", lift_time)?;
        check::positive("opening_height", opening_height)?;
        Ok(GateMotion { lift_time, opening_height, profile, start_time: 0.0, start_height: 0.0 })
    }

    /// The same gate with a new lift time from `now` on: it continues from its current height
    /// and reaches the top at `new_lift_time`. A lift time of 0 opens it at once. Otherwise it
    /// never rises faster than a whole lift of [`MIN_GATE_LIFT_TIME`] would (a lift time that
    /// has passed, or nearly, would fling the concrete as too short a lift does).
    pub fn retimed(&self, now: f64, new_lift_time: f64) -> Result<Self> {
        check::non_negative("gate_lift_time", new_lift_time)?;
        check::finite("time", now)?;
        let remaining = 1.0 - self.edge_height(now) / self.opening_height;
        let lift_time = if new_lift_time == 0.0 {
            now
        } else {
            new_lift_time.max(now + MIN_GATE_LIFT_TIME * remaining)
        };
        Ok(GateMotion { lift_time, start_time: now, start_height: self.edge_height(now), ..*self })
    }

    fn duration(&self) -> f64 {
        self.lift_time - self.start_time
    }

    fn progress(&self, t: f64) -> f64 {
        if self.duration() <= 0.0 {
            return if t >= self.start_time { 1.0 } else { 0.0 };
        }
        ((t - self.start_time) / self.duration()).clamp(0.0, 1.0)
    }

    /// Height of the lower edge above the floor at time `t`, m.
    pub fn edge_height(&self, t: f64) -> f64 {
        if t < self.start_time {
            return self.start_height;
        }
        let s = self.progress(t);
        let shape = match self.profile {
            LiftProfile::Linear => s,
            LiftProfile::Smooth => s * s * (3.0 - 2.0 * s),
        };
        self.start_height + (self.opening_height - self.start_height) * shape
    }

    /// Upward speed of the gate at time `t`, m/s (0 outside the lift).
    pub fn speed(&self, t: f64) -> f64 {
        let duration = self.duration();
        if duration <= 0.0 || t < self.start_time || t > self.lift_time {
            return 0.0;
        }
        let s = (t - self.start_time) / duration;
        let rate = (self.opening_height - self.start_height) / duration;
        match self.profile {
            LiftProfile::Linear => rate,
            LiftProfile::Smooth => rate * 6.0 * s * (1.0 - s),
        }
    }

    /// Whether the gate has fully cleared the opening at time `t`.
    pub fn is_open(&self, t: f64) -> bool {
        self.progress(t) >= 1.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lift_reaches_the_top_at_lift_time() {
        for profile in [LiftProfile::Linear, LiftProfile::Smooth] {
            let g = GateMotion::new(0.5, 0.15, profile).unwrap();
            assert_eq!(g.edge_height(0.0), 0.0);
            assert!((g.edge_height(0.5) - 0.15).abs() < 1e-15);
            assert!((g.edge_height(0.25) - 0.075).abs() < 1e-15, "symmetric profiles halve");
            assert!(g.is_open(0.5) && !g.is_open(0.49));
        }
    }

    #[test]
    fn speed_is_the_derivative_of_height() {
        for profile in [LiftProfile::Linear, LiftProfile::Smooth] {
            let g = GateMotion::new(0.8, 0.15, profile).unwrap();
            for t in [0.1, 0.3, 0.55, 0.7] {
                let h = 1e-6;
                let fd = (g.edge_height(t + h) - g.edge_height(t - h)) / (2.0 * h);
                assert!((fd - g.speed(t)).abs() < 1e-6, "{profile:?} t={t}");
            }
        }
    }

    #[test]
    fn a_retimed_gate_continues_from_where_it_is() {
        let g = GateMotion::new(1.0, 0.15, LiftProfile::Linear).unwrap();
        let faster = g.retimed(0.5, 0.6).unwrap();
        assert!((faster.edge_height(0.5) - 0.075).abs() < 1e-15, "no jump");
        assert!((faster.edge_height(0.6) - 0.15).abs() < 1e-15);
        assert!((faster.speed(0.55) - 0.075 / 0.1).abs() < 1e-12);
        let late = g.retimed(0.5, 0.2).unwrap();
        assert!(!late.is_open(0.5), "a lift time already passed does not fling the gate up");
        let fastest = 0.15 / MIN_GATE_LIFT_TIME;
        assert!((late.speed(0.51) - fastest).abs() < 1e-9, "{} m/s", late.speed(0.51));
        assert!(late.is_open(0.5 + 0.5 * MIN_GATE_LIFT_TIME + 1e-12));
        assert!(g.retimed(0.5, 0.0).unwrap().is_open(0.5), "0 opens the gate at once");
        assert!(g.retimed(0.5, -1.0).is_err());
    }

    #[test]
    fn zero_lift_time_is_instantaneous_and_negative_is_refused() {
        let g = GateMotion::new(0.0, 0.15, LiftProfile::Linear).unwrap();
        assert!(g.is_open(0.0) && g.speed(0.0) == 0.0);
        assert!(GateMotion::new(-1.0, 0.15, LiftProfile::Linear).is_err());
        assert!(GateMotion::new(f64::NAN, 0.15, LiftProfile::Linear).is_err());
    }
}
