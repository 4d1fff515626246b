//! The mirror plane (`sph::neighbours::Mirror`) computes the same flow as the full domain.
//!
//! A 2D water column `2a x 2a` (a = 0.1 m) collapses both ways in the middle of a tank
//! `8a` wide; by symmetry its left half in a tank `4a` wide, closed by a mirror at the
//! centre line, must give the same surge. Both runs start from the same lattice, so they
//! differ only by round-off growing through the dynamics.
//!
//! Tolerance, measured at a/10 spacing to T = t sqrt(2 g / a) = 3: the surge front and the
//! column height at the centre line agree to 1e-10 m (round-off: the sums run in another
//! order); the test allows 1e-6 a. No particle of the half run crosses the plane.

use scc::sph::boundary::Body;
use scc::sph::scene::cases::WALL_LAYERS;
use scc::sph::scene::{Fluid, Scene};
use scc::sph::{Params, Simulation, Vector};

const A: f64 = 0.1;
const SPACING: f64 = A / 10.0;

fn v(x: f64, y: f64) -> Vector<2> {
    Vector::<2>::new(x, y)
}

/// The tank from x = -4a to `right` (4a, or 0 for the half) with the column from -a to
/// `column_right` (a, or 0); in the half tank the floor runs on past the plane.
fn scene(half: bool) -> Scene<2> {
    let t = WALL_LAYERS as f64 * SPACING;
    let mut scene = Scene::<2>::new(SPACING, Fluid::water()).unwrap();
    let walls = scene.add_body(Body::fixed("tank")).unwrap();
    let (right, column_right) = if half { (0.0, 0.0) } else { (4.0 * A, A) };
    let up = Some(v(0.0, 1.0));
    scene.wall_box(walls, v(-4.0 * A - t, -t), v(right + t, 0.0), up).unwrap();
    scene.wall_box(walls, v(-4.0 * A - t, 0.0), v(-4.0 * A, 3.0 * A), Some(v(1.0, 0.0))).unwrap();
    if !half {
        scene
            .wall_box(walls, v(4.0 * A, 0.0), v(4.0 * A + t, 3.0 * A), Some(v(-1.0, 0.0)))
            .unwrap();
    }
    scene.fluid_box(v(-A, 0.0), v(column_right, 2.0 * A)).unwrap();
    if half {
        scene.set_mirror(0, 0.0).unwrap();
    }
    scene
}

/// (surge front x, column height at the centre line) at each T.
fn run(half: bool, times: &[f64]) -> Vec<(f64, f64)> {
    let mut simulation = Simulation::new(scene(half), Params::default()).unwrap();
    let scale = (2.0 * 9.81 / A).sqrt();
    times
        .iter()
        .map(|&t| {
            simulation.advance_to(t / scale, |_| {}).unwrap();
            let x = simulation.positions();
            let front = x.iter().map(|p| p[0]).fold(f64::INFINITY, f64::min);
            let centre =
                x.iter().filter(|p| p[0].abs() < 1.5 * SPACING).map(|p| p[1]).fold(0.0, f64::max);
            if half {
                assert!(x.iter().all(|p| p[0] <= 0.0), "a particle crossed the plane");
            }
            (front, centre)
        })
        .collect()
}

#[test]
fn half_domain_with_a_mirror_reproduces_the_symmetric_collapse() {
    let times = [1.0, 2.0, 3.0];
    let full = run(false, &times);
    let half = run(true, &times);
    for ((t, f), h) in times.iter().zip(&full).zip(&half) {
        println!(
            "T = {t}: front {:.5} m (half - full {:.1e}), centre height {:.5} m ({:.1e})",
            f.0,
            h.0 - f.0,
            f.1,
            h.1 - f.1
        );
    }
    for ((t, f), h) in times.iter().zip(&full).zip(&half) {
        assert!((f.0 - h.0).abs() < 1e-6 * A, "front at T = {t}: {f:?} vs {h:?}");
        assert!((f.1 - h.1).abs() < 1e-6 * A, "centre height at T = {t}: {f:?} vs {h:?}");
    }
    // The surge did move: the front left the column by more than a column width.
    assert!(full[2].0 < -2.0 * A, "{full:?}");
}
