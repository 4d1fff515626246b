//! The two dimensions the engine runs in, as a type: a `Dimension` cannot hold 1 or 4, so the
//! check is made once, where a number from outside (C, FMI, the CLI) becomes one.

use crate::{Error, Result};
use serde::{Deserialize, Serialize};

/// 2: the vertical mid-plane slice of an apparatus; 3: the full apparatus.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(try_from = "u32", into = "u32")]
pub enum Dimension {
    /// The vertical mid-plane slice (x, z).
    Two,
    /// Full 3D.
    Three,
}

impl Dimension {
    /// 2 or 3.
    pub fn count(self) -> u32 {
        match self {
            Dimension::Two => 2,
            Dimension::Three => 3,
        }
    }

    /// The dimension `n`, or an error naming what exists; the one check every interface
    /// (C ABI, FMI, CLI, saved states) goes through.
    pub fn from_count(n: i64) -> Result<Self> {
        match n {
            2 => Ok(Dimension::Two),
            3 => Ok(Dimension::Three),
            _ => Err(Error::InvalidArgument(format!("dimension must be 2 or 3, got {n}"))),
        }
    }
}

impl TryFrom<u32> for Dimension {
    type Error = Error;
    fn try_from(n: u32) -> Result<Self> {
        Dimension::from_count(n as i64)
    }
}

impl From<Dimension> for u32 {
    fn from(d: Dimension) -> u32 {
        d.count()
    }
}

impl std::fmt::Display for Dimension {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}D", self.count())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn only_two_and_three_exist() {
        assert_eq!(Dimension::from_count(2).unwrap(), Dimension::Two);
        assert_eq!(Dimension::from_count(3).unwrap().count(), 3);
        for n in [-3, 0, 1, 4, i64::MAX] {
            assert!(Dimension::from_count(n).unwrap_err().to_string().contains("2 or 3"));
        }
    }
}
