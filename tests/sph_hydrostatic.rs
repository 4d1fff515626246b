//! A tank at rest (thesis §7.3 boundary conditions): after 1 s the pressure must be
//! hydrostatic, the fluid at rest and its volume unchanged, for water and for a fluid so
//! viscous that the implicit viscosity dominates every step.

use scc::sph::scene::{Fluid, cases};
use scc::sph::{Params, Rheology, Simulation};

/// Runs a tank `width` x `depth` of water for 1 s and returns (worst relative pressure error
/// below the surface layer, max speed / sqrt(g H), |volume error|).
fn tank<const D: usize>(width: f64, depth: f64, spacing: f64) -> (f64, f64, f64) {
    tank_of::<D>(width, depth, spacing, Fluid::water(), Params::default())
}

fn tank_of<const D: usize>(
    width: f64,
    depth: f64,
    spacing: f64,
    fluid: Fluid,
    params: Params<D>,
) -> (f64, f64, f64) {
    let scene = cases::hydrostatic_tank::<D>(width, depth, spacing, fluid).unwrap();
    let mut simulation = Simulation::new(scene, params).unwrap();
    let mut worst_volume: f64 = 0.0;
    simulation
        .advance_to(1.0, |info| worst_volume = worst_volume.max(info.volume_error.abs()))
        .unwrap();
    let top = simulation.positions().iter().map(|x| x[D - 1]).fold(f64::MIN, f64::max);
    let g = 9.81;
    let mut worst_pressure: f64 = 0.0;
    for (x, p) in simulation.positions().iter().zip(simulation.pressures()) {
        // Depth below the surface layer, whose particles carry p = 0.
        let below = top - x[D - 1];
        if below > 1.5 * spacing {
            worst_pressure =
                worst_pressure.max((p - 1000.0 * g * below).abs() / (1000.0 * g * below));
        }
    }
    let speed = simulation.max_speed() / (g * depth).sqrt();
    worst_volume = worst_volume.max(simulation.volume_error().unwrap().abs());
    (worst_pressure, speed, worst_volume)
}

#[test]
fn water_tank_2d_stays_hydrostatic_for_one_second() {
    let (pressure, speed, volume) = tank::<2>(0.5, 0.5, 0.025);
    println!("2D: pressure error {pressure:.2e}, speed {speed:.2e} sqrt(gH), volume {volume:.2e}");
    assert!(pressure < 0.02, "pressure error {pressure}");
    assert!(speed < 0.01, "spurious speed {speed} sqrt(gH)");
    assert!(volume < 1e-3, "volume drift {volume}");
}

#[test]
fn water_tank_3d_stays_hydrostatic_for_one_second() {
    let (pressure, speed, volume) = tank::<3>(0.2, 0.2, 0.02);
    println!("3D: pressure error {pressure:.2e}, speed {speed:.2e} sqrt(gH), volume {volume:.2e}");
    assert!(pressure < 0.02, "pressure error {pressure}");
    assert!(speed < 0.01, "spurious speed {speed} sqrt(gH)");
    assert!(volume < 1e-3, "volume drift {volume}");
}

/// 50 Pa s at r0 = 5 mm: `mu dt / (rho r0^2)` is about 14, so the implicit viscosity pins the
/// wall layer in every step. The thesis's non-incremental projection (the pressure gradient
/// added after the viscous solve) then lifts the fluid off the floor; measured with
/// `incremental_pressure: false`: volume drift 2.7 %, pressure error above 20 %.
#[test]
fn viscous_tank_stays_hydrostatic_with_the_incremental_projection() {
    let fluid = Fluid { density: 1000.0, rheology: Rheology::Newtonian { viscosity: 50.0 } };
    let (pressure, speed, volume) = tank_of::<2>(0.1, 0.1, 0.005, fluid, Params::default());
    println!(
        "50 Pa s: pressure error {pressure:.2e}, speed {speed:.2e} sqrt(gH), volume {volume:.2e}"
    );
    assert!(pressure < 0.02, "pressure error {pressure}");
    assert!(speed < 0.01, "spurious speed {speed} sqrt(gH)");
    assert!(volume < 1e-3, "volume drift {volume}");
    let thesis = Params { incremental_pressure: false, ..Params::default() };
    let (pressure, _, volume) = tank_of::<2>(0.1, 0.1, 0.005, fluid, thesis);
    println!("50 Pa s, non-incremental: pressure error {pressure:.2e}, volume {volume:.2e}");
    assert!(volume > 1e-2 || pressure > 0.1, "the non-incremental scheme no longer fails");
}

/// A tank deep enough (40 x 80 particles, 200 aggregates of 4 x 4) for the default pressure
/// solve to use its two-level preconditioner: the same criteria as the shallow tanks, and the
/// same pressure field as Jacobi alone to within both solves' tolerance.
#[test]
fn deep_tank_with_the_two_level_preconditioner_stays_hydrostatic() {
    let run = |params: Params<2>| {
        let scene = cases::hydrostatic_tank::<2>(0.5, 1.0, 0.0125, Fluid::water()).unwrap();
        let mut simulation = Simulation::new(scene, params).unwrap();
        let (mut coarse, mut iterations, mut steps, mut volume) = (usize::MAX, 0, 0, 0.0f64);
        simulation
            .advance_to(1.0, |info| {
                coarse = coarse.min(info.pressure.coarse_unknowns);
                iterations += info.pressure.iterations;
                steps += 1;
                volume = volume.max(info.volume_error.abs());
            })
            .unwrap();
        (simulation, coarse, iterations as f64 / steps as f64, volume)
    };
    let (two_level, coarse, two_level_iterations, volume) = run(Params::default());
    let jacobi_params = Params { pressure_coarse_cells: 0.0, ..Params::default() };
    let (jacobi, none, jacobi_iterations, _) = run(jacobi_params);
    println!(
        "coarse unknowns at least {coarse}; CG iterations per step {two_level_iterations:.1} \
         (Jacobi {jacobi_iterations:.1}); volume {volume:.2e}"
    );
    assert!(coarse >= 100 && none == 0, "coarse level: {coarse} / {none} unknowns");
    assert!(2.0 * two_level_iterations < jacobi_iterations);
    assert!(volume < 1e-3, "volume drift {volume}");
    let top = two_level.positions().iter().map(|x| x[1]).fold(f64::MIN, f64::max);
    let g = 9.81;
    // The runs may store their particles in different orders (a particle on a cell boundary
    // is binned by its last bits), so they are matched by id.
    let mut jacobi_pressure = vec![f64::NAN; jacobi.fluid_count()];
    for (&id, &p) in jacobi.ids().iter().zip(jacobi.pressures()) {
        jacobi_pressure[id as usize] = p;
    }
    for ((x, p), &id) in
        two_level.positions().iter().zip(two_level.pressures()).zip(two_level.ids())
    {
        let below = top - x[1];
        if below > 1.5 * 0.0125 {
            let hydrostatic = 1000.0 * g * below;
            assert!((p - hydrostatic).abs() < 0.02 * hydrostatic, "{p} vs {hydrostatic}");
            // Same positions (both at rest), pressures within the two solves' tolerances.
            let other = jacobi_pressure[id as usize];
            assert!((p - other).abs() < 1e-3 * hydrostatic, "particle {id}: {p} vs {other}");
        }
    }
    assert!(two_level.max_speed() < 0.01 * (g * 1.0f64).sqrt());
}

/// A small column (Jacobi alone) and one 50 x 50 particles (the two-level preconditioner,
/// whose sparse Cholesky runs sequentially).
#[test]
fn runs_are_bit_identical_for_one_and_two_threads() {
    let run = |threads: usize, column: [f64; 2]| {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
        pool.install(|| {
            let domain = [4.0 * column[0], 1.5 * column[1]];
            let scene = cases::dam_break::<2>(&column, &domain, 0.01, Fluid::water()).unwrap();
            let mut simulation = Simulation::new(scene, Params::default()).unwrap();
            let mut coarse = 0;
            simulation.advance_to(0.05, |info| coarse = info.pressure.coarse_unknowns).unwrap();
            (simulation.positions().to_vec(), simulation.pressures().to_vec(), coarse)
        })
    };
    for (column, two_level) in [([0.1, 0.2], false), ([0.5, 0.5], true)] {
        let (x1, p1, coarse) = run(1, column);
        let (x2, p2, _) = run(2, column);
        assert_eq!(coarse > 0, two_level, "{column:?}: {coarse} coarse unknowns");
        assert!(
            x1.iter()
                .zip(&x2)
                .all(|(a, b)| a.iter().zip(b.iter()).all(|(u, v)| u.to_bits() == v.to_bits()))
        );
        assert!(p1.iter().zip(&p2).all(|(a, b)| a.to_bits() == b.to_bits()));
    }
}

/// A Bingham layer (tau_y 17 Pa, eta 1 Pa s) 30 mm deep at rest for 2 s: nothing may move.
/// With the density-invariance correction in the velocity (the default) the layer keeps a
/// residual motion of about 1e-4 m/s, because the correction bypasses the plug viscosity;
/// as a displacement (`DensityCorrection::Displacement`) the layer is still to 1e-7 m/s and
/// keeps its volume to 1e-5 (measured rms 2.1e-4 / 5.3e-8 m/s, volume 1.7e-3 / 3.2e-6).
#[test]
fn a_bingham_layer_at_rest_stays_still_with_the_density_correction_as_a_displacement() {
    use scc::sph::DensityCorrection;
    let run = |mode: DensityCorrection| {
        let fluid = Fluid { density: 1000.0, rheology: Rheology::bingham(1.0, 17.0, 1000.0) };
        let scene = cases::hydrostatic_tank::<2>(0.3, 0.03, 0.005, fluid).unwrap();
        let params = Params { density_correction: mode, ..Params::default() };
        let mut simulation = Simulation::new(scene, params).unwrap();
        simulation.advance_to(2.0, |_| {}).unwrap();
        let n = simulation.fluid_count() as f64;
        let rms =
            (simulation.velocities().iter().map(|v| v.norm_squared()).sum::<f64>() / n).sqrt();
        (rms, simulation.volume_error().unwrap().abs())
    };
    let (rms, volume) = run(DensityCorrection::Displacement);
    let (velocity_rms, velocity_volume) = run(DensityCorrection::Velocity);
    println!("Bingham layer at rest: displacement rms {rms:.2e} m/s, volume {volume:.2e}");
    println!(
        "                       velocity     rms {velocity_rms:.2e} m/s, volume {velocity_volume:.2e}"
    );
    assert!(rms < 1e-6 && volume < 1e-4, "rms {rms} m/s, volume {volume}");
    // Both within the tank criterion (1 % of sqrt(g H) = 5.4e-3 m/s), the default visibly less still.
    assert!(velocity_rms < 5.4e-3 && velocity_rms > 10.0 * rms, "velocity mode rms {velocity_rms}");
}
