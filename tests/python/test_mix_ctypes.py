"""Mix design through ctypes (thesis Ch. 4), against the thesis tables in data/."""
import ctypes
import math

import pytest

from conftest import (SCC_INVALID_ARGUMENT, SCC_INTERNAL_ERROR, SCC_OK, SCC_OUT_OF_RANGE,
                      declare, last_error, read_table)

D = ctypes.c_double
PD = ctypes.POINTER(D)
MIX_FIELDS = ["cement", "ggbs", "water", "superplasticizer", "limestone_powder",
              "fine_limestone", "sand", "coarse_aggregate"]


class Mix(ctypes.Structure):
    _fields_ = [(name, D) for name in MIX_FIELDS]


class Densities(ctypes.Structure):
    _fields_ = [(name, D) for name in MIX_FIELDS]


class Properties(ctypes.Structure):
    _fields_ = [(name, D) for name in [
        "volume", "phi_filler", "phi_fine", "phi_coarse", "plastic_viscosity", "paste_volume",
        "solids_volume", "paste_to_solids", "water_to_powder", "w_cm", "density"]]


class Request(ctypes.Structure):
    _fields_ = [(name, D) for name in [
        "target_strength", "target_viscosity", "water", "sp_fraction", "ggbs_fraction",
        "air_volume", "w_cm", "paste_viscosity", "t1", "t2", "t3", "cementitious",
        "limestone_powder", "fine", "coarse"]] + [
        ("strength_law", ctypes.c_uint32), ("solids", ctypes.c_uint32)]


class Design(ctypes.Structure):
    _fields_ = [("before_scaling", Mix), ("volume_before_scaling", D), ("mix", Mix),
                ("properties", Properties)] + [(n, D) for n in [
                    "w_cm", "paste_viscosity", "t1", "t2", "t3", "viscosity_deviation",
                    "fine_share", "coarse_volume"]] + [
                ("viscosity_accepted", ctypes.c_int32), ("efnarc_violations", ctypes.c_uint32),
                ("accepted", ctypes.c_int32), ("reserved", ctypes.c_uint32)]


SOLIDS_SPLIT, SOLIDS_AMOUNTS = 0, 1
EFNARC_COARSE_MASS = 4


@pytest.fixture
def api(lib):
    class Api:
        strength = declare(lib, "scc_strength_from_wcm", D, PD)
        inverse = declare(lib, "scc_wcm_for_strength", D, PD)
        paste = declare(lib, "scc_paste_viscosity", D, PD)
        properties = declare(lib, "scc_mix_properties", ctypes.POINTER(Mix),
                             ctypes.POINTER(Densities), D, D, ctypes.POINTER(Properties))
        request_default = declare(lib, "scc_mix_design_request_default",
                                  ctypes.POINTER(Request), restype=None)
        design = declare(lib, "scc_mix_design", ctypes.POINTER(Request),
                         ctypes.POINTER(Densities), ctypes.POINTER(Design))
        slump = declare(lib, "scc_yield_stress_from_slump", D, D, D, PD)
        densities_default = declare(lib, "scc_densities_default", ctypes.POINTER(Densities),
                                    restype=None)
    return Api


def c_mix(row):
    return Mix(float(row["cement"]), float(row["ggbs"]), float(row["water"]), float(row["sp"]),
               float(row["lp"]), float(row["fa_lp_coarse"]), float(row["fa_sand"]),
               float(row["ca"]))


def test_strength_law_round_trip(api):
    f = D()
    assert api.strength(0.40, ctypes.byref(f)) == SCC_OK
    assert f.value == pytest.approx(70.7e6, rel=5e-3)
    w = D()
    assert api.inverse(f.value, ctypes.byref(w)) == SCC_OK
    assert w.value == pytest.approx(0.40, rel=1e-12)


@pytest.mark.parametrize("w_cm", [math.nan, -0.4, 0.0, math.inf])
def test_bad_wcm_is_invalid_and_leaves_output(api, lib, w_cm):
    f = D(-1.0)
    assert api.strength(w_cm, ctypes.byref(f)) == SCC_INVALID_ARGUMENT
    assert f.value == -1.0
    assert "w/cm" in last_error(lib)


def test_unreachable_strength_is_out_of_range(api, lib):
    w = D()
    assert api.inverse(500e6, ctypes.byref(w)) == SCC_OUT_OF_RANGE
    assert "not reachable" in last_error(lib)


def test_null_output_is_invalid(api):
    assert api.strength(0.4, None) == SCC_INVALID_ARGUMENT


def test_paste_viscosity_reproduces_table_4_2(api):
    for row in read_table("paste_viscosity.csv"):
        eta = D()
        assert api.paste(float(row["w_cm"]), ctypes.byref(eta)) == SCC_OK
        assert eta.value == pytest.approx(float(row["eta_paste_plus_air_pa_s"]), abs=1e-12)


@pytest.mark.parametrize("w_cm", [0.30, 0.64, 0.9])
def test_paste_outside_table_is_out_of_range(api, lib, w_cm):
    eta = D(-1.0)
    assert api.paste(w_cm, ctypes.byref(eta)) == SCC_OUT_OF_RANGE
    assert eta.value == -1.0
    assert "Table 4.2" in last_error(lib)


def test_c_mixes_match_table_5_2(api):
    for row in read_table("lbox_c_mixes.csv"):
        mix = c_mix(row)
        eta = D()
        assert api.paste(float(row["w_cm"]), ctypes.byref(eta)) == SCC_OK
        p = Properties()
        assert api.properties(ctypes.byref(mix), None, eta.value, 0.02, ctypes.byref(p)) == SCC_OK
        assert p.plastic_viscosity == pytest.approx(float(row["plastic_viscosity_pa_s"]), rel=0.03)
        assert p.volume == pytest.approx(1.0, abs=0.002)


def test_p_s_matches_the_fracture_table(api):
    for row in read_table("fracture_c_mixes.csv"):
        mix = c_mix(row)
        eta = D()
        assert api.paste(float(row["w_cm"]), ctypes.byref(eta)) == SCC_OK
        p = Properties()
        assert api.properties(ctypes.byref(mix), None, eta.value, 0.02, ctypes.byref(p)) == SCC_OK
        assert p.paste_to_solids == pytest.approx(float(row["p_s"]), abs=0.01)


@pytest.mark.parametrize("field,value,status,word", [
    ("sand", -5.0, SCC_INVALID_ARGUMENT, "sand"),
    ("water", math.nan, SCC_INVALID_ARGUMENT, "water"),
    ("coarse_aggregate", 1e5, SCC_OUT_OF_RANGE, "coarse aggregate"),
])
def test_bad_mix_is_refused_and_output_untouched(api, lib, field, value, status, word):
    row = read_table("lbox_c_mixes.csv")[0]
    mix = c_mix(row)
    setattr(mix, field, value)
    p = Properties(volume=-7.0)
    assert api.properties(ctypes.byref(mix), None, 0.11, 0.02, ctypes.byref(p)) == status
    assert p.volume == -7.0
    assert word in last_error(lib)


def test_null_mix_and_output(api, lib):
    p = Properties()
    assert api.properties(None, None, 0.11, 0.02, ctypes.byref(p)) == SCC_INVALID_ARGUMENT
    assert "mix is NULL" in last_error(lib)
    mix = c_mix(read_table("lbox_c_mixes.csv")[0])
    assert api.properties(ctypes.byref(mix), None, 0.11, 0.02, None) == SCC_INVALID_ARGUMENT


def example_request(api, row):
    r = Request()
    api.request_default(ctypes.byref(r))
    r.target_strength = float(row["target_fcu_mpa"]) * 1e6
    r.target_viscosity = float(row["target_eta_pa_s"])
    r.w_cm = float(row["w_cm"])
    r.paste_viscosity = float(row["eta_paste"])
    r.water = float(row["water_in"])
    r.sp_fraction = float(row["sp_pct_cm"]) / 100
    if row["t1"]:
        r.solids = SOLIDS_SPLIT
        r.t1, r.t2, r.t3 = float(row["t1"]), float(row["t2"]), float(row["t3"])
    else:
        r.solids = SOLIDS_AMOUNTS
        r.cementitious, r.limestone_powder = float(row["cm_in"]), float(row["lp_in"])
        r.fine, r.coarse = float(row["fa_in"]), float(row["ca_in"])
    return r


def test_worked_examples(api):
    for row in read_table("mix_design_examples.csv"):
        r = example_request(api, row)
        d = Design()
        assert api.design(ctypes.byref(r), None, ctypes.byref(d)) == SCC_OK
        eta = d.properties.plastic_viscosity
        if row["t1"]:  # Tables 4.3, 4.4: the printed digits
            assert round(eta, 2) == pytest.approx(float(row["eta_mix_out"]), abs=1e-9)
            assert round(100 * d.viscosity_deviation, 2) == pytest.approx(float(row["diff_pct"]))
            assert round(d.mix.limestone_powder, 1) == pytest.approx(
                float(row["lp_out"]), abs=0.06)
        else:  # design-chart examples: within 1.5 %, same verdict
            assert eta == pytest.approx(float(row["eta_mix_out"]), rel=0.015)
            assert bool(d.viscosity_accepted) == (abs(float(row["diff_pct"])) <= 5)
    table_4_3 = next(r for r in read_table("mix_design_examples.csv")
                     if "Table 4.3" in r["source"])
    d = Design()
    assert api.design(ctypes.byref(example_request(api, table_4_3)), None,
                      ctypes.byref(d)) == SCC_OK
    assert d.efnarc_violations & EFNARC_COARSE_MASS


@pytest.mark.parametrize("field,value,status", [
    ("target_viscosity", math.nan, SCC_INVALID_ARGUMENT),
    ("water", -1.0, SCC_INVALID_ARGUMENT),
    ("t3", 2.0, SCC_INVALID_ARGUMENT),
    ("w_cm", 0.9, SCC_OUT_OF_RANGE),
    ("solids", 42, SCC_INVALID_ARGUMENT),
])
def test_bad_design_requests(api, lib, field, value, status):
    r = Request()
    api.request_default(ctypes.byref(r))
    setattr(r, field, value)
    d = Design(volume_before_scaling=-3.0)
    assert api.design(ctypes.byref(r), None, ctypes.byref(d)) == status
    assert d.volume_before_scaling == -3.0
    assert last_error(lib)


def test_slump_yield_stress_of_the_c_mixes(api):
    for row in read_table("lbox_c_mixes.csv"):
        tau = D()
        spread = float(row["slump_spread_mm"]) / 1000
        assert api.slump(spread, float(row["density_kg_m3"]), 0.0, ctypes.byref(tau)) == SCC_OK
        assert 16 < tau.value < 34


def test_slump_errors(api, lib):
    tau = D(-1.0)
    assert api.slump(0.3, 2300.0, 0.0, ctypes.byref(tau)) == SCC_OUT_OF_RANGE
    assert "thin-layer" in last_error(lib)
    assert api.slump(math.nan, 2300.0, 0.0, ctypes.byref(tau)) == SCC_INVALID_ARGUMENT
    assert api.slump(0.7, 2300.0, 0.0, None) == SCC_INVALID_ARGUMENT
    assert tau.value == -1.0


def test_no_input_reaches_internal_error(api):
    values = [math.nan, math.inf, -math.inf, -1.0, 0.0, 1e-300, 1e300, 0.4, 5.0]
    for v in values:
        out = D()
        for fn in (api.strength, api.inverse, api.paste):
            assert fn(v, ctypes.byref(out)) != SCC_INTERNAL_ERROR
        for w in values:
            assert api.slump(v, w, 0.0, ctypes.byref(out)) != SCC_INTERNAL_ERROR
            r = Request()
            api.request_default(ctypes.byref(r))
            r.target_viscosity, r.water = v, w
            assert api.design(ctypes.byref(r), None, ctypes.byref(Design())) != SCC_INTERNAL_ERROR


class ChartFit(ctypes.Structure):
    _fields_ = [(n, D) for n in ["grade", "w_cm", "paste_viscosity", "viscosity_min",
                                 "viscosity_max"]] + [
        ("a", D * 4), ("b", D * 4), ("r_squared", D * 4), ("water_to_powder_min", D),
        ("points", ctypes.c_uint32), ("water_to_powder_relaxed", ctypes.c_uint32)]


def test_chart_fit_passes_through_the_best_fit_example(lib):
    fit_fn = declare(lib, "scc_mix_chart_fit", D, ctypes.POINTER(ChartFit))
    row = next(r for r in read_table("mix_design_examples.csv") if r["example"] == "4.5.1-a")
    fit = ChartFit()
    assert fit_fn(float(row["target_fcu_mpa"]) * 1e6, ctypes.byref(fit)) == SCC_OK
    eta = float(row["target_eta_pa_s"])
    total = sum(float(row[k]) for k in ("cm_in", "lp_in", "fa_in", "ca_in"))
    assert fit.a[3] * eta ** fit.b[3] * eta == pytest.approx(total, rel=0.03)
    assert fit.a[0] * eta ** fit.b[0] * eta == pytest.approx(float(row["cm_in"]), rel=0.03)
    bad = ChartFit(grade=-1.0)
    assert fit_fn(20e6, ctypes.byref(bad)) == SCC_OUT_OF_RANGE
    assert bad.grade == -1.0


class ChartPoint(ctypes.Structure):
    _fields_ = [(n, D) for n in [
        "target_viscosity", "t1", "t2", "t3", "cementitious", "limestone_powder", "sand",
        "coarse_aggregate", "water", "superplasticizer", "total_volume", "w_cm",
        "water_to_powder", "sand_share", "paste_to_solids", "deviation", "viscosity"]]


def test_chart_points_count_then_fill(lib):
    fn = declare(lib, "scc_mix_chart_points", D, D, ctypes.POINTER(ChartPoint), ctypes.c_size_t,
                 ctypes.POINTER(ctypes.c_size_t))
    n = ctypes.c_size_t()
    assert fn(70e6, 1.0, None, 0, ctypes.byref(n)) == SCC_OK
    assert n.value > 100
    points = (ChartPoint * n.value)()
    again = ctypes.c_size_t()
    assert fn(70e6, 1.0, points, n.value, ctypes.byref(again)) == SCC_OK
    assert again.value == n.value
    assert all(abs(p.deviation) <= 0.05 and 0.48 <= p.sand_share <= 0.55 for p in points)
    assert fn(70e6, 1.0, None, 3, ctypes.byref(n)) == SCC_INVALID_ARGUMENT
    assert fn(70e6, 1e-9, None, 0, ctypes.byref(n)) == SCC_OUT_OF_RANGE
