// The key table: one entry per config key, in the order of the resolved YAML. A binding
// M(member) names the struct member; a number's range is in the file's units. The
// provenance letters: P = stated in the paper, D = derived from the paper's numbers,
// C = calibrated so the uncontrolled rows of Table 2 are reproduced, A = assumed.

#include "gearilc/io/keys.hpp"

// GCC 12 warns -Wrestrict inside std::string concatenation at -O2 (a known false positive,
// GCC bug 105329); the strings built here are ordinary
#pragma GCC diagnostic ignored "-Wrestrict"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <type_traits>

#include "gearilc/io/config.hpp"
#include "gearilc/model/contact_law.hpp"
#include "gearilc/model/drivetrain.hpp"
#include "gearilc/model/mesh_stiffness.hpp"
#include "gearilc/model/transmission_error.hpp"

namespace gearilc::config {

namespace {

constexpr double kPi = 3.141592653589793;
constexpr double kRpm = 2.0 * kPi / 60.0;
constexpr double kInf = std::numeric_limits<double>::infinity();

// a member reference as a captureless lambda (C++20 makes them default-constructible)
#define M(member) [](Config & c, std::size_t i) -> auto& { (void)i; return c.member; }

template <class F>
using MemberOf = std::remove_cvref_t<decltype(F{}(std::declval<Config&>(), 0))>;

template <class F>
Value GetMember(const Config& c, std::size_t i) {
  const auto& m = F{}(const_cast<Config&>(c), i);
  using T = MemberOf<F>;
  if constexpr (std::is_same_v<T, bool>) return Value(m);
  else if constexpr (std::is_same_v<T, std::string>) return Value(m);
  else if constexpr (std::is_floating_point_v<T>) return Value(static_cast<double>(m));
  else return Value(static_cast<std::int64_t>(m));
}

template <class F>
void SetMember(Config& c, std::size_t i, const Value& v) {
  auto& m = F{}(c, i);
  using T = MemberOf<F>;
  if constexpr (std::is_same_v<T, bool>) m = std::get<bool>(v);
  else if constexpr (std::is_same_v<T, std::string>) m = std::get<std::string>(v);
  else if constexpr (std::is_floating_point_v<T>) m = std::get<double>(v);
  else m = static_cast<T>(std::get<std::int64_t>(v));
}

template <class T>
constexpr Kind KindOf() {
  if constexpr (std::is_same_v<T, bool>) return Kind::kBoolean;
  else if constexpr (std::is_floating_point_v<T>) return Kind::kNumber;
  else if constexpr (std::is_enum_v<T> || std::is_same_v<T, std::string>) return Kind::kChoice;
  else return Kind::kInteger;
}

// the integer range a member's type can hold, so a file value never wraps
template <class T>
Range IntegerLimits() {
  if constexpr (std::is_integral_v<T> && !std::is_same_v<T, bool>) {
    constexpr double lo = std::is_signed_v<T> ? static_cast<double>(std::numeric_limits<T>::min()) : 0.0;
    // 64-bit members: what the file's int64 can spell (2^63 - 1, which a double rounds to 2^63)
    constexpr double hi = sizeof(T) >= 8 ? 9223372036854775807.0 : static_cast<double>(std::numeric_limits<T>::max());
    return Range{lo, hi, false, false};
  }
  return Range{};
}

// builds one entry with chained setters
struct Entry {
  Key k;
  Entry& Unit(std::string u, Conversion c = Conversion::kNone) { k.unit = std::move(u); k.conversion = c; return *this; }
  Entry& Symbol(std::string s) { k.symbol = std::move(s); return *this; }
  Entry& In(double lo, double hi, bool lo_open = false, bool hi_open = false) {
    k.range = Range{lo, hi, lo_open, hi_open};
    return *this;
  }
  Entry& Positive() { return In(0.0, kInf, true, false); }
  Entry& NonNegative() { return In(0.0, kInf); }
  Entry& AtLeast(double lo) { return In(lo, kInf); }
  Entry& Note(std::string n) { k.range_note = std::move(n); return *this; }
  // a sanity bound: no gear this tool models is beyond it, and past it the results are garbage
  // or the memory is not there; the reason goes into the message
  Entry& AtMost(double hi, std::string why) {
    k.range.max = hi;
    k.sanity_note = "a sanity bound: " + why;
    return *this;
  }
  // a sanity lower bound: no gear is below it (the likely cause is a unit slip); the reason
  // goes into the message
  Entry& AtLeastSane(double lo, std::string why) {
    k.range.min = lo;
    k.range.min_open = false;
    k.sanity_note_low = "a sanity bound: " + why;
    return *this;
  }
  Entry& Required() { k.required = true; return *this; }
  Entry& Choices(std::vector<std::string> c) { k.choices = std::move(c); return *this; }
  Entry& Doc(std::string d) { k.doc = std::move(d); return *this; }
  Entry& From(std::string p) { k.provenance = std::move(p); return *this; }
  Entry& Alias(std::string a) { k.aliases.push_back(std::move(a)); return *this; }
  Entry& When(bool (*f)(const Config&, std::size_t), std::string when) {
    k.applies = f;
    k.applies_when = std::move(when);
    return *this;
  }
  // a CSV table the loader reads: its columns, how its rows fill the config, their check
  Entry& Table(std::vector<std::string> columns,
               void (*fill)(Config&, std::size_t, const std::vector<std::vector<double>>&),
               std::optional<TableProblem> (*check)(const Config&, std::size_t),
               std::string (*digest)(const Config&, std::size_t)) {
    k.kind = Kind::kPath;
    k.csv_columns = std::move(columns);
    k.fill = fill;
    k.check_rows = check;
    k.digest = digest;
    return *this;
  }
  // a name the file gives (a body, a mesh): a word, not one of a fixed list
  Entry& Word() {
    k.kind = Kind::kName;
    k.unit.clear();
    return *this;
  }
  Entry& Bounds(std::vector<std::string> keys) {
    k.csv_bounds = std::move(keys);
    return *this;
  }
  operator Key() const { return k; }
};

template <class F>
Entry Bind(std::string path, F) {
  using T = MemberOf<F>;
  Entry e;
  e.k.path = std::move(path);
  e.k.kind = KindOf<T>();
  e.k.get = &GetMember<F>;
  e.k.set = &SetMember<F>;
  if constexpr (KindOf<T>() == Kind::kInteger) e.k.range = IntegerLimits<T>();
  if constexpr (KindOf<T>() == Kind::kInteger) e.k.unit = "1";
  if constexpr (KindOf<T>() == Kind::kNumber) e.k.unit = "1";
  return e;
}

using C = Conversion;

// the bytes of a loaded table, for the config hash
template <class T>
std::string Bytes(const std::vector<T>& v) {
  return std::string(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
}

std::vector<CurvePoint> Points(const std::vector<std::vector<double>>& rows, double y_scale) {
  std::vector<CurvePoint> p;
  for (const auto& r : rows) p.push_back({r[0], r[1] * y_scale});
  return p;
}

bool StiffnessIs(const Config& c, StiffnessModel m) { return c.gear.stiffness_model == m; }
bool ProfileIs(const Config& c, SpeedProfile p) { return c.task.profile == p; }
bool KindIs(const Config& c, std::size_t i, DisturbanceKind k) { return c.gear.disturbance[i].kind == k; }

// stiffness.harmonics: a list whose amplitude is written as a fraction of k_m
std::vector<Key> HarmonicFields() {
  Entry amplitude;
  amplitude.k.path = "stiffness.harmonics[].amplitude_ratio";
  amplitude.k.kind = Kind::kNumber;
  amplitude.k.unit = "1";
  amplitude.k.get = [](const Config& c, std::size_t i) -> Value {
    return c.gear.harmonics[i].amplitude_N_per_m / c.gear.mesh_stiffness_N_per_m;
  };
  amplitude.k.set = [](Config& c, std::size_t i, const Value& v) {
    c.gear.harmonics[i].amplitude_N_per_m = std::get<double>(v) * c.gear.mesh_stiffness_N_per_m;
  };
  return {
      Bind("stiffness.harmonics[].order", M(gear.harmonics[i].order))
          .Symbol("n_i").In(1, 1000).Required()
          .Doc("harmonic order n_i in mesh phase (Eq. 6)").From("C (nominal: 1 and 2)"),
      amplitude.Symbol("A_i/k_m").In(-1.0, 1.0).Required()
          .Doc("amplitude A_i as a fraction of k_m (Eq. 6); stored as A_i = ratio x stiffness.mean_N_per_m")
          .From("C (nominal: 0.0584, 0.0599)"),
      Bind("stiffness.harmonics[].phase_rad", M(gear.harmonics[i].phase_rad))
          .Unit("rad").Symbol("psi_i").Required()
          .Doc("phase psi_i (Eq. 6)").From("C (nominal: 0.2833, -0.025)"),
  };
}

Key HarmonicList() {
  Key k;
  k.path = "stiffness.harmonics";
  k.kind = Kind::kList;
  k.doc = "the Fourier terms of Eq. 6, k_raw = k_m + sum A_i cos(n_i phi_k + psi_i); none: k_raw = k_m";
  k.provenance = "C";
  k.range = Range{0, 64};  // element count: more terms than any measured TVMS spectrum resolves
  k.size = [](const Config& c) { return c.gear.harmonics.size(); };
  k.resize = [](Config& c, std::size_t n) { c.gear.harmonics.resize(n); };
  k.fields = HarmonicFields();
  return k;
}

// gear pair (Eq. 2)
std::vector<Key> GearKeys() {
  return {
      Bind("gear.module_mm", M(gear.module_m)).Unit("mm", C::kMilli).Symbol("m").Positive().AtLeastSane(0.01, "micro-gears reach module 0.02 mm; 0.01 mm is below any gear").AtMost(100, "100 mm is past the largest industrial gears").Required()
          .Doc("module m, for the base radii r_p, r_g (Eq. 2)").From("C"),
      Bind("gear.teeth_pinion", M(gear.teeth_pinion)).Symbol("Z_p").In(1, 10000).Required()
          .Doc("pinion tooth count Z_p (Eq. 2); also sets the mesh phases phi_k, phi_e (Eq. 5, 8)").From("C"),
      Bind("gear.teeth_gear", M(gear.teeth_gear)).Symbol("Z_g").In(1, 10000).Required()
          .Doc("gear tooth count Z_g (Eq. 2)").From("C"),
      Bind("gear.pressure_angle_deg", M(gear.pressure_angle_rad)).Unit("deg", C::kDegree).Symbol("alpha_0")
          .In(0, 90, true, true).Note("degrees").Required()
          .Doc("pressure angle alpha_0 (Eq. 2)").From("A: the standard involute pressure angle"),
      Bind("gear.inertia_pinion_kg_m2", M(gear.inertia_pinion_kg_m2)).Unit("kg m2").Symbol("J_p").Positive().AtLeastSane(1e-13, "a watch's escape wheel has about 5e-12 kg m2").AtMost(1e6, "1e6 kg m2 is a ship's main gear")
          .Required().Doc("pinion inertia J_p, for m_eq (Eq. 2)")
          .From("C (gives r_p 35.24 mm, m_eq 11.30 kg, f_n 748.6 Hz)"),
      Bind("gear.inertia_gear_kg_m2", M(gear.inertia_gear_kg_m2)).Unit("kg m2").Symbol("J_g").Positive().AtLeastSane(1e-13, "a watch's escape wheel has about 5e-12 kg m2").AtMost(1e6, "1e6 kg m2 is a ship's main gear")
          .Required().Doc("gear inertia J_g, for m_eq (Eq. 2)").From("C"),
  };
}

// mesh stiffness (Eq. 5-7)
std::vector<Key> StiffnessKeys() {
  auto harmonics = [](const Config& c, std::size_t) { return StiffnessIs(c, StiffnessModel::kHarmonics); };
  auto table = [](const Config& c, std::size_t) { return StiffnessIs(c, StiffnessModel::kTable); };
  auto iso = [](const Config& c, std::size_t) { return StiffnessIs(c, StiffnessModel::kIso6336); };
  Key list = HarmonicList();
  list.applies = harmonics;
  list.applies_when = "stiffness.model is harmonics";
  return {
      Bind("stiffness.model", M(gear.stiffness_model)).Choices({"harmonics", "table", "iso6336"})
          .Doc("harmonics: k_m and the Fourier terms of Eq. 6; table: a CSV over one mesh period "
               "(stiffness.table_file); iso6336: ISO 6336-1 method B from the geometry (stiffness.iso6336); "
               "for table and iso6336, k_m is the period mean of the model")
          .From("P: Eq. 6"),
      Bind("stiffness.mean_N_per_m", M(gear.mesh_stiffness_N_per_m)).Unit("N/m").Symbol("k_m").Positive().AtLeastSane(1e4, "polymer micro-gears mesh at about 1e5 N/m; below 1e4 N/m is a soft spring, not a mesh (N/um typed as N/m?)").AtMost(1e12, "ISO 6336 gives about 2e10 N/m per metre of face width")
          .Required().When(harmonics, "stiffness.model is harmonics")
          .Doc("mean mesh stiffness k_m (Eq. 6); also in Eq. 16-17 (x_bias, G_yu)")
          .From("D: F_static / k_m = 10 um (Sec. 2.1.5)"),
      Bind("stiffness.min_ratio", M(gear.stiffness_floor_ratio)).Symbol("k_min/k_m").In(0, 1, true, false)
          .Note("k_min must satisfy 0 < k_min <= k_m").Doc("stiffness floor k_min / k_m (Eq. 7)")
          .From("P: k_min = 0.5 k_m (Eq. 7)"),
      list,
      Bind("stiffness.table_file", M(gear.stiffness_table_file))
          .Bounds({"", "stiffness.mean_N_per_m"})
          .Table({"mesh_phase_rad", "k_N_per_m"},
                 [](Config& c, std::size_t, const std::vector<std::vector<double>>& rows) {
                   c.gear.stiffness_table = Points(rows, 1.0);
                 },
                 [](const Config& c, std::size_t) { return CheckStiffnessTable(c.gear.stiffness_table); },
                 [](const Config& c, std::size_t) { return Bytes(c.gear.stiffness_table); })
          .Required().When(table, "stiffness.model is table")
          .Doc("CSV mesh_phase_rad,k_N_per_m over one mesh period of phi_k (Eq. 5), as a loaded tooth contact "
               "analysis or FE exports it; positive stiffnesses; a last row one period past the first repeats it")
          .From("user data"),
      Bind("stiffness.interpolation", M(gear.stiffness_interpolation)).Choices({"linear", "cubic"})
          .When(table, "stiffness.model is table")
          .Doc("between the table's rows: linear, or cubic (the periodic cubic spline, C2)").From("A: cubic"),
      Bind("stiffness.iso6336.face_width_mm", M(gear.iso.face_width_m)).Unit("mm", C::kMilli).Symbol("b")
          .Positive().AtLeastSane(0.1, "0.1 mm is below the thinnest micro-gear face").AtMost(5000, "5 m is past any gear's face").Required().When(iso, "stiffness.model is iso6336")
          .Doc("face width b; c' and c_gamma_alpha are per unit face width").From("user data"),
      Bind("stiffness.iso6336.addendum_coeff_pinion", M(gear.iso.addendum_coeff_pinion)).Symbol("h_a*")
          .In(0.5, 1.5).When(iso, "stiffness.model is iso6336")
          .Doc("pinion addendum coefficient: tip radius r + m (h_a* + x)").From("A: standard basic rack, 1.0"),
      Bind("stiffness.iso6336.addendum_coeff_gear", M(gear.iso.addendum_coeff_gear)).Symbol("h_a*")
          .In(0.5, 1.5).When(iso, "stiffness.model is iso6336")
          .Doc("gear addendum coefficient").From("A: standard basic rack, 1.0"),
      Bind("stiffness.iso6336.dedendum_coeff", M(gear.iso.dedendum_coeff)).Symbol("h_fP/m")
          .In(1.0, 1.4).When(iso, "stiffness.model is iso6336")
          .Doc("basic rack dedendum h_fP / m, in the basic rack factor C_B").From("A: ISO 53 profile A, 1.25"),
      Bind("stiffness.iso6336.profile_shift_pinion", M(gear.iso.profile_shift_pinion)).Symbol("x_1")
          .In(-0.5, 2.0).When(iso, "stiffness.model is iso6336")
          .Doc("pinion profile-shift coefficient").From("A: 0"),
      Bind("stiffness.iso6336.profile_shift_gear", M(gear.iso.profile_shift_gear)).Symbol("x_2")
          .In(-0.5, 2.0).When(iso, "stiffness.model is iso6336")
          .Doc("gear profile-shift coefficient").From("A: 0"),
      Bind("stiffness.iso6336.youngs_modulus_pinion_GPa", M(gear.iso.youngs_modulus_pinion_Pa)).Unit("GPa", C::kGiga)
          .Symbol("E_1").Positive().AtLeastSane(0.01, "rubber is about 0.01 GPa, gear polymers 1-3 GPa (MPa typed as GPa?)").AtMost(1000, "past any gear material").When(iso, "stiffness.model is iso6336")
          .Doc("pinion Young's modulus").From("A: steel, 206 GPa (ISO 6336-1)"),
      Bind("stiffness.iso6336.youngs_modulus_gear_GPa", M(gear.iso.youngs_modulus_gear_Pa)).Unit("GPa", C::kGiga)
          .Symbol("E_2").Positive().AtLeastSane(0.01, "rubber is about 0.01 GPa, gear polymers 1-3 GPa (MPa typed as GPa?)").AtMost(1000, "past any gear material").When(iso, "stiffness.model is iso6336")
          .Doc("gear Young's modulus").From("A: steel, 206 GPa (ISO 6336-1)"),
      Bind("stiffness.iso6336.poisson_ratio_pinion", M(gear.iso.poisson_ratio_pinion)).Symbol("nu_1")
          .In(0, 0.5, false, true).When(iso, "stiffness.model is iso6336")
          .Doc("pinion Poisson ratio (docs/model.md says how it enters)").From("A: steel, 0.3"),
      Bind("stiffness.iso6336.poisson_ratio_gear", M(gear.iso.poisson_ratio_gear)).Symbol("nu_2")
          .In(0, 0.5, false, true).When(iso, "stiffness.model is iso6336")
          .Doc("gear Poisson ratio").From("A: steel, 0.3"),
      Bind("stiffness.iso6336.rim_factor", M(gear.iso.rim_factor)).Symbol("C_R").In(0, 1, true, false)
          .When(iso, "stiffness.model is iso6336")
          .Doc("gear blank factor C_R of ISO 6336-1: 1 for solid gears, less for thin rims and webs")
          .From("A: solid, 1"),
      Bind("stiffness.iso6336.ramp_fraction", M(gear.iso.ramp_fraction)).In(0, 0.5, false, true)
          .When(iso, "stiffness.model is iso6336")
          .Doc("width of each raised-cosine transition between the single- and double-pair zones, as a "
               "fraction of the mesh period (0: rectangular)")
          .From("A: 0.05, tip relief and tooth deflection smear the load transfer"),
      Bind("stiffness.iso6336.phase_offset_rad", M(gear.iso.phase_offset_rad)).Unit("rad")
          .When(iso, "stiffness.model is iso6336")
          .Doc("mesh phase phi_k at which a double-pair zone starts").From("A: 0"),
  };
}

// transmission error (Eq. 8)
Key TeHarmonicList() {
  Key k;
  k.path = "transmission_error.harmonics";
  k.kind = Kind::kList;
  k.doc = "further mesh-order terms added to e: A sin(order Z_p theta_avg + phase) (Eq. 8)";
  k.provenance = "user data";
  k.range = Range{0, 64};
  k.size = [](const Config& c) { return c.gear.te_harmonics.size(); };
  k.resize = [](Config& c, std::size_t n) { c.gear.te_harmonics.resize(n); };
  k.fields = {
      Bind("transmission_error.harmonics[].order", M(gear.te_harmonics[i].order)).In(1, 1000).Required()
          .Doc("mesh order (1: the tooth-meshing frequency)").From("user data"),
      Bind("transmission_error.harmonics[].amplitude_um", M(gear.te_harmonics[i].amplitude_m))
          .Unit("um", C::kMicro).In(-1000, 1000).Required().Doc("amplitude A").From("user data"),
      Bind("transmission_error.harmonics[].phase_rad", M(gear.te_harmonics[i].phase_rad)).Unit("rad")
          .Doc("phase").From("user data"),
  };
  return k;
}

Key TeLongPeriodList() {
  Key k;
  k.path = "transmission_error.long_period";
  k.kind = Kind::kList;
  k.doc = "once-per-revolution terms (runout, eccentricity) added to e: A sin(order theta + phase), theta the "
          "pinion's angle theta_avg or the gear's theta_avg Z_p / Z_g";
  k.provenance = "user data";
  k.range = Range{0, 64};
  k.size = [](const Config& c) { return c.gear.te_long_period.size(); };
  k.resize = [](Config& c, std::size_t n) { c.gear.te_long_period.resize(n); };
  k.fields = {
      Bind("transmission_error.long_period[].per", M(gear.te_long_period[i].per)).Choices({"pinion", "gear"})
          .Required().Doc("whose revolution the term follows").From("user data"),
      Bind("transmission_error.long_period[].order", M(gear.te_long_period[i].order)).In(1, 1000)
          .Doc("order of that revolution (1: once per revolution)").From("A: 1"),
      Bind("transmission_error.long_period[].amplitude_um", M(gear.te_long_period[i].amplitude_m))
          .Unit("um", C::kMicro).In(-1000, 1000).Required().Doc("amplitude A").From("user data"),
      Bind("transmission_error.long_period[].phase_rad", M(gear.te_long_period[i].phase_rad)).Unit("rad")
          .Doc("phase").From("user data"),
  };
  return k;
}

std::vector<Key> TransmissionErrorKeys() {
  auto has_table = [](const Config& c, std::size_t) { return !c.gear.te_table_file.empty(); };
  return {
      Bind("transmission_error.amplitude_um", M(gear.te_amplitude_m)).Unit("um", C::kMicro).Symbol("e_a")
          .NonNegative().AtMost(1000, "1 mm is past any manufacturing error").Required().Doc("TE amplitude e_a of the order-1 term, e = e_a sin(Z_p theta_avg) (Eq. 8); 0 when the harmonics carry the spectrum").From("C"),
      TeHarmonicList(),
      TeLongPeriodList(),
      Bind("transmission_error.table_file", M(gear.te_table_file))
          .Bounds({"", "transmission_error.harmonics[].amplitude_um"})
          .Table({"pinion_angle_rad", "te_um"},
                 [](Config& c, std::size_t, const std::vector<std::vector<double>>& rows) {
                   c.gear.te_table = Points(rows, 1e-6);
                 },
                 [](const Config& c, std::size_t) { return CheckTeTable(c.gear.te_table); },
                 [](const Config& c, std::size_t) { return Bytes(c.gear.te_table); })
          .Doc("CSV pinion_angle_rad,te_um over one pinion revolution (periodic), added to the terms; the "
               "angle is theta_avg")
          .From("user data"),
      Bind("transmission_error.interpolation", M(gear.te_interpolation)).Choices({"linear", "cubic"})
          .When(has_table, "transmission_error.table_file is given")
          .Doc("between the table's rows: cubic (periodic spline: the rate in the gap rate of Eq. 9 is "
               "continuous) or linear (the rate jumps at every row)")
          .From("A: cubic"),
  };
}

// contact (Eq. 10-14)
std::vector<Key> ContactKeys() {
  return {
      Bind("contact.law", M(gear.contact_law)).Choices(ContactLawNames())
          .Doc("unilateral: Eq. 14, compressive only, a tensile trial force is clipped to zero; linear: a "
               "two-sided linear spring-damper that never releases (the Table 2 'no contact nonlinearity' "
               "ablation)")
          .From("P: Eq. 14"),
      Bind("contact.half_backlash_um", M(gear.half_backlash_m)).Unit("um", C::kMicro).Symbol("b_half")
          .NonNegative().AtMost(10000, "10 mm is past the backlash of any gear pair").Required()
          .Doc("half-backlash b_half of the dead zone (Eq. 10-11); enters x_rel(0) and x_bias (Eq. 16-17)")
          .From("D: x_rel(0) = 160 um with F_static/k_m = 10 um (Eq. 16)"),
      Bind("contact.damping_N_s_per_m", M(gear.contact_damping_N_s_per_m)).Unit("N s/m").Symbol("c_m")
          .NonNegative().AtMost(1e9, "far past critical damping of any mesh").Required().Doc("contact damping c_m, active while I_c = 1 (Eq. 13-14)")
          .From("C: damping ratio 0.045"),
      Bind("contact.separated_damping_N_s_per_m", M(gear.separated_damping_N_s_per_m)).Unit("N s/m")
          .Symbol("c_sep").NonNegative()
          .Doc("separated-state damping c_sep (Eq. 13); no force results, because Eq. 14 multiplies by I_c")
          .From("A: c_sep has no effect on the force (Eq. 14)"),
  };
}

// load.disturbance: F_dist of Eq. 3, terms that add
Key DisturbanceList() {
  auto harmonic = [](const Config& c, std::size_t i) { return KindIs(c, i, DisturbanceKind::kHarmonic); };
  auto timed = [](const Config& c, std::size_t i) {
    return KindIs(c, i, DisturbanceKind::kStep) || KindIs(c, i, DisturbanceKind::kImpulseTrain);
  };
  auto pulses = [](const Config& c, std::size_t i) { return KindIs(c, i, DisturbanceKind::kImpulseTrain); };
  auto table = [](const Config& c, std::size_t i) { return KindIs(c, i, DisturbanceKind::kTable); };
  auto not_table = [](const Config& c, std::size_t i) { return !KindIs(c, i, DisturbanceKind::kTable); };
  Key k;
  k.path = "load.disturbance";
  k.kind = Kind::kList;
  k.doc = "F_dist of Eq. 3 along the line of action, terms that add; steps and pulse edges are stop times "
          "of the integrator, where it restarts";
  k.provenance = "P: Eq. 3 (F_dist = 0 in the paper's study)";
  k.range = Range{0, 256};
  k.size = [](const Config& c) { return c.gear.disturbance.size(); };
  k.resize = [](Config& c, std::size_t n) { c.gear.disturbance.resize(n); };
  k.fields = {
      Bind("load.disturbance[].kind", M(gear.disturbance[i].kind))
          .Choices({"harmonic", "step", "impulse_train", "table"}).Required()
          .Doc("harmonic: A sin(2 pi f t + phase), or A sin(order theta_avg + phase); step: A from time_s on; "
               "impulse_train: rectangular pulses of height A and width width_s every period_s from time_s; "
               "table: a CSV t_s,F_N, linear in time, its end values held outside it")
          .From("user data"),
      Bind("load.disturbance[].amplitude_N", M(gear.disturbance[i].amplitude_N)).Unit("N").In(-1e9, 1e9)
          .When(not_table, "kind is harmonic, step or impulse_train").Required()
          .Doc("amplitude A (a pulse's impulse is A width_s)").From("user data"),
      Bind("load.disturbance[].frequency_Hz", M(gear.disturbance[i].frequency_Hz)).Unit("Hz").NonNegative()
          .AtMost(1e6, "past any sampled dynamics").When(harmonic, "kind is harmonic")
          .Doc("harmonic in time: its frequency (give this or order)").From("user data"),
      Bind("load.disturbance[].order", M(gear.disturbance[i].order)).In(0, 100000).When(harmonic, "kind is harmonic")
          .Doc("harmonic in the pinion's rotation: its order (give this or frequency_Hz; 0: not used)")
          .From("user data"),
      Bind("load.disturbance[].phase_rad", M(gear.disturbance[i].phase_rad)).Unit("rad")
          .When(harmonic, "kind is harmonic").Doc("harmonic: phase").From("A: 0"),
      Bind("load.disturbance[].time_s", M(gear.disturbance[i].time_s)).Unit("s").NonNegative()
          .When(timed, "kind is step or impulse_train").Doc("step: when it acts; impulse_train: the first pulse's start")
          .From("user data"),
      Bind("load.disturbance[].period_s", M(gear.disturbance[i].period_s)).Unit("s").NonNegative()
          .When(pulses, "kind is impulse_train").Required().Doc("impulse_train: start-to-start spacing").From("user data"),
      Bind("load.disturbance[].width_s", M(gear.disturbance[i].width_s)).Unit("s").NonNegative()
          .When(pulses, "kind is impulse_train").Required().Doc("impulse_train: each pulse's width, below period_s")
          .From("user data"),
      Bind("load.disturbance[].count", M(gear.disturbance[i].count)).In(0, 1e9).When(pulses, "kind is impulse_train")
          .Doc("impulse_train: how many pulses (0: until the horizon)").From("A: 0"),
      Bind("load.disturbance[].file", M(gear.disturbance[i].file))
          .Bounds({"load.disturbance[].time_s", "load.disturbance[].amplitude_N"})
          .Table({"t_s", "F_N"},
                 [](Config& c, std::size_t i, const std::vector<std::vector<double>>& rows) {
                   auto& t = c.gear.disturbance[i].table;
                   t.clear();
                   for (const auto& r : rows) t.push_back({r[0], r[1]});
                 },
                 [](const Config& c, std::size_t i) { return LoadDisturbance::CheckTable(c.gear.disturbance[i].table); },
                 [](const Config& c, std::size_t i) { return Bytes(c.gear.disturbance[i].table); })
          .Required().When(table, "kind is table").Doc("table: CSV t_s,F_N").From("user data"),
  };
  return k;
}

// load (Eq. 3)
std::vector<Key> LoadKeys() {
  return {
      Bind("load.static_N", M(gear.static_load_N)).Unit("N").Symbol("F_static").In(-1e9, 1e9).Required()
          .Doc("static preload F_static (Eq. 3); its sign sets the loaded flank and x_rel(0) (Eq. 16); non-zero")
          .From("P: F_static = 2.5 kN"),
      Bind("load.speed_linear_N_s_per_rad", M(gear.speed_linear_N_s_per_rad)).Unit("N s/rad").Symbol("C_v")
          .In(-1e9, 1e9)
          .Doc("C_v, load term C_v omega_avg (Eq. 3); 0: none").From("C: 2.040 in configs/nominal.yaml"),
      Bind("load.speed_quadratic_N_s2_per_rad2", M(gear.speed_quadratic_N_s2_per_rad2)).Unit("N s2/rad2")
          .In(-1e9, 1e9)
          .Symbol("C_a").Doc("C_a, load term C_a omega_avg |omega_avg| (Eq. 3); 0: none")
          .From("C: 0.04472 in configs/nominal.yaml"),
      DisturbanceList(),
  };
}

// task (Eq. 15)
std::vector<Key> TaskKeys() {
  auto three = [](const Config& c, std::size_t) { return ProfileIs(c, SpeedProfile::kThreeStage); };
  auto constant = [](const Config& c, std::size_t) { return ProfileIs(c, SpeedProfile::kConstant); };
  auto table = [](const Config& c, std::size_t) { return ProfileIs(c, SpeedProfile::kTable); };
  const std::string is_three = "task.profile is three_stage";
  return {
      Bind("task.profile", M(task.profile)).Choices({"three_stage", "constant", "table"})
          .Doc("three_stage: the paper's accelerate-brake-cruise task (Eq. 15); constant: task.speed_rpm "
               "throughout, starting at that speed; table: a piecewise-linear CSV (task.table_file), theta_avg "
               "exact on each piece, every breakpoint a stop time")
          .From("P: Eq. 15"),
      Bind("task.high_speed_rpm", M(task.high_speed_rad_per_s)).Unit("rpm", C::kRpm).Symbol("omega_h")
          .Positive().AtMost(1e5, "100 000 rpm is past any geared drive").Required().When(three, is_three).Doc("omega_h, speed at the end of acceleration (Eq. 15)").From("P: 1000 rpm"),
      Bind("task.low_speed_rpm", M(task.low_speed_rad_per_s)).Unit("rpm", C::kRpm).Symbol("omega_l")
          .NonNegative().AtMost(1e5, "100 000 rpm is past any geared drive").Required().When(three, is_three).Doc("omega_l, speed after braking (Eq. 15)").From("P: 200 rpm"),
      Bind("task.accel_end_s", M(task.accel_end_s)).Unit("s").Symbol("t_1").Positive().Required().When(three, is_three)
          .Doc("t_1, end of acceleration (Eq. 15); on the sampling grid").From("P: 0.5 s"),
      Bind("task.brake_end_s", M(task.brake_end_s)).Unit("s").Symbol("t_2").Positive().Required().When(three, is_three)
          .Doc("t_2, end of braking (Eq. 15); > t_1, <= T, on the sampling grid").From("P: 0.8 s"),
      Bind("task.speed_rpm", M(task.speed_rad_per_s)).Unit("rpm", C::kRpm).Symbol("omega")
          .In(-1e5, 1e5).Required().When(constant, "task.profile is constant")
          .Doc("the constant pinion speed; the trial starts at it, in preload equilibrium with its load")
          .From("user data"),
      Bind("task.table_file", M(task.table_file))
          .Bounds({"task.settle_s", "task.speed_rpm"})
          .Table({"t_s", "speed_rpm"},
                 [](Config& c, std::size_t, const std::vector<std::vector<double>>& rows) {
                   c.task.table.clear();
                   for (const auto& r : rows) c.task.table.push_back({r[0], ToMember(Conversion::kRpm, r[1])});
                 },
                 [](const Config& c, std::size_t) { return Task::CheckTable(c.task.table, c.task.horizon_s); },
                 [](const Config& c, std::size_t) { return Bytes(c.task.table); })
          .Required().When(table, "task.profile is table")
          .Doc("CSV t_s,speed_rpm: breakpoints of a piecewise-linear speed from t_s = 0 to at least the horizon")
          .From("user data"),
      Bind("task.settle_s", M(task.settle_s)).Unit("s").NonNegative().When(constant, "task.profile is constant")
          .Doc("constant task: every window (mid, steady) starts this much later, so the metrics see the "
               "steady state; the horizon must cover the shifted windows")
          .From("A: 0"),
      Bind("task.variation.speed_sigma", M(variation.speed_sigma)).In(0, 0.2)
          .Doc("trial-to-trial variation: each trial scales the speed levels and stage times by its own factors "
               "1 + sigma N(0, 1) (three_stage, constant); 0: the task is repeated identically")
          .From("A: 0, the paper's identically repeated task"),
      Bind("task.variation.seed", M(variation.seed))
          .Doc("seed of the task's variation; trial j draws from the stream (seed, j)").From("A: 1"),
      Bind("task.horizon_s", M(task.horizon_s)).Unit("s").Symbol("T").Positive().AtLeastSane(1e-3, "a millisecond holds less than one mesh period at any speed modelled").AtMost(3600, "an hour of trial at the grid rate is already gigabytes of trace").Required()
          .Doc("trial length T; the trial covers [0, T], a whole number of samples (Sec. 2.1.5)")
          .From("P: 2.0 s"),
  };
}

// sampling grid
std::vector<Key> SamplingKeys() {
  return {
      Bind("sampling.rate_Hz", M(sampling.rate_Hz)).Unit("Hz").Symbol("fs").In(1, 1e6).AtMost(1e6, "the mesh frequency of any gear is far below 500 kHz")
          .Doc("fs of the uniform grid for inputs, traces and metrics (both ends of [0, T] included)")
          .From("conventions: 10 kHz (the paper's loss percentages are integers over 2001)"),
  };
}

// windows (Sec. 3.1)
std::vector<Key> WindowKeys() {
  return {
      Bind("windows.mid_start_s", M(windows.mid_start_s)).Unit("s").NonNegative()
          .Doc("start of the mid-transient window (inclusive); constant task: 0, the window from task.settle_s").From("P: Sec. 3.1"),
      Bind("windows.mid_end_s", M(windows.mid_end_s)).Unit("s").NonNegative()
          .Doc("end of the mid-transient window (inclusive); > mid_start_s, <= T; constant task: T - task.settle_s, to the horizon").From("P: Sec. 3.1"),
      Bind("windows.steady_start_s", M(windows.steady_start_s)).Unit("s").NonNegative()
          .Doc("start of the steady window, t >= this up to T (Omega_std of Eq. 24); constant task: 0, from task.settle_s").From("P: Sec. 3.1"),
  };
}

// model terms: the ablation switches of Table 2
std::vector<Key> TermKeys() {
  return {
      Bind("terms.tvms", M(terms.tvms)).Doc("false: no harmonics of Eq. 6, k_raw = k_m").From("default"),
      Bind("terms.stiffness_floor", M(terms.stiffness_floor)).Doc("false: no k_min clip of Eq. 7")
          .From("default"),
      Bind("terms.transmission_error", M(terms.transmission_error)).Doc("false: e(t) = 0 in Eq. 8")
          .From("default"),
      Bind("terms.backlash", M(terms.backlash))
          .Doc("false: b_half = 0 everywhere, Eq. 16-17 included (x_rel(0) = x_bias = 10 um nominally)")
          .From("default"),
      Bind("terms.contact_damping", M(terms.contact_damping)).Doc("false: c_m = 0 (Eq. 13)").From("default"),
      Bind("terms.speed_resistance", M(terms.speed_resistance)).Doc("false: C_v = C_a = 0 (Eq. 3)")
          .From("default"),
  };
}

// numerics
std::vector<Key> NumericsKeys() {
  return {
      Bind("numerics.integrator", M(numerics.integrator)).Choices({"cvode", "rk4"})
          .Doc("cvode: CVODE with root-finding, the default; rk4: fixed-step RK4 with event bisection, the "
               "cross-check")
          .From("default"),
      Bind("numerics.method", M(numerics.method)).Choices({"adams", "bdf", "adams_newton"})
          .Doc("CVODE linear multistep method (CVODE only); adams_newton: Adams with Newton iteration, for "
               "drivetrains with high modes").From("A: non-stiff plant (f_n 749 Hz); see bench/"),
      Bind("numerics.rtol", M(numerics.rtol)).In(0, 1, true, true).Doc("CVODE relative tolerance")
          .From("A: a 10x tighter rtol changes the window metrics by < 4e-6"),
      Bind("numerics.atol_x_um", M(numerics.atol_x_m)).Unit("um", C::kMicro).Positive().AtLeastSane(1e-12, "a million times tighter than the default: past it CVODE works at round-off")
          .Doc("absolute tolerance on x_rel").From("default"),
      Bind("numerics.atol_v_m_per_s", M(numerics.atol_v_m_per_s)).Unit("m/s").Positive().AtLeastSane(1e-14, "a million times tighter than the default: past it CVODE works at round-off")
          .Doc("absolute tolerance on v_rel").From("default"),
      Bind("numerics.atol_theta_rad", M(numerics.atol_theta_rad)).Unit("rad").Positive().AtLeastSane(1e-16, "a million times tighter than the default: past it CVODE works at round-off")
          .Doc("absolute tolerance on theta_avg").From("default"),
      Bind("numerics.atol_omega_rad_per_s", M(numerics.atol_omega_rad_per_s)).Unit("rad/s").Positive().AtLeastSane(1e-16, "a million times tighter than the default: past it CVODE works at round-off")
          .Doc("absolute tolerance on omega_avg").From("default"),
      Bind("numerics.atol_twist_rad", M(numerics.atol_twist_rad)).Unit("rad").Positive().AtLeastSane(1e-16, "a million times tighter than the default: past it CVODE works at round-off")
          .Doc("absolute tolerance on a shaft's twist (drivetrains)")
          .From("A: 3.5e-12 m at the paper pinion's 35.2 mm base radius, the order of atol_x")
          .When([](const Config& c, std::size_t) { return !c.drivetrain.shafts.empty(); }, "drivetrain.shafts is given"),
      Bind("numerics.atol_twist_rate_rad_per_s", M(numerics.atol_twist_rate_rad_per_s)).Unit("rad/s").Positive().AtLeastSane(1e-14, "a million times tighter than the default: past it CVODE works at round-off")
          .Doc("absolute tolerance on a shaft's twist rate (drivetrains)")
          .From("A: 3.5e-10 m/s at the paper pinion's 35.2 mm base radius, tighter than atol_v; looser saves few steps")
          .When([](const Config& c, std::size_t) { return !c.drivetrain.shafts.empty(); }, "drivetrain.shafts is given"),
      Bind("numerics.max_step_s", M(numerics.max_step_s)).Unit("s").Positive().AtLeastSane(1e-9, "a billion steps per second: the step budget runs out first").Doc("CVODE maximum step")
          .From("A: one sample period, so a step never spans two unseen switches"),
      Bind("numerics.max_steps", M(numerics.max_steps)).In(1, 1e12)
          .Doc("step budget of one trial (CVODE and RK4); going over it is a solver failure").From("default"),
      Bind("numerics.zoh_split", M(numerics.zoh_split))
          .Doc("CVODE, trials with an input: integrate z = x_rel - x_c (x_c the exact response of the linear "
               "reference oscillator to the held force) and theta - theta_c, omega - omega_c (the held "
               "speed-channel acceleration integrated), so a held input needs no restart per sample; "
               "false: stop and restart at every input change")
          .From("default"),
      Bind("numerics.split_follows_stiffness", M(numerics.split_follows_stiffness))
          .Doc("with zoh_split, the paper's pair with harmonic stiffness: x_c from a reference oscillator "
               "whose stiffness follows the task's mesh phase (k_m + sum a_n cos(n Z_p (theta_task + "
               "x_bias / (r_bp + r_bg)) + psi_n), by its Taylor series per sample), so a learning trial's "
               "held input costs CVODE few more steps than the uncontrolled trial; false: the mean "
               "stiffness k_m (the closed form, as before this key)")
          .From("A: issue 26's second target (learning trials' steps against the baseline's)"),
      Bind("numerics.rk4_step_s", M(numerics.rk4_step_s)).Unit("s").Positive().AtLeastSane(1e-10, "ten billion steps per second: the step budget runs out first")
          .Doc("fixed step of the RK4 cross-check; must divide the sampling period")
          .From("conventions: the independent implementation's 1 us step"),
      Bind("numerics.event_time_tol_s", M(numerics.event_time_tol_s)).Unit("s").Positive().AtLeastSane(1e-18, "below a double's resolution of t (2e-16 s near 1 s) it has no effect")
          .Doc("bisection tolerance of the RK4 event location").From("default"),
      Bind("numerics.chatter_window_s", M(numerics.chatter_window_s)).Unit("s").Positive().AtLeastSane(1e-15, "below a double's resolution of t near 1 s")
          .Doc("chattering guard: chatter_max_events events inside this window end the trial with a report")
          .From("default"),
      Bind("numerics.chatter_max_events", M(numerics.chatter_max_events)).In(2, 1e9)
          .Doc("chattering guard: the event count").From("default"),
      Bind("numerics.max_events", M(numerics.max_events)).In(1, 1e12)
          .Doc("switching-event budget of one trial").From("default"),
  };
}

// --check
std::vector<Key> CheckKeys() {
  return {
      Bind("check.tighten_factor", M(check.tighten_factor)).In(1, kInf, true)
          .Doc("--check repeats every trial with the tolerances divided by this")
          .From("A: --check repeats with tolerances / 10"),
      Bind("check.rel_threshold", M(check.rel_threshold)).Positive().AtLeastSane(1e-12, "below the reproducibility of any two integrations")
          .Doc("a metric whose relative change between the two runs is at most this counts as converged")
          .From("A: a 0.2 % relative change marks a metric unconverged"),
  };
}

// output
std::vector<Key> OutputKeys() {
  return {
      Bind("output.format", M(output.format)).Choices({"h5", "csv"})
          .Doc("trace format: trace.h5, or one CSV per trace; summary.json is written either way")
          .From("default"),
      Bind("output.save_trials", M(output.save_trials)).Choices({"selected", "tradeoff", "all"})
          .Doc("run: the trials trace.h5 holds; selected: the baseline, the performance, P2P and trade-off "
               "representatives, the rejected trials and the terminal one; tradeoff: the baseline and the "
               "trade-off trial; all: every trial (CSV: the baseline and the trade-off trial)")
          .From("default"),
      Bind("output.h5_deflate_level", M(output.h5_deflate_level)).In(0, 9)
          .Doc("trace.h5: deflate level of every dataset, with the shuffle filter (readable without plugins); "
               "0 writes them uncompressed")
          .From("A: 1: the nominal run's trace.h5 at 0.45 of its size (6.1 of 13.6 MB), libdeflate's chunks "
                "filtered in parallel; higher levels save 1-3 % more for 10-30 % more time"),
  };
}

// a list of a drivetrain's elements
template <class Size, class Resize>
Key DrivetrainList(std::string path, std::string doc, Size size, Resize resize, std::vector<Key> fields) {
  Key k;
  k.path = std::move(path);
  k.kind = Kind::kList;
  k.doc = std::move(doc);
  k.provenance = "the user's drivetrain";
  k.range = Range{0, 256};  // element count: more than any gearbox model needs
  k.size = size;
  k.resize = resize;
  k.fields = std::move(fields);
  return k;
}

// CF-ILC (Sec. 2.2, Algorithm 1)
std::vector<Key> LearningKeys() {
  return {
      Bind("learning.trials", M(learning.trials)).In(0, 1000)
          .Doc("learning trials after the baseline trial 0").From("conventions"),
      Bind("learning.q_f", M(learning.q_f)).Symbol("q_f").In(0, 1)
          .Doc("retention (forgetting) factor q_f (Eq. 19)").From("conventions"),
      Bind("learning.gamma0", M(learning.gamma0)).Symbol("gamma_0").Positive().AtLeastSane(1e-9, "a gain below 1e-9 learns nothing in 1000 trials")
          .Doc("initial learning gain gamma_0 (Eq. 19)").From("conventions"),
      Bind("learning.gamma_up", M(learning.gamma_up)).AtLeast(1)
          .Doc("gain factor after an accepted trial (Algorithm 1, line 7)").From("conventions"),
      Bind("learning.gamma_max", M(learning.gamma_max)).Positive()
          .Doc("cap on the learning gain; >= gamma0").From("conventions"),
      Bind("learning.gamma_down", M(learning.gamma_down)).In(0, 1, true, false)
          .Doc("gain factor after a rollback (Algorithm 1, line 9)").From("conventions"),
      Bind("learning.window_start_s", M(learning.window_start_s)).Unit("s").NonNegative()
          .Doc("start of the support of the raised-cosine learning window w (Eq. 19-20); constant task: task.settle_s")
          .From("conventions: support 0.30-1.95 s"),
      Bind("learning.window_end_s", M(learning.window_end_s)).Unit("s").Positive()
          .Doc("end of the support of w; > window_start_s, <= T; constant task: T").From("conventions"),
      Bind("learning.window_ramp_s", M(learning.window_ramp_s)).Unit("s").NonNegative()
          .Doc("raised-cosine ramp at each end of w; the plateau P between them is where D_P removes the mean; constant task: at most a quarter of the window")
          .From("conventions: plateau P = 0.35-1.90 s"),
      Bind("learning.cutoff_Hz", M(learning.cutoff_Hz)).Unit("Hz").Symbol("f_c").Positive().AtLeastSane(1e-3, "below one cycle in 1000 s the filter passes nothing of a trial")
          .Doc("cutoff of the zero-phase FFT brick-wall low-pass Q_lp (Eq. 20)").From("P: Q_lp cutoff"),
      Bind("learning.u_min_kN", M(learning.u_min_kN)).Unit("kN").In(-kInf, 0)
          .Note("the amplitude box must contain 0").Doc("lower bound of the amplitude projection Pi_U (Eq. 20)")
          .From("conventions"),
      Bind("learning.u_max_kN", M(learning.u_max_kN)).Unit("kN").NonNegative()
          .Note("the amplitude box must contain 0").Doc("upper bound of Pi_U (Eq. 20); > u_min_kN")
          .From("conventions"),
      Bind("learning.du_max_kN", M(learning.du_max_kN)).Unit("kN").Positive().AtLeastSane(1e-9, "a micronewton per sample is below any actuator's resolution")
          .Doc("adjacent-sample increment bound of Pi_V, |u[k] - u[k-1]| <= this (Eq. 20)").From("conventions"),
      Bind("learning.accept_loss_pp", M(learning.accept_loss_pp)).Unit("percent").NonNegative()
          .Doc("acceptance: contact loss may grow by at most this many percentage points over the last "
               "accepted trial")
          .From("conventions"),
      Bind("learning.accept_reengagements", M(learning.accept_reengagements)).In(0, 1e9)
          .Doc("acceptance: re-engagements may grow by at most this many").From("conventions"),
      Bind("learning.accept_peak_ratio", M(learning.accept_peak_ratio)).AtLeast(1)
          .Doc("acceptance: the window peak |F_mesh| may grow by at most this factor").From("conventions"),
      Bind("learning.selection_rms_fraction", M(learning.selection_rms_fraction)).In(0, 1, true, false)
          .Doc("trade-off pick: the smallest C_u among trials with S_RMS >= this x the best S_RMS (Eq. 23-24)")
          .From("conventions"),
      Bind("learning.rollback", M(learning.rollback))
          .Doc("false (or run --no-rollback): the no-rollback comparator of Sec. 3.5 keeps every candidate")
          .From("conventions"),
      Bind("learning.norollback_judge_last_safe", M(learning.norollback_judge_last_safe))
          .Doc("no-rollback comparator: judge each trial's safety against the last safe trial, and lower the gain "
               "after an unsafe one (true), or against the last kept trial, unsafe or not, with the gain raised "
               "every trial (false: gearsim 0.1)")
          .From("A: the last safe trial, so a slow drift through unsafe trials is counted"),
      Bind("learning.mesh", M(drivetrain.controlled_mesh)).Word()
          .When([](const Config& c, std::size_t) { return !c.drivetrain.empty(); }, "drivetrain.bodies is given")
          .Doc("the drivetrain mesh the learner acts on (a line-of-action force) and measures (its DTE); "
               "empty: the first mesh")
          .From("A: the first mesh"),
      DrivetrainList(
          "learning.channels",
          "the learning channels: each drives one actuator and learns from one mesh's DTE; none listed: one "
          "channel, the first actuator, learning from the learning mesh",
          [](const Config& c) { return c.channels.channels.size(); },
          [](Config& c, std::size_t n) { c.channels.channels.resize(n); },
          {Bind("learning.channels[].actuator", M(channels.channels[i].actuator)).Word().Required()
               .Doc("the actuator the channel drives (actuators[].name)").From("the user's drivetrain"),
           Bind("learning.channels[].feedback_mesh", M(channels.channels[i].feedback_mesh)).Word()
               .Doc("the mesh whose DTE the channel learns from (parallel coordination); empty: the actuator's own "
                    "mesh, or the learning mesh for a torque actuator").From("A: the actuator's mesh")}),
      Bind("learning.domain", M(domain)).Choices({"time", "angle"})
          .Doc("what the learner's record and input are indexed by: time, the sample (the paper); angle, the "
               "drive's rigid angle, each trial's record resampled onto the nominal task's angles and the input "
               "mapped back to the trial's time through its angle, so the input follows the mesh phase when "
               "the speed varies from trial to trial")
          .From("A: time, the paper's repeated task"),
      Bind("learning.coordination", M(channels.coordination)).Choices({"parallel", "joint"})
          .Doc("parallel: each channel is CF-ILC on its own mesh with the gain 1 / H of its actuator on that mesh; "
               "joint: one multivariable update with the regularised least-squares inverse of the actuator-to-mesh "
               "gain matrix H and a joint projection onto every channel's bounds (docs/model.md)")
          .From("A: parallel, the paper's weakly coupled case"),
      Bind("learning.joint_regularisation", M(channels.joint_regularisation)).In(0, 1e3)
          .When([](const Config& c, std::size_t) { return c.channels.coordination == learner::Coordination::kJoint; },
                "learning.coordination is joint")
          .Doc("lambda of the joint gain (H' H + lambda I)^-1 H', relative to trace(H' H) / C")
          .From("A: 1e-3, a condition number of at most about 1e3 for the joint update"),
      Bind("learning.gain_frequency_Hz", M(channels.gain_frequency_Hz)).Unit("Hz").NonNegative()
          .AtMost(1e6, "a megahertz is past any mesh frequency")
          .Doc("the frequency the actuator-to-mesh gain matrix H is taken at: the in-phase part of the linear "
               "drivetrain's response there; 0: the static gain (1 / k_m for a line-of-action channel on its mesh)")
          .From("A: 0, the paper's static G_yu"),
  };
}

// what the learner measures: the DTE feedback and its noise (an experiment setting since 0.2.0)
std::vector<Key> MeasurementKeys() {
  return {
      Bind("measurement.noise_um", M(noise.amplitude_um)).Unit("um").NonNegative().Alias("learning.noise_um")
          .Doc("amplitude of the white uniform (+-) measurement noise on the DTE feedback y_j (Eq. 17)")
          .From("conventions: off nominally"),
      Bind("measurement.noise_seed", M(noise.seed)).Alias("learning.noise_seed")
          .Doc("seed of the measurement noise; trial j draws from the stream (seed, j)").From("conventions"),
      Bind("measurement.dte", M(measurement.dte)).Choices({"true", "encoders", "deflection"})
          .Doc("the DTE the learner sees: true, the model's deflection of each mesh; encoders, each mesh's DTE "
               "estimated from its two bodies' quantised encoder angles, base radii and nominal ratio; "
               "deflection, each mesh's deflection net of its transmission error, x - e (a force or strain "
               "measurement over k_m: what the mesh force follows where a mesh complies with its TE)")
          .From("A: true, the paper's measurement"),
      Bind("measurement.encoders.counts_per_rev", M(measurement.encoders.counts_per_rev)).In(2, 4294967296.0)
          .When([](const Config& c, std::size_t) { return c.measurement.dte == DteSource::kEncoders; },
                "measurement.dte is encoders")
          .Doc("counts per revolution of every body's encoder (a quadrature count of a 1024-line encoder is 4096)")
          .From("A: 4096, a common industrial incremental encoder's quadrature count"),
      Bind("measurement.encoders.noise_rad", M(measurement.encoders.noise_rad)).Unit("rad").NonNegative()
          .AtMost(1.0, "a radian of angle noise reads nothing")
          .When([](const Config& c, std::size_t) { return c.measurement.dte == DteSource::kEncoders; },
                "measurement.dte is encoders")
          .Doc("standard deviation of white Gaussian angle noise before the count").From("A: 0"),
      Bind("measurement.encoders.seed", M(measurement.encoders.seed))
          .When([](const Config& c, std::size_t) { return c.measurement.dte == DteSource::kEncoders; },
                "measurement.dte is encoders")
          .Doc("seed of the encoders' zero phases (stream (seed, body)) and noise (stream (seed, 1000 + trial))")
          .From("A: 1"),
  };
}

// the perturbation batch (Sec. 3.6); the paper gives no spreads
std::vector<Key> PerturbKeys() {
  return {
      Bind("perturb.sigma_stiffness", M(perturb.sigma_stiffness)).NonNegative()
          .Doc("relative spread of k_m and every TVMS amplitude (the TVMS shape is kept)")
          .From("A: geometry-derived, well known"),
      Bind("perturb.sigma_speed", M(perturb.sigma_speed)).NonNegative()
          .Doc("relative spread of omega_h and omega_l (t_1, t_2, T kept)").From("A: the duty cycle's spread"),
      Bind("perturb.sigma_resistance", M(perturb.sigma_resistance)).NonNegative()
          .Doc("relative spread of C_v and C_a").From("A: lumped, weakly identified (wider, as the paper says)"),
      Bind("perturb.sigma_backlash", M(perturb.sigma_backlash)).NonNegative()
          .Doc("relative spread of b_half").From("A: a tolerance-class spread"),
      Bind("perturb.sigma_damping", M(perturb.sigma_damping)).NonNegative()
          .Doc("relative spread of c_m (not c_sep)").From("A: lumped (wider)"),
      Bind("perturb.sigma_load", M(perturb.sigma_load)).NonNegative()
          .Doc("relative spread of F_static").From("A: operating load (wider)"),
      Bind("perturb.sigma_te", M(perturb.sigma_te)).NonNegative()
          .Doc("relative spread of e_a").From("A: manufacturing error amplitude"),
      Bind("perturb.sigma_inertia_pinion", M(perturb.sigma_inertia_pinion)).NonNegative()
          .Doc("relative spread of J_p").From("A: from mass properties"),
      Bind("perturb.sigma_inertia_gear", M(perturb.sigma_inertia_gear)).NonNegative()
          .Doc("relative spread of J_g").From("A: from mass properties"),
      Bind("perturb.spread_scale", M(perturb.spread_scale)).NonNegative()
          .AtMost(20.0, "twenty times every spread floors most factors at factor_floor")
          .Doc("multiplies every physical spread (stiffness .. inertia_gear) together, not the control ones; "
               "docs/paper-fit.md studies it against the paper's section 3.6 statistics")
          .From("A: 1, the spreads as given"),
      Bind("perturb.sigma_gain", M(perturb.sigma_gain)).NonNegative()
          .Doc("relative spread of the learning gain: gamma_0 and gamma_max together")
          .From("A: the paper scales 'physical and control parameter groups' with no spreads given; 10 %"),
      Bind("perturb.sigma_retention", M(perturb.sigma_retention)).NonNegative()
          .Doc("relative spread of the forgetting 1 - q_f (so q_f stays in (0, 1])").From("A: 10 %"),
      Bind("perturb.sigma_cutoff", M(perturb.sigma_cutoff)).NonNegative()
          .Doc("relative spread of the low-pass cutoff f_c").From("A: 10 %"),
      Bind("perturb.sigma_bounds", M(perturb.sigma_bounds)).NonNegative()
          .Doc("relative spread of the input bounds u_min, u_max and du_max together (an actuator's rating)")
          .From("A: 10 %"),
      Bind("perturb.noise_scale_um", M(perturb.noise_scale_um)).Unit("um").NonNegative()
          .Doc("each case's DTE-feedback noise amplitude is this x |N(0, 1)| (half-normal)").From("A"),
      Bind("perturb.factor_floor", M(perturb.factor_floor)).In(0, 1, true, false)
          .Doc("floor of every factor, f_p = max(1 + sigma_p xi, floor)").From("P: f_p = max(1 + sigma xi, 0.05)"),
      Bind("perturb.seed", M(perturb.seed)).Doc("default batch seed (--seed overrides)").From("default"),
  };
}

// the speed-channel comparators of Sec. 3.5
std::vector<Key> CompareKeys() {
  return {
      Bind("compare.accel_bound_rad_per_s2", M(compare.accel_bound_rad_per_s2)).Unit("rad/s2").Positive().AtLeastSane(1e-6, "below any drive's speed resolution")
          .Doc("bound of the PIDs' acceleration |a|, added to a_cmd")
          .From("A: about 10 % of the run-up acceleration (209 rad/s2)"),
      Bind("compare.pid_kp", M(compare.pid_kp)).Unit("rad/s2/um").NonNegative()
          .Note("the sign convention is fixed: e = -DTE").Doc("positional PID: proportional gain on e = -DTE")
          .From("A: stable and unsaturated on the nominal case"),
      Bind("compare.pid_ki", M(compare.pid_ki)).Unit("rad/s3/um").NonNegative()
          .Note("the sign convention is fixed: e = -DTE").Doc("positional PID: integral gain").From("A"),
      Bind("compare.pid_kd", M(compare.pid_kd)).Unit("rad/s/um").NonNegative()
          .Note("the sign convention is fixed: e = -DTE").Doc("positional PID: derivative gain").From("A"),
      Bind("compare.ipid_kp", M(compare.ipid_kp)).Unit("rad/s2/um").NonNegative()
          .Note("the sign convention is fixed: e = -DTE").Doc("incremental PID: proportional gain (its own tuning)")
          .From("A"),
      Bind("compare.ipid_ki", M(compare.ipid_ki)).Unit("rad/s3/um").NonNegative()
          .Note("the sign convention is fixed: e = -DTE").Doc("incremental PID: integral gain").From("A"),
      Bind("compare.ipid_kd", M(compare.ipid_kd)).Unit("rad/s/um").NonNegative()
          .Note("the sign convention is fixed: e = -DTE").Doc("incremental PID: derivative gain").From("A"),
  };
}

// the force channel of Eq. 18: feedback u_fb on the DTE and the actuator
std::vector<Key> ControlKeys() {
  auto on = [](const Config& c, std::size_t) { return c.control.feedback.law != FeedbackLaw::kNone; };
  auto pid = [](const Config& c, std::size_t) { return c.control.feedback.law == FeedbackLaw::kPid; };
  return {
      Bind("control.feedback", M(control.feedback.law)).Choices({"none", "pd", "pid"})
          .Doc("u_fb of Eq. 18 on the DTE e = (x_rel - x_bias) in um, added to the learned input sample by "
               "sample: u_fb = -(kp e + ki sum e / fs + kd (e_k - e_k-1) fs), bounded; the learner learns on top")
          .From("P: Eq. 18 (u_fb = 0 in the paper's study)"),
      Bind("control.kp_kN_per_um", M(control.feedback.kp_kN_per_um)).Unit("kN/um").NonNegative()
          .When(on, "control.feedback is pd or pid").Doc("proportional gain (G_yu = 0.25 kN/um is the mesh's own)")
          .From("user choice"),
      Bind("control.ki_kN_per_um_s", M(control.feedback.ki_kN_per_um_s)).Unit("kN/(um s)").NonNegative()
          .When(pid, "control.feedback is pid").Doc("integral gain").From("user choice"),
      Bind("control.kd_kN_s_per_um", M(control.feedback.kd_kN_s_per_um)).Unit("kN s/um").NonNegative()
          .When(on, "control.feedback is pd or pid").Doc("derivative gain on the sampled DTE").From("user choice"),
      Bind("control.feedback_bound_kN", M(control.feedback.bound_kN)).Unit("kN").Positive().AtLeastSane(1e-9, "a micronewton is below any actuator's resolution")
          .When(on, "control.feedback is pd or pid")
          .Doc("|u_fb| <= this; the integral stops growing at the bound (anti-windup)")
          .From("A: the learner's own amplitude box, 1 kN"),
      Bind("actuator.delay_samples", M(control.actuator.delay_samples)).In(0, 100000)
          .Doc("pure delay between the commanded and the applied force, in samples (10 = 1 ms at 10 kHz)")
          .From("A: ideal, 0"),
      Bind("actuator.bandwidth_Hz", M(control.actuator.bandwidth_Hz)).Unit("Hz").NonNegative()
          .Doc("first-order lag corner of the actuator, discretised exactly for the held input; 0: no lag")
          .From("A: ideal, 0"),
      Bind("actuator.discretisation", M(control.actuator.discretisation)).Choices({"end_value", "interval_mean"})
          .When([](const Config& c, std::size_t) { return c.control.actuator.bandwidth_Hz > 0.0; },
                "actuator.bandwidth_Hz is positive")
          .Doc("the force held over a sample, of the lag's continuous output: its value at the end of the sample "
               "(about half a sample of lead against the continuous lag) or its mean over the sample (the "
               "impulse the continuous lag delivers)")
          .From("A: end_value, the 0.2 behaviour"),
      Bind("actuator.rate_limit_kN_per_s", M(control.actuator.rate_limit_kN_per_s)).Unit("kN/s").NonNegative()
          .Doc("bound on the applied force's rate of change; 0: none").From("A: ideal, 0"),
  };
}


// a mapping of a mesh that holds the keys of a top-level section
Key MeshSection(const std::string& name, const std::string& section, const std::string& doc) {
  Key k;
  k.path = "drivetrain.meshes[]." + name;
  k.kind = Kind::kSection;
  k.section_of = section;
  k.doc = doc;
  k.provenance = "the user's drivetrain";
  k.mesh = [](const Config& c, std::size_t i) -> const GearParams& { return c.drivetrain.meshes[i].params; };
  return k;
}

// a list whose elements a planetary set may have added (shown in the resolved YAML by the set)
Key WithGenerated(Key k, bool (*generated)(const Config&, std::size_t)) {
  k.generated = generated;
  return k;
}

// a planetary set's field holding a mesh model's stiffness, transmission_error and contact
Key SetMesh(const std::string& name, const GearParams& (*mesh)(const Config&, std::size_t), const std::string& doc) {
  Key k;
  k.path = "drivetrain.planetary_sets[]." + name;
  k.kind = Kind::kSection;
  k.section_of = "(mesh)";
  k.mesh = mesh;
  k.required = true;  // read and required by the set's reader (ReadSetMesh)
  k.doc = doc;
  k.provenance = "the user's planetary set";
  return k;
}

// a planetary set's field holding one number per planet (or null)
Key SetNumbers(const std::string& name, const std::string& unit, Conversion conversion, double lo, double hi,
               const std::vector<double>& (*numbers)(const Config&, std::size_t), const std::string& doc,
               const std::string& from) {
  Key k;
  k.path = "drivetrain.planetary_sets[]." + name;
  k.kind = Kind::kSection;
  k.section_of = "(numbers)";
  k.unit = unit;
  k.conversion = conversion;
  k.range = Range{lo, hi};
  k.numbers = numbers;
  k.doc = doc;
  k.provenance = from;
  return k;
}

// drivetrain.planetary_sets: a sun, ring and carrier of the user's bodies and N planets the set
// adds with their bearings and meshes (model/planetary_set.hpp)
Key PlanetarySetsKey() {
  return DrivetrainList(
      "drivetrain.planetary_sets",
      "planetary sets: each adds N planets on bearings on its carrier and their sun-planet and ring-planet meshes "
      "(named <set>.planet<k>, <set>.sun_planet<k>, <set>.ring_planet<k>) to the drivetrain",
      [](const Config& c) { return c.drivetrain.planetary_sets.size(); },
      [](Config& c, std::size_t n) { c.drivetrain.planetary_sets.resize(n); },
      {Bind("drivetrain.planetary_sets[].name", M(drivetrain.planetary_sets[i].name)).Word().Required()
           .Doc("the set's name, the prefix of its planets and meshes; load_sharing_factor is keyed by it")
           .From("the user's planetary set"),
       Bind("drivetrain.planetary_sets[].sun", M(drivetrain.planetary_sets[i].sun)).Word().Required()
           .Doc("the sun: a body of drivetrain.bodies (with a bearing where it translates)").From("the user's planetary set"),
       Bind("drivetrain.planetary_sets[].ring", M(drivetrain.planetary_sets[i].ring)).Word().Required()
           .Doc("the ring: a body of drivetrain.bodies; held by a shaft to ground, or driven").From("the user's planetary set"),
       Bind("drivetrain.planetary_sets[].carrier", M(drivetrain.planetary_sets[i].carrier)).Word().Required()
           .Doc("the carrier: a body of drivetrain.bodies, the planets' bearings sit on it").From("the user's planetary set"),
       Bind("drivetrain.planetary_sets[].planets.count", M(drivetrain.planetary_sets[i].planets.count)).In(1, 64)
           .Required().Doc("the number of planets N").From("the user's planetary set"),
       Bind("drivetrain.planetary_sets[].planets.teeth", M(drivetrain.planetary_sets[i].planets.teeth)).In(1, 10000)
           .Required().Doc("a planet's teeth Z_p").From("the user's planetary set"),
       Bind("drivetrain.planetary_sets[].planets.inertia_kg_m2", M(drivetrain.planetary_sets[i].planets.inertia_kg_m2))
           .Unit("kg m2").Positive().AtLeastSane(1e-13, "a watch's escape wheel has about 5e-12 kg m2")
           .AtMost(1e6, "1e6 kg m2 is a ship's main gear").Required()
           .Doc("a planet's polar moment of inertia").From("the user's planetary set"),
       Bind("drivetrain.planetary_sets[].planets.mass_kg", M(drivetrain.planetary_sets[i].planets.mass_kg)).Unit("kg")
           .Positive().AtMost(1e6, "1e6 kg is past any gear body").Required()
           .Doc("a planet's mass, for its translation on its bearing").From("the user's planetary set"),
       Bind("drivetrain.planetary_sets[].planets.bearing_stiffness_N_per_m",
            M(drivetrain.planetary_sets[i].planets.bearing_stiffness_N_per_m))
           .Unit("N/m").Positive().AtMost(1e13, "1e13 N/m is past any rolling bearing").Required()
           .Doc("a planet bearing's stiffness, radial and tangential on the carrier").From("the user's planetary set"),
       Bind("drivetrain.planetary_sets[].planets.bearing_damping_N_s_per_m",
            M(drivetrain.planetary_sets[i].planets.bearing_damping_N_s_per_m))
           .Unit("N s/m").NonNegative().AtMost(1e9, "1e9 N s/m is past any bearing")
           .Doc("a planet bearing's damping").From("A: 0"),
       SetNumbers("planets.angles_deg", "deg", Conversion::kDegree, -360, 360,
                  [](const Config& c, std::size_t i) -> const std::vector<double>& {
                    return c.drivetrain.planetary_sets[i].planets.angles_rad;
                  },
                  "each planet's angle psi on the carrier from x, in the carrier's forward sense; null: equally "
                  "spaced, 360 (k - 1) / N",
                  "A: null, equally spaced"),
       SetNumbers("planets.position_error_um", "um", Conversion::kMicro, -1e4, 1e4,
                  [](const Config& c, std::size_t i) -> const std::vector<double>& {
                    return c.drivetrain.planetary_sets[i].planets.position_error_m;
                  },
                  "each planet pin's tangential position error on the carrier, ahead in its forward sense "
                  "(load-sharing studies); null: none",
                  "A: null, a perfect carrier"),
       Bind("drivetrain.planetary_sets[].geometry.module_mm", M(drivetrain.planetary_sets[i].geometry.module_m))
           .Unit("mm", C::kMilli).Positive().AtLeastSane(0.01, "micro-gears reach module 0.02 mm; 0.01 mm is below any gear")
           .AtMost(100, "100 mm is past the largest industrial gears").Required()
           .Doc("the set's module: pitch radii m Z / 2, the pins at m (Z_s + Z_p) / 2").From("the user's planetary set"),
       Bind("drivetrain.planetary_sets[].geometry.teeth_sun", M(drivetrain.planetary_sets[i].geometry.teeth_sun))
           .In(1, 10000).Required().Doc("the sun's teeth Z_s").From("the user's planetary set"),
       Bind("drivetrain.planetary_sets[].geometry.teeth_ring", M(drivetrain.planetary_sets[i].geometry.teeth_ring))
           .In(1, 10000).Required().Doc("the ring's (internal) teeth Z_r = Z_s + 2 Z_p").From("the user's planetary set"),
       Bind("drivetrain.planetary_sets[].geometry.pressure_angle_deg",
            M(drivetrain.planetary_sets[i].geometry.pressure_angle_rad))
           .Unit("deg", C::kDegree).In(0, 90, true, true)
           .Doc("the pressure angle alpha of both meshes: their lines of action at psi -+ (alpha - 90 deg)")
           .From("A: the standard involute pressure angle, 20"),
       SetMesh("sun_planet",
               [](const Config& c, std::size_t i) -> const GearParams& { return c.drivetrain.planetary_sets[i].sun_planet; },
               "every sun-planet mesh's stiffness, transmission_error and contact (the keys of those sections)"),
       SetMesh("ring_planet",
               [](const Config& c, std::size_t i) -> const GearParams& { return c.drivetrain.planetary_sets[i].ring_planet; },
               "every ring-planet mesh's stiffness, transmission_error and contact (the keys of those sections)"),
       Bind("drivetrain.planetary_sets[].phasing", M(drivetrain.planetary_sets[i].phasing)).Choices({"auto", "in_phase"})
           .Doc("auto: each planet's meshes phased by its angle, gamma_s = Z_s psi / 2 pi and gamma_r = -Z_r psi / 2 pi "
                "(Parker and Lin 2004), planet 1's two meshes in phase; in_phase: every mesh at phase 0")
           .From("A: auto, the geometry's")});
}

// a drivetrain of bodies, shafts, bearings and meshes (docs/model.md, "Drivetrains"); with
// one, the sections gear, stiffness, transmission_error, contact and load do not apply
std::vector<Key> DrivetrainKeys() {
  return {
      WithGenerated(DrivetrainList(
          "drivetrain.bodies", "the bodies: each rotates, and translates in x and y where a bearing holds it",
          [](const Config& c) { return c.drivetrain.bodies.size(); },
          [](Config& c, std::size_t n) { c.drivetrain.bodies.resize(n); },
          {Bind("drivetrain.bodies[].name", M(drivetrain.bodies[i].name)).Word().Required()
               .Doc("the body's name, as shafts, bearings, meshes and loads name it").From("the user's drivetrain"),
           Bind("drivetrain.bodies[].inertia_kg_m2", M(drivetrain.bodies[i].inertia_kg_m2)).Unit("kg m2").Positive()
               .AtLeastSane(1e-13, "a watch's escape wheel has about 5e-12 kg m2").AtMost(1e6, "1e6 kg m2 is a ship's main gear")
               .Required().Doc("polar moment of inertia about its axis").From("the user's drivetrain"),
           Bind("drivetrain.bodies[].mass_kg", M(drivetrain.bodies[i].mass_kg)).Unit("kg").NonNegative()
               .AtMost(1e6, "1e6 kg is past any gear body")
               .Doc("its mass, for the translation on its bearing; 0: the centre is fixed (no bearing)")
               .From("A: 0, a torsional body")}),
          [](const Config& c, std::size_t i) { return !c.drivetrain.bodies[i].set.empty(); }),
      DrivetrainList(
          "drivetrain.shafts", "torsional spring-dampers between two bodies turning at one speed",
          [](const Config& c) { return c.drivetrain.shafts.size(); },
          [](Config& c, std::size_t n) { c.drivetrain.shafts.resize(n); },
          {Bind("drivetrain.shafts[].name", M(drivetrain.shafts[i].name)).Word().Required()
               .Doc("the shaft's name (its torque in traces and summaries)").From("the user's drivetrain"),
           Bind("drivetrain.shafts[].from", M(drivetrain.shafts[i].from)).Word().Required()
               .Doc("one end: a body's name; the twist is theta_from - theta_to").From("the user's drivetrain"),
           Bind("drivetrain.shafts[].to", M(drivetrain.shafts[i].to)).Word().Required()
               .Doc("the other end: a body's name, or ground (a torsional support: a held ring)").From("the user's drivetrain"),
           Bind("drivetrain.shafts[].stiffness_N_m_per_rad", M(drivetrain.shafts[i].stiffness_N_m_per_rad))
               .Unit("N m/rad").Positive().AtMost(1e12, "1e12 N m/rad is past a rigid coupling").Required()
               .Doc("torsional stiffness").From("the user's drivetrain"),
           Bind("drivetrain.shafts[].damping_N_m_s_per_rad", M(drivetrain.shafts[i].damping_N_m_s_per_rad))
               .Unit("N m s/rad").NonNegative().AtMost(1e9, "1e9 N m s/rad is past any shaft").Doc("torsional damping")
               .From("A: 0")}),
      WithGenerated(DrivetrainList(
          "drivetrain.bearings", "isotropic x-y spring-dampers holding a body's centre (the body needs mass_kg)",
          [](const Config& c) { return c.drivetrain.bearings.size(); },
          [](Config& c, std::size_t n) { c.drivetrain.bearings.resize(n); },
          {Bind("drivetrain.bearings[].body", M(drivetrain.bearings[i].body)).Word().Required()
               .Doc("the body it holds").From("the user's drivetrain"),
           Bind("drivetrain.bearings[].stiffness_N_per_m", M(drivetrain.bearings[i].stiffness_N_per_m)).Unit("N/m")
               .Positive().AtMost(1e13, "1e13 N/m is past any rolling bearing").Required()
               .Doc("radial stiffness, the same in x and y").From("the user's drivetrain"),
           Bind("drivetrain.bearings[].damping_N_s_per_m", M(drivetrain.bearings[i].damping_N_s_per_m)).Unit("N s/m")
               .NonNegative().AtMost(1e9, "1e9 N s/m is past any bearing").Doc("radial damping").From("A: 0"),
           Bind("drivetrain.bearings[].on", M(drivetrain.bearings[i].on)).Word()
               .Doc("a planet's bearing: the carrier body it sits on (its deflections radial and tangential on the "
                    "carrier, Lin and Parker 1999); empty: the ground").From("A: the ground"),
           Bind("drivetrain.bearings[].position_deg", M(drivetrain.bearings[i].position_rad))
               .Unit("deg", Conversion::kDegree).In(-360, 360)
               .When([](const Config& c, std::size_t i) { return !c.drivetrain.bearings[i].on.empty(); },
                     "drivetrain.bearings[].on is given")
               .Doc("the planet's angle psi on its carrier, from x").From("the user's planetary set"),
           Bind("drivetrain.bearings[].radius_mm", M(drivetrain.bearings[i].radius_m)).Unit("mm", Conversion::kMilli)
               .NonNegative().AtMost(1e4, "10 m is past any carrier")
               .When([](const Config& c, std::size_t i) { return !c.drivetrain.bearings[i].on.empty(); },
                     "drivetrain.bearings[].on is given")
               .Doc("the radius of the planet's pin on the carrier (sun and planet pitch radii summed)")
               .From("the user's planetary set"),
           Bind("drivetrain.bearings[].position_error_um", M(drivetrain.bearings[i].position_error_m))
               .Unit("um", Conversion::kMicro).In(-1e4, 1e4)
               .When([](const Config& c, std::size_t i) { return !c.drivetrain.bearings[i].on.empty(); },
                     "drivetrain.bearings[].on is given")
               .Doc("the pin's tangential position error on the carrier, ahead in the carrier's forward sense: "
                    "the planet's meshes take up more or less of the load (load-sharing studies)")
               .From("A: 0, a perfect carrier")}),
          [](const Config& c, std::size_t i) { return !c.drivetrain.bearings[i].set.empty(); }),
      WithGenerated(DrivetrainList(
          "drivetrain.meshes",
          "the meshes: each the full mesh model (geometry, stiffness, TE, contact) between a pinion and a gear",
          [](const Config& c) { return c.drivetrain.meshes.size(); },
          [](Config& c, std::size_t n) { c.drivetrain.meshes.resize(n); },
          {Bind("drivetrain.meshes[].name", M(drivetrain.meshes[i].name)).Word().Required()
               .Doc("the mesh's name, in summaries, traces and events").From("the user's drivetrain"),
           Bind("drivetrain.meshes[].pinion", M(drivetrain.meshes[i].pinion)).Word().Required()
               .Doc("the driving body (its teeth are geometry.teeth_pinion; the mesh phase follows it)")
               .From("the user's drivetrain"),
           Bind("drivetrain.meshes[].gear", M(drivetrain.meshes[i].gear)).Word().Required()
               .Doc("the driven body").From("the user's drivetrain"),
           Bind("drivetrain.meshes[].line_of_action_deg", M(drivetrain.meshes[i].line_of_action_rad))
               .Unit("deg", C::kDegree).In(-360, 360)
               .Doc("direction of the line of action in the plane, from x; bearing translations project onto it")
               .From("A: 90, along y as in Kahraman 1994"),
           Bind("drivetrain.meshes[].phase_cycles", M(drivetrain.meshes[i].phase_cycles)).In(-1e3, 1e3)
               .Doc("the mesh's phase against its set's first mesh in mesh cycles (Parker and Lin 2004's gamma): "
                    "its TVMS and TE run on Z_p theta - 2 pi gamma")
               .From("A: 0, in phase"),
           MeshSection("geometry", "gear",
                       "the gear keys module_mm, teeth_pinion, teeth_gear, pressure_angle_deg (as in section gear)"),
           MeshSection("stiffness", "stiffness", "the keys of section stiffness (model, mean_N_per_m, harmonics, ...)"),
           MeshSection("transmission_error", "transmission_error", "the keys of section transmission_error"),
           MeshSection("contact", "contact", "the keys of section contact (law, half_backlash_um, damping, ...)")}),
          [](const Config& c, std::size_t i) { return !c.drivetrain.meshes[i].set.empty(); }),
      PlanetarySetsKey(),
      DrivetrainList(
          "drivetrain.loads",
          "loads: a torque resisting a body's turning (T0 + C_v w + C_a w|w|), or a force along a mesh's line of "
          "action with the paper's sign (Eq. 3, as the torque pair F r_p, -F r_g); w: the rigid-motion speed",
          [](const Config& c) { return c.drivetrain.loads.size(); },
          [](Config& c, std::size_t n) { c.drivetrain.loads.resize(n); },
          {Bind("drivetrain.loads[].body", M(drivetrain.loads[i].body)).Word()
               .Doc("a torque load's body (give body or mesh)").From("the user's drivetrain"),
           Bind("drivetrain.loads[].mesh", M(drivetrain.loads[i].mesh)).Word()
               .Doc("a line-of-action load's mesh (give body or mesh)").From("the user's drivetrain"),
           Bind("drivetrain.loads[].torque_N_m", M(drivetrain.loads[i].torque_N_m)).Unit("N m")
               .In(-1e9, 1e9).Doc("torque T0 against the body's forward turning").From("the user's drivetrain"),
           Bind("drivetrain.loads[].speed_linear_N_m_s_per_rad", M(drivetrain.loads[i].speed_linear_N_m_s_per_rad))
               .Unit("N m s/rad").In(-1e9, 1e9).Doc("C_v of a torque load").From("A: 0"),
           Bind("drivetrain.loads[].speed_quadratic_N_m_s2_per_rad2", M(drivetrain.loads[i].speed_quadratic_N_m_s2_per_rad2))
               .Unit("N m s2/rad2").In(-1e9, 1e9).Doc("C_a of a torque load").From("A: 0"),
           Bind("drivetrain.loads[].force_N", M(drivetrain.loads[i].force_N)).Unit("N").In(-1e9, 1e9)
               .Doc("F_static of a line-of-action load (Eq. 3)").From("the user's drivetrain"),
           Bind("drivetrain.loads[].speed_linear_N_s_per_rad", M(drivetrain.loads[i].speed_linear_N_s_per_rad))
               .Unit("N s/rad").In(-1e9, 1e9).Doc("C_v of a line-of-action load (Eq. 3)").From("A: 0"),
           Bind("drivetrain.loads[].speed_quadratic_N_s2_per_rad2", M(drivetrain.loads[i].speed_quadratic_N_s2_per_rad2))
               .Unit("N s2/rad2").In(-1e9, 1e9).Doc("C_a of a line-of-action load (Eq. 3)").From("A: 0")}),
      Bind("drivetrain.drive.body", M(drivetrain.drive_body)).Word()
          .When([](const Config& c, std::size_t) { return !c.drivetrain.empty(); }, "drivetrain.bodies is given")
          .Required()
          .Doc("the body whose speed the task is written in (its rigid-motion speed)")
          .From("the user's drivetrain"),
      Bind("drivetrain.drive.kind", M(drivetrain.drive)).Choices({"mean", "body"})
          .Doc("mean: the train's mass-weighted mean motion follows the task and the drive's torque is spread "
               "over the bodies by their inertia (the paper's hybrid reference; the pair's m_eq); body: the drive "
               "body's angle is the task's, an ideal speed-controlled motor whose torque enters at that body, so "
               "loads and the task's acceleration pass through every mesh")
          .From("A: mean, the paper's model"),
  };
}

// the actuators (docs/model.md, "Several channels"): each a force on a mesh's line of action
// or a torque on a body, with its own dynamics and its channel's bounds in its own unit
std::vector<Key> ActuatorKeys() {
  using K = DrivetrainActuator::Kind;
  auto loa = [](const Config& c, std::size_t i) { return c.drivetrain.actuators[i].kind == K::kLineOfAction; };
  auto torque = [](const Config& c, std::size_t i) { return c.drivetrain.actuators[i].kind == K::kTorque; };
  auto lagged = [](const Config& c, std::size_t i) { return c.control.actuators[i].dynamics.bandwidth_Hz > 0.0; };
  return {
      DrivetrainList(
          "actuators",
          "the actuators, in input order: a force along a mesh's line of action (applied as the paper's F_c, the "
          "torque pair F r_p, -F r_g) or a torque on a body (a motor's torque command, an auxiliary actuator); "
          "none listed: one line-of-action actuator on the learning mesh, the actuator section's",
          [](const Config& c) { return c.drivetrain.actuators.size(); },
          [](Config& c, std::size_t n) {
            c.drivetrain.actuators.resize(n);
            c.control.actuators.resize(n);
          },
          {Bind("actuators[].name", M(drivetrain.actuators[i].name)).Word().Required()
               .Doc("the actuator's name, as learning.channels and the outputs (u_exec/<name>) name it")
               .From("the user's drivetrain"),
           Bind("actuators[].kind", M(drivetrain.actuators[i].kind)).Choices({"line_of_action", "torque"})
               .Doc("line_of_action: a force on a mesh's line of action, in kN; torque: a torque on a body in its "
                    "forward sense, in N m").From("A: line_of_action, the paper's channel"),
           Bind("actuators[].mesh", M(drivetrain.actuators[i].mesh)).Word().When(loa, "actuators[].kind is line_of_action")
               .Required().Doc("the mesh whose line of action the force acts on").From("the user's drivetrain"),
           Bind("actuators[].body", M(drivetrain.actuators[i].body)).Word().When(torque, "actuators[].kind is torque")
               .Required().Doc("the body the torque acts on").From("the user's drivetrain"),
           Bind("actuators[].u_min_kN", M(control.actuators[i].u_min_kN)).Unit("kN").In(-1e6, 0)
               .When(loa, "actuators[].kind is line_of_action")
               .Doc("Pi_U lower bound of the channel's input").From("A: learning.u_min_kN's default"),
           Bind("actuators[].u_max_kN", M(control.actuators[i].u_max_kN)).Unit("kN").In(0, 1e6)
               .When(loa, "actuators[].kind is line_of_action")
               .Doc("Pi_U upper bound of the channel's input").From("A: learning.u_max_kN's default"),
           Bind("actuators[].du_max_kN", M(control.actuators[i].du_max_kN)).Unit("kN").Positive().AtMost(1e6, "a meganewton a sample is past any actuator")
               .When(loa, "actuators[].kind is line_of_action")
               .Doc("Pi_V adjacent-sample increment bound of the channel's input").From("A: learning.du_max_kN's default"),
           Bind("actuators[].u_min_N_m", M(control.actuators[i].u_min_N_m)).Unit("N m").In(-1e9, 0)
               .When(torque, "actuators[].kind is torque")
               .Doc("Pi_U lower bound of the channel's torque")
               .From("A: -0.70 kN at the paper's pinion base radius 35.2 mm, -25 N m"),
           Bind("actuators[].u_max_N_m", M(control.actuators[i].u_max_N_m)).Unit("N m").In(0, 1e9)
               .When(torque, "actuators[].kind is torque")
               .Doc("Pi_U upper bound of the channel's torque")
               .From("A: 0.70 kN at the paper's pinion base radius 35.2 mm, 25 N m"),
           Bind("actuators[].du_max_N_m", M(control.actuators[i].du_max_N_m)).Unit("N m").Positive().AtMost(1e9, "a giganewton metre a sample is past any motor")
               .When(torque, "actuators[].kind is torque")
               .Doc("Pi_V adjacent-sample increment bound of the channel's torque")
               .From("A: 0.20 kN at the paper's pinion base radius 35.2 mm, 7 N m"),
           Bind("actuators[].delay_samples", M(control.actuators[i].dynamics.delay_samples)).In(0, 100000)
               .Doc("pure delay between the commanded and the applied input, in samples").From("A: ideal, 0"),
           Bind("actuators[].bandwidth_Hz", M(control.actuators[i].dynamics.bandwidth_Hz)).Unit("Hz").NonNegative()
               .Doc("first-order lag corner, discretised exactly for the held input; 0: no lag").From("A: ideal, 0"),
           Bind("actuators[].discretisation", M(control.actuators[i].dynamics.discretisation))
               .Choices({"end_value", "interval_mean"}).When(lagged, "actuators[].bandwidth_Hz is positive")
               .Doc("the input held over a sample, of the lag's output: its end value or its mean (as actuator.discretisation)")
               .From("A: end_value"),
           Bind("actuators[].rate_limit_kN_per_s", M(control.actuators[i].dynamics.rate_limit_kN_per_s)).Unit("kN/s")
               .NonNegative().When(loa, "actuators[].kind is line_of_action")
               .Doc("bound on the applied force's rate of change; 0: none").From("A: ideal, 0"),
           Bind("actuators[].rate_limit_N_m_per_s", M(control.actuators[i].dynamics.rate_limit_kN_per_s)).Unit("N m/s")
               .NonNegative().When(torque, "actuators[].kind is torque")
               .Doc("bound on the applied torque's rate of change; 0: none").From("A: ideal, 0")}),
  };
}

// the table in the order of the resolved YAML, one function per section
std::vector<Key> MakeTable() {
  std::vector<Key> t;
  for (auto section : {GearKeys, StiffnessKeys, TransmissionErrorKeys, ContactKeys, LoadKeys, DrivetrainKeys, TaskKeys,
                       SamplingKeys, WindowKeys, TermKeys, NumericsKeys, CheckKeys, OutputKeys, LearningKeys,
                       MeasurementKeys, PerturbKeys, CompareKeys, ControlKeys, ActuatorKeys})
    for (auto& k : section()) t.push_back(std::move(k));
  // booleans and words carry no unit
  for (auto& k : t)
    if (k.kind == Kind::kBoolean || k.kind == Kind::kChoice || k.kind == Kind::kList || k.kind == Kind::kPath ||
        k.kind == Kind::kName)
      k.unit.clear();
  for (auto& k : t)
    for (auto& f : k.fields)
      if (f.kind == Kind::kBoolean || f.kind == Kind::kChoice || f.kind == Kind::kPath || f.kind == Kind::kName)
        f.unit.clear();
  return t;
}

#undef M

}  // namespace

namespace {
// the sections of the paper's pair, which a drivetrain's meshes and loads replace
bool PaperSection(const std::string& path) {
  for (const char* s : {"gear.", "stiffness.", "transmission_error.", "contact.", "load."})
    if (path.rfind(s, 0) == 0) return true;
  return false;
}
bool DrivetrainKey(const std::string& path) { return path.rfind("drivetrain.", 0) == 0; }
}  // namespace

bool Key::Applies(const Config& c, std::size_t element) const {
  if (!c.drivetrain.empty() && PaperSection(path)) return false;
  if (c.drivetrain.empty() && DrivetrainKey(path)) return false;
  return !applies || applies(c, element);
}

std::string Key::AppliesWhen(const Config& c) const {
  if (!c.drivetrain.empty() && PaperSection(path)) return "there is no drivetrain section";
  if (c.drivetrain.empty() && DrivetrainKey(path)) return "drivetrain.bodies is given";
  return applies_when;
}

const std::vector<Key>& Keys() {
  static const std::vector<Key> table = MakeTable();
  return table;
}

const Key* FindKey(std::string_view path) {
  static const std::map<std::string, const Key*, std::less<>> index = [] {
    std::map<std::string, const Key*, std::less<>> m;
    for (const auto& k : Keys()) {
      m[k.path] = &k;
      for (const auto& a : k.aliases) m[a] = &k;
      for (const auto& f : k.fields) m[f.path] = &f;
    }
    return m;
  }();
  const auto it = index.find(path);
  if (it != index.end()) return it->second;
  // a drivetrain mesh's key: the key of the section it holds
  if (const auto inner = MeshSectionPath(path)) return FindKey(*inner);
  return nullptr;
}

bool IsMeshSectionKey(std::string_view path) {
  for (std::string_view s : {"stiffness.", "transmission_error.", "contact."})
    if (path.substr(0, s.size()) == s) return true;
  return path.substr(0, 5) == "gear." && path.find("inertia") == std::string_view::npos;
}

namespace {
// a planetary set's mesh key ("drivetrain.planetary_sets[0].sun_planet.contact.half_backlash_um"):
// the set's mesh ("sun_planet" or "ring_planet") and the section key it is read by
std::optional<std::pair<std::string, std::string>> SetMeshSectionPath(std::string_view path) {
  constexpr std::string_view list = "drivetrain.planetary_sets[";
  if (path.substr(0, list.size()) != list) return std::nullopt;
  const auto close = path.find("].", list.size());
  if (close == std::string_view::npos) return std::nullopt;
  const std::string rest(path.substr(close + 2));
  for (const char* which : {"sun_planet.", "ring_planet."}) {
    const std::string w = which;
    if (rest.rfind(w, 0) != 0) continue;
    const std::string inner = rest.substr(w.size());
    if (inner.rfind("gear.", 0) == 0 || !IsMeshSectionKey(inner)) return std::nullopt;
    return std::pair{w.substr(0, w.size() - 1), inner};
  }
  return std::nullopt;
}
}  // namespace

std::optional<std::string> MeshSectionPath(std::string_view path) {
  if (const auto set = SetMeshSectionPath(path)) return set->second;
  constexpr std::string_view list = "drivetrain.meshes[";
  if (path.substr(0, list.size()) != list) return std::nullopt;
  const auto close = path.find("].", list.size());
  if (close == std::string_view::npos) return std::nullopt;
  std::string rest(path.substr(close + 2));
  if (rest.rfind("gear.", 0) == 0) return std::nullopt;  // a mesh's gear keys are its geometry
  if (rest.rfind("geometry.", 0) == 0) rest = "gear." + rest.substr(9);
  return IsMeshSectionKey(rest) ? std::optional<std::string>(rest) : std::nullopt;
}

const Key* NumericKeyAt(std::string_view path) {
  const auto p = ParseKeyPath(path);
  if (!p) return nullptr;
  const Key* k = FindKey(p->table_path);
  return k && (k->kind == Kind::kNumber || k->kind == Kind::kInteger) ? k : nullptr;
}

std::optional<double> FileValue(const Config& c, std::string_view path) {
  const auto parsed = ParseKeyPath(path);
  if (!parsed) return std::nullopt;
  // a planetary set's mesh key: read on a config whose gear is that set's mesh
  if (const auto set = SetMeshSectionPath(path)) {
    const std::size_t i = parsed->indices.front();
    if (i >= c.drivetrain.planetary_sets.size()) return std::nullopt;
    const PlanetarySet& ps = c.drivetrain.planetary_sets[i];
    Config mesh;
    mesh.gear = set->first == "sun_planet" ? ps.sun_planet : ps.ring_planet;
    return FileValue(mesh, set->second);
  }
  // a drivetrain mesh's key: read on a config whose gear is that mesh's
  if (const auto inner = MeshSectionPath(path)) {
    const std::size_t i = parsed->indices.front();
    if (i >= c.drivetrain.meshes.size()) return std::nullopt;
    Config mesh;
    mesh.gear = c.drivetrain.meshes[i].params;
    return FileValue(mesh, *inner);
  }
  const std::string& lookup = parsed->table_path;
  if (parsed->indices.size() > 1) return std::nullopt;  // nested lists are a drivetrain mesh's only
  const std::size_t element = parsed->indices.empty() ? 0 : parsed->indices.front();
  const Key* k = FindKey(lookup);
  if (!k || (k->kind != Kind::kNumber && k->kind != Kind::kInteger)) return std::nullopt;
  if (lookup.find("[]") != std::string::npos) {
    const Key* list = FindKey(lookup.substr(0, lookup.find("[]")));
    if (!list || element >= list->size(c)) return std::nullopt;
  }
  const Value v = k->get(c, element);
  if (auto d = std::get_if<double>(&v)) return ToFile(k->conversion, *d);
  if (auto i = std::get_if<std::int64_t>(&v)) return static_cast<double>(*i);
  return std::nullopt;
}

}  // namespace gearilc::config
