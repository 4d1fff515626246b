/* Fracture mechanics through the C ABI (thesis Ch. 6, App. C-E): Table 6.4 from the Table 6.3
 * means read from data/, the hinge load and its inverse fit, and the error statuses. */
#include <stdlib.h>
#include <string.h>
#include "check.h"

#define MAX_ROWS 8
#define MAX_COLS 40

static char header[MAX_COLS][40];
static double table[MAX_ROWS][MAX_COLS];
static int n_cols = 0, n_rows = 0;

/* Reads the repository's data/fracture_c_mixes.csv (numeric cells; the mix name column reads
 * as 0). SCC_DATA_DIR is the repository's data/ folder, defined by the Makefile. */
#ifndef SCC_DATA_DIR
#define SCC_DATA_DIR "data"
#endif
static int read_table(void) {
  const char *path = SCC_DATA_DIR "/fracture_c_mixes.csv";
  FILE *f = fopen(path, "r");
  if (!f) return 0;
  char line[2048];
  if (!fgets(line, sizeof line, f)) { fclose(f); return 0; }
  for (char *tok = strtok(line, ",\r\n"); tok && n_cols < MAX_COLS; tok = strtok(NULL, ",\r\n"))
    snprintf(header[n_cols++], sizeof header[0], "%s", tok);
  while (n_rows < MAX_ROWS && fgets(line, sizeof line, f)) {
    int c = 0;
    for (char *tok = strtok(line, ",\r\n"); tok && c < MAX_COLS; tok = strtok(NULL, ",\r\n"))
      table[n_rows][c++] = atof(tok);
    n_rows++;
  }
  fclose(f);
  return n_rows;
}

static double cell(int row, const char *name) {
  for (int c = 0; c < n_cols; c++)
    if (strcmp(header[c], name) == 0) return table[row][c];
  fprintf(stderr, "no column %s\n", name);
  exit(EXIT_FAILURE);
}

int main(void) {
  CHECK(read_table() == 3);
  for (int r = 0; r < n_rows; r++) {
    double g_F = 0.0, a_l = 0.0;
    CHECK(scc_fracture_sbe(cell(r, "gf_shallow_mean_n_per_m"), cell(r, "gf_shallow_a_w"),
                           cell(r, "gf_deep_mean_n_per_m"), cell(r, "gf_deep_a_w"),
                           cell(r, "beam_depth_mm") * 1e-3, &g_F, &a_l) == SCC_OK);
    CHECK_REL(g_F, cell(r, "GF_n_per_m"), 0.015); /* Table 6.4 */
    CHECK_REL(a_l * 1e3, cell(r, "al_mm"), 0.03);
    double l_ch = scc_characteristic_length(cell(r, "e_gpa") * 1e9, cell(r, "GF_n_per_m"),
                                            cell(r, "fct_mpa") * 1e6);
    CHECK_REL(l_ch * 1e3, cell(r, "lch_mm"), 0.01); /* Table 6.5, Eq. 6.9 */
  }

  /* Work of fracture of a triangle: 0.5 J over a 90 x 100 mm ligament. */
  double d[3] = {0.0, 0.1e-3, 1.0e-3}, p[3] = {0.0, 1000.0, 0.0}, g_f = 0.0;
  CHECK(scc_work_of_fracture(d, p, 3, 0.1, 0.1, 0.01, &g_f) == SCC_OK);
  CHECK_REL(g_f, 0.5 / 0.009, 1e-12);
  CHECK_FAILS(scc_work_of_fracture(d, p, 2, 0.1, 0.1, 0.01, &g_f), SCC_INVALID_ARGUMENT, g_f);
  CHECK(strstr(scc_last_error(), "at least 3") != NULL);
  CHECK_FAILS(scc_work_of_fracture(d, p, 3, -0.1, 0.1, 0.01, &g_f), SCC_INVALID_ARGUMENT, g_f);
  CHECK_FAILS(scc_work_of_fracture(d, p, 3, 0.1, 0.1, 0.15, &g_f), SCC_INVALID_ARGUMENT, g_f);
  CHECK(strstr(scc_last_error(), "smaller than the beam depth") != NULL);
  double back[3] = {0.0, 1e-3, 0.5e-3};
  CHECK_FAILS(scc_work_of_fracture(back, p, 3, 0.1, 0.1, 0.01, &g_f), SCC_INVALID_ARGUMENT, g_f);
  CHECK(strstr(scc_last_error(), "must not decrease") != NULL);

  /* The hinge: the Table 6.5 law of the first mix, shallow notch, then fitted back. */
  SccBeam beam = {0.1, 0.1, 0.4, 0.01, 0.0};
  double a2 = cell(0, "a2_per_mm") * 1e3;
  SccBilinear law = {cell(0, "fct_mpa") * 1e6, cell(0, "a1_per_mm") * 1e3, a2,
                     a2 * cell(0, "wc_mm") * 1e-3};
  double e = cell(0, "e_gpa") * 1e9;
  enum { N = 60 };
  double cmod[N], load[N];
  for (int i = 0; i < N; i++) cmod[i] = 0.42e-3 * (double)(i * i) / ((N - 1) * (N - 1));
  CHECK(scc_hinge_load(&beam, &law, e, cmod, N, load) == SCC_OK);
  double peak = 0.0;
  for (int i = 0; i < N; i++) peak = load[i] > peak ? load[i] : peak;
  CHECK(peak > 3000.0 && peak < 8000.0);
  SccHingeFit fit;
  SccHingeFitUncertainty sd;
  CHECK(scc_hinge_fit_uncertainty(&beam, cmod, load, N, &fit, &sd) == SCC_OK);
  CHECK_REL(fit.law.f_t, law.f_t, 0.01);
  CHECK_REL(fit.e_modulus, e, 0.01);
  CHECK_REL(fit.w2, law.b2 / law.a2, 0.02);
  CHECK(fit.rms_error < 0.001 * peak);

  double unsorted[3] = {2e-5, 1e-5, 3e-5}, out[3] = {-1.0, -1.0, -1.0};
  CHECK(scc_hinge_load(&beam, &law, e, unsorted, 3, out) == SCC_INVALID_ARGUMENT);
  CHECK(strstr(scc_last_error(), "sorted") != NULL);
  CHECK(out[0] == -1.0 && out[1] == -1.0 && out[2] == -1.0);
  cmod[3] = NAN;
  CHECK(scc_hinge_load(&beam, &law, e, cmod, N, load) == SCC_INVALID_ARGUMENT);
  CHECK(scc_hinge_load(NULL, &law, e, cmod, N, load) == SCC_INVALID_ARGUMENT);
  CHECK(scc_hinge_fit(&beam, cmod, load, 3, &fit) == SCC_INVALID_ARGUMENT);
  CHECK(strstr(scc_last_error(), "at least 6") != NULL);
  SccBeam too_deep = {0.1, 0.1, 0.4, 0.12, 0.0};
  CHECK(scc_hinge_fit(&too_deep, cmod, load, N, &fit) == SCC_INVALID_ARGUMENT);

  CHECK(isnan(scc_characteristic_length(NAN, 90.0, 2.4e6)));
  CHECK(strstr(scc_last_error(), "E must be a finite number") != NULL);

  SccScaledLaw scaled;
  double f_t = 0.0;
  CHECK(scc_fracture_tensile_from_split(cell(0, "fst_mpa") * 1e6, &f_t) == SCC_OK);
  CHECK(scc_fracture_scale(&fit.law, cell(0, "GF_n_per_m"), f_t, &scaled) == SCC_OK);
  CHECK_REL(scaled.g_f, cell(0, "GF_n_per_m"), 1e-12);
  return check_report("test_fracture");
}
