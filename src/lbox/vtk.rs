//! Particle snapshots for ParaView: legacy VTK polydata (ASCII, one vertex per particle, point
//! data velocity, pressure, effective viscosity) and a `.pvd` collection that groups the
//! snapshots in time. Formats: "VTK File Formats", Kitware (legacy `DATASET POLYDATA` with
//! `VERTICES`; ParaView's `Collection` of `DataSet timestep= file=`).

use crate::lbox::simulation::ParticleState;
use std::fmt::Write;

/// A legacy VTK polydata file of `particles`. With `mirror_width` (the full channel width,
/// for a half-width run) every particle is also written mirrored about y = width/2, so the
/// file shows the whole apparatus.
pub fn polydata(particles: &[ParticleState], time: f64, mirror_width: Option<f64>) -> String {
    let mut all: Vec<ParticleState> = particles.to_vec();
    if let Some(width) = mirror_width {
        all.extend(particles.iter().map(|p| {
            let mut q = *p;
            q.position[1] = width - p.position[1];
            q.velocity[1] = -p.velocity[1];
            q
        }));
    }
    let n = all.len();
    let mut out = String::with_capacity(96 * n + 512);
    let _ = writeln!(out, "# vtk DataFile Version 3.0");
    let _ = writeln!(out, "scc L-box fluid particles, t = {time:.6} s");
    let _ = writeln!(out, "ASCII\nDATASET POLYDATA");
    let _ = writeln!(out, "POINTS {n} double");
    for p in &all {
        let [x, y, z] = p.position;
        let _ = writeln!(out, "{x:.6e} {y:.6e} {z:.6e}");
    }
    let _ = writeln!(out, "VERTICES {n} {}", 2 * n);
    for i in 0..n {
        let _ = writeln!(out, "1 {i}");
    }
    let _ = writeln!(out, "POINT_DATA {n}");
    let _ = writeln!(out, "VECTORS velocity double");
    for p in &all {
        let [u, v, w] = p.velocity;
        let _ = writeln!(out, "{u:.6e} {v:.6e} {w:.6e}");
    }
    for (name, value) in [
        ("pressure", (|p: &ParticleState| p.pressure) as fn(&ParticleState) -> f64),
        ("effective_viscosity", |p: &ParticleState| p.viscosity),
    ] {
        let _ = writeln!(out, "SCALARS {name} double 1\nLOOKUP_TABLE default");
        for p in &all {
            let _ = writeln!(out, "{:.6e}", value(p));
        }
    }
    out
}

/// A ParaView collection (`.pvd`) of snapshot files (names relative to the .pvd) and times, s.
pub fn collection(snapshots: &[(f64, String)]) -> String {
    let mut out = String::from(
        "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n  <Collection>\n",
    );
    for (t, file) in snapshots {
        let _ = writeln!(
            out,
            "    <DataSet timestep=\"{t:.6}\" group=\"\" part=\"0\" file=\"{file}\"/>"
        );
    }
    out.push_str("  </Collection>\n</VTKFile>\n");
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn particle(y: f64) -> ParticleState {
        ParticleState {
            position: [0.1, y, 0.2],
            velocity: [1.0, 0.5, -0.25],
            pressure: 1200.0,
            viscosity: 9.0,
        }
    }

    #[test]
    fn polydata_declares_every_particle_and_field() {
        let text = polydata(&[particle(0.02), particle(0.05)], 0.25, None);
        assert!(text.starts_with("# vtk DataFile Version 3.0\n"));
        assert!(text.contains("POINTS 2 double") && text.contains("VERTICES 2 4"));
        assert!(text.contains("POINT_DATA 2") && text.contains("VECTORS velocity double"));
        assert!(text.contains("SCALARS pressure") && text.contains("SCALARS effective_viscosity"));
        // 12 header lines, then 2 lines each of points, vertices, velocities, pressures and
        // viscosities.
        assert_eq!(text.lines().count(), 22);
    }

    #[test]
    fn mirroring_reflects_positions_and_the_cross_velocity() {
        let text = polydata(&[particle(0.02)], 0.0, Some(0.2));
        assert!(text.contains("POINTS 2 double"));
        let points: Vec<Vec<f64>> = text
            .lines()
            .skip_while(|l| !l.starts_with("POINTS"))
            .skip(1)
            .take(2)
            .map(|l| l.split_whitespace().map(|v| v.parse().unwrap()).collect())
            .collect();
        assert!((points[1][1] - 0.18).abs() < 1e-9, "{points:?}");
        let vel = text.lines().skip_while(|l| !l.starts_with("VECTORS")).nth(2).unwrap();
        assert!(vel.split_whitespace().nth(1).unwrap().parse::<f64>().unwrap() < 0.0);
    }

    #[test]
    fn collection_lists_the_snapshots_in_time() {
        let pvd = collection(&[(0.0, "a_0000.vtk".into()), (0.05, "a_0001.vtk".into())]);
        assert!(pvd.contains("timestep=\"0.050000\"") && pvd.contains("file=\"a_0001.vtk\""));
    }
}
