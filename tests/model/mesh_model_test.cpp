// One mesh on its own kinematics: a geometry that is not the paper's against the reference
// law of mesh.hpp (Eq. 5-14 with their sign tests), and the armed witnesses of each
// classified mode on the side the mode says.

#include <catch2/catch.hpp>

#include <random>

#include "gearilc/model/mesh_model.hpp"

using namespace gearilc;

namespace {
GearParams OtherMesh() {
  GearParams g;
  g.module_m = 2.0e-3;
  g.teeth_pinion = 31;
  g.teeth_gear = 47;
  g.mesh_stiffness_N_per_m = 3.1e8;
  g.harmonics = {{1, 0.08 * 3.1e8, 0.4}, {3, 0.03 * 3.1e8, -1.0}};
  g.te_amplitude_m = 12e-6;
  g.half_backlash_m = 80e-6;
  g.contact_damping_N_s_per_m = 3000.0;
  return g;
}
}  // namespace

TEST_CASE("a mesh's force in its classified mode equals the reference law", "[mesh_model]") {
  const GearParams g = OtherMesh();
  const MeshModel mesh(g);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> x(-200e-6, 200e-6), v(-1.0, 1.0), th(0.0, 80.0), w(0.0, 150.0);
  int in_contact = 0, free = 0;
  for (int i = 0; i < 5000; ++i) {
    const MeshKinematics k{x(rng), v(rng), th(rng), w(rng)};
    const Mode m = mesh.Classify(k);
    Observation o{};
    mesh.Observe(k, m, &o);
    const double e = mesh::Te(g, k.theta_avg_rad), e_rate = mesh::TeRate(g, k.theta_avg_rad, k.omega_avg_rad_per_s);
    const double phi = mesh::StiffnessPhase(g, mesh.derived(), k.theta_avg_rad, k.x_rel_m);
    const double k_t = mesh::Stiffness(g, phi);
    const auto ref = mesh::UnilateralContact(k.x_rel_m - e, k.v_rel_m_per_s - e_rate, g.half_backlash_m, k_t,
                                             g.contact_damping_N_s_per_m, 0.0);
    CHECK(o.F_mesh_N == Approx(ref.F_mesh_N).margin(1e-6));
    CHECK(o.I_c == ref.I_c);
    // the armed gap witness is on the side the mode says: positive before a crossing
    PerSurface<double> w4;
    mesh.Witnesses(k, m, &w4);
    const auto dir = mesh.Directions(m);
    for (Surface s : {Surface::kUpperGap, Surface::kLowerGap}) {
      if (dir[s] == Direction::kFalling) CHECK(w4[s] > 0.0);
      if (dir[s] == Direction::kRising) CHECK(w4[s] < 0.0);
    }
    // in contact the clip's witness is the reference law's trial force, and its sign the mode's
    if (m.flank != Flank::kNone) {
      REQUIRE(dir[Surface::kTrialForce] != Direction::kInactive);
      CHECK(w4[Surface::kTrialForce] == Approx(ref.trial_force_N).margin(1e-6));
      CHECK((w4[Surface::kTrialForce] < 0.0) == m.clipped);
    }
    (m.flank == Flank::kNone ? free : in_contact) += 1;
  }
  CHECK(free > 100);
  CHECK(in_contact > 100);
}

TEST_CASE("a mesh's transitions: into contact on the flank crossed, out through the dead zone", "[mesh_model]") {
  const MeshModel mesh(OtherMesh());
  Crossings up, down;
  up[Surface::kUpperGap] = true;
  down[Surface::kLowerGap] = true;
  CHECK(mesh.Transition(Mode{}, up).flank == Flank::kPositive);
  CHECK(mesh.Transition(Mode{}, down).flank == Flank::kNegative);
  Mode clipped{Flank::kPositive, true, false};
  CHECK(mesh.Transition(clipped, up).flank == Flank::kNone);
  CHECK_FALSE(mesh.Transition(clipped, up).clipped);
}

TEST_CASE("a drivetrain mesh's harmonics by angle sums equal Eq. 6 term by term", "[mesh_model]") {
  // orders 1, 2, 5 and a negative one, phases of every sign; deflections small (the Taylor
  // rotation) and far past the backlash (the libm one)
  GearParams g = OtherMesh();
  g.harmonics = {{1, 0.08 * 3.1e8, 0.4}, {2, 0.05 * 3.1e8, -2.9}, {5, 0.02 * 3.1e8, 1.7}, {-3, 0.01 * 3.1e8, 0.2}};
  const MeshModel exact(g), sums(g, true);
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> small(-200e-6, 200e-6), large(-5e-3, 5e-3), v(-1.0, 1.0), th(0.0, 500.0),
      w(0.0, 150.0);
  for (int i = 0; i < 20000; ++i) {
    const MeshKinematics k{i % 2 ? small(rng) : large(rng), v(rng), th(rng), w(rng)};
    const Mode m{Flank::kPositive, false, false};
    double kt_a, kt_b, a, b, c;
    exact.Force(k, m, &kt_a, &a, &b, &c);
    sums.Force(k, m, &kt_b, &a, &b, &c);
    // round-off of a 2.5e8 sum with angles near 500 * 31 rad: a few ulps of the phase
    REQUIRE(kt_b == Approx(kt_a).epsilon(1e-11));
  }
  // a table or ISO model has no harmonics to sum: the same numbers, bit for bit
  GearParams t = OtherMesh();
  t.stiffness_model = StiffnessModel::kTable;
  t.stiffness_table = {{0.0, 3.0e8}, {3.0, 3.4e8}, {6.0, 2.9e8}};
  const MeshModel table_exact(t), table_sums(t, true);
  const MeshKinematics k{20e-6, 0.1, 3.3, 100.0};
  double ka, kb, a, b, c;
  table_exact.Force(k, {Flank::kPositive, false, false}, &ka, &a, &b, &c);
  table_sums.Force(k, {Flank::kPositive, false, false}, &kb, &a, &b, &c);
  CHECK(ka == kb);
}
