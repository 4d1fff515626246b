//! Fluid that splashes out of an open container (`Params::escape`): removed and counted, the
//! run goes on, and the state with fewer particles survives save and restore.
//!
//! A 2D water column a x 2a (a = 0.1 m) collapses in a tank 2a long whose walls are only
//! a/2 high: the surge runs up the far wall and over it, out of the domain.

use scc::sph::scene::cases::WALL_LAYERS;
use scc::sph::scene::{Fluid, Scene, cases};
use scc::sph::{Escape, Params, Simulation, Vector};

const A: f64 = 0.1;

fn low_tank() -> Scene<2> {
    let mut scene =
        cases::dam_break::<2>(&[A, 2.0 * A], &[2.0 * A, 0.5 * A], A / 10.0, Fluid::water())
            .unwrap();
    // Just beyond the walls' outer faces (at -0.3a and 2.3a), so that a splash leaves the
    // domain soon after clearing a wall.
    scene.set_domain(Vector::<2>::new(-0.4 * A, -0.5 * A), Vector::<2>::new(2.4 * A, 10.0 * A));
    scene
}

fn params(remove: bool) -> Params<2> {
    let t = WALL_LAYERS as f64 * A / 10.0;
    let escape = Escape {
        footprint_min: Vector::<2>::new(-t, 0.0),
        footprint_max: Vector::<2>::new(2.0 * A + t, 0.0),
        wall_top: 0.5 * A,
    };
    Params { escape: remove.then_some(escape), ..Params::default() }
}

#[test]
fn a_splash_over_the_wall_is_removed_and_counted_not_an_error() {
    // Without the option the splash ends the run with a clear error.
    let mut strict = Simulation::new(low_tank(), params(false)).unwrap();
    let error = strict.advance_to(0.6, |_| {}).unwrap_err().to_string();
    assert!(error.contains("outside the domain"), "{error}");

    let mut sim = Simulation::new(low_tank(), params(true)).unwrap();
    let total = sim.fluid_count();
    let mut worst_drift: f64 = 0.0;
    sim.advance_to(0.6, |info| worst_drift = worst_drift.max(info.volume_error.abs())).unwrap();
    let lost = sim.escaped();
    println!("escaped {lost} of {total} particles by 0.6 s");
    assert!(lost > 0, "the surge must clear the a/2 wall");
    assert_eq!(sim.fluid_count() + lost, total);
    // What is left is inside the domain, and the volume error is the loss (each particle
    // carries 1/total of the volume), not a compression.
    let volume_error = sim.last_step().volume_error;
    let loss = lost as f64 / total as f64;
    assert!((volume_error + loss).abs() < 0.02, "volume error {volume_error}, loss {loss}");

    // Save after the loss and restore into a fresh run of the same scene: the two continue
    // bit for bit.
    let mut copy = Simulation::new(low_tank(), params(true)).unwrap();
    copy.restore(sim.state()).unwrap();
    assert_eq!(copy.escaped(), lost);
    sim.advance_to(0.65, |_| {}).unwrap();
    copy.advance_to(0.65, |_| {}).unwrap();
    assert_eq!(sim.positions(), copy.positions());
}
