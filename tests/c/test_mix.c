/* Mix design through the C ABI (thesis Ch. 4): results, error statuses, untouched outputs. */
#include <string.h>
#include "check.h"

static SccMix c70_mix(void) {
  /* Mix 70C of thesis Table 5.1 (lbox_c_mixes.csv), used only as a realistic input here;
   * the data-driven comparison with Table 5.2 is in tests/mix_validation.rs and the Python test. */
  SccMix m = {345.0, 115.0, 184.0, 3.3, 170.0, 255.0, 478.0, 756.0};
  return m;
}

static void strength(void) {
  double f_cu = 0.0, w_cm = 0.0;
  CHECK(scc_strength_from_wcm(0.40, &f_cu) == SCC_OK);
  CHECK_REL(f_cu, 70.7e6, 0.005); /* Eq. 4.1, §4.4.1: C70 <-> w/cm 0.40 */
  CHECK(strcmp(scc_last_error(), "") == 0);
  CHECK(scc_wcm_for_strength(f_cu, &w_cm) == SCC_OK);
  CHECK_REL(w_cm, 0.40, 1e-12);
  double plain = 0.0, corrected = 0.0;
  CHECK(scc_wcm_for_strength_law(30e6, SCC_STRENGTH_ABRAMS, &plain) == SCC_OK);
  CHECK(scc_wcm_for_strength_law(30e6, SCC_STRENGTH_LOW_CORRECTED, &corrected) == SCC_OK);
  CHECK_REL(corrected / plain, 0.86, 1e-12); /* §4.2: -14 % at 30 MPa */
  CHECK_FAILS(scc_wcm_for_strength_law(30e6, 7, &w_cm), SCC_INVALID_ARGUMENT, w_cm);

  CHECK_FAILS(scc_strength_from_wcm(NAN, &f_cu), SCC_INVALID_ARGUMENT, f_cu);
  CHECK(strstr(scc_last_error(), "w/cm") != NULL);
  CHECK_FAILS(scc_strength_from_wcm(-0.4, &f_cu), SCC_INVALID_ARGUMENT, f_cu);
  CHECK_FAILS(scc_wcm_for_strength(500e6, &w_cm), SCC_OUT_OF_RANGE, w_cm);
  CHECK(scc_strength_from_wcm(0.4, NULL) == SCC_INVALID_ARGUMENT);
}

static void paste(void) {
  double eta = 0.0;
  CHECK(scc_paste_viscosity(0.40, &eta) == SCC_OK);
  CHECK_REL(eta, 0.34, 1e-12); /* Table 4.2 row C70 */
  CHECK(scc_paste_viscosity(0.435, &eta) == SCC_OK);
  CHECK(eta < 0.34 && eta > 0.29); /* between the 0.40 and 0.47 rows */
  CHECK_FAILS(scc_paste_viscosity(0.30, &eta), SCC_OUT_OF_RANGE, eta);
  CHECK(strstr(scc_last_error(), "Table 4.2") != NULL);
  CHECK_FAILS(scc_paste_viscosity(0.70, &eta), SCC_OUT_OF_RANGE, eta);
  CHECK_FAILS(scc_paste_viscosity(NAN, &eta), SCC_INVALID_ARGUMENT, eta);
  CHECK(scc_paste_viscosity(0.4, NULL) == SCC_INVALID_ARGUMENT);
}

static void properties(void) {
  SccDensities rho;
  scc_densities_default(&rho);
  CHECK(rho.cement == 2950.0 && rho.fine_limestone == 2400.0 && rho.sand == 2650.0);
  scc_densities_default(NULL); /* NULL-safe */

  SccMix m = c70_mix();
  SccMixProperties p, q;
  double eta_paste = 0.0;
  CHECK(scc_paste_viscosity(0.40, &eta_paste) == SCC_OK);
  CHECK(scc_mix_properties(&m, NULL, eta_paste, 0.02, &p) == SCC_OK);
  CHECK(fabs(p.volume - 1.0) < 0.002);
  CHECK(fabs(p.plastic_viscosity - 10.22) < 0.03 * 10.22); /* Table 5.2, 70C */
  CHECK(fabs(p.paste_volume + p.solids_volume - p.volume) < 1e-12);
  CHECK_REL(p.paste_to_solids, p.paste_volume / p.solids_volume, 1e-12);
  CHECK_REL(p.w_cm, 184.0 / 460.0, 1e-12);
  CHECK(scc_mix_properties(&m, &rho, eta_paste, 0.02, &q) == SCC_OK);
  CHECK(q.plastic_viscosity == p.plastic_viscosity); /* NULL densities == defaults */

  /* errors leave the output untouched */
  SccMixProperties untouched;
  memset(&untouched, 0x5a, sizeof untouched);
  SccMixProperties out = untouched;
  SccMix bad = m;
  bad.sand = -1.0;
  CHECK(scc_mix_properties(&bad, NULL, eta_paste, 0.02, &out) == SCC_INVALID_ARGUMENT);
  CHECK(strstr(scc_last_error(), "sand") != NULL);
  CHECK(memcmp(&out, &untouched, sizeof out) == 0);
  bad = m;
  bad.water = NAN;
  CHECK(scc_mix_properties(&bad, NULL, eta_paste, 0.02, &out) == SCC_INVALID_ARGUMENT);
  CHECK(scc_mix_properties(NULL, NULL, eta_paste, 0.02, &out) == SCC_INVALID_ARGUMENT);
  CHECK(strstr(scc_last_error(), "mix is NULL") != NULL);
  CHECK(scc_mix_properties(&m, NULL, eta_paste, 0.02, NULL) == SCC_INVALID_ARGUMENT);
  CHECK(scc_mix_properties(&m, NULL, -0.3, 0.02, &out) == SCC_INVALID_ARGUMENT);
  CHECK(scc_mix_properties(&m, NULL, eta_paste, 0.9, &out) == SCC_OUT_OF_RANGE);
  SccDensities zero = rho;
  zero.ggbs = 0.0;
  CHECK(scc_mix_properties(&m, &zero, eta_paste, 0.02, &out) == SCC_INVALID_ARGUMENT);
  bad = m;
  bad.coarse_aggregate = 10000.0; /* beyond the packing limit 0.74 */
  CHECK(scc_mix_properties(&bad, NULL, eta_paste, 0.02, &out) == SCC_OUT_OF_RANGE);
  CHECK(memcmp(&out, &untouched, sizeof out) == 0);
}

static void design(void) {
  SccMixDesignRequest r;
  scc_mix_design_request_default(&r);
  scc_mix_design_request_default(NULL);
  CHECK(r.target_strength == 70e6 && r.target_viscosity == 11.0 && r.solids == SCC_SOLIDS_SPLIT);
  SccMixDesign d;
  CHECK(scc_mix_design(&r, NULL, &d) == SCC_OK);
  /* §4.4.1, Table 4.3: even split, -0.68 %, CA above the EFNARC limit */
  CHECK(fabs(d.mix.coarse_aggregate - 1121.0) < 0.5);
  CHECK(fabs(100.0 * d.viscosity_deviation + 0.68) < 0.005);
  CHECK(d.viscosity_accepted == 1);
  CHECK((d.efnarc_violations & SCC_EFNARC_COARSE_MASS) != 0);
  CHECK(d.accepted == 0);

  r.t1 = 1.25; r.t2 = 0.64; r.t3 = 1.25; /* Table 4.4 */
  CHECK(scc_mix_design(&r, NULL, &d) == SCC_OK);
  CHECK(fabs(d.properties.plastic_viscosity - 10.99) < 0.005);
  CHECK(d.accepted == 1);
  CHECK((d.efnarc_violations & ~(uint32_t)SCC_EFNARC_FINE_SHARE) == 0);

  r.solids = SCC_SOLIDS_AUTO;
  CHECK(scc_mix_design(&r, NULL, &d) == SCC_OK);
  CHECK(d.accepted == 1 && fabs(d.t1 * d.t2 * d.t3 - 1.0) < 1e-9);

  r.solids = SCC_SOLIDS_AMOUNTS; /* §4.5.1 example 4.5.1-c: rejected at +17 % */
  r.target_viscosity = 12.0;
  r.cementitious = 408.0; r.limestone_powder = 120.0; r.fine = 720.0; r.coarse = 912.0;
  CHECK(scc_mix_design(&r, NULL, &d) == SCC_OK);
  CHECK(d.viscosity_accepted == 0 && d.viscosity_deviation > 0.15);

  SccMixDesign untouched;
  memset(&untouched, 0x33, sizeof untouched);
  SccMixDesign out = untouched;
  scc_mix_design_request_default(&r);
  r.t3 = 1.3; /* product != 1 */
  CHECK(scc_mix_design(&r, NULL, &out) == SCC_INVALID_ARGUMENT);
  CHECK(strstr(scc_last_error(), "t1 * t2 * t3") != NULL);
  scc_mix_design_request_default(&r);
  r.w_cm = 0.8; /* outside Table 4.2 */
  CHECK(scc_mix_design(&r, NULL, &out) == SCC_OUT_OF_RANGE);
  scc_mix_design_request_default(&r);
  r.target_viscosity = NAN;
  CHECK(scc_mix_design(&r, NULL, &out) == SCC_INVALID_ARGUMENT);
  scc_mix_design_request_default(&r);
  r.water = -180.0;
  CHECK(scc_mix_design(&r, NULL, &out) == SCC_INVALID_ARGUMENT);
  scc_mix_design_request_default(&r);
  r.solids = 9;
  CHECK(scc_mix_design(&r, NULL, &out) == SCC_INVALID_ARGUMENT);
  CHECK(scc_mix_design(NULL, NULL, &out) == SCC_INVALID_ARGUMENT);
  CHECK(scc_mix_design(&r, NULL, NULL) == SCC_INVALID_ARGUMENT);
  CHECK(memcmp(&out, &untouched, sizeof out) == 0);
}

static void chart(void) {
  SccChartFit fit;
  CHECK(scc_mix_chart_fit(70e6, &fit) == SCC_OK);
  CHECK(fit.points > 1000 && fit.w_cm == 0.40);
  CHECK(fit.water_to_powder_min == 0.85 && fit.water_to_powder_relaxed == 0);
  CHECK(fit.viscosity_min > 3.5 && fit.viscosity_max < 16.0);
  for (int i = 0; i < 4; i++) CHECK(fit.r_squared[i] > 0.9 && fit.b[i] < 0.0);
  SccChartFit untouched;
  memset(&untouched, 0x11, sizeof untouched);
  SccChartFit out = untouched;
  /* grade 80 (w/p bound relaxed) is covered by the Rust and CLI tests: a chart under
   * valgrind takes ~15 s */
  CHECK(scc_mix_chart_fit(95e6, &out) == SCC_OUT_OF_RANGE);

  size_t n = 0, n_again = 0;
  CHECK(scc_mix_chart_points(70e6, 1.0, NULL, 0, &n) == SCC_OK);
  CHECK(n > 100);
  SccChartPoint *points = calloc(n, sizeof *points);
  CHECK(points != NULL);
  if (points) {
    CHECK(scc_mix_chart_points(70e6, 1.0, points, n, &n_again) == SCC_OK && n_again == n);
    for (size_t i = 0; i < n; i++) {
      CHECK(fabs(points[i].deviation) <= 0.05 && fabs(points[i].total_volume - 1.0) < 1e-9);
      CHECK(fabs(points[i].t1 * points[i].t2 * points[i].t3 - 1.0) <= 1e-4);
    }
    free(points);
  }
  CHECK(scc_mix_chart_points(70e6, 1.0, NULL, 5, &n) == SCC_INVALID_ARGUMENT);
  CHECK(scc_mix_chart_points(70e6, NAN, NULL, 0, &n) == SCC_INVALID_ARGUMENT);
  CHECK(scc_mix_chart_points(70e6, 1.0, NULL, 0, NULL) == SCC_INVALID_ARGUMENT);
  CHECK(scc_mix_chart_fit(NAN, &out) == SCC_INVALID_ARGUMENT);
  CHECK(scc_mix_chart_fit(70e6, NULL) == SCC_INVALID_ARGUMENT);
  CHECK(memcmp(&out, &untouched, sizeof out) == 0);
}

static void slump(void) {
  double tau = 0.0;
  CHECK(scc_yield_stress_from_slump(0.655, 2310.0, 0.0, &tau) == SCC_OK);
  CHECK(tau > 16.0 && tau < 34.0);
  double tau_explicit = 0.0;
  CHECK(scc_yield_stress_from_slump(0.655, 2310.0, 0.0055, &tau_explicit) == SCC_OK);
  CHECK(fabs(tau_explicit / tau - 1.0) < 0.01);
  CHECK_FAILS(scc_yield_stress_from_slump(0.30, 2310.0, 0.0, &tau), SCC_OUT_OF_RANGE, tau);
  CHECK_FAILS(scc_yield_stress_from_slump(-0.6, 2310.0, 0.0, &tau), SCC_INVALID_ARGUMENT, tau);
  CHECK_FAILS(scc_yield_stress_from_slump(0.6, NAN, 0.0, &tau), SCC_INVALID_ARGUMENT, tau);
  CHECK_FAILS(scc_yield_stress_from_slump(0.6, 2300.0, -1.0, &tau), SCC_INVALID_ARGUMENT, tau);
  CHECK(scc_yield_stress_from_slump(0.6, 2300.0, 0.0, NULL) == SCC_INVALID_ARGUMENT);
}

/* The rheology of a slump-flow test: tau_y by the closed form above, eta from t500. */
static void rheology(void) {
  SccRheology r = {0.0, 0.0};
  CHECK(scc_rheology_from_slump_flow(0.655, 1.40, 2310.3, &r) == SCC_OK);
  double tau = 0.0;
  CHECK(scc_yield_stress_from_slump(0.655, 2310.3, 0.0, &tau) == SCC_OK);
  CHECK_REL(r.yield_stress, tau, 1e-12);
  CHECK(r.plastic_viscosity > 10.0 && r.plastic_viscosity < 100.0);
  /* A slower test of the same spread needs a more viscous mix. */
  SccRheology slower = {0.0, 0.0};
  CHECK(scc_rheology_from_slump_flow(0.655, 2.0, 2310.3, &slower) == SCC_OK);
  CHECK(slower.plastic_viscosity > r.plastic_viscosity);
  const SccRheology sentinel = {-7.0, -7.0};
  struct { double spread, t500, density; SccStatus status; } bad[] = {
      {NAN, 1.4, 2310.0, SCC_INVALID_ARGUMENT}, {0.655, 0.0, 2310.0, SCC_INVALID_ARGUMENT},
      {0.655, 1.4, INFINITY, SCC_INVALID_ARGUMENT}, {0.45, 1.4, 2310.0, SCC_OUT_OF_RANGE},
      {0.655, 60.0, 2310.0, SCC_OUT_OF_RANGE}};
  for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
    SccRheology out = sentinel;
    CHECK(scc_rheology_from_slump_flow(bad[i].spread, bad[i].t500, bad[i].density, &out) ==
          bad[i].status);
    CHECK(out.yield_stress == sentinel.yield_stress &&
          out.plastic_viscosity == sentinel.plastic_viscosity);
    CHECK(scc_last_error()[0] != '\0');
  }
  CHECK(scc_rheology_from_slump_flow(0.655, 1.4, 2310.0, NULL) == SCC_INVALID_ARGUMENT);
}

int main(void) {
  rheology();
  strength();
  paste();
  properties();
  design();
  chart();
  slump();
  return check_report("test_mix");
}
