"""scc_sweep: many runs of the libscc FMUs as Dask tasks (sweeps, maps, calibration).

    python -m scc_sweep lbox --yield-stress 10:200:8 --viscosity 5:120:8 --out sweep/
    python -m scc_sweep plot sweep/
    python -m scc_sweep calibrate --mixes data/lbox_c_mixes.csv --out calib/

Each task is one FMU instance through fmpy on a Dask worker (a LocalCluster sized to the
machine, or a running cluster given by ``--scheduler``); the archive travels to the workers
as a Dask worker plugin, so they need no shared file system. Every finished run is appended
at once to ``results.csv``; a sweep started again with the same arguments runs only what is
missing. See docs/SWEEPS.md.
"""
__version__ = "0.1.0"
