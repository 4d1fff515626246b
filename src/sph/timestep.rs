//! The adaptive time step (thesis §3.8.3, Eq. 3.26).
//!
//! Eq. 3.26 limits the step by the CFL condition `alpha_1 r0 / v_max` and by the viscous
//! diffusion limit `alpha_2 r0^2 rho / mu`. The second limit belongs to an explicit viscous
//! update; with the regularised Bingham viscosity `eta + m tau_y` of Eq. 3.5 it would force
//! steps of order 1e-9 s. The viscous term is integrated implicitly here (`viscosity`), so
//! only limits of the explicit parts remain: the CFL condition on the particle and wall speeds
//! and the force condition `dt <= c_f sqrt(h / |a|)` (Monaghan 1992), which bounds how far a
//! particle can move under its acceleration within one step relative to the kernel size.
//! Here `|a| = |g|`, the one explicit force: the viscous and pressure accelerations are
//! implicit in the projection (the incremental `-grad p_n / rho` of the predictor is taken
//! back out before the pressure solve), and the velocity they give a particle is what the
//! CFL condition of the next step is taken on. Monaghan's form with the largest particle
//! acceleration of an explicit (weakly compressible) scheme would instead let one pressure
//! spike at an impact cut the following step for no stability gain.
//!
//! The CFL condition exists so that interacting particles do not overtake each other within a
//! step. A fluid particle with no neighbour (fluid or wall) within the kernel support `s`
//! interacts with nothing: it has no pressure gradient and no viscous force, so its step is
//! exact free flight whatever its length. What still limits it is that it must not land too
//! close to another particle. At the step's start every other particle is at least `s` away;
//! an interacting one moves at most `cfl r0`, a free one at most `d`; so after the step the
//! gap is at least `s - d - max(d, cfl r0)`, and keeping it at least `r0` (the spacing)
//! needs `d <= s - (1 + cfl) r0` and `d <= (s - r0) / 2`. With `h/r0 = 1.3` (`s = 2.6 r0`)
//! that is `d = 0.8 r0` against the CFL's `0.25 r0`; the limit never goes below the CFL's.
//! A particle whose only neighbours are wall particles flies freely along the walls as well:
//! the kernel sums of a wall do not change as the particle slides along its surface, so only
//! its speed across the walls (the largest approach to any wall particle's surface: on one
//! flat wall its speed across it, in the edge of two walls its speed across either) needs
//! the CFL condition. This matters after a splash: in the DFSPH
//! reference scene the water thrown up a corner at 11 m/s skates up the side wall alone for
//! 0.3 s and otherwise sets every step (docs/BENCHMARKS.md). A viscous particle alone on a
//! wall is braked by it, and that braking needs the CFL step; so only a water-like particle
//! (viscous number `mu dt / (rho r0^2)` below 1e-3 at its CFL step) qualifies.
//! The particle's acceleration by gravity within the step adds `|g| dt^2`, which the force
//! condition keeps below `c_f^2 h`, a few per cent of `r0`.

/// Time-step inputs.
#[derive(Debug, Clone, Copy)]
pub struct Limits {
    /// CFL number alpha_1.
    pub cfl: f64,
    /// Body-force number c_f.
    pub force_number: f64,
    /// Upper bound (s).
    pub max_dt: f64,
}

/// The fastest particles of a step (m/s).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Speeds {
    /// Of particles with a fluid neighbour within the support, of every particle that is not
    /// water-like, of moving walls, and, across the walls, of a particle whose only
    /// neighbours are wall particles.
    pub interacting: f64,
    /// Of water-like fluid particles in free flight: no neighbour within the support, or
    /// only wall particles.
    pub free: f64,
}

/// `dt = min(cfl r0 / v_interacting, d / v_free, c_f sqrt(h / |g|), max_dt)`, with `d` the
/// free-flight distance of the module documentation.
pub fn choose(
    limits: &Limits,
    spacing: f64,
    h: f64,
    support: f64,
    speeds: Speeds,
    gravity: f64,
) -> f64 {
    let mut dt = limits.max_dt;
    if speeds.interacting > 0.0 {
        dt = dt.min(limits.cfl * spacing / speeds.interacting);
    }
    if speeds.free > 0.0 {
        dt = dt.min(free_flight_distance(limits.cfl, spacing, support) / speeds.free);
    }
    if gravity > 0.0 {
        dt = dt.min(limits.force_number * (h / gravity).sqrt());
    }
    dt
}

/// How far a particle with no neighbour within `support` may fly in one step: the most that
/// keeps it at least `spacing` from every other particle, never less than the CFL distance.
pub fn free_flight_distance(cfl: f64, spacing: f64, support: f64) -> f64 {
    let cfl_distance = cfl * spacing;
    let gap = (support - spacing - cfl_distance).min(0.5 * (support - spacing));
    gap.max(cfl_distance)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_smallest_limit_wins() {
        let limits = Limits { cfl: 0.25, force_number: 0.25, max_dt: 1.0 };
        let s = 0.03;
        let moving = |v: f64| Speeds { interacting: v, free: 0.0 };
        assert!((choose(&limits, 0.01, 0.015, s, moving(2.0), 9.81) - 0.00125).abs() < 1e-15);
        let still = choose(&limits, 0.01, 0.015, s, moving(0.0), 9.81);
        assert!((still - 0.25 * (0.015f64 / 9.81).sqrt()).abs() < 1e-15);
        assert_eq!(choose(&limits, 0.01, 0.015, s, moving(0.0), 0.0), 1.0);
        // A free particle 4x faster than the fastest interacting one: s = 3 r0 allows it
        // min(3 - 1.25, 1) r0 = r0 a step, so it binds at 4 * 0.25 r0 = r0 exactly.
        let spray = Speeds { interacting: 2.0, free: 8.0 };
        assert!((choose(&limits, 0.01, 0.015, s, spray, 0.0) - 0.00125).abs() < 1e-15);
        let faster = Speeds { interacting: 2.0, free: 16.0 };
        assert!((choose(&limits, 0.01, 0.015, s, faster, 0.0) - 0.000625).abs() < 1e-15);
    }

    /// Two free particles `s` apart flying at each other, each `d`, end at least `r0` apart;
    /// a free one and an interacting one likewise; and a support too small to leave room
    /// falls back to the CFL distance.
    #[test]
    fn free_flight_keeps_particles_a_spacing_apart() {
        for (cfl, r0, s) in [(0.25, 1.0, 2.6), (0.25, 1.0, 2.0), (0.5, 1.0, 2.6), (1.0, 1.0, 2.6)] {
            let d = free_flight_distance(cfl, r0, s);
            assert!(d >= cfl * r0 - 1e-15);
            if d > cfl * r0 {
                assert!(s - 2.0 * d >= r0 - 1e-12, "{cfl} {s}: two free");
                assert!(s - d - cfl * r0 >= r0 - 1e-12, "{cfl} {s}: free and interacting");
            }
        }
        assert!((free_flight_distance(0.25, 1.0, 2.6) - 0.8).abs() < 1e-12);
        assert!((free_flight_distance(0.25, 1.0, 2.0) - 0.5).abs() < 1e-12);
        assert_eq!(free_flight_distance(1.0, 1.0, 2.6), 1.0);
    }
}
