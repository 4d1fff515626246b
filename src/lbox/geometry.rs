//! L-box apparatus geometry (lbox.md "Geometry"; thesis §2.10.2.2, Fig. 7.1).
//!
//! Coordinates: x along the channel with x = 0 the gate plane (downstream face of the hopper),
//! y across from one side wall, z up from the floor. All lengths in metres.

use crate::error::check;
use crate::{Error, Result};

/// The bar obstacle behind the gate: smooth vertical steel rods from floor to channel top.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum BarLayout {
    /// No bars (filling ability only).
    None,
    /// Two 12 mm bars with a 59 mm clear gap between them (centres y = 64.5, 135.5 mm).
    Two,
    /// Three 12 mm bars with 41 mm clear gaps (centres y = 47, 100, 153 mm).
    Three,
}

impl BarLayout {
    /// Number of bars.
    pub fn count(self) -> usize {
        match self {
            BarLayout::None => 0,
            BarLayout::Two => 2,
            BarLayout::Three => 3,
        }
    }

    /// The layout with `n` bars (0, 2 or 3).
    pub fn from_count(n: i64) -> Result<Self> {
        match n {
            0 => Ok(BarLayout::None),
            2 => Ok(BarLayout::Two),
            3 => Ok(BarLayout::Three),
            _ => Err(Error::InvalidArgument(format!("bars must be 0, 2 or 3, got {n}"))),
        }
    }

    /// Clear gap between neighbouring bars of the standard apparatus (EN 12350-10), m.
    pub fn standard_clear_gap(self) -> f64 {
        match self {
            BarLayout::None => 0.0,
            BarLayout::Two => 0.059,
            BarLayout::Three => 0.041,
        }
    }
}

/// Inner dimensions of the L-box (defaults of lbox.md), in metres.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct LboxGeometry {
    /// Hopper length along x (it occupies x in [-hopper_length, 0]).
    pub hopper_length: f64,
    /// Inner width (y) of hopper and channel.
    pub width: f64,
    /// Hopper height (the fill height may be lower).
    pub hopper_height: f64,
    /// Channel length from the gate to the end wall.
    pub channel_length: f64,
    /// Channel height; also the height of the gate opening.
    pub channel_height: f64,
    /// Height of the concrete in the hopper before release (0.6 m: 12.0 litres).
    pub fill_height: f64,
    /// Bar layout.
    pub bars: BarLayout,
    /// Bar diameter (12 mm).
    pub bar_diameter: f64,
    /// x of the bar centres (25 mm behind the gate).
    pub bar_x: f64,
    /// Clear gap between neighbouring bars; the layout is centred across the width.
    pub bar_clear_gap: f64,
}

impl Default for LboxGeometry {
    fn default() -> Self {
        LboxGeometry {
            hopper_length: 0.100,
            width: 0.200,
            hopper_height: 0.600,
            channel_length: 0.600,
            channel_height: 0.150,
            fill_height: 0.600,
            bars: BarLayout::Two,
            bar_diameter: 0.012,
            bar_x: 0.025,
            bar_clear_gap: BarLayout::Two.standard_clear_gap(),
        }
    }
}

impl LboxGeometry {
    /// The standard apparatus with the given bar layout and its standard clear gap.
    pub fn with_bars(bars: BarLayout) -> Self {
        LboxGeometry { bars, bar_clear_gap: bars.standard_clear_gap(), ..Self::default() }
    }

    /// Checks that every dimension is physical and that the bars fit in the channel.
    pub fn validate(&self) -> Result<()> {
        check::positive("hopper_length", self.hopper_length)?;
        check::positive("width", self.width)?;
        check::positive("hopper_height", self.hopper_height)?;
        check::positive("channel_length", self.channel_length)?;
        check::positive("channel_height", self.channel_height)?;
        check::positive("fill_height", self.fill_height)?;
        if self.fill_height > self.hopper_height {
            return Err(Error::InvalidArgument(format!(
                "fill_height {} m exceeds the hopper height {} m",
                self.fill_height, self.hopper_height
            )));
        }
        if self.channel_height > self.hopper_height {
            return Err(Error::InvalidArgument("channel_height exceeds hopper_height".into()));
        }
        if self.bars != BarLayout::None {
            check::positive("bar_diameter", self.bar_diameter)?;
            check::non_negative("bar_clear_gap", self.bar_clear_gap)?;
            check::finite("bar_x", self.bar_x)?;
            let r = 0.5 * self.bar_diameter;
            if self.bar_x - r < 0.0 || self.bar_x + r > self.channel_length {
                return Err(Error::InvalidArgument(format!(
                    "bars at x = {} m do not fit in the channel",
                    self.bar_x
                )));
            }
            let centres = self.bar_centres_y();
            if centres.first().is_some_and(|&y| y - r <= 0.0)
                || centres.last().is_some_and(|&y| y + r >= self.width)
            {
                return Err(Error::InvalidArgument(
                    "bars with this clear gap do not fit across the width".into(),
                ));
            }
        }
        Ok(())
    }

    /// Concrete volume in the hopper before release, m^3 (12.0 litres by default).
    pub fn fill_volume(&self) -> f64 {
        self.hopper_length * self.width * self.fill_height
    }

    /// y of the bar centres: the layout is symmetric about the mid-width, with `bar_clear_gap`
    /// between neighbouring bars (two bars: 64.5 and 135.5 mm; three: 47, 100, 153 mm).
    pub fn bar_centres_y(&self) -> Vec<f64> {
        let n = self.bars.count();
        let pitch = self.bar_clear_gap + self.bar_diameter;
        let mid = 0.5 * self.width;
        (0..n).map(|k| mid + (k as f64 - 0.5 * (n as f64 - 1.0)) * pitch).collect()
    }

    /// Whether the configuration is mirror-symmetric about the plane y = width/2, so a
    /// half-width domain with a symmetry plane gives the same answer (all standard layouts are).
    pub fn is_symmetric(&self) -> bool {
        let centres = self.bar_centres_y();
        centres.iter().zip(centres.iter().rev()).all(|(a, b)| (a + b - self.width).abs() < 1e-12)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn standard_bar_centres_match_lbox_spec() {
        let two = LboxGeometry::with_bars(BarLayout::Two).bar_centres_y();
        assert!((two[0] - 0.0645).abs() < 1e-12 && (two[1] - 0.1355).abs() < 1e-12);
        let three = LboxGeometry::with_bars(BarLayout::Three).bar_centres_y();
        for (y, want) in three.iter().zip([0.047, 0.100, 0.153]) {
            assert!((y - want).abs() < 1e-12, "{y} vs {want}");
        }
        assert!(LboxGeometry::with_bars(BarLayout::None).bar_centres_y().is_empty());
    }

    #[test]
    fn default_fill_is_twelve_litres() {
        assert!((LboxGeometry::default().fill_volume() - 0.012).abs() < 1e-15);
    }

    #[test]
    fn invalid_geometry_is_refused_with_the_field_named() {
        let g = LboxGeometry { fill_height: 0.7, ..Default::default() };
        assert!(
            matches!(g.validate(), Err(Error::InvalidArgument(m)) if m.contains("fill_height"))
        );
        let g = LboxGeometry { bar_clear_gap: 0.2, ..Default::default() };
        assert!(g.validate().is_err());
        let g = LboxGeometry { width: f64::NAN, ..Default::default() };
        assert!(g.validate().is_err());
        assert!(LboxGeometry::default().validate().is_ok());
        assert!(LboxGeometry::with_bars(BarLayout::Three).validate().is_ok());
    }

    #[test]
    fn standard_layouts_are_symmetric() {
        for bars in [BarLayout::None, BarLayout::Two, BarLayout::Three] {
            assert!(LboxGeometry::with_bars(bars).is_symmetric());
        }
    }
}
