// The learner's own validation names the member it rejects.

#include <catch2/catch.hpp>

#include "gearilc/learner/options.hpp"

using namespace gearilc::learner;

TEST_CASE("the nominal options are valid; each bad one names its field", "[learner][options]") {
  CHECK_FALSE(Options{}.Check().has_value());
  struct Case {
    void (*edit)(Options*);
    const char* field;
  };
  const Case cases[] = {
      {[](Options* o) { o->q_f = 1.5; }, "q_f"},
      {[](Options* o) { o->gamma0 = 0; }, "gamma0"},
      {[](Options* o) { o->gamma_max = 0.001; }, "gamma_max"},
      {[](Options* o) { o->gamma_down = 0; }, "gamma_down"},
      {[](Options* o) { o->window_end_s = 0.1; }, "window_end_s"},
      {[](Options* o) { o->window_ramp_s = 1.0; }, "window_ramp_s"},
      {[](Options* o) { o->u_min_kN = 0.1; }, "u_min_kN"},
      {[](Options* o) { o->du_max_kN = 0; }, "du_max_kN"},
      {[](Options* o) { o->accept_peak_ratio = 0.9; }, "accept_peak_ratio"},
      {[](Options* o) { o->selection_rms_fraction = 0; }, "selection_rms_fraction"},
  };
  for (const auto& c : cases) {
    Options o;
    c.edit(&o);
    const auto bad = o.Check();
    REQUIRE(bad.has_value());
    CHECK(bad->field == c.field);
  }
}
