//! The free-flight step limit (`Params::free_flight_step`, `sph::timestep`): a water particle
//! with no neighbour, or one skating alone along a flat wall, is stepped by how far it may fly
//! (here r0 a step: 2D, h/r0 = 1.5, support 3 r0) instead of the CFL's 0.25 r0, and still
//! follows its exact path; a viscous particle on the same wall keeps the CFL step.

use scc::sph::scene::{Fluid, Scene};
use scc::sph::{Body, Params, Rheology, Simulation, Vector};

const R0: f64 = 0.01;
const G: f64 = 9.81;

/// One particle in a closed 2 x 2 m box (3 wall layers).
fn lone_particle(fluid: Fluid, position: [f64; 2], velocity: [f64; 2]) -> Scene<2> {
    let mut scene = Scene::<2>::new(R0, fluid).unwrap();
    let walls = scene.add_body(Body::fixed("box")).unwrap();
    let v = Vector::<2>::new;
    scene.container(walls, v(0.0, 0.0), v(2.0, 2.0), 3, false).unwrap();
    scene.fluid_particle(v(position[0], position[1]), v(velocity[0], velocity[1]));
    scene
}

fn first_step(scene: Scene<2>, free_flight_step: bool) -> (f64, Simulation<2>) {
    let params = Params { free_flight_step, ..Params::default() };
    let mut simulation = Simulation::new(scene, params).unwrap();
    let dt = simulation.step().unwrap().dt;
    (dt, simulation)
}

#[test]
fn a_lone_droplet_flies_its_parabola_in_steps_of_r0() {
    let (u, w) = (8.0, 3.0);
    let speed = f64::hypot(u, w);
    let launch = || lone_particle(Fluid::water(), [0.5, 0.5], [u, w]);
    let (cfl_dt, _) = first_step(launch(), false);
    let (free_dt, _) = first_step(launch(), true);
    // Stated tolerances: the steps to 1e-12 relative; they are closed forms.
    assert!((cfl_dt - 0.25 * R0 / speed).abs() < 1e-12 * cfl_dt, "{cfl_dt}");
    assert!((free_dt - R0 / speed).abs() < 1e-12 * free_dt, "{free_dt}");

    // Over 0.1 s the particle follows the parabola of its launch: semi-implicit Euler lands
    // `g t dt / 2` below it (0.5 mm at r0 a step), nothing else acts on it.
    let mut simulation =
        Simulation::new(launch(), Params { free_flight_step: true, ..Params::default() }).unwrap();
    let mut steps = 0;
    simulation.advance_to(0.1, |_| steps += 1).unwrap();
    let t = simulation.time();
    let x = simulation.positions()[0];
    let exact = [0.5 + u * t, 0.5 + w * t - 0.5 * G * t * t];
    assert!((x[0] - exact[0]).abs() < 1e-9, "x {} against {}", x[0], exact[0]);
    assert!((x[1] - exact[1]).abs() < 1e-3, "z {} against {}", x[1], exact[1]);
    // About speed * t / r0 = 85 steps, against 4x as many under the CFL condition.
    assert!((80..=95).contains(&steps), "{steps} steps");
}

#[test]
fn water_skating_on_a_floor_steps_by_its_speed_across_it_a_viscous_particle_does_not() {
    // Resting height over the floor: r0 / 2 from its surface.
    let skate = |fluid| lone_particle(fluid, [0.5, 0.5 * R0], [8.0, 0.0]);
    let (water_dt, water) = first_step(skate(Fluid::water()), true);
    assert!((water_dt - R0 / 8.0).abs() < 1e-12 * water_dt, "{water_dt}");
    // It slides on, held on the floor.
    let x = water.positions()[0];
    assert!((x[0] - (0.5 + 8.0 * water_dt)).abs() < 1e-3 * R0, "{x:?}");
    assert!(x[1] > 0.25 * R0 && x[1] < 0.75 * R0, "{x:?}");

    // A 10 Pa s fluid: mu dt / (rho r0^2) = 0.022 at the CFL step, braked by the floor, so
    // the CFL condition applies.
    let honey = Fluid { density: 1400.0, rheology: Rheology::Newtonian { viscosity: 10.0 } };
    let (viscous_dt, _) = first_step(skate(honey), true);
    assert!((viscous_dt - 0.25 * R0 / 8.0).abs() < 1e-12 * viscous_dt, "{viscous_dt}");

    // Near a corner the wall is not flat: the CFL condition again.
    let corner = lone_particle(Fluid::water(), [0.5 * R0 + 0.005, 0.5 * R0], [-8.0, 0.0]);
    let (corner_dt, _) = first_step(corner, true);
    assert!((corner_dt - 0.25 * R0 / 8.0).abs() < 1e-12 * corner_dt, "{corner_dt}");
}

/// One particle in a closed 3D box 1 m on a side (3 wall layers), at h/r0 = 1.3 (support
/// 2.6 r0: free flight 0.8 r0 a step against the CFL's 0.25 r0).
fn lone_particle_3d(position: [f64; 3], velocity: [f64; 3]) -> Scene<3> {
    let mut scene = Scene::<3>::new(R0, Fluid::water()).unwrap();
    let walls = scene.add_body(Body::fixed("box")).unwrap();
    let v = Vector::<3>::new;
    scene.container(walls, v(0.0, 0.0, 0.0), v(1.0, 1.0, 1.0), 3, false).unwrap();
    scene.fluid_particle(
        v(position[0], position[1], position[2]),
        v(velocity[0], velocity[1], velocity[2]),
    );
    scene
}

#[test]
fn water_skating_up_the_edge_of_two_walls_flies_freely_along_it_not_into_it() {
    let step = |position, velocity| {
        let params = Params::<3> { free_flight_step: true, ..Params::default() };
        let mut simulation = Simulation::new(lone_particle_3d(position, velocity), params).unwrap();
        let dt = simulation.step().unwrap().dt;
        (dt, simulation.positions()[0])
    };
    // In the vertical edge of the walls x = 0 and y = 0, r0 / 2 from each: both walls and
    // the edge's own particles are within the support, and none is approached.
    let edge = [0.5 * R0, 0.5 * R0, 0.5];
    let (dt, x) = step(edge, [0.0, 0.0, 8.0]);
    assert!((dt - 0.8 * R0 / 8.0).abs() < 1e-12 * dt, "{dt}");
    // It slides on up the edge, held in it.
    assert!((x[2] - (0.5 + 8.0 * dt)).abs() < 1e-3 * R0, "{x:?}");
    for d in 0..2 {
        assert!(x[d] > 0.25 * R0 && x[d] < 0.75 * R0, "{x:?}");
    }
    // Heading across the edge, into the wall x = 0 at 1 m/s and up it at 8: the CFL step on
    // its speed across (1 m/s), which is longer than free flight on its speed (0.8 r0 over
    // 8.06 m/s), so free flight binds.
    let (dt, _) = step(edge, [-1.0, 0.0, 8.0]);
    let speed = f64::hypot(1.0, 8.0);
    assert!((dt - 0.8 * R0 / speed).abs() < 1e-12 * dt, "{dt}");
    // Heading into the wall at 8 m/s: the CFL step on 8 m/s.
    let (dt, _) = step(edge, [-8.0, 0.0, 1.0]);
    assert!((dt - 0.25 * R0 / 8.0).abs() < 1e-12 * dt, "{dt}");
    // Along the edge's diagonal wall particles' normals: the CFL step on that approach,
    // (8, 8) / sqrt 2 against the edge particles' normal (-1, -1) / sqrt 2, i.e. 8 sqrt 2.
    let (dt, _) = step(edge, [-8.0, -8.0, 0.0]);
    assert!((dt - 0.25 * R0 / (8.0 * 2f64.sqrt())).abs() < 1e-9 * dt, "{dt}");
}
