"""tools/dfsph_side_by_side.py reads SPlisHSPlasH's legacy binary VTK frames: a synthetic
frame in the layout the peer build writes (checked against its own output, 2026-12-25:
header, big-endian float32 POINTS, cell blocks, then `FIELD FieldData 1` and the
`velocity 3 N float` block) must give back the points, the velocities, the 0.1 % front and
the speed ranks, in our axes."""
import importlib.util
import pathlib
import struct

ROOT = pathlib.Path(__file__).resolve().parents[2]
spec = importlib.util.spec_from_file_location("side", ROOT / "tools" / "dfsph_side_by_side.py")
side = importlib.util.module_from_spec(spec)
spec.loader.exec_module(side)


def frame(tmp_path, points, velocities):
    n = len(points)
    flat = lambda rows: struct.pack(f">{3 * n}f", *[c for row in rows for c in row])
    cells = struct.pack(f">{2 * n}i", *[v for i in range(n) for v in (1, i)])
    data = (b"# vtk DataFile Version 4.1\nSPlisHSPlasH particle data\nBINARY\n"
            b"DATASET UNSTRUCTURED_GRID\n" + f"POINTS {n} float\n".encode() + flat(points)
            + f"\nCELLS {n} {2 * n}\n".encode() + cells
            + f"\nCELL_TYPES {n}\n".encode() + struct.pack(f">{n}i", *[1] * n)
            + f"\nPOINT_DATA {n}\nFIELD FieldData 1\nvelocity 3 {n} float\n".encode()
            + flat(velocities) + b"\n")
    path = tmp_path / "ParticleData_Fluid_2.vtk"
    path.write_bytes(data)
    return path


def test_a_frame_gives_back_its_points_velocities_front_and_speed_ranks(tmp_path):
    n = 2000
    # DFSPH's axes: x along (-2..2), y up, z across (-0.75..0.75); values exact in float32.
    points = [(-2.0 + i / 1024, 0.25 + i / 2048, -0.5) for i in range(n)]
    velocities = [(0.0, -0.5 * (i % 8), 0.0) for i in range(n)]
    velocities[1234] = (3.0, 4.0, 0.0)  # the fastest, 5 m/s
    path = frame(tmp_path, points, velocities)
    assert side.vtk_points(path) == [tuple(p) for p in points]
    assert side.vtk_vectors(path, rb"velocity 3 (\d+) float\n")[1234] == (3.0, 4.0, 0.0)
    # The 0.1 % front: the third largest x of 2000 (k = n / 1000 = 2), shifted by 2 m.
    xs = [p[0] + 2.0 for p in side.vtk_points(path)]
    assert side.tail_front(xs) == (n - 3) / 1024
    s = side.speed_sample(points, velocities)
    assert s["max"] == 5.0
    # Our axes: x from the end wall, y across from the side wall, z up.
    p = points[1234]
    assert s["fastest_at"] == [p[0] + 2.0, p[2] + 0.75, p[1]]
    # Ranks as `scc --speeds` takes them: the (n / 1000)-th and (n / 100)-th fastest,
    # counted from 0. After the 5 m/s particle come 249 others at 3.5 m/s.
    assert s["p999"] == 3.5 and s["p99"] == 3.5
    # Mean |v|^2 / 2 + g y.
    energy = sum(0.5 * (a * a + b * b + c * c) for a, b, c in velocities) / n + 9.81 * sum(
        q[1] for q in points) / n
    assert abs(s["energy"] - energy) < 1e-9 * energy


def test_a_frame_without_the_block_says_so(tmp_path):
    path = tmp_path / "empty.vtk"
    path.write_bytes(b"# vtk DataFile Version 4.1\nBINARY\n")
    try:
        side.vtk_points(path)
    except ValueError as e:
        assert "POINTS" in str(e)
    else:
        raise AssertionError("a frame without POINTS was read")
