//! Constitutive laws of the mix: Newtonian, Bingham with the Papanastasiou regularisation
//! (thesis Eq. 3.5) and Herschel-Bulkley (Eq. 3.3, regularised the same way).
//!
//! The SPH momentum equation needs an effective viscosity `mu(gamma_dot) = tau / gamma_dot`.
//! Eq. 3.5, `tau = eta gamma_dot + tau_y (1 - exp(-m gamma_dot))`, gives
//! `mu = eta + tau_y (1 - exp(-m gamma_dot)) / gamma_dot`, which tends to the finite value
//! `eta + m tau_y` as `gamma_dot -> 0` (the "plug" viscosity) and to `eta + tau_y / gamma_dot`
//! (exact Bingham, Eq. 3.1) when `m gamma_dot >> 1`. The caption of the thesis's Fig. 3.1
//! calls the continuous function "(3.3)"; it means Eq. 3.5.
//! Herschel-Bulkley (Eq. 3.3, `tau = tau_y + K gamma_dot^n`) is regularised identically:
//! `mu = K gamma_dot^(n-1) + tau_y (1 - exp(-m gamma_dot)) / gamma_dot`, with `gamma_dot`
//! floored at `min_shear_rate` for the power-law part so that `n < 1` stays finite.
//! `gamma_dot` is the magnitude `sqrt(2 D:D)` of the strain-rate tensor `D`.

use crate::error::check;
use crate::{Error, Result};

/// A constitutive law. All viscosities in Pa s, stresses in Pa, `m` in s.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Rheology {
    /// `tau = mu gamma_dot`.
    Newtonian {
        /// Dynamic viscosity (Pa s).
        viscosity: f64,
    },
    /// Bingham (Eq. 3.1-3.2) regularised by Papanastasiou (Eq. 3.5).
    Bingham {
        /// Plastic viscosity eta (Pa s).
        plastic_viscosity: f64,
        /// Yield stress tau_y (Pa).
        yield_stress: f64,
        /// Papanastasiou exponent m (s); the plug viscosity is `eta + m tau_y`.
        regularisation: f64,
    },
    /// Herschel-Bulkley (Eq. 3.3) regularised like Eq. 3.5.
    HerschelBulkley {
        /// Consistency K (Pa s^n).
        consistency: f64,
        /// Flow index n (-): < 1 shear thinning, > 1 shear thickening.
        flow_index: f64,
        /// Yield stress tau_y (Pa).
        yield_stress: f64,
        /// Papanastasiou exponent m (s).
        regularisation: f64,
        /// Floor of the shear rate in the power-law term (1/s).
        min_shear_rate: f64,
    },
}

impl Rheology {
    /// Bingham fluid with Papanastasiou exponent `m` (s).
    pub fn bingham(plastic_viscosity: f64, yield_stress: f64, m: f64) -> Self {
        Rheology::Bingham { plastic_viscosity, yield_stress, regularisation: m }
    }

    /// Checks every parameter (finite, non-negative, a positive viscosity somewhere).
    pub fn validate(&self) -> Result<()> {
        match *self {
            Rheology::Newtonian { viscosity } => {
                check::positive("viscosity", viscosity)?;
            }
            Rheology::Bingham { plastic_viscosity, yield_stress, regularisation } => {
                check::positive("plastic viscosity", plastic_viscosity)?;
                check::non_negative("yield stress", yield_stress)?;
                check::positive("Papanastasiou exponent m", regularisation)?;
            }
            Rheology::HerschelBulkley {
                consistency,
                flow_index,
                yield_stress,
                regularisation,
                min_shear_rate,
            } => {
                check::positive("consistency", consistency)?;
                check::positive("flow index", flow_index)?;
                check::non_negative("yield stress", yield_stress)?;
                check::positive("Papanastasiou exponent m", regularisation)?;
                check::positive("minimum shear rate", min_shear_rate)?;
                if flow_index > 3.0 {
                    return Err(Error::OutOfRange(format!(
                        "flow index n = {flow_index} is outside [0, 3]"
                    )));
                }
            }
        }
        Ok(())
    }

    /// Effective viscosity `mu = tau(gamma_dot) / gamma_dot` (Pa s) at shear rate
    /// `gamma_dot >= 0` (1/s).
    pub fn effective_viscosity(&self, shear_rate: f64) -> f64 {
        let gamma = shear_rate.max(0.0);
        match *self {
            Rheology::Newtonian { viscosity } => viscosity,
            Rheology::Bingham { plastic_viscosity, yield_stress, regularisation } => {
                plastic_viscosity + yield_stress * regularised_inverse(regularisation, gamma)
            }
            Rheology::HerschelBulkley {
                consistency,
                flow_index,
                yield_stress,
                regularisation,
                min_shear_rate,
            } => {
                consistency * gamma.max(min_shear_rate).powf(flow_index - 1.0)
                    + yield_stress * regularised_inverse(regularisation, gamma)
            }
        }
    }

    /// The viscosity (Pa s) when it does not depend on the shear rate: Newtonian, or a law
    /// with no yield stress and `n = 1`. The step then skips the strain rates, which cost a
    /// velocity gradient per particle (measured 8 % of a water step in 3D).
    pub fn constant_viscosity(&self) -> Option<f64> {
        match *self {
            Rheology::Newtonian { viscosity } => Some(viscosity),
            Rheology::Bingham { plastic_viscosity, yield_stress: 0.0, .. } => {
                Some(plastic_viscosity)
            }
            Rheology::HerschelBulkley { consistency, flow_index, yield_stress, .. }
                if yield_stress == 0.0 && flow_index == 1.0 =>
            {
                Some(consistency)
            }
            _ => None,
        }
    }

    /// Shear stress `tau(gamma_dot)` (Pa).
    pub fn shear_stress(&self, shear_rate: f64) -> f64 {
        self.effective_viscosity(shear_rate) * shear_rate.max(0.0)
    }

    /// The largest effective viscosity this law can produce (Pa s): the plug value.
    pub fn max_viscosity(&self) -> f64 {
        self.effective_viscosity(0.0)
    }

    /// The yield stress (0 for a Newtonian fluid).
    pub fn yield_stress(&self) -> f64 {
        match *self {
            Rheology::Newtonian { .. } => 0.0,
            Rheology::Bingham { yield_stress, .. }
            | Rheology::HerschelBulkley { yield_stress, .. } => yield_stress,
        }
    }
}

/// `(1 - exp(-m g)) / g`, continuous at `g = 0` (value `m`), without cancellation.
fn regularised_inverse(m: f64, gamma: f64) -> f64 {
    let x = m * gamma;
    if x < 1e-8 { m * (1.0 - 0.5 * x) } else { -(-x).exp_m1() / gamma }
}

#[cfg(test)]
mod tests {

    #[test]
    fn a_constant_viscosity_is_the_effective_viscosity_at_every_shear_rate() {
        let laws = [
            Rheology::Newtonian { viscosity: 1e-3 },
            Rheology::bingham(9.0, 0.0, 1000.0),
            Rheology::HerschelBulkley {
                consistency: 4.0,
                flow_index: 1.0,
                yield_stress: 0.0,
                regularisation: 1000.0,
                min_shear_rate: 1e-3,
            },
        ];
        for law in laws {
            let mu = law.constant_viscosity().expect("constant");
            for gamma in [0.0, 1e-6, 0.3, 10.0, 1e4] {
                assert_eq!(law.effective_viscosity(gamma).to_bits(), mu.to_bits(), "{law:?}");
            }
        }
        assert_eq!(Rheology::bingham(9.0, 30.0, 1000.0).constant_viscosity(), None);
    }

    use super::*;

    #[test]
    fn papanastasiou_tends_to_bingham_at_large_m() {
        // Eq. 3.5 against Eq. 3.1 at gamma_dot = 1/s: the gap is tau_y exp(-m).
        let exact = 10.0 + 200.0;
        for (m, tol) in [(10.0, 1e-2), (100.0, 1e-12), (5000.0, 1e-12)] {
            let tau = Rheology::bingham(10.0, 200.0, m).shear_stress(1.0);
            assert!((tau - exact).abs() / exact < tol, "m={m}: {tau}");
        }
    }

    #[test]
    fn plug_viscosity_is_eta_plus_m_tau_y() {
        let law = Rheology::bingham(5.0, 180.0, 1000.0);
        assert!((law.effective_viscosity(0.0) - (5.0 + 180.0e3)).abs() < 1e-6);
        // Continuity across the series branch.
        let a = law.effective_viscosity(0.99e-11);
        let b = law.effective_viscosity(1.01e-11);
        assert!((a - b).abs() / a < 1e-9);
    }

    #[test]
    fn herschel_bulkley_with_n_one_is_bingham() {
        let hb = Rheology::HerschelBulkley {
            consistency: 7.0,
            flow_index: 1.0,
            yield_stress: 50.0,
            regularisation: 300.0,
            min_shear_rate: 1e-6,
        };
        let b = Rheology::bingham(7.0, 50.0, 300.0);
        for g in [0.0, 1e-3, 0.1, 3.0, 100.0] {
            assert!((hb.effective_viscosity(g) - b.effective_viscosity(g)).abs() < 1e-9);
        }
        // Shear thinning: stress grows like gamma^n at high rates.
        let thin = Rheology::HerschelBulkley {
            consistency: 2.0,
            flow_index: 0.5,
            yield_stress: 0.0,
            regularisation: 1.0,
            min_shear_rate: 1e-6,
        };
        assert!((thin.shear_stress(100.0) - 2.0 * 10.0).abs() < 1e-9);
    }

    #[test]
    fn invalid_parameters_are_refused() {
        assert!(Rheology::Newtonian { viscosity: 0.0 }.validate().is_err());
        assert!(Rheology::bingham(1.0, -1.0, 100.0).validate().is_err());
        assert!(Rheology::bingham(1.0, 1.0, f64::NAN).validate().is_err());
        assert!(Rheology::bingham(1.0, 0.0, 100.0).validate().is_ok());
    }
}
