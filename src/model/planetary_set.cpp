// a planetary set's expansion into the drivetrain's bodies, bearings and meshes
#include "gearilc/model/planetary_set.hpp"

#include <algorithm>
#include <cmath>

#include "gearilc/model/drivetrain.hpp"

namespace gearilc {

namespace {
constexpr double kPi = 3.141592653589793;

// x mod 1 in [0, 1); within 1e-12 of a whole number (Z psi / 2 pi of an angle given in
// degrees, through radians): 0
double Cycles(double x) {
  const double f = x - std::floor(x);
  return f < 1e-12 || f > 1.0 - 1e-12 ? 0.0 : f;
}

// the fraction (z k mod n) / n in [0, 1), exact for equally spaced planets
double EqualSpacingCycles(std::int64_t z, std::size_t k, std::int64_t n) {
  const std::int64_t r = ((z * static_cast<std::int64_t>(k)) % n + n) % n;
  return static_cast<double>(r) / static_cast<double>(n);
}

std::string At(std::size_t i, const std::string& key) {
  return "drivetrain.planetary_sets[" + std::to_string(i) + "]." + key;
}
}  // namespace

double PlanetarySet::AngleRad(std::size_t k) const {
  if (!planets.angles_rad.empty()) return planets.angles_rad[k];
  return 2.0 * kPi * static_cast<double>(k) / static_cast<double>(planets.count);
}

double PlanetarySet::AngleDeg(std::size_t k) const {
  if (!planets.angles_rad.empty()) return planets.angles_rad[k] * 180.0 / kPi;
  return 360.0 * static_cast<double>(k) / static_cast<double>(planets.count);
}

double PlanetarySet::PinRadius() const {
  return geometry.module_m * static_cast<double>(geometry.teeth_sun + planets.teeth) / 2.0;
}

namespace {
// the phase of planet k's mesh whose teeth roll z per carrier turn (Z_s for the sun's, -Z_r for
// the ring's): z psi / 2 pi mod 1, exact fractions for equal spacing
double PhaseCycles(const PlanetarySet& s, std::int64_t z, std::size_t k) {
  if (s.phasing == PlanetarySet::Phasing::kInPhase) return 0.0;
  if (s.planets.angles_rad.empty()) return EqualSpacingCycles(z, k, s.planets.count);
  return Cycles(static_cast<double>(z) * s.planets.angles_rad[k] / (2.0 * kPi));
}
}  // namespace

double PlanetarySet::SunPhaseCycles(std::size_t k) const { return PhaseCycles(*this, geometry.teeth_sun, k); }
double PlanetarySet::RingPhaseCycles(std::size_t k) const { return PhaseCycles(*this, -geometry.teeth_ring, k); }

std::optional<Invalid> CheckPlanetarySet(const DrivetrainParams& p, std::size_t i) {
  const PlanetarySet& s = p.planetary_sets[i];
  const auto n = static_cast<std::size_t>(s.planets.count);
  for (const auto& [key, name] : {std::pair{"sun", &s.sun}, {"ring", &s.ring}, {"carrier", &s.carrier}}) {
    const int b = p.BodyIndex(*name);
    if (b < 0 || !p.bodies[static_cast<std::size_t>(b)].set.empty())
      return Invalid{At(i, key), "'" + *name + "' is not a body of drivetrain.bodies"};
  }
  for (std::size_t j = 0; j < i; ++j)
    if (p.planetary_sets[j].name == s.name) return Invalid{At(i, "name"), "'" + s.name + "' names two planetary sets"};
  // the names the set gives must be free among the user's bodies and meshes
  for (std::size_t k = 0; k < static_cast<std::size_t>(std::max<std::int64_t>(s.planets.count, 0)); ++k) {
    for (const std::string& given : {s.PlanetName(k), s.SunMeshName(k), s.RingMeshName(k)}) {
      for (const auto& b : p.bodies)
        if (b.set.empty() && b.name == given)
          return Invalid{At(i, "name"), "the set names its planet " + given + ", which drivetrain.bodies already names"};
      for (const auto& m : p.meshes)
        if (m.set.empty() && m.name == given)
          return Invalid{At(i, "name"), "the set names its mesh " + given + ", which drivetrain.meshes already names"};
    }
  }
  if (s.sun == s.ring || s.sun == s.carrier || s.ring == s.carrier)
    return Invalid{At(i, "sun"), "the sun, ring and carrier must be three different bodies"};
  // standard gears on one centre distance: r_r = r_s + 2 r_p
  if (s.geometry.teeth_ring != s.geometry.teeth_sun + 2 * s.planets.teeth)
    return Invalid{At(i, "geometry.teeth_ring"),
                   "the ring's teeth must be Z_s + 2 Z_p = " + std::to_string(s.geometry.teeth_sun + 2 * s.planets.teeth) +
                       " for the planets to mesh with the sun and the ring on one pin radius (standard gears, "
                       "no profile shift), got " + std::to_string(s.geometry.teeth_ring)};
  // two planets closer than their tip circles' diameter would overlap
  const double r_c = s.PinRadius(), tip = s.geometry.module_m * (static_cast<double>(s.planets.teeth) + 2.0);
  if (!s.planets.angles_rad.empty()) {
    if (s.planets.angles_rad.size() != n)
      return Invalid{At(i, "planets.angles_deg"), "gives " + std::to_string(s.planets.angles_rad.size()) +
                                                      " angles for " + std::to_string(n) + " planets"};
    for (std::size_t a = 0; a < n; ++a)
      for (std::size_t b = a + 1; b < n; ++b) {
        const double d = 2.0 * r_c * std::fabs(std::sin(0.5 * (s.planets.angles_rad[a] - s.planets.angles_rad[b])));
        if (d < tip)
          return Invalid{At(i, "planets.angles_deg"),
                         "planets " + std::to_string(a + 1) + " and " + std::to_string(b + 1) +
                             " overlap: their pins are " + std::to_string(d * 1e3) + " mm apart, less than a planet's tip "
                             "diameter m (Z_p + 2) = " + std::to_string(tip * 1e3) + " mm"};
      }
  } else {
    if (n > 1 && 2.0 * r_c * std::sin(kPi / static_cast<double>(n)) < tip)
      return Invalid{At(i, "planets.count"), std::to_string(n) + " equally spaced planets overlap: neighbouring pins " +
                                                 std::to_string(2e3 * r_c * std::sin(kPi / static_cast<double>(n))) +
                                                 " mm apart, less than a planet's tip diameter " +
                                                 std::to_string(tip * 1e3) + " mm"};
  }
  if (!s.planets.position_error_m.empty() && s.planets.position_error_m.size() != n)
    return Invalid{At(i, "planets.position_error_um"), "gives " + std::to_string(s.planets.position_error_m.size()) +
                                                           " errors for " + std::to_string(n) + " planets"};
  return std::nullopt;
}

void ExpandPlanetarySets(DrivetrainParams* p) {
  auto from_set = [](const auto& e) { return !e.set.empty(); };
  std::erase_if(p->bodies, from_set);
  std::erase_if(p->bearings, from_set);
  std::erase_if(p->meshes, from_set);
  for (std::size_t i = 0; i < p->planetary_sets.size(); ++i) {
    const PlanetarySet& s = p->planetary_sets[i];
    if (CheckPlanetarySet(*p, i)) continue;  // DrivetrainParams::Check names what is wrong
    const double m = s.geometry.module_m, alpha = s.geometry.pressure_angle_rad, r_c = s.PinRadius();
    auto with_geometry = [&](GearParams g, std::int64_t z_pinion, std::int64_t z_gear) {
      g.module_m = m;
      g.teeth_pinion = static_cast<int>(z_pinion);
      g.teeth_gear = static_cast<int>(z_gear);
      g.pressure_angle_rad = alpha;
      return g;
    };
    const GearParams sun_mesh = with_geometry(s.sun_planet, s.geometry.teeth_sun, s.planets.teeth);
    const GearParams ring_mesh = with_geometry(s.ring_planet, s.planets.teeth, s.geometry.teeth_ring);
    for (std::size_t k = 0; k < static_cast<std::size_t>(s.planets.count); ++k) {
      const std::string planet = s.PlanetName(k);
      const double psi = s.AngleRad(k);
      p->bodies.push_back({planet, s.planets.inertia_kg_m2, s.planets.mass_kg, s.name});
      DrivetrainBearing b;
      b.body = planet;
      b.stiffness_N_per_m = s.planets.bearing_stiffness_N_per_m;
      b.damping_N_s_per_m = s.planets.bearing_damping_N_s_per_m;
      b.on = s.carrier;
      b.position_rad = psi;
      b.radius_m = r_c;
      b.position_error_m = s.planets.position_error_m.empty() ? 0.0 : s.planets.position_error_m[k];
      b.set = s.name;
      p->bearings.push_back(b);
      DrivetrainMesh sun;
      sun.name = s.SunMeshName(k);
      sun.pinion = s.sun;
      sun.gear = planet;
      sun.line_of_action_rad = psi - alpha + 0.5 * kPi;
      sun.params = sun_mesh;
      sun.phase_cycles = s.SunPhaseCycles(k);
      sun.set = s.name;
      p->meshes.push_back(sun);
      DrivetrainMesh ring;
      ring.name = s.RingMeshName(k);
      ring.pinion = planet;
      ring.gear = s.ring;
      ring.line_of_action_rad = psi + alpha - 0.5 * kPi;
      ring.params = ring_mesh;
      ring.phase_cycles = s.RingPhaseCycles(k);
      ring.set = s.name;
      p->meshes.push_back(ring);
    }
  }
}

}  // namespace gearilc
