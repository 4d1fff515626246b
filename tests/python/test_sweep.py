"""scc_sweep (python/scc_sweep): L-box sweeps as Dask tasks, resumable, fault tolerant.

Small and quick: the 2D slice at 25 mm, at most 1 s simulated, a LocalCluster of 2 worker
processes of one thread each."""
import csv
import os
import signal
import subprocess
import sys
import threading
import time

import pytest
from fmpy import simulate_fmu

from conftest import ROOT
from fmu_helpers import FMU2

pytest.importorskip("distributed")
from distributed import Client, LocalCluster  # noqa: E402

from scc_sweep import lbox, results, spec  # noqa: E402

COARSE = ["--fmu", str(FMU2), "--dimension", "2", "--spacing", "0.025", "--gate-lift-time", "0.1"]
SWEEP_ENV = dict(os.environ, PYTHONPATH=str(ROOT / "python"))


@pytest.fixture(scope="module")
def client():
    cluster = LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None,
                           silence_logs=40, env={"RAYON_NUM_THREADS": "1"})
    c = Client(cluster)
    yield c
    c.close()
    cluster.close()


def rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def cli(*args, timeout=120):
    return subprocess.run([sys.executable, "-m", "scc_sweep", *args], capture_output=True, text=True,
                          timeout=timeout, env=SWEEP_ENV, cwd=ROOT)


def serial_outputs(values, end_time, interval):
    """The same run through fmpy's simulate_fmu in this process, its last communication point."""
    names = spec.outputs(lbox.Archive(FMU2).md)
    result = simulate_fmu(str(FMU2), stop_time=end_time, output_interval=interval, start_values=values,
                          output=names)
    return {name: result[-1][name].item() for name in ["time"] + names}


def test_rows_from_the_cluster_equal_serial_fmpy_runs_bit_for_bit(client, tmp_path):
    argv = COARSE + ["--yield-stress", "10,60", "--viscosity", "5,30", "--end-time", "0.5", "--interval", "0.1",
                     "--no-stop-at-rest", "--out", str(tmp_path)]
    # as a user reaches a running cluster: the archive and the package are uploaded to it
    assert lbox.main(argv + ["--scheduler", client.scheduler.address]) == 0
    got = rows(tmp_path / "results.csv")
    assert len(got) == 4 and len({r["key"] for r in got}) == 4
    assert len({r["worker"] for r in got}) == 2, "both workers ran some"
    for row in got:
        assert row["status"] == "ok", row["message"]
        values = {"dimension": 2, "particle_spacing": 0.025, "gate_lift_time": 0.1,
                  "yield_stress": float(row["yield_stress"]), "plastic_viscosity": float(row["plastic_viscosity"])}
        expected = serial_outputs(values, 0.5, 0.1)
        for name, value in expected.items():
            text = row[name]
            actual = {"True": True, "False": False}.get(text, None)
            actual = actual if actual is not None else (int(text) if isinstance(value, int) else float(text))
            assert actual == value, f"{name}: {text} from Dask against {value!r} serial"
        assert float(row["t200"]) > 0, "the front passed 200 mm in 0.5 s"


def test_a_worker_killed_mid_sweep_loses_no_run_and_duplicates_none(client, tmp_path):
    argv = COARSE + ["--yield-stress", "10,30,60", "--viscosity", "5,20", "--end-time", "1.0", "--interval",
                     "0.1", "--no-stop-at-rest", "--quiet", "--out", str(tmp_path)]
    pids = client.run(os.getpid)
    killed = []

    def kill_a_busy_worker():
        deadline = time.monotonic() + 60
        path = tmp_path / "results.csv"
        while time.monotonic() < deadline:
            if path.exists() and len(rows(path)) >= 1:
                busy = [addr for addr, keys in client.processing().items() if keys and addr in pids]
                if busy:
                    os.kill(pids[busy[0]], signal.SIGKILL)
                    killed.append(pids[busy[0]])
                    return
            time.sleep(0.05)

    thread = threading.Thread(target=kill_a_busy_worker)
    thread.start()
    code = lbox.main(argv, client=client)
    thread.join()
    assert killed, "a worker was killed while it ran a task"
    got = rows(tmp_path / "results.csv")
    assert code == 0
    assert len(got) == 6 and len({r["key"] for r in got}) == 6, "every run once"
    assert all(r["status"] == "ok" for r in got)
    assert {(float(r["yield_stress"]), float(r["plastic_viscosity"])) for r in got} == {
        (y, v) for y in (10.0, 30.0, 60.0) for v in (5.0, 20.0)}


@pytest.mark.parametrize("stop", [signal.SIGINT, signal.SIGKILL], ids=["ctrl-c", "killed-client"])
def test_an_interrupted_sweep_started_again_runs_only_what_is_missing(tmp_path, stop):
    argv = ["lbox"] + COARSE + ["--yield-stress", "10:60:3", "--viscosity", "5,20", "--end-time", "1.0",
                                "--interval", "0.1", "--workers", "1", "--out", str(tmp_path)]
    path = tmp_path / "results.csv"
    # A process killed outright cannot remove the FMU it extracted: keep it in this test's
    # folder, not in /tmp.
    scratch = tmp_path / "tmp"
    scratch.mkdir()
    env = dict(SWEEP_ENV, TMPDIR=str(scratch))
    process = subprocess.Popen([sys.executable, "-m", "scc_sweep", *argv], env=env, cwd=ROOT,
                               stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    deadline = time.monotonic() + 90
    while time.monotonic() < deadline and not (path.exists() and len(rows(path)) >= 2):
        time.sleep(0.05)
    process.send_signal(stop)
    _, err = process.communicate(timeout=60)
    if stop == signal.SIGINT:
        assert process.returncode == 130, err
        assert "run the same command again" in err
    else:
        assert process.returncode == -signal.SIGKILL
    before = rows(path)
    assert 2 <= len(before) < 6
    again = cli(*argv[:-4], "--workers", "2", "--out", str(tmp_path))
    assert again.returncode == 0, again.stderr
    assert f"{len(before)} already in" in again.stdout
    after = rows(path)
    assert len(after) == 6 and len({r["key"] for r in after}) == 6
    assert after[:len(before)] == before, "the rows there before are kept as they were"
    third = cli(*argv[:-4], "--workers", "2", "--out", str(tmp_path))
    assert third.returncode == 0 and "0 to run" in third.stdout
    assert len(rows(path)) == 6


def test_a_half_written_last_line_is_cut_and_its_run_done_again(tmp_path):
    path = tmp_path / "results.csv"
    f = results.ResultsFile(path, ["key", "status", "x"])
    f.append({"key": "a", "status": "ok", "x": 0.1})
    with open(path, "a") as out:
        out.write("b,ok,0.")  # the client was killed mid-write
    g = results.ResultsFile(path, ["key", "status", "x"])
    assert g.done() == {"a"}
    assert g.append({"key": "b", "status": "ok", "x": 0.2}) and not g.append({"key": "b", "status": "ok", "x": 0.2})
    assert [r["x"] for r in rows(path)] == ["0.1", "0.2"]


@pytest.mark.parametrize("args,message", [
    (["--set", "slump_height=1"], "unknown variable 'slump_height'"),
    (["--yield-stress", "10:200:0"], "is empty"),
    (["--yield-stress", "10,,20"], "empty item"),
    (["--dimension", "2.5"], "dimension is an integer"),
    (["--gate-lift-time", "0.02"], "shorter than 0.05 s"),
    (["--viscosity=-1,5"], "plastic_viscosity must be positive"),
    (["--end-time", "0"], "--end-time"),
    (["--mix", "99C"], "unknown mix 99C"),
    (["--mix", "30C", "--yield-stress", "10"], "--mix sets"),
])
def test_bad_input_is_refused_before_any_task(tmp_path, args, message):
    result = cli("lbox", *COARSE, *args, "--out", str(tmp_path))
    assert result.returncode == 2, result.stdout + result.stderr
    assert message in result.stderr
    assert not (tmp_path / "results.csv").exists(), "no task started"


def test_an_unknown_option_is_an_argparse_error(tmp_path):
    result = cli("lbox", *COARSE, "--yeild-stress", "10", "--out", str(tmp_path))
    assert result.returncode == 2 and "unrecognized arguments: --yeild-stress" in result.stderr


def test_values_only_the_fmu_can_judge_are_failed_rows_and_the_sweep_goes_on(tmp_path):
    # 2 mm is fine in 2D and too many particles in 3D: that run is a failed row with the reason
    result = cli("lbox", "--fmu", str(FMU2), "--dimension", "2,3", "--spacing", "0.002,0.025", "--end-time",
                 "0.01", "--interval", "0.01", "--serial", "--out", str(tmp_path))
    assert result.returncode == 0, result.stderr
    got = {(r["dimension"], r["particle_spacing"]): r for r in rows(tmp_path / "results.csv")}
    assert len(got) == 4
    failed = got[("3", "0.002")]
    assert failed["status"] == "error" and "max_particles" in failed["message"]
    assert all(r["status"] == "ok" for k, r in got.items() if k != ("3", "0.002"))


def test_the_map_has_three_panels_over_the_two_swept_inputs_with_the_mix_points(tmp_path):
    out = tmp_path / "sweep"
    result = cli("lbox", *COARSE, "--yield-stress", "10,100,200", "--viscosity", "5,60", "--end-time", "1.0",
                 "--interval", "0.1", "--serial", "--quiet", "--out", str(out))
    assert result.returncode == 0, result.stderr
    fits = tmp_path / "fits.csv"
    fits.write_text("key,status,mix,yield_stress,plastic_viscosity\na,ok,30C,40.0,20.0\nb,error,40C,,\n")
    result = cli("plot", str(out), "--mixes-fit", str(fits))
    assert result.returncode == 0, result.stderr
    assert "6 runs, yield_stress x plastic_viscosity" in result.stdout
    image = (out / "map.png").read_bytes()
    assert image[:8] == b"\x89PNG\r\n\x1a\n" and len(image) > 20_000


def test_the_map_asks_which_value_of_a_third_swept_input(tmp_path):
    (tmp_path / "results.csv").write_text(
        "key,status,yield_stress,plastic_viscosity,density,t200,t400,H2_H1\n"
        + "".join(f"k{i},ok,{y},{v},{d},0.5,1.0,0.9\n" for i, (y, v, d) in
                  enumerate((y, v, d) for y in (10, 20) for v in (5, 9) for d in (2300, 2350))))
    result = cli("plot", str(tmp_path))
    assert result.returncode != 0 and "--where" in result.stderr
    assert cli("plot", str(tmp_path), "--where", "density=2300").returncode == 0


def test_calibration_fits_mixes_as_tasks_or_says_the_library_lacks_the_fit(client, tmp_path):
    from scc_sweep import calibrate, worker
    from scc_sweep.archive import Archive

    archive = Archive(FMU2)
    argv = ["--fmu", str(FMU2), "--only", "30C,60C", "--out", str(tmp_path), "--quiet"]
    if not worker.has_rheology_fit(archive.library()):
        result = cli("calibrate", *argv)
        assert result.returncode == 2 and "has no scc_rheology_from_slump_flow" in result.stderr
        pytest.skip("this libscc has no scc_rheology_from_slump_flow: checked the message only")
    assert calibrate.main(argv, client=client) == 0
    got = {r["mix"]: r for r in rows(tmp_path / "fits.csv")}
    assert sorted(got) == ["30C", "60C"]
    for mix, r in got.items():
        assert r["status"] == "ok", r["message"]
        # the same fit in this process, through the same library: equal to the last bit
        expected = worker.fit_mix(archive.folder, archive.md, float(r["spread"]), float(r["t500"]),
                                  float(r["density"]))
        assert (float(r["yield_stress"]), float(r["plastic_viscosity"])) == (
            expected["yield_stress"], expected["plastic_viscosity"])
        assert 0 < float(r["yield_stress"]) < 200 and 0 < float(r["plastic_viscosity"]) < 200
    assert got["30C"]["spread"] == "0.655" and got["30C"]["t500"] == "0.81"
    again = cli("calibrate", *argv)
    assert again.returncode == 0 and "0 to fit" in again.stdout


def test_a_mix_the_fit_refuses_is_a_failed_row_and_the_others_are_fitted(tmp_path):
    from scc_sweep import worker
    from scc_sweep.archive import Archive

    if not worker.has_rheology_fit(Archive(FMU2).library()):
        pytest.skip("this libscc has no scc_rheology_from_slump_flow")
    mixes = tmp_path / "mixes.csv"
    mixes.write_text("mix,slump_spread_mm,t500_s,density_kg_m3\nstiff,450,2.0,2300\nfluid,680,1.2,2310\n")
    result = cli("calibrate", "--fmu", str(FMU2), "--mixes", str(mixes), "--serial", "--out", str(tmp_path / "c"))
    assert result.returncode == 0, result.stderr
    got = {r["mix"]: r for r in rows(tmp_path / "c" / "fits.csv")}
    assert got["stiff"]["status"] == "error" and "returned" in got["stiff"]["message"]
    assert got["fluid"]["status"] == "ok" and float(got["fluid"]["yield_stress"]) > 0


def test_a_process_that_extracted_the_fmu_removes_it_when_it_exits():
    # Every worker process extracts the archive once; the folder (about 10 MB) used to stay
    # in the temporary directory after the sweep.
    code = ("from scc_sweep import worker; import sys; "
            f"print(worker.extracted(sys.argv[1])[0])")
    out = subprocess.run([sys.executable, "-c", code, str(FMU2)], capture_output=True, text=True,
                         timeout=60, env=SWEEP_ENV, cwd=ROOT, check=True)
    folder = out.stdout.strip()
    assert folder and "scc-sweep-fmu-" in folder
    assert not os.path.exists(folder), f"{folder} was left behind"


def test_a_dask_worker_extracts_the_fmu_into_its_own_local_directory(client):
    # distributed removes a worker's local directory when it closes, and purges the
    # directories of killed workers at the next start; a folder of our own would stay.
    from scc_sweep import worker

    folders = client.gather([client.submit(worker.extracted, str(FMU2), pure=False)
                             for _ in range(2)])
    local = client.run(lambda dask_worker: dask_worker.local_directory)
    for folder, _ in folders:
        assert any(os.path.commonpath([folder, d]) == d for d in local.values()), (folder, local)
