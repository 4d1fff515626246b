//! Plane Poiseuille flow in a periodic 2D channel driven by a body force: the Newtonian
//! parabola and the Bingham profile with its plug (thesis Eqs. 3.1-3.2 and 3.5).
//!
//! Channel of width `2a` between no-slip plates, body force `g` along x. Exact steady
//! solution, `s` the distance from the centre line and `s0 = tau_y / (rho g)` the plug
//! half-width: `u(s) = rho g (a^2 - s^2) / (2 eta) - tau_y (a - s) / eta` for `s >= s0`,
//! `u(s0)` in the plug (tau_y = 0 gives the parabola).
//!
//! With Navier-slip plates (wall shear stress `k u_wall`, the L-box's friction model) the
//! force balance fixes the wall stress at `rho g a`, so the Newtonian profile is the parabola
//! lifted by the slip velocity `u_s = rho g a / k`.

use scc::sph::boundary::{Body, Motion, WallCondition};
use scc::sph::scene::{Fluid, Scene, cases};
use scc::sph::{Params, Rheology, Simulation, Vector};

const RHO: f64 = 1000.0;
const ETA: f64 = 100.0;
const G: f64 = 1.0;
const HEIGHT: f64 = 1.0;

fn exact(y: f64, yield_stress: f64) -> f64 {
    let a = 0.5 * HEIGHT;
    let s = (y - a).abs().max(yield_stress / (RHO * G));
    RHO * G / (2.0 * ETA) * (a * a - s * s) - yield_stress / ETA * (a - s)
}

/// Relative L2 error of the velocity profile after 10 s (10 viscous times).
fn channel_error(rheology: Rheology, yield_stress: f64, layers: usize) -> f64 {
    let spacing = HEIGHT / layers as f64;
    let fluid = Fluid { density: RHO, rheology };
    let scene = cases::periodic_channel(10.0 * spacing, HEIGHT, spacing, fluid).unwrap();
    profile_error(scene, |y| exact(y, yield_stress))
}

/// Relative L2 error of the steady velocity profile against `exact` after 10 s.
fn profile_error(scene: Scene<2>, exact: impl Fn(f64) -> f64) -> f64 {
    let params =
        Params::<2> { gravity: Vector::<2>::new(G, 0.0), max_dt: 0.02, ..Default::default() };
    let mut simulation = Simulation::new(scene, params).unwrap();
    // The slowest mode decays like exp(-pi^2 eta t / (rho H^2)): 10 s leaves 5e-5.
    simulation.advance_to(10.0, |_| {}).unwrap();
    let (mut error, mut norm) = (0.0, 0.0);
    for (x, v) in simulation.positions().iter().zip(simulation.velocities()) {
        let u = exact(x[1]);
        error += (v[0] - u).powi(2) + v[1].powi(2);
        norm += u * u;
    }
    (error / norm).sqrt()
}

#[test]
fn newtonian_channel_matches_the_parabola() {
    let error = channel_error(Rheology::Newtonian { viscosity: ETA }, 0.0, 20);
    println!("Newtonian Poiseuille L2 error {error:.2e}");
    assert!(error < 0.02, "L2 error {error}");
}

#[test]
fn bingham_channel_converges_to_the_plug_profile_as_m_grows() {
    // Plug half-width a/3: tau_y = rho g a / 3.
    let yield_stress = RHO * G * 0.5 * HEIGHT / 3.0;
    let errors: Vec<(f64, f64)> = [0.3, 1.0, 3.0, 30.0, 1e3]
        .iter()
        .map(|&m| (m, channel_error(Rheology::bingham(ETA, yield_stress, m), yield_stress, 20)))
        .collect();
    for (m, e) in &errors {
        println!("Bingham Poiseuille m = {m:>6} s: L2 error {e:.3e}");
    }
    for pair in errors.windows(2) {
        assert!(pair[1].1 <= pair[0].1 * 1.01, "no convergence in m: {errors:?}");
    }
    assert!(errors[0].1 > 0.1, "the coarse regularisation must be visibly wrong: {errors:?}");
    assert!(errors.last().unwrap().1 < 0.03, "L2 error at large m: {errors:?}");
}

#[test]
fn navier_slip_plates_lift_the_parabola_by_the_slip_velocity() {
    let a = 0.5 * HEIGHT;
    let wall_stress = RHO * G * a;
    let error = |k: f64, layers: usize| {
        let plates = Body {
            name: "plates".into(),
            motion: Motion::Fixed,
            condition: WallCondition::navier(k),
        };
        let spacing = HEIGHT / layers as f64;
        let fluid = Fluid { density: RHO, rheology: Rheology::Newtonian { viscosity: ETA } };
        let scene = cases::periodic_channel_between(10.0 * spacing, HEIGHT, spacing, fluid, plates)
            .unwrap();
        let slip = wall_stress / k;
        let e = profile_error(scene, |y| exact(y, 0.0) + slip);
        println!("Navier slip k = {k}, {layers} layers: L2 error {e:.2e}");
        e
    };
    // Slip as fast as the centre line's parabola part, then a tenth of it. Measured at 20
    // layers: 2.5e-2 and 2.0e-3 (40 layers: 1.7e-2, 1.4e-3).
    let strong_slip = error(400.0, 20);
    let weak_slip = error(4000.0, 20);
    assert!(strong_slip < 0.04, "k = 400: L2 error {strong_slip}");
    assert!(weak_slip < 0.01, "k = 4000: L2 error {weak_slip}");
}

/// The Bingham slip law `tau_w = tau_s + k u_s` (the L-box walls, with tau_s the mix's yield
/// stress): below the slip yield stress the plates hold as no-slip walls, above it they slip
/// at `u_s = (tau_w - tau_s) / k`, `tau_w = rho g a` = 500 Pa fixed by the force balance.
#[test]
fn bingham_slip_plates_slide_only_above_the_slip_yield_stress() {
    let a = 0.5 * HEIGHT;
    let wall_stress = RHO * G * a;
    let k = 400.0;
    let error = |slip_yield_stress: f64| {
        let plates = Body {
            name: "plates".into(),
            motion: Motion::Fixed,
            condition: WallCondition::NavierSlip {
                coefficient: k,
                yield_stress: slip_yield_stress,
            },
        };
        let spacing = HEIGHT / 20.0;
        let fluid = Fluid { density: RHO, rheology: Rheology::Newtonian { viscosity: ETA } };
        let scene = cases::periodic_channel_between(10.0 * spacing, HEIGHT, spacing, fluid, plates)
            .unwrap();
        let slip = ((wall_stress - slip_yield_stress) / k).max(0.0);
        let e = profile_error(scene, |y| exact(y, 0.0) + slip);
        println!("Bingham slip tau_s = {slip_yield_stress} Pa, k = {k}: L2 error {e:.2e}");
        e
    };
    // Slipping at half the Navier speed (0.625 m/s), and held (tau_s twice the wall stress).
    let sliding = error(0.5 * wall_stress);
    let held = error(2.0 * wall_stress);
    assert!(sliding < 0.04, "tau_s = 250 Pa: L2 error {sliding}");
    assert!(held < 0.02, "tau_s = 1000 Pa: L2 error {held}");
}

/// The same Newtonian channel in 3D (periodic in x and y, plates in z): the viscous operator
/// and the no-slip ghost are written once for both dimensions, and this checks that their
/// lattice calibration holds in 3D too.
#[test]
fn newtonian_channel_in_3d_matches_the_parabola() {
    let layers = 12;
    let spacing = HEIGHT / layers as f64;
    let fluid = Fluid { density: RHO, rheology: Rheology::Newtonian { viscosity: ETA } };
    let mut scene = Scene::<3>::new(spacing, fluid).unwrap();
    let side = 8.0 * spacing;
    scene.set_periodic(0, 0.0, side).unwrap();
    scene.set_periodic(1, 0.0, side).unwrap();
    let walls = scene.add_body(Body::fixed("plates")).unwrap();
    let top = Vector::<3>::new(side, side, HEIGHT);
    scene.fluid_box(Vector::<3>::zeros(), top).unwrap();
    scene.container(walls, Vector::<3>::zeros(), top, cases::WALL_LAYERS, false).unwrap();
    let params =
        Params::<3> { gravity: Vector::<3>::new(G, 0.0, 0.0), max_dt: 0.02, ..Default::default() };
    let mut simulation = Simulation::new(scene, params).unwrap();
    simulation.advance_to(10.0, |_| {}).unwrap();
    let (mut error, mut norm) = (0.0, 0.0);
    for (x, v) in simulation.positions().iter().zip(simulation.velocities()) {
        let u = exact(x[2], 0.0);
        error += (v[0] - u).powi(2) + v[1].powi(2) + v[2].powi(2);
        norm += u * u;
    }
    let error = (error / norm).sqrt();
    println!("3D Newtonian Poiseuille L2 error {error:.2e}");
    assert!(error < 0.02, "L2 error {error}");
}

/// Film flow down an incline (Nusselt): a periodic layer of depth `H` on a no-slip floor, its
/// top a free surface, gravity tilted by `theta`. Steady solution
/// `u(y) = g sin(theta) (H y - y^2 / 2) / nu`, flux `g sin(theta) H^3 / (3 nu)`. This is the
/// free-surface shear flow of a viscous current or a slumping paste, where the pressure
/// (hydrostatic across the layer) and the implicit viscosity meet at the wall. Returns the L2
/// error of the profile and the flux ratio after 0.2 s (25 viscous times).
fn film(layers: usize, params: Params<2>) -> (f64, f64) {
    let (depth, viscosity) = (0.02, 50.0);
    let sin = params.gravity[0] / params.gravity.norm();
    let spacing = depth / layers as f64;
    let fluid = Fluid { density: RHO, rheology: Rheology::Newtonian { viscosity } };
    let mut scene = Scene::<2>::new(spacing, fluid).unwrap();
    let length = 10.0 * spacing;
    scene.set_periodic(0, 0.0, length).unwrap();
    let floor = scene.add_body(Body::fixed("floor")).unwrap();
    scene.fluid_box(Vector::<2>::zeros(), Vector::<2>::new(length, depth)).unwrap();
    let top = Vector::<2>::new(length, 2.0 * depth);
    scene.container(floor, Vector::<2>::zeros(), top, cases::WALL_LAYERS, true).unwrap();
    let g = params.gravity.norm();
    let mut simulation = Simulation::new(scene, params).unwrap();
    simulation.advance_to(0.2, |_| {}).unwrap();
    let nu = viscosity / RHO;
    let exact = |y: f64| g * sin / nu * (depth * y - 0.5 * y * y);
    let (mut error, mut norm, mut flux, mut exact_flux) = (0.0, 0.0, 0.0, 0.0);
    for (x, v) in simulation.positions().iter().zip(simulation.velocities()) {
        let u = exact(x[1].min(depth));
        error += (v[0] - u).powi(2);
        norm += u * u;
        flux += v[0];
        exact_flux += u;
    }
    ((error / norm).sqrt(), flux / exact_flux)
}

#[test]
fn free_surface_film_on_an_incline_matches_the_nusselt_profile() {
    let (sin, cos) = (0.25f64, (1.0f64 - 0.0625).sqrt());
    let gravity = Vector::<2>::new(9.81 * sin, -9.81 * cos);
    let params = Params::<2> { gravity, ..Default::default() };
    // Measured: 8 layers L2 9.5e-3, flux +1.0 %; 16 layers 5.1e-3, +0.5 % (first order).
    let (coarse, coarse_flux) = film(8, params);
    let (fine, fine_flux) = film(16, params);
    println!(
        "film: 8 layers L2 {coarse:.2e} flux {coarse_flux:.4}; 16 layers {fine:.2e} {fine_flux:.4}"
    );
    assert!(coarse < 0.02 && (coarse_flux - 1.0).abs() < 0.02, "8 layers: {coarse}, {coarse_flux}");
    assert!(fine < 0.7 * coarse, "no convergence: {coarse} -> {fine}");
    // The thesis's non-incremental projection lets the wall layer slip: measured flux x2.2.
    let (_, thesis_flux) = film(8, Params { incremental_pressure: false, ..params });
    println!("film, non-incremental projection: flux {thesis_flux:.3}");
    assert!(thesis_flux > 1.5, "the non-incremental scheme no longer slips: {thesis_flux}");
}
