#pragma once
// A planetary set written as a set (drivetrain.planetary_sets): the sun, ring and carrier are
// the user's bodies; the set adds N planets, each a body on a bearing on the carrier, and its
// two meshes (sun-planet, ring-planet) along their lines of action at the planet's angle, with
// the mesh phases of Parker and Lin (2004). The expansion is what a user would write by hand
// (configs/examples/planetary_written_out.yaml is the same set written out); it is appended to
// the drivetrain's lists, each element tagged with the set's name.
//
// Planet k at angle psi_k (from x, in the carrier's forward sense), pressure angle alpha:
//   sun-planet mesh  "<set>.sun_planet<k>":  pinion sun,    gear planet, line of action psi - alpha + 90 deg
//   ring-planet mesh "<set>.ring_planet<k>": pinion planet, gear ring,   line of action psi + alpha - 90 deg
//   pin radius r_c = m (Z_s + Z_p) / 2; bearing on the carrier at psi_k, r_c
//   phasing auto: gamma_sk = Z_s psi_k / 2 pi, gamma_rk = -Z_r psi_k / 2 pi (mod 1), planet 1's
//   two meshes in phase; in_phase: every gamma 0

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "gearilc/model/invalid.hpp"
#include "gearilc/model/params.hpp"

namespace gearilc {

struct DrivetrainParams;

struct PlanetarySet {
  std::string name;                // the prefix of its planets and meshes ("ps1.planet1")
  std::string sun, ring, carrier;  // the user's bodies
  struct Planets {
    std::int64_t count = 3;        // N
    std::int64_t teeth = 0;        // Z_p
    double inertia_kg_m2 = 0.0;
    double mass_kg = 0.0;          // > 0: each planet translates on its bearing
    double bearing_stiffness_N_per_m = 0.0;
    double bearing_damping_N_s_per_m = 0.0;
    std::vector<double> angles_rad;        // psi_k; empty: equally spaced, 2 pi (k - 1) / N
    std::vector<double> position_error_m;  // per planet, tangential; empty: none
  } planets;
  struct Geometry {
    double module_m = 0.0;
    std::int64_t teeth_sun = 0;    // Z_s
    std::int64_t teeth_ring = 0;   // Z_r
    double pressure_angle_rad = 0.3490658503988659;  // 20 deg
  } geometry;
  // each kind of mesh's stiffness, transmission error and contact (geometry from the set)
  GearParams sun_planet, ring_planet;
  enum class Phasing { kAuto, kInPhase } phasing = Phasing::kAuto;

  // planet k's angle psi_k, k from 0 (equally spaced: 2 pi k / N; in degrees 360 k / N)
  double AngleRad(std::size_t k) const;
  double AngleDeg(std::size_t k) const;
  // the radius of the planets' pins, m (Z_s + Z_p) / 2
  double PinRadius() const;
  // the mesh phases gamma (mesh cycles, in [0, 1)) of planet k's sun and ring meshes
  double SunPhaseCycles(std::size_t k) const;
  double RingPhaseCycles(std::size_t k) const;
  // the names the set gives planet k (from 0): "<set>.planet<k+1>", its two meshes
  std::string PlanetName(std::size_t k) const { return name + ".planet" + std::to_string(k + 1); }
  std::string SunMeshName(std::size_t k) const { return name + ".sun_planet" + std::to_string(k + 1); }
  std::string RingMeshName(std::size_t k) const { return name + ".ring_planet" + std::to_string(k + 1); }
};

// set i's own rules (its bodies are the user's, three distinct; teeth, counts, angles), by
// key path under drivetrain.planetary_sets[i]
std::optional<Invalid> CheckPlanetarySet(const DrivetrainParams& params, std::size_t i);

// drops what earlier expansions added (elements tagged with a set) and appends every set's
// planets, bearings and meshes; the user's elements keep their places and indices
void ExpandPlanetarySets(DrivetrainParams* params);

}  // namespace gearilc
