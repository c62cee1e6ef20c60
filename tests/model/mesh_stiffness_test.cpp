// The stiffness models behind Eq. 6-7: the harmonics bit for bit as mesh.hpp, a table's
// interpolant and mean, ISO 6336's mean as k_m, and the table checks.

#include <catch2/catch.hpp>

#include <cmath>

#include "gearilc/experiments/trial.hpp"
#include "gearilc/integrate/input_response.hpp"
#include "gearilc/model/iso6336.hpp"
#include "gearilc/model/mesh.hpp"
#include "gearilc/model/mesh_stiffness.hpp"
#include "test_support.hpp"

using namespace gearilc;

TEST_CASE("the harmonics model is mesh.hpp's Eq. 6, bit for bit", "[mesh_stiffness]") {
  const Config c = testing::Nominal();
  const MeshStiffness k(c.gear);
  for (double phi = -3.0; phi < 40.0; phi += 0.173) CHECK(k.Raw(phi) == mesh::RawStiffness(c.gear, phi));
  CHECK(k.Min() == Approx(c.gear.mesh_stiffness_N_per_m * (1 - 0.0584 - 0.0599)));
  CHECK(ModelMeanStiffness(c.gear) == c.gear.mesh_stiffness_N_per_m);
}

TEST_CASE("a table sampled from the harmonics reproduces them, and its mean becomes k_m", "[mesh_stiffness]") {
  Config c = testing::Nominal();
  GearParams g = c.gear;
  g.stiffness_model = StiffnessModel::kTable;
  for (int i = 0; i < 4096; ++i) {
    const double phi = 2 * M_PI * i / 4096.0;
    g.stiffness_table.push_back({phi, mesh::RawStiffness(c.gear, phi)});
  }
  CHECK_FALSE(CheckStiffnessTable(g.stiffness_table));
  const MeshStiffness k(g);
  for (double phi = 0.01; phi < 20.0; phi += 0.37)
    CHECK(k.Raw(phi) == Approx(mesh::RawStiffness(c.gear, phi)).epsilon(1e-12));
  CHECK(ModelMeanStiffness(g) == Approx(c.gear.mesh_stiffness_N_per_m).epsilon(1e-12));
  const GearParams eff = ApplyTerms(g, c.terms);
  CHECK(eff.mesh_stiffness_N_per_m == Approx(2.5e8).epsilon(1e-12));
  // TVMS off: the table's mean, constant
  ModelTerms off = c.terms;
  off.tvms = false;
  const MeshStiffness flat(ApplyTerms(g, off));
  CHECK(flat.Raw(0.3) == Approx(2.5e8).epsilon(1e-12));
  auto negative = g.stiffness_table;
  negative[17].y = -1.0;
  REQUIRE(CheckStiffnessTable(negative));
  CHECK(CheckStiffnessTable(negative)->row == 17);
  CHECK(CheckStiffnessTable(negative)->column == 1);
}

TEST_CASE("the iso6336 model's mean is c_gamma_alpha b and its shape the two-zone one", "[mesh_stiffness]") {
  GearParams g;
  g.stiffness_model = StiffnessModel::kIso6336;
  g.iso.face_width_m = 20e-3;
  g.static_load_N = 2500.0;
  REQUIRE_FALSE(CheckIsoModel(g));
  const double mean = ModelMeanStiffness(g);
  iso6336::SpurGeometry s;
  s.face_width_m = 20e-3;
  s.line_load_N_per_m = 2500.0 * std::cos(g.pressure_angle_rad) / 20e-3;
  const auto iso = iso6336::Compute(s);
  CHECK(mean == Approx(iso.mesh_N_per_m).epsilon(1e-14));
  const MeshStiffness k(g);
  double sum = 0.0;
  for (int i = 0; i < 20000; ++i) sum += k.Raw(2 * M_PI * (i + 0.5) / 20000.0);
  CHECK(sum / 20000.0 == Approx(mean).epsilon(1e-9));
  CHECK(k.Min() == Approx(iso.single_pair_N_per_m));
  // a model copies and assigns like a value
  MeshStiffness other(testing::Nominal().gear);
  other = k;
  const MeshStiffness copy(k);
  CHECK(other.Raw(0.3) == k.Raw(0.3));
  CHECK(copy.Raw(2.0) == k.Raw(2.0));
  g.iso.face_width_m = 2e-3;  // 1.1 kN/mm: no small-load correction either way
  g.teeth_pinion = 12;        // undercut: outside the formulas
  CHECK(CheckIsoModel(g));
}

TEST_CASE("the stiffness along the task is Eq. 6 at the task's rigid angle and the bias's deflection",
          "[mesh_stiffness][input_response]") {
  const Config c = testing::Nominal();
  const Plant plant = MakePlant(c);
  const SplitReference ref = plant.Reference();
  REQUIRE_FALSE(ref.along.empty());
  // the reference's k(t), read through the response it drives (a force held throughout)
  InputResponse r(c.sampling.rate_Hz, ref.m_kg, ref.k_N_per_m, ref.c_N_s_per_m, ref.along);
  REQUIRE(r.varying());
  const long n = std::lround(c.task.horizon_s * c.sampling.rate_Hz);
  for (long k = 0; k < n; ++k) r.Append(100.0, 0.0);
  const GearParams& g = c.gear;
  const Derived d = ComputeDerived(g);
  for (double t : {0.01234, 0.25, 0.4999, 0.5, 0.6543, 0.8, 1.23456, 1.9999}) {
    double x, v, k;
    r.At(t, &x, &v, &k);
    const double expected = mesh::RawStiffness(g, mesh::StiffnessPhase(g, d, c.task.AngleAt(t), d.x_bias_m));
    CHECK(k == Approx(expected).epsilon(1e-12));
  }
  // a table stiffness has no harmonics to follow: the mean
  Config tc = c;
  tc.gear.harmonics.clear();
  CHECK(MakePlant(tc).Reference().along.empty());
}
