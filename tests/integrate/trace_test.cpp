// The trace record: one entry per sample in every column, events counted by kind.

#include <catch2/catch.hpp>

#include "gearilc/integrate/trace.hpp"

using namespace gearilc;

TEST_CASE("appending a sample fills every column once", "[trace]") {
  Trace t;
  Observation o{1e-6, 0.1, 2e-6, 2.5e8, 100.0, 100.0, 2500.0, 5.0, 1, 1};
  t.Append(0.5, 160e-6, 0.01, 3.0, 100.0, o);
  t.Append(0.6, 150e-6, 0.02, 4.0, 101.0, o);
  CHECK(t.size() == 2);
  for (const auto* v : {&t.x_rel_m, &t.v_rel_m_per_s, &t.theta_avg_rad, &t.omega_avg_rad_per_s, &t.x_gap_m, &t.e_m,
                        &t.k_t_N_per_m, &t.F_n_N, &t.F_mesh_N, &t.F_load_N, &t.F_c_N, &t.a_ctrl_rad_per_s2})
    CHECK(v->size() == 2);
  CHECK(t.x_rel_m[1] == 150e-6);
  CHECK(t.F_c_N[0] == 5.0);
  CHECK(t.a_ctrl_rad_per_s2[0] == 0.0);
  CHECK(t.I_c.size() == 2);
}

TEST_CASE("events are counted by kind", "[trace]") {
  TrialResult r;
  r.events = {{0.1, EventKind::kContactLoss, 0}, {0.2, EventKind::kReengagement, 1},
              {0.3, EventKind::kContactLoss, 0}};
  const auto n = r.EventCounts();
  CHECK(n[static_cast<int>(EventKind::kContactLoss)] == 2);
  CHECK(n[static_cast<int>(EventKind::kReengagement)] == 1);
  CHECK(n[static_cast<int>(EventKind::kFlankSwitch)] == 0);
}
