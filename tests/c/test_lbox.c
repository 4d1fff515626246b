/* The L-box simulation through the C ABI: defaults, a short 2D run, and every refusal. */
#include <string.h>
#include "check.h"

int main(void) {
  SccLboxConfig config;
  scc_lbox_config_default(&config);
  CHECK(config.bars == 2 && config.dimension == 3 && config.aggregates == 0);
  CHECK_REL(config.density, 2310.0, 1e-12);
  CHECK_REL(config.fill_height * config.width * config.hopper_length, 0.012, 1e-12);

  /* A fast run: the 2D mid-plane slice at 12.5 mm, gate lifted in 0.1 s. */
  config.dimension = 2;
  config.particle_spacing = 0.0125;
  config.gate_lift_time = 0.1;
  SccLbox *lbox = NULL;
  CHECK(scc_lbox_new(&config, &lbox) == SCC_OK && lbox != NULL);
  CHECK(scc_lbox_advance(lbox, 0.1) == SCC_OK);
  SccLboxObservation o;
  memset(&o, 0, sizeof o);
  CHECK(scc_lbox_observe(lbox, &o) == SCC_OK);
  CHECK_REL(o.time, 0.1, 1e-9);
  CHECK(o.flow_front > 0.0 && o.flow_front < 0.2);
  CHECK(o.t200 == -1.0 && o.t400 == -1.0 && o.stopped == 0);
  CHECK(o.h1 > 0.5 && o.h1 < 0.6);
  CHECK(o.volume_error > -0.005 && o.volume_error < 0.005);
  CHECK(scc_lbox_advance(lbox, NAN) == SCC_INVALID_ARGUMENT);
  CHECK(strstr(scc_last_error(), "t_end") != NULL);
  CHECK(scc_lbox_observe(lbox, NULL) == SCC_INVALID_ARGUMENT);
  CHECK(scc_lbox_advance(lbox, 0.05) == SCC_INVALID_ARGUMENT && strstr(scc_last_error(), "backwards"));

  /* A budget of 2 steps stops the next call, which then changes nothing. */
  CHECK(scc_lbox_set_budget(lbox, 0.0, 2) == SCC_OK);
  SccLboxObservation before = o;
  CHECK(scc_lbox_advance(lbox, 0.2) == SCC_CANCELLED);
  CHECK(scc_lbox_observe(lbox, &o) == SCC_OK);
  CHECK(o.time == before.time && o.flow_front == before.flow_front && o.h1 == before.h1);
  CHECK(o.h2 == before.h2 && o.kinetic_energy == before.kinetic_energy);
  CHECK(o.volume_error == before.volume_error && o.stopped == before.stopped);
  CHECK(scc_lbox_cancel(lbox) == SCC_OK);
  CHECK(scc_lbox_set_budget(lbox, 0.0, 0) == SCC_OK);
  CHECK(scc_lbox_advance(lbox, 0.2) == SCC_CANCELLED && strstr(scc_last_error(), "cancelled"));
  CHECK(scc_lbox_advance(lbox, 0.2) == SCC_OK);
  scc_lbox_free(lbox);
  /* A freed handle is refused, never dereferenced. */
  CHECK(scc_lbox_observe(lbox, &o) == SCC_INVALID_ARGUMENT && strstr(scc_last_error(), "live handle"));
  scc_lbox_free(lbox);

  /* Refusals: the handle stays NULL and the message names the field. */
  SccLbox *none = NULL;
  CHECK(scc_lbox_new(NULL, &none) == SCC_INVALID_ARGUMENT && none == NULL);
  SccLboxConfig bad = config;
  bad.bars = 1;
  CHECK(scc_lbox_new(&bad, &none) == SCC_INVALID_ARGUMENT && strstr(scc_last_error(), "bars"));
  bad = config;
  bad.plastic_viscosity = NAN;
  CHECK(scc_lbox_new(&bad, &none) == SCC_INVALID_ARGUMENT && strstr(scc_last_error(), "plastic_viscosity"));
  bad = config;
  bad.yield_stress = -1.0;
  CHECK(scc_lbox_new(&bad, &none) == SCC_INVALID_ARGUMENT);
  bad = config;
  bad.dimension = 4;
  CHECK(scc_lbox_new(&bad, &none) == SCC_INVALID_ARGUMENT);
  bad = config;
  bad.particle_spacing = 0.1;
  CHECK(scc_lbox_new(&bad, &none) == SCC_OUT_OF_RANGE && strstr(scc_last_error(), "particle_spacing"));
  bad = config;
  bad.aggregates = 1; /* aggregates need the 3D model */
  CHECK(scc_lbox_new(&bad, &none) == SCC_INVALID_ARGUMENT && strstr(scc_last_error(), "3D"));
  CHECK(none == NULL);
  CHECK(scc_lbox_advance(NULL, 1.0) == SCC_INVALID_ARGUMENT);
  CHECK(scc_lbox_observe(NULL, &o) == SCC_INVALID_ARGUMENT);
  CHECK(scc_lbox_cancel(NULL) == SCC_INVALID_ARGUMENT);
  /* A spacing that would make billions of particles is refused with its estimate. */
  bad = config;
  bad.particle_spacing = 1e-6;
  CHECK(scc_lbox_new(&bad, &none) == SCC_OUT_OF_RANGE && strstr(scc_last_error(), "max_particles"));
  CHECK(none == NULL);
  scc_lbox_free(NULL);
  return check_report("test_lbox");
}
