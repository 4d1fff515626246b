//! When has the flow stopped? (lbox.md "flow_stopped")
//!
//! A regularised Bingham fluid (Eq. 3.5) never stops exactly: in the plug its viscosity is
//! large but finite, so it creeps. The test's H1, H2 are read "after the flow has stopped", so
//! the definition must not depend on waiting forever. We call the flow stopped once the gate is
//! fully open and, for a whole `hold_time`, the three things the test reads (the flow front,
//! H1 and H2) each stay within `level_tolerance` of their values at the start of that window.
//! With the defaults (1 mm over 0.25 s) nothing a person with a ruler reads changes any more,
//! and each level moves at under 4 mm/s.
//!
//! An earlier form asked for an rms particle speed below 2 mm/s. At the spacings we run
//! (6-17 mm) the particle noise of a settled L-box keeps the rms at 1-4 cm/s for seconds
//! after the levels have frozen, so rest was never declared and every run went to its end
//! time. The levels are what the test reports, so they are what must have stopped.

use crate::Result;
use crate::error::check;

/// Detects rest from the time series of the measured levels (front, H1, H2).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct StopDetector {
    /// Largest change of front, H1 or H2 over the hold time that still counts as rest, m.
    pub level_tolerance: f64,
    /// How long the levels must hold, s.
    pub hold_time: f64,
    calm_since: Option<(f64, [f64; 3])>,
    stopped_at: Option<f64>,
}

impl StopDetector {
    /// A detector with the given tolerance (m) and hold time (s).
    pub fn new(level_tolerance: f64, hold_time: f64) -> Result<Self> {
        check::positive("level_tolerance", level_tolerance)?;
        check::positive("hold_time", hold_time)?;
        Ok(StopDetector { level_tolerance, hold_time, calm_since: None, stopped_at: None })
    }

    /// Feeds one observation of `[front, h1, h2]` (m) at time `t`; `gate_open` says whether
    /// the gate has finished rising (before that a level concrete is held, not at rest).
    /// Returns whether the flow has (by now) stopped.
    pub fn observe(&mut self, t: f64, levels: [f64; 3], gate_open: bool) -> bool {
        if self.stopped_at.is_some() {
            return true;
        }
        if !gate_open {
            self.calm_since = None;
            return false;
        }
        let (t0, start) = *self.calm_since.get_or_insert((t, levels));
        if levels.iter().zip(start).any(|(now, then)| (now - then).abs() > self.level_tolerance) {
            self.calm_since = Some((t, levels));
            return false;
        }
        if t - t0 >= self.hold_time {
            self.stopped_at = Some(t);
        }
        self.stopped_at.is_some()
    }

    /// Forgets a declared rest (the inputs changed, so the flow may start again).
    pub fn rearm(&mut self) {
        self.calm_since = None;
        self.stopped_at = None;
    }

    /// Whether the fields are those of a detector (a restored one is checked).
    pub fn is_valid(&self) -> bool {
        let finite = |v: f64| v.is_finite();
        finite(self.level_tolerance)
            && self.level_tolerance > 0.0
            && finite(self.hold_time)
            && self.hold_time > 0.0
            && self
                .calm_since
                .is_none_or(|(t, levels)| finite(t) && levels.iter().all(|v| finite(*v)))
            && self.stopped_at.is_none_or(finite)
    }

    /// The time at which rest was declared, if it has been.
    pub fn stopped_at(&self) -> Option<f64> {
        self.stopped_at
    }
}

impl Default for StopDetector {
    fn default() -> Self {
        StopDetector::new(0.001, 0.25).expect("defaults are valid")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn settling_levels_are_declared_stopped_after_the_hold_time() {
        let mut d = StopDetector::default();
        let mut stopped_at = None;
        for i in 0..800 {
            let t = i as f64 * 0.005;
            // H1 falls from 0.6 m to 0.08 m, H2 rises to 0.07 m, with 0.3 mm of noise.
            let decay = (-3.0 * t).exp();
            let noise = 3e-4 * (37.0 * t).sin();
            let levels = [0.6 * (1.0 - decay), 0.08 + 0.52 * decay + noise, 0.07 * (1.0 - decay)];
            if d.observe(t, levels, t >= 0.5) && stopped_at.is_none() {
                stopped_at = Some(t);
            }
        }
        let t = stopped_at.expect("stops");
        // H1 moves fastest: 1.56 e^(-3t) m/s, under 1 mm per 0.25 s (4 mm/s, less the noise)
        // from t0 ~ ln(1.56 / 0.0028) / 3 = 2.1 s; rest is declared within two windows after.
        let t0 = (1.56f64 / 0.0028).ln() / 3.0;
        assert!(t >= t0 - 0.3 && t <= t0 + 0.6, "stopped at {t}, t0 = {t0}");
    }

    #[test]
    fn a_creeping_front_is_not_rest() {
        let mut d = StopDetector::default();
        for i in 0..600 {
            let t = i as f64 * 0.005;
            // Levels steady, but the front creeps at 5 mm/s.
            assert!(!d.observe(t, [0.3 + 0.005 * t, 0.1, 0.0], true));
        }
    }

    #[test]
    fn a_held_column_behind_the_closed_gate_is_not_rest() {
        let mut d = StopDetector::default();
        for i in 0..200 {
            let t = i as f64 * 0.005;
            assert!(!d.observe(t, [0.0, 0.6, 0.0], false));
        }
        // Once the gate is open the same levels count, from then on.
        for i in 200..400 {
            d.observe(i as f64 * 0.005, [0.0, 0.6, 0.0], true);
        }
        let t = d.stopped_at().expect("rest once the gate is open");
        assert!((t - 1.25).abs() < 1e-9, "stopped at {t}");
    }
}
