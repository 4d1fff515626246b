"""Shared fixtures: the built libscc.so through ctypes, and the thesis data tables."""
import csv
import ctypes
import os
import pathlib

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
DATA = ROOT / "data"  # the repository's copy of the thesis tables (tests/data_drift.rs)

SCC_OK, SCC_INVALID_ARGUMENT, SCC_OUT_OF_RANGE, SCC_NOT_CONVERGED, SCC_INTERNAL_ERROR = range(5)


def _load():
    path = os.environ.get("SCC_LIB", str(ROOT / "target" / "release" / "libscc.so"))
    lib = ctypes.CDLL(path)
    lib.scc_version.restype = ctypes.c_char_p
    lib.scc_last_error.restype = ctypes.c_char_p
    return lib


@pytest.fixture(scope="session")
def lib():
    return _load()


def last_error(lib) -> str:
    return lib.scc_last_error().decode()


def read_table(name):
    """Rows of a thesis table in data/ as dicts of strings."""
    with open(DATA / name, newline="") as f:
        return list(csv.DictReader(f))


def declare(lib, name, *argtypes, restype=ctypes.c_int):
    fn = getattr(lib, name)
    fn.argtypes = list(argtypes)
    fn.restype = restype
    return fn
