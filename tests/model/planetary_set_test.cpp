// A planetary set expands into the drivetrain a user would write by hand: the set form of the
// planetary example gives the bodies, bearings and meshes of its written-out form (whose
// angles, radii, lines of action and phases were worked out by hand), and the set's own rules
// refuse what no set can be.

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>

#include "gearilc/experiments/trial.hpp"
#include "gearilc/io/config.hpp"
#include "gearilc/model/drivetrain.hpp"
#include "gearilc/model/planetary_set.hpp"
#include "test_support.hpp"

using namespace gearilc;

namespace {
const double kPi = 3.141592653589793;

Config Example(const std::vector<std::string>& sets = {}) {
  return LoadConfig(testing::SourcePath("configs/examples/planetary.yaml"), sets);
}

// angles equal as directions (the written-out file gives 358 deg where psi - alpha + 90 is -2)
bool SameAngle(double a, double b) { return std::fabs(std::remainder(a - b, 2.0 * kPi)) < 1e-14; }

bool SameMesh(const GearParams& a, const GearParams& b) {
  return a.module_m == b.module_m && a.teeth_pinion == b.teeth_pinion && a.teeth_gear == b.teeth_gear &&
         a.pressure_angle_rad == b.pressure_angle_rad && a.mesh_stiffness_N_per_m == b.mesh_stiffness_N_per_m &&
         a.harmonics.size() == b.harmonics.size() && a.harmonics[0].amplitude_N_per_m == b.harmonics[0].amplitude_N_per_m &&
         a.te_amplitude_m == b.te_amplitude_m && a.half_backlash_m == b.half_backlash_m &&
         a.contact_damping_N_s_per_m == b.contact_damping_N_s_per_m && a.contact_law == b.contact_law;
}
}  // namespace

TEST_CASE("the planetary set expands into the drivetrain written out by hand", "[planetary_set]") {
  const DrivetrainParams set = Example().drivetrain;
  const DrivetrainParams hand = LoadConfig(testing::SourcePath("configs/examples/planetary_written_out.yaml")).drivetrain;
  REQUIRE(set.bodies.size() == hand.bodies.size());
  REQUIRE(set.bearings.size() == hand.bearings.size());
  REQUIRE(set.meshes.size() == hand.meshes.size());
  auto renamed = [](const std::string& n) { return n.rfind("ps1.", 0) == 0 ? n.substr(4) : n; };
  for (std::size_t b = 0; b < set.bodies.size(); ++b) {
    INFO(set.bodies[b].name);
    CHECK(renamed(set.bodies[b].name) == hand.bodies[b].name);
    CHECK(set.bodies[b].inertia_kg_m2 == hand.bodies[b].inertia_kg_m2);
    CHECK(set.bodies[b].mass_kg == hand.bodies[b].mass_kg);
    CHECK(set.bodies[b].set == (b < 3 ? "" : "ps1"));
  }
  for (std::size_t b = 0; b < set.bearings.size(); ++b) {
    const auto &x = set.bearings[b], &y = hand.bearings[b];
    INFO(x.body);
    CHECK(renamed(x.body) == y.body);
    CHECK(x.on == y.on);
    CHECK(SameAngle(x.position_rad, y.position_rad));
    CHECK(x.radius_m == Approx(y.radius_m).epsilon(1e-15));  // 2 mm (24 + 21) / 2 = 45 mm
    CHECK(x.stiffness_N_per_m == y.stiffness_N_per_m);
    CHECK(x.damping_N_s_per_m == y.damping_N_s_per_m);
    CHECK(x.position_error_m == 0.0);
  }
  for (std::size_t m = 0; m < set.meshes.size(); ++m) {
    const auto &x = set.meshes[m], &y = hand.meshes[m];
    INFO(x.name);
    CHECK(renamed(x.name) == y.name);
    CHECK(renamed(x.pinion) == y.pinion);
    CHECK(renamed(x.gear) == y.gear);
    CHECK(SameAngle(x.line_of_action_rad, y.line_of_action_rad));
    CHECK(x.phase_cycles == y.phase_cycles);  // the fractions exactly: 0.8, 0.6, 0.4, 0.2
    CHECK(SameMesh(x.params, y.params));
  }
}

TEST_CASE("a planetary set's phases follow its angles and tooth counts; in_phase zeroes them", "[planetary_set]") {
  // four planets at 0, 90, 180, 270 deg; Z_s = 30, Z_p = 19, Z_r = 68: gamma_s = 30 psi / 360
  // and gamma_r = -68 psi / 360, mod 1, worked by hand
  const Config c = Example({"drivetrain.planetary_sets[0].planets.count=4",
                            "drivetrain.planetary_sets[0].planets.teeth=19",
                            "drivetrain.planetary_sets[0].geometry.teeth_sun=30",
                            "drivetrain.planetary_sets[0].geometry.teeth_ring=68",
                            "drivetrain.planetary_sets[0].planets.angles_deg=[0, 90, 180, 270]",
                            "drivetrain.planetary_sets[0].planets.position_error_um=[0, 15, 0, -5]"});
  const auto& d = c.drivetrain;
  REQUIRE(d.meshes.size() == 8);
  const double sun[] = {0.0, 0.5, 0.0, 0.5};   // 30/4 = 7.5, 15, 22.5
  const double ring[] = {0.0, 0.0, 0.0, 0.0};  // -68/4 = -17: whole
  for (std::size_t k = 0; k < 4; ++k) {
    CHECK(d.meshes[2 * k].phase_cycles == Approx(sun[k]).margin(1e-12));
    CHECK(d.meshes[2 * k + 1].phase_cycles == Approx(ring[k]).margin(1e-12));
    CHECK(d.bearings[3 + k].radius_m == Approx(2e-3 * 49.0 / 2.0).epsilon(1e-15));
  }
  CHECK(d.bearings[4].position_error_m == Approx(15e-6).epsilon(1e-15));
  CHECK(d.bearings[6].position_error_m == Approx(-5e-6).epsilon(1e-15));
  // an uneven spacing: 0, 100, 200 deg with Z_s = 24, Z_r = 66: 24 psi / 360 = 6.667 and 13.333
  // -> 2/3 and 1/3; -66 psi / 360 = -18.333 and -36.667 -> 2/3 and 1/3
  const Config u = Example({"drivetrain.planetary_sets[0].planets.count=3",
                            "drivetrain.planetary_sets[0].planets.angles_deg=[0, 100, 200]"});
  CHECK(u.drivetrain.meshes[2].phase_cycles == Approx(2.0 / 3.0).margin(1e-12));
  CHECK(u.drivetrain.meshes[3].phase_cycles == Approx(2.0 / 3.0).margin(1e-12));
  CHECK(u.drivetrain.meshes[4].phase_cycles == Approx(1.0 / 3.0).margin(1e-12));
  CHECK(u.drivetrain.meshes[5].phase_cycles == Approx(1.0 / 3.0).margin(1e-12));
  for (const auto& m : Example({"drivetrain.planetary_sets[0].phasing=in_phase"}).drivetrain.meshes)
    CHECK(m.phase_cycles == 0.0);
}

TEST_CASE("a planetary set refuses what no set can be, at the set's key", "[planetary_set]") {
  auto error_of = [](const std::vector<std::string>& sets) -> std::string {
    try {
      Example(sets);
    } catch (const ConfigError& e) {
      return e.what();
    }
    return "";
  };
  const std::string at = "drivetrain.planetary_sets[0].";
  CHECK_THAT(error_of({at + "geometry.teeth_ring=70"}),
             Catch::Contains(at + "geometry.teeth_ring") && Catch::Contains("Z_s + 2 Z_p = 66"));
  CHECK_THAT(error_of({at + "planets.angles_deg=[0, 90]"}), Catch::Contains(at + "planets.angles_deg=[0, 90]: gives 2 angles for 5 planets"));
  CHECK_THAT(error_of({at + "planets.angles_deg=[0, 10, 144, 216, 288]"}), Catch::Contains("planets 1 and 2 overlap"));
  CHECK_THAT(error_of({at + "planets.count=9"}), Catch::Contains(at + "planets.count=9: 9 equally spaced planets overlap"));
  CHECK_THAT(error_of({at + "carrier=sun"}), Catch::Contains("three different bodies"));
  CHECK_THAT(error_of({at + "ring=rim"}), Catch::Contains(at + "ring=rim: 'rim' is not a body of drivetrain.bodies"));
  CHECK_THAT(error_of({at + "planets.position_error_um=[1, 2]"}), Catch::Contains("gives 2 errors for 5 planets"));
  CHECK_THAT(error_of({at + "planets.angles_deg=[0, 72, 144, 216, 400]"}), Catch::Contains(at + "planets.angles_deg[4]"));
  CHECK_THAT(error_of({at + "planets.angles_deg=[0, 72, x, 216, 288]"}), Catch::Contains(at + "planets.angles_deg[2]"));
  CHECK_THAT(error_of({at + "planets.angles_deg=[]"}), Catch::Contains("one per planet, or null"));
  // the names the set gives are free among the user's
  CHECK_THAT(error_of({"drivetrain.bodies[2].name=ps1.planet2", at + "carrier=ps1.planet2",
                       "drivetrain.bearings[2].body=ps1.planet2", "drivetrain.drive.body=ps1.planet2"}),
             Catch::Contains("names its planet ps1.planet2, which drivetrain.bodies already names"));
  // a set's meshes: required, and not on ISO 6336 (no face geometry; the ring's is internal)
  CHECK_THAT(error_of({at + "sun_planet.stiffness.model=iso6336"}),
             Catch::Contains(at + "sun_planet.stiffness.model") && Catch::Contains("no face geometry"));
}

TEST_CASE("a planetary set without its ring mesh is refused, not run on the pair's defaults", "[planetary_set]") {
  std::string text = testing::ReadSource("configs/examples/planetary.yaml");
  const auto a = text.find("      ring_planet:\n"), b = text.find("      phasing: auto");
  REQUIRE(a != std::string::npos);
  REQUIRE(b != std::string::npos);
  text.erase(a, b - a);
  try {
    LoadConfigFromString(text, "ps.yaml");
    FAIL("no error");
  } catch (const ConfigError& e) {
    CHECK_THAT(std::string(e.what()), Catch::Contains("drivetrain.planetary_sets[0].ring_planet: missing required key"));
  }
}

TEST_CASE("a line-of-action load on a planet's mesh takes its pinion's speed in the start and the right-hand side",
          "[planetary_set]") {
  // the set's carrier at 600 rpm drives the sun at 600 (1 + 66 / 24) rpm against the held ring;
  // a load of C_v = F0 / w_sun on ps1.sun_planet1 is then F0, the same as a constant F0: the
  // start (Equilibrium) and the right-hand side must agree on it, neither taking the sun's
  // speed relative to the carrier (1650 rpm)
  const double w_sun = 600.0 * (1.0 + 66.0 / 24.0) * 2.0 * kPi / 60.0;
  char cv[64];
  std::snprintf(cv, sizeof cv, "%.17g", 50.0 / w_sun);
  const std::vector<std::string> task = {"task.profile=constant", "task.speed_rpm=600", "task.horizon_s=1.0",
                                         "windows.steady_start_s=0.5", "learning.trials=0"};
  auto with = [&](const std::string& load) {
    std::vector<std::string> sets = task;
    sets.push_back("drivetrain.loads=[{body: sun, torque_N_m: 100.0}, " + load + "]");
    const Config c = Example(sets);
    return Drivetrain(DrivetrainOf(c), c.task);
  };
  const Drivetrain constant = with("{mesh: ps1.sun_planet1, force_N: 50.0}");
  const Drivetrain by_speed = with(std::string("{mesh: ps1.sun_planet1, force_N: 0.0, speed_linear_N_s_per_rad: ") + cv + "}");
  const StateVector x0 = constant.InitialState(), x1 = by_speed.InitialState();
  REQUIRE(x0.size() == x1.size());
  std::vector<double> dx0(x0.size()), dx1(x0.size());
  constant.Rhs(0.0, x0, constant.ClassifyModes(x0), Piece{}, HeldInput{}, dx0);
  by_speed.Rhs(0.0, x0, by_speed.ClassifyModes(x0), Piece{}, HeldInput{}, dx1);
  double scale = 0.0;
  for (double v : dx0) scale = std::max(scale, std::fabs(v));
  for (std::size_t i = 0; i < x0.size(); ++i) {
    INFO("state " << i);
    CHECK(x1[i] == Approx(x0[i]).epsilon(1e-12).margin(1e-18));
    CHECK(std::fabs(dx1[i] - dx0[i]) <= 1e-12 * scale);
  }
}
