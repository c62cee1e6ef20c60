// The drivetrain as a hybrid system: the rigid mode by propagation from the drive body, the
// elastic coordinates as the deflections of n - 1 independent connections, and the
// right-hand side as sums over meshes, shafts, bearings and loads of precomputed vectors.

#include "gearilc/model/drivetrain.hpp"

#include <Eigen/Dense>

#include <cmath>
#include <complex>
#include <cstdio>
#include <deque>
#include <sstream>

#include "gearilc/integrate/trace.hpp"

namespace gearilc {

namespace {

using Matrix = Eigen::MatrixXd;
using Vector = Eigen::VectorXd;

std::vector<double> ToStd(const Vector& v) { return std::vector<double>(v.data(), v.data() + v.size()); }

// a load's speed terms: T0 + C_v w + C_a w |w|
double WithSpeed(double base, double Cv, double Ca, double w) { return base + Cv * w + Ca * w * std::fabs(w); }

}  // namespace

std::string MeshKeyPath(std::size_t mesh, std::string_view section_path) {
  const std::string prefix = "drivetrain.meshes[" + std::to_string(mesh) + "]";
  if (section_path == "gear" || section_path.substr(0, 5) == "gear.")
    return prefix + ".geometry" + std::string(section_path.substr(4));
  return prefix + "." + std::string(section_path);
}

// each body's rigid-motion speed per unit drive speed, by the tooth ratios along shafts and
// meshes from the drive body (breadth first); seen: which bodies the drive reaches (0: not)
std::vector<double> RigidRatios(const DrivetrainParams& p, std::vector<char>* seen_out) {
  const std::size_t nb = p.bodies.size();
  std::vector<double> ratio(nb, 0.0);
  std::vector<char> seen(nb, 0);
  std::deque<int> todo{p.BodyIndex(p.drive_body)};
  ratio[static_cast<std::size_t>(todo.front())] = 1.0;
  seen[static_cast<std::size_t>(todo.front())] = 1;
  auto visit = [&](int to, double r) {
    if (seen[static_cast<std::size_t>(to)]) return;
    seen[static_cast<std::size_t>(to)] = 1;
    ratio[static_cast<std::size_t>(to)] = r;
    todo.push_back(to);
  };
  while (!todo.empty()) {
    const int b = todo.front();
    todo.pop_front();
    const double rb = ratio[static_cast<std::size_t>(b)];
    for (const auto& s : p.shafts) {
      const int f = p.BodyIndex(s.from), t = p.BodyIndex(s.to);
      if (f == b) visit(t, rb);
      if (t == b) visit(f, rb);
    }
    for (const auto& m : p.meshes) {
      const int pi = p.BodyIndex(m.pinion), gi = p.BodyIndex(m.gear);
      const double zp = m.params.teeth_pinion, zg = m.params.teeth_gear;
      if (pi == b) visit(gi, rb * zp / zg);
      if (gi == b) visit(pi, rb * zg / zp);
    }
  }
  if (seen_out) *seen_out = std::move(seen);
  return ratio;
}

int DrivetrainParams::BodyIndex(const std::string& name) const {
  for (std::size_t i = 0; i < bodies.size(); ++i)
    if (bodies[i].name == name) return static_cast<int>(i);
  return -1;
}

int DrivetrainParams::MeshIndex(const std::string& name) const {
  for (std::size_t i = 0; i < meshes.size(); ++i)
    if (meshes[i].name == name) return static_cast<int>(i);
  return -1;
}

int DrivetrainParams::ActuatorIndex(const std::string& name) const {
  for (std::size_t i = 0; i < actuators.size(); ++i)
    if (actuators[i].name == name) return static_cast<int>(i);
  return -1;
}

bool DrivetrainParams::Planetary() const {
  for (const auto& b : bearings)
    if (!b.on.empty()) return true;
  for (const auto& sh : shafts)
    if (sh.to == "ground") return true;
  return false;
}

std::vector<int> DrivetrainParams::CarrierOf() const {
  std::vector<int> carrier(bodies.size(), -1);
  for (const auto& b : bearings)
    if (!b.on.empty()) carrier[static_cast<std::size_t>(BodyIndex(b.body))] = BodyIndex(b.on);
  return carrier;
}

std::optional<Invalid> DrivetrainParams::Check() const {
  if (bodies.empty()) return std::nullopt;
  for (std::size_t i = 0; i < planetary_sets.size(); ++i)
    if (auto bad = CheckPlanetarySet(*this, i)) return bad;
  auto item = [](const char* list, std::size_t i, const char* key) {
    return std::string("drivetrain.") + list + "[" + std::to_string(i) + "]." + key;
  };
  for (std::size_t i = 0; i < bodies.size(); ++i) {
    if (bodies[i].name.empty() || bodies[i].name == "ground")
      return Invalid{item("bodies", i, "name"), "needs a name (not 'ground')"};
    for (std::size_t j = 0; j < i; ++j)
      if (bodies[j].name == bodies[i].name)
        return Invalid{item("bodies", i, "name"), "'" + bodies[i].name + "' names two bodies"};
  }
  auto body = [&](const std::string& name, const std::string& path) -> std::optional<Invalid> {
    if (BodyIndex(name) < 0) return Invalid{path, "'" + name + "' is not a body of drivetrain.bodies"};
    return std::nullopt;
  };
  for (std::size_t i = 0; i < shafts.size(); ++i) {
    if (auto bad = body(shafts[i].from, item("shafts", i, "from"))) return bad;
    if (shafts[i].to != "ground")
      if (auto bad = body(shafts[i].to, item("shafts", i, "to"))) return bad;
    if (shafts[i].from == shafts[i].to) return Invalid{item("shafts", i, "to"), "a shaft joins two different bodies"};
  }
  std::vector<int> bearing_of(bodies.size(), -1);
  for (std::size_t i = 0; i < bearings.size(); ++i) {
    if (auto bad = body(bearings[i].body, item("bearings", i, "body"))) return bad;
    const int b = BodyIndex(bearings[i].body);
    if (bearing_of[static_cast<std::size_t>(b)] >= 0)
      return Invalid{item("bearings", i, "body"), "'" + bearings[i].body + "' has two bearings"};
    bearing_of[static_cast<std::size_t>(b)] = static_cast<int>(i);
    if (!(bodies[static_cast<std::size_t>(b)].mass_kg > 0.0))
      return Invalid{item("bearings", i, "body"),
                     "the body '" + bearings[i].body + "' has no mass_kg: a bearing carries a body that translates"};
    if (!bearings[i].on.empty()) {
      if (auto bad = body(bearings[i].on, item("bearings", i, "on"))) return bad;
      if (bearings[i].on == bearings[i].body)
        return Invalid{item("bearings", i, "on"), "a planet's bearing sits on another body (its carrier)"};
      if (!(bearings[i].radius_m > 0.0))
        return Invalid{item("bearings", i, "radius_mm"), "a bearing on a carrier needs the radius of its pin"};
    }
  }
  for (std::size_t i = 0; i < bodies.size(); ++i)
    if (bodies[i].mass_kg > 0.0 && bearing_of[i] < 0)
      return Invalid{item("bodies", i, "mass_kg"),
                     "'" + bodies[i].name + "' translates (mass_kg) but no bearing holds it (drivetrain.bearings)"};
  if (meshes.empty()) return Invalid{"drivetrain.meshes", "a drivetrain needs at least one mesh"};
  for (std::size_t i = 0; i < meshes.size(); ++i) {
    if (meshes[i].name.empty()) return Invalid{item("meshes", i, "name"), "needs a name"};
    for (std::size_t j = 0; j < i; ++j)
      if (meshes[j].name == meshes[i].name)
        return Invalid{item("meshes", i, "name"), "'" + meshes[i].name + "' names two meshes"};
    if (auto bad = body(meshes[i].pinion, item("meshes", i, "pinion"))) return bad;
    if (auto bad = body(meshes[i].gear, item("meshes", i, "gear"))) return bad;
    if (meshes[i].pinion == meshes[i].gear) return Invalid{item("meshes", i, "gear"), "a mesh joins two different bodies"};
  }
  for (std::size_t i = 0; i < loads.size(); ++i) {
    const bool at_body = !loads[i].body.empty(), at_mesh = !loads[i].mesh.empty();
    if (at_body == at_mesh) return Invalid{item("loads", i, "body"), "a load names either a body or a mesh"};
    if (at_body) {
      if (auto bad = body(loads[i].body, item("loads", i, "body"))) return bad;
    } else if (MeshIndex(loads[i].mesh) < 0) {
      return Invalid{item("loads", i, "mesh"), "'" + loads[i].mesh + "' is not a mesh of drivetrain.meshes"};
    }
  }
  if (auto bad = body(drive_body, "drivetrain.drive.body")) return bad;
  if (actuators.size() > static_cast<std::size_t>(kMaxInputs))
    return Invalid{"actuators", "at most " + std::to_string(kMaxInputs) + " actuators"};
  for (std::size_t i = 0; i < actuators.size(); ++i) {
    const DrivetrainActuator& a = actuators[i];
    const std::string at = "actuators[" + std::to_string(i) + "].";
    if (a.name.empty()) return Invalid{at + "name", "needs a name"};
    for (std::size_t j = 0; j < i; ++j)
      if (actuators[j].name == a.name) return Invalid{at + "name", "'" + a.name + "' names two actuators"};
    if (a.kind == DrivetrainActuator::Kind::kLineOfAction) {
      if (MeshIndex(a.mesh) < 0) return Invalid{at + "mesh", "'" + a.mesh + "' is not a mesh of drivetrain.meshes"};
    } else {
      if (auto bad = body(a.body, at + "body")) return bad;
      if (drive == Drive::kBody && a.body == drive_body)
        return Invalid{at + "body", "'" + a.body + "' is the drive body of a body drive, an ideal speed source: a torque "
                                    "there moves nothing (drive a mean motion, or drive another body)"};
    }
  }
  if (!controlled_mesh.empty() && MeshIndex(controlled_mesh) < 0)
    return Invalid{"learning.mesh", "'" + controlled_mesh + "' is not a mesh of drivetrain.meshes"};
  // a planetary structure: its rigid mode is the null space of its rows, checked as the
  // drivetrain is built (Drivetrain::PlaceCoordinates)
  if (Planetary()) return std::nullopt;
  // one kinematic chain: every body turns with the drive, and every loop agrees
  std::vector<char> seen;
  const std::vector<double> ratio = RigidRatios(*this, &seen);
  for (std::size_t i = 0; i < bodies.size(); ++i)
    if (!seen[i])
      return Invalid{item("bodies", i, "name"), "'" + bodies[i].name + "' is joined to the drive by no shaft or mesh: "
                                                 "a drivetrain is one kinematic chain"};
  for (std::size_t i = 0; i < meshes.size(); ++i) {
    const double rp = ratio[static_cast<std::size_t>(BodyIndex(meshes[i].pinion))];
    const double rg = ratio[static_cast<std::size_t>(BodyIndex(meshes[i].gear))];
    const double zr = static_cast<double>(meshes[i].params.teeth_pinion) / meshes[i].params.teeth_gear;
    if (std::fabs(rg - rp * zr) > 1e-9 * std::fabs(rp))
      return Invalid{item("meshes", i, "gear"), "this mesh closes a loop whose tooth ratios disagree: the train would lock"};
  }
  for (std::size_t i = 0; i < shafts.size(); ++i)
    if (std::fabs(ratio[static_cast<std::size_t>(BodyIndex(shafts[i].from))] -
                  ratio[static_cast<std::size_t>(BodyIndex(shafts[i].to))]) > 1e-9)
      return Invalid{item("shafts", i, "to"), "this shaft closes a loop between bodies at different speeds: the train would lock"};
  return std::nullopt;
}

// what the constructor's stages hand on: the masses in q, every connection's row of D, the
// rows chosen as eta, eta'' = A F and q = r s + B eta
struct Drivetrain::Build {
  struct Row {
    std::vector<double> d;
    CoordinateKind kind;
    int mesh = -1, shaft = -1, bearing = -1;
  };
  std::vector<double> mass;
  std::vector<Row> rows;
  std::vector<std::size_t> chosen;
  Matrix A, B;
};

Drivetrain::Drivetrain(const DrivetrainParams& params, const Task& task)
    : p_(params), task_(task), segments_(task_.Segments()), no_disturbance_(std::vector<DisturbanceTerm>{}) {
  for (const auto& s : segments_) stage_accel_.push_back(s.accel_rad_per_s2);
  Build bd;
  PlaceCoordinates(bd);
  Connect(bd);
  if (p_.Planetary()) RigidFromRows(bd);
  ChooseCoordinates(bd);
  Couple(bd);
  controlled_ = p_.controlled_mesh.empty() ? 0 : p_.MeshIndex(p_.controlled_mesh);
  PhaseMeshes();
  PlaceActuators(bd);
  single_ = n_eta_ == 1 && meshes_.size() == 1 && shafts_.empty() && bearings_.empty() &&
            p_.drive == DrivetrainParams::Drive::kMean;
  Linearise();
  SetInitialState();
}

void Drivetrain::PlaceCoordinates(Build& bd) {
  const std::size_t nb = p_.bodies.size();
  // the generalised coordinates: each body's angle, then x and y on a bearing
  theta_dof_.assign(nb, -1);
  x_dof_.assign(nb, -1);
  for (std::size_t i = 0; i < nb; ++i) {
    theta_dof_[i] = static_cast<int>(bd.mass.size());
    bd.mass.push_back(p_.bodies[i].inertia_kg_m2);
    linear_.dof_names.push_back(p_.bodies[i].name + ".theta");
    if (p_.bodies[i].mass_kg > 0.0) {
      x_dof_[i] = static_cast<int>(bd.mass.size());
      bd.mass.push_back(p_.bodies[i].mass_kg);
      bd.mass.push_back(p_.bodies[i].mass_kg);
      linear_.dof_names.push_back(p_.bodies[i].name + ".x");
      linear_.dof_names.push_back(p_.bodies[i].name + ".y");
    }
  }
  n_q_ = bd.mass.size();
  linear_.mass = bd.mass;
  // the rigid mode: angles by the tooth ratios from the drive body, translations still
  rigid_.assign(n_q_, 0.0);
  if (p_.Planetary()) return;  // the null space of the rows (RigidFromRows, after Connect)
  const std::vector<double> ratio = RigidRatios(p_);
  for (std::size_t i = 0; i < nb; ++i) rigid_[static_cast<std::size_t>(theta_dof_[i])] = ratio[i];
  linear_.rigid_mode = rigid_;
}

void Drivetrain::RigidFromRows(const Build& bd) {
  // the motion in which no connection deflects: the null space of D, one-dimensional, scaled
  // to 1 at the drive body's angle
  const auto n = static_cast<Eigen::Index>(n_q_);
  Matrix D(static_cast<Eigen::Index>(bd.rows.size()), n);
  for (std::size_t i = 0; i < bd.rows.size(); ++i)
    D.row(static_cast<Eigen::Index>(i)) = Eigen::Map<const Vector>(bd.rows[i].d.data(), n).transpose();
  const Eigen::JacobiSVD<Matrix> svd(D, Eigen::ComputeFullV);
  const Vector sv = svd.singularValues();
  const double tol = 1e-9 * (sv.size() ? sv(0) : 1.0);
  long null = n - static_cast<long>((sv.array() > tol).count());
  if (null != 1)
    throw std::invalid_argument(null == 0 ? "the train locks: no motion leaves every connection undeformed"
                                          : "the train has " + std::to_string(null) +
                                                " rigid motions (a free differential): hold one member (a shaft to "
                                                "the ground) or drive it");
  Vector r = svd.matrixV().col(n - 1);
  const double at_drive = r(theta_dof_[static_cast<std::size_t>(p_.BodyIndex(p_.drive_body))]);
  if (!(std::fabs(at_drive) > 1e-9 * r.cwiseAbs().maxCoeff()))
    throw std::invalid_argument("the drive body '" + p_.drive_body + "' does not turn in the rigid motion");
  r /= at_drive;
  for (Eigen::Index i = 0; i < n; ++i)
    if (std::fabs(r(i)) < 1e-12) r(i) = 0.0;
  rigid_ = ToStd(r);
  linear_.rigid_mode = rigid_;
}

void Drivetrain::Connect(Build& bd) {
  // every connection's row of D, its kind and its stiffness
  // several meshes: each mesh's harmonics by angle sums from its TE phase (a libm call less
  // per harmonic and evaluation; equal to Eq. 6 term by term within round-off); one mesh keeps
  // the paper's arithmetic, so drivetrain_nominal.yaml is nominal.yaml bit for bit
  const bool angle_sums = p_.meshes.size() > 1;
  for (std::size_t m = 0; m < p_.meshes.size(); ++m) {
    const auto& dm = p_.meshes[m];
    MeshSlot slot{MeshModel(dm.params, angle_sums), p_.BodyIndex(dm.pinion), p_.BodyIndex(dm.gear), 0, 0, 0, {}, {}, {}};
    slot.r_p = slot.model.derived().base_radius_pinion_m;
    slot.r_g = slot.model.derived().base_radius_gear_m;
    Build::Row r{std::vector<double>(n_q_, 0.0), CoordinateKind::kLength, static_cast<int>(m)};
    r.d[static_cast<std::size_t>(theta_dof_[static_cast<std::size_t>(slot.pinion)])] += slot.r_p;
    r.d[static_cast<std::size_t>(theta_dof_[static_cast<std::size_t>(slot.gear)])] -= slot.r_g;
    const double nx = std::cos(dm.line_of_action_rad), ny = std::sin(dm.line_of_action_rad);
    if (int xp = x_dof_[static_cast<std::size_t>(slot.pinion)]; xp >= 0) {
      r.d[static_cast<std::size_t>(xp)] += nx;
      r.d[static_cast<std::size_t>(xp + 1)] += ny;
    }
    if (int xg = x_dof_[static_cast<std::size_t>(slot.gear)]; xg >= 0) {
      r.d[static_cast<std::size_t>(xg)] -= nx;
      r.d[static_cast<std::size_t>(xg + 1)] -= ny;
    }
    bd.rows.push_back(r);
    meshes_.push_back(std::move(slot));
    linear_.elements.push_back({dm.name, "mesh", dm.params.mesh_stiffness_N_per_m, dm.params.contact_damping_N_s_per_m, r.d});
  }
  for (std::size_t s = 0; s < p_.shafts.size(); ++s) {
    const auto& ds = p_.shafts[s];
    Build::Row r{std::vector<double>(n_q_, 0.0), CoordinateKind::kTwist, -1, static_cast<int>(s)};
    r.d[static_cast<std::size_t>(theta_dof_[static_cast<std::size_t>(p_.BodyIndex(ds.from))])] += 1.0;
    if (ds.to != "ground") r.d[static_cast<std::size_t>(theta_dof_[static_cast<std::size_t>(p_.BodyIndex(ds.to))])] -= 1.0;
    bd.rows.push_back(r);
    shafts_.push_back({ds.stiffness_N_m_per_rad, ds.damping_N_m_s_per_rad, {}, {}});
    linear_.elements.push_back({ds.name, "shaft", ds.stiffness_N_m_per_rad, ds.damping_N_m_s_per_rad, r.d});
  }
  for (std::size_t b = 0; b < p_.bearings.size(); ++b) {
    const auto& db = p_.bearings[b];
    const int x = x_dof_[static_cast<std::size_t>(p_.BodyIndex(db.body))];
    for (int axis = 0; axis < 2; ++axis) {
      Build::Row r{std::vector<double>(n_q_, 0.0), CoordinateKind::kLength, -1, -1, static_cast<int>(2 * b) + axis};
      if (db.on.empty()) {
        r.d[static_cast<std::size_t>(x + axis)] = 1.0;
      } else {
        // on a carrier: axis 0 radial e_r . (u_c - u_p), axis 1 tangential e_t . (u_c - u_p) + r_c theta_c
        const int c = p_.BodyIndex(db.on);
        const double cs = std::cos(db.position_rad), sn = std::sin(db.position_rad);
        const double ex = axis == 0 ? cs : -sn, ey = axis == 0 ? sn : cs;
        r.d[static_cast<std::size_t>(x)] -= ex;
        r.d[static_cast<std::size_t>(x + 1)] -= ey;
        if (int xc = x_dof_[static_cast<std::size_t>(c)]; xc >= 0) {
          r.d[static_cast<std::size_t>(xc)] += ex;
          r.d[static_cast<std::size_t>(xc + 1)] += ey;
        }
        if (axis == 1) r.d[static_cast<std::size_t>(theta_dof_[static_cast<std::size_t>(c)])] += db.radius_m;
      }
      bd.rows.push_back(r);
      // a pin ahead of its place by e: the planet rests where the tangential row reads -e
      bearings_.push_back({db.stiffness_N_per_m, db.damping_N_s_per_m, {}, {}, axis == 1 ? -db.position_error_m : 0.0});
      const char* dir = db.on.empty() ? (axis ? ".y" : ".x") : (axis ? ".tangential" : ".radial");
      linear_.elements.push_back({db.body + dir, "bearing", db.stiffness_N_per_m, db.damping_N_s_per_m, r.d});
    }
  }
}

void Drivetrain::ChooseCoordinates(Build& bd) {
  // the elastic coordinates: independent rows in order (meshes, shafts, bearings)
  std::vector<Vector> basis;  // orthonormalised chosen rows
  for (std::size_t i = 0; i < bd.rows.size() && bd.chosen.size() + 1 < n_q_; ++i) {
    Vector v = Eigen::Map<const Vector>(bd.rows[i].d.data(), static_cast<Eigen::Index>(n_q_));
    const double norm0 = v.norm();
    for (const auto& b : basis) v -= b.dot(v) * b;
    if (v.norm() <= 1e-9 * norm0) continue;
    basis.push_back(v / v.norm());
    bd.chosen.push_back(i);
  }
  n_eta_ = bd.chosen.size();
  Matrix E(static_cast<Eigen::Index>(n_eta_), static_cast<Eigen::Index>(n_q_));
  for (std::size_t i = 0; i < n_eta_; ++i)
    for (std::size_t j = 0; j < n_q_; ++j) E(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = bd.rows[bd.chosen[i]].d[j];
  Vector Minv(static_cast<Eigen::Index>(n_q_));
  for (std::size_t j = 0; j < n_q_; ++j) Minv(static_cast<Eigen::Index>(j)) = 1.0 / bd.mass[j];
  bd.A = E * Minv.asDiagonal();  // eta'' = A F (the mean drive)
  bd.B = bd.A.transpose() * (bd.A * E.transpose()).inverse();  // q = r s + B eta
  const Eigen::Map<const Vector> r_vec(rigid_.data(), static_cast<Eigen::Index>(n_q_));
  a_rigid_.assign(n_eta_, 0.0);
  if (p_.drive == DrivetrainParams::Drive::kBody) {
    // the drive body's angle is the task's: B without its row, E B = I on the other columns
    const auto d = static_cast<Eigen::Index>(theta_dof_[static_cast<std::size_t>(p_.BodyIndex(p_.drive_body))]);
    Matrix Ehat(static_cast<Eigen::Index>(n_eta_), static_cast<Eigen::Index>(n_q_ - 1));
    for (Eigen::Index j = 0, col = 0; j < static_cast<Eigen::Index>(n_q_); ++j)
      if (j != d) Ehat.col(col++) = E.col(j);
    const Matrix Binv = Ehat.inverse();
    bd.B = Matrix::Zero(static_cast<Eigen::Index>(n_q_), static_cast<Eigen::Index>(n_eta_));
    for (Eigen::Index j = 0, row = 0; j < static_cast<Eigen::Index>(n_q_); ++j)
      if (j != d) bd.B.row(j) = Binv.row(row++);
    const Matrix Mq = Vector(Minv.cwiseInverse()).asDiagonal();
    const Matrix Meta_inv = (bd.B.transpose() * Mq * bd.B).inverse();
    bd.A = Meta_inv * bd.B.transpose();
    a_rigid_ = ToStd(-(bd.A * (Mq * r_vec)));
  }
  B_.assign(n_q_, std::vector<double>(n_eta_, 0.0));
  for (std::size_t i = 0; i < n_q_; ++i)
    for (std::size_t j = 0; j < n_eta_; ++j) B_[i][j] = bd.B(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j));
  for (std::size_t i = 0; i < n_eta_; ++i) kinds_.push_back(bd.rows[bd.chosen[i]].kind);
  kinds_.push_back(CoordinateKind::kAngle);  // the task angle and speed
}

void Drivetrain::Couple(Build& bd) {
  // per connection: its deflection's weights in eta (exactly one for a chosen row) and the
  // eta'' its force makes
  auto weights = [&](std::size_t row) {
    Weights w;
    for (std::size_t i = 0; i < n_eta_; ++i)
      if (bd.chosen[i] == row) {
        w.w.push_back({i, 1.0});
        return w;
      }
    const Vector d = Eigen::Map<const Vector>(bd.rows[row].d.data(), static_cast<Eigen::Index>(n_q_));
    const Vector wv = bd.B.transpose() * d;
    const double scale = wv.cwiseAbs().maxCoeff();
    for (std::size_t i = 0; i < n_eta_; ++i)
      if (std::fabs(wv(static_cast<Eigen::Index>(i))) > 1e-14 * scale) w.w.push_back({i, wv(static_cast<Eigen::Index>(i))});
    return w;
  };
  auto response = [&](const std::vector<double>& generalised) {  // eta'' of a generalised force
    return ToStd(bd.A * Eigen::Map<const Vector>(generalised.data(), static_cast<Eigen::Index>(n_q_)));
  };
  auto negated = [](std::vector<double> v) {
    for (double& x : v) x = -x;
    return v;
  };
  for (std::size_t i = 0; i < bd.rows.size(); ++i) {
    const Build::Row& r = bd.rows[i];
    if (r.mesh >= 0) {
      MeshSlot& slot = meshes_[static_cast<std::size_t>(r.mesh)];
      slot.delta = weights(i);
      slot.a_force = negated(response(r.d));
      std::vector<double> pair(n_q_, 0.0);
      pair[static_cast<std::size_t>(theta_dof_[static_cast<std::size_t>(slot.pinion)])] = slot.r_p;
      pair[static_cast<std::size_t>(theta_dof_[static_cast<std::size_t>(slot.gear)])] = -slot.r_g;
      slot.a_pair = response(pair);
      double dMd = 0.0;
      for (std::size_t j = 0; j < n_q_; ++j) dMd += r.d[j] * r.d[j] / bd.mass[j];
      slot.m_eq_kg = 1.0 / dMd;
      // on two torsional bodies, in the article's own spelling (Eq. 2)
      if (x_dof_[static_cast<std::size_t>(slot.pinion)] < 0 && x_dof_[static_cast<std::size_t>(slot.gear)] < 0) {
        const double Jp = bd.mass[static_cast<std::size_t>(theta_dof_[static_cast<std::size_t>(slot.pinion)])];
        const double Jg = bd.mass[static_cast<std::size_t>(theta_dof_[static_cast<std::size_t>(slot.gear)])];
        slot.m_eq_kg = Jp * Jg / (Jp * slot.r_g * slot.r_g + Jg * slot.r_p * slot.r_p);
      }
      slot.impact_mass_kg = slot.m_eq_kg;
      const int driven = p_.drive == DrivetrainParams::Drive::kBody ? p_.BodyIndex(p_.drive_body) : -1;
      if (driven == slot.pinion || driven == slot.gear) {
        // held by the drive: the mass the mesh's own bodies leave (a body behind a shaft or a
        // bearing does not take part in an impact, so m_eq stands for every other mesh)
        slot.impact_mass_kg = 1.0 / PairResponse(slot);
      }
    } else {
      Spring& s = r.shaft >= 0 ? shafts_[static_cast<std::size_t>(r.shaft)] : bearings_[static_cast<std::size_t>(r.bearing)];
      s.phi = weights(i);
      s.a_force = negated(response(r.d));
    }
  }
  for (const auto& l : p_.loads) {
    if (!l.body.empty()) {
      const int b = p_.BodyIndex(l.body);
      std::vector<double> unit(n_q_, 0.0);
      unit[static_cast<std::size_t>(theta_dof_[static_cast<std::size_t>(b)])] = 1.0;
      torque_loads_.push_back({b, l.torque_N_m, l.speed_linear_N_m_s_per_rad, l.speed_quadratic_N_m_s2_per_rad2,
                               rigid_[static_cast<std::size_t>(theta_dof_[static_cast<std::size_t>(b)])], response(unit)});
    } else {
      force_loads_.push_back({p_.MeshIndex(l.mesh), l.force_N, l.speed_linear_N_s_per_rad, l.speed_quadratic_N_s2_per_rad2});
    }
  }
}

void Drivetrain::PhaseMeshes() {
  // a fixed-axis mesh rolls with its pinion; a planet's meshes relative to its carrier: the
  // sun's (the sun its pinion) with w_s - w_c, the ring's (the planet its pinion, whose
  // forward sense is the sun mesh's gear's) with w_p + w_c
  const std::vector<int> carrier_of = p_.CarrierOf();
  for (std::size_t m = 0; m < meshes_.size(); ++m) {
    MeshSlot& s = meshes_[m];
    s.load_ratio = Ratio(s.pinion);  // a planet mesh rolls relative to its carrier; its load turns with the pinion
    s.phase_ratio = Ratio(s.pinion);
    if (const int c = carrier_of[static_cast<std::size_t>(s.gear)]; c >= 0) s.phase_ratio = Ratio(s.pinion) - Ratio(c);
    else if (const int c2 = carrier_of[static_cast<std::size_t>(s.pinion)]; c2 >= 0) s.phase_ratio = Ratio(s.pinion) + Ratio(c2);
    const double gamma = p_.meshes[m].phase_cycles;
    s.phase_offset_rad = gamma == 0.0 ? 0.0 : -6.283185307179586 * gamma / p_.meshes[m].params.teeth_pinion;
  }
}

void Drivetrain::PlaceActuators(Build& bd) {
  if (p_.actuators.empty()) {
    actuators_ = {ActuatorSlot{controlled_, {}}};  // the default: the controlled mesh's line of action
    return;
  }
  for (const DrivetrainActuator& a : p_.actuators) {
    ActuatorSlot slot;
    if (a.kind == DrivetrainActuator::Kind::kLineOfAction) {
      slot.mesh = p_.MeshIndex(a.mesh);
    } else {
      std::vector<double> unit(n_q_, 0.0);
      unit[static_cast<std::size_t>(theta_dof_[static_cast<std::size_t>(p_.BodyIndex(a.body))])] = 1.0;
      slot.a_torque = ToStd(bd.A * Eigen::Map<const Vector>(unit.data(), static_cast<Eigen::Index>(n_q_)));
    }
    actuators_.push_back(std::move(slot));
  }
  split_input_ = actuators_.size() == 1 && actuators_[0].mesh == controlled_;
}

double Drivetrain::ControlledForce(const HeldInput& held) const {
  double F = 0.0;
  bool any = false;
  for (std::size_t i = 0; i < actuators_.size(); ++i)
    if (actuators_[i].mesh == controlled_) {
      F = any ? F + Input(held, i) : Input(held, i);  // one actuator: its input's own bits
      any = true;
    }
  return F;
}

std::vector<std::complex<double>> Drivetrain::FrequencyGain(int actuator, double omega_rad_per_s) const {
  // eta'' = -K eta - C eta' + b u with every mesh in contact at k_m and c_m: (K - w^2 + i w C) eta = b
  using CMatrix = Eigen::MatrixXcd;
  using CVector = Eigen::VectorXcd;
  const auto n = static_cast<Eigen::Index>(n_eta_);
  Matrix K = Matrix::Zero(n, n), C = Matrix::Zero(n, n);
  auto add = [&](const Weights& w, const std::vector<double>& a, double k, double c) {
    const Vector av = Eigen::Map<const Vector>(a.data(), n);
    for (const auto& [i, coef] : w.w) {
      K.col(static_cast<Eigen::Index>(i)) -= k * coef * av;
      C.col(static_cast<Eigen::Index>(i)) -= c * coef * av;
    }
  };
  for (const auto& s : meshes_)
    add(s.delta, s.a_force, s.model.gear().mesh_stiffness_N_per_m, s.model.gear().contact_damping_N_s_per_m);
  for (const auto& s : shafts_) add(s.phi, s.a_force, s.k, s.c);
  for (const auto& s : bearings_) add(s.phi, s.a_force, s.k, s.c);
  const double w = omega_rad_per_s;
  CMatrix Z = K.cast<std::complex<double>>() + std::complex<double>(0.0, w) * C.cast<std::complex<double>>();
  Z.diagonal().array() -= w * w;
  const ActuatorSlot& a = actuators_[static_cast<std::size_t>(actuator)];
  const std::vector<double>& b = a.mesh >= 0 ? meshes_[static_cast<std::size_t>(a.mesh)].a_pair : a.a_torque;
  const CVector rhs = Eigen::Map<const Vector>(b.data(), n).cast<std::complex<double>>();
  const CVector eta = Z.fullPivLu().solve(rhs);
  std::vector<std::complex<double>> gain(meshes_.size(), 0.0);
  for (std::size_t m = 0; m < meshes_.size(); ++m)
    for (const auto& [i, coef] : meshes_[m].delta.w) gain[m] += coef * eta(static_cast<Eigen::Index>(i));
  return gain;
}

void Drivetrain::Linearise() {
  // the linear matrices in q, every mesh at k_m, c_m (modes and the tests)
  linear_.K.assign(n_q_, std::vector<double>(n_q_, 0.0));
  linear_.C = linear_.K;
  for (const auto& e : linear_.elements)
    for (std::size_t i = 0; i < n_q_; ++i)
      for (std::size_t j = 0; j < n_q_; ++j) {
        linear_.K[i][j] += e.k * e.row[i] * e.row[j];
        linear_.C[i][j] += e.c * e.row[i] * e.row[j];
      }
}

void Drivetrain::SetInitialState() {
  // the initial state: the static equilibrium at the task's start (Eq. 16 at every mesh)
  const double s0 = segments_.front().angle0_rad, w0 = segments_.front().speed0_rad_per_s;
  x0_ = Equilibrium(s0, w0);
  // x_bias: the controlled mesh's deflection at rest, the TE taken out (Eq. 16-17)
  {
    const StateVector rest = Equilibrium(s0, 0.0);
    for (std::size_t m = 0; m < meshes_.size(); ++m) {
      const MeshState k = Kin(rest, static_cast<int>(m));
      double e, e_rate;
      meshes_[m].model.Te(k.theta_avg_rad, 0.0, &e, &e_rate);
      mesh_bias_m_.push_back(k.x_rel_m - e);
    }
    x_bias_m_ = mesh_bias_m_[static_cast<std::size_t>(controlled_)];
  }
  if (single_) {
    // the paper's pair: Eq. 16 as the article writes it, so both spellings start on the same bits
    const MeshSlot& m = meshes_[0];
    const GearParams& g = m.model.gear();
    const double ratio = Ratio(m.pinion);
    auto force = [&](double w) {
      double F = LoadForce(0, ratio * w);
      for (const auto& l : torque_loads_) F += m.m_eq_kg * -WithSpeed(l.T0, l.Cv, l.Ca, l.ratio * w) * l.a_torque[0];
      return F;
    };
    auto pressed = [&](double F) { return (F > 0 ? 1.0 : -1.0) * (g.half_backlash_m + std::fabs(F) / g.mesh_stiffness_N_per_m); };
    x_bias_m_ = pressed(force(0.0));
    mesh_bias_m_[0] = x_bias_m_;
    double e, e_rate, theta0 = ratio * s0;
    if (m.phase_offset_rad != 0.0) theta0 += m.phase_offset_rad;  // the rolling angle as Kin has it
    m.model.Te(theta0, ratio * w0, &e, &e_rate);
    if (w0 == 0.0 && m.model.single_te() && m.phase_offset_rad == 0.0) {
      x0_[0] = x_bias_m_;
      x0_[1] = 0.0;
    } else {
      const double F0 = force(w0);
      x0_[0] = e + (F0 > 0 ? 1.0 : -1.0) * (g.half_backlash_m + std::fabs(F0) / g.mesh_stiffness_N_per_m);
      x0_[1] = e_rate;
    }
  }
}

// the static equilibrium at task angle s0 and speed w0 with every mesh at k_m on the flank
// its load presses, moving with its TE's rate
StateVector Drivetrain::Equilibrium(double s0, double w0) const {
  Vector g_ext = Vector::Zero(static_cast<Eigen::Index>(n_eta_));
  for (const auto& l : torque_loads_)
    g_ext -= WithSpeed(l.T0, l.Cv, l.Ca, l.ratio * w0) * Eigen::Map<const Vector>(l.a_torque.data(), static_cast<Eigen::Index>(n_eta_));
  for (std::size_t m = 0; m < meshes_.size(); ++m) {
    const double F = LoadForce(static_cast<int>(m), meshes_[m].load_ratio * w0);
    g_ext += F * Eigen::Map<const Vector>(meshes_[m].a_pair.data(), static_cast<Eigen::Index>(n_eta_));
  }
  std::vector<double> flank(meshes_.size(), 1.0);
  Vector eta, eta_rate;
  for (int pass = 0; pass < 8; ++pass) {
    Matrix K = Matrix::Zero(static_cast<Eigen::Index>(n_eta_), static_cast<Eigen::Index>(n_eta_));
    Vector rhs = g_ext, rhs_rate = Vector::Zero(static_cast<Eigen::Index>(n_eta_));
    auto add = [&](const Weights& w, const std::vector<double>& a, double k, double offset, double offset_rate) {
      const Vector av = Eigen::Map<const Vector>(a.data(), static_cast<Eigen::Index>(n_eta_));
      for (const auto& [i, c] : w.w) K.col(static_cast<Eigen::Index>(i)) -= k * c * av;
      rhs -= k * offset * av;
      rhs_rate -= k * offset_rate * av;
    };
    std::vector<double> e(meshes_.size()), e_rate(meshes_.size());
    for (std::size_t m = 0; m < meshes_.size(); ++m) {
      const MeshSlot& s = meshes_[m];
      s.model.Te(s.phase_ratio * s0 + s.phase_offset_rad, s.phase_ratio * w0, &e[m], &e_rate[m]);
      add(s.delta, s.a_force, s.model.gear().mesh_stiffness_N_per_m, e[m] + flank[m] * s.model.gear().half_backlash_m,
          e_rate[m]);
    }
    for (const auto& s : shafts_) add(s.phi, s.a_force, s.k, 0.0, 0.0);
    for (const auto& s : bearings_) add(s.phi, s.a_force, s.k, s.offset, 0.0);
    const auto lu = K.fullPivLu();
    eta = lu.solve(rhs);
    eta_rate = lu.solve(rhs_rate);
    bool flipped = false;
    for (std::size_t m = 0; m < meshes_.size(); ++m) {
      const MeshSlot& s = meshes_[m];
      double delta = 0.0;
      for (const auto& [i, c] : s.delta.w) delta += c * eta(static_cast<Eigen::Index>(i));
      if (flank[m] * (delta - e[m]) - s.model.gear().half_backlash_m < 0.0) {
        flank[m] = -flank[m];
        flipped = true;
      }
    }
    if (!flipped) break;
  }
  StateVector x(size(), 0.0);
  for (std::size_t i = 0; i < n_eta_; ++i) {
    x[2 * i] = eta(static_cast<Eigen::Index>(i));
    x[2 * i + 1] = eta_rate(static_cast<Eigen::Index>(i));
  }
  x[size() - 2] = s0;
  x[size() - 1] = w0;
  return x;
}

double Drivetrain::LoadForce(int m, double omega_pinion) const {
  double F = 0.0;
  for (const auto& l : force_loads_)
    if (l.mesh == m) F += WithSpeed(l.F0, l.Cv, l.Ca, omega_pinion);
  return F;
}

MeshState Drivetrain::Kin(std::span<const double> x, int m) const {
  const MeshSlot& s = meshes_[static_cast<std::size_t>(m)];
  const double ratio = s.phase_ratio;
  const std::size_t n = size();
  MeshState k{s.delta.Of(x, 0), s.delta.Of(x, 1), ratio * x[n - 2], ratio * x[n - 1]};
  if (s.phase_offset_rad != 0.0) k.theta_avg_rad += s.phase_offset_rad;  // a planet's mesh phasing
  return k;
}

StateVector Drivetrain::InitialState() const { return x0_; }

Modes Drivetrain::ClassifyModes(std::span<const double> x) const {
  Modes modes;
  for (std::size_t m = 0; m < meshes_.size(); ++m) {
    const MeshState k = Kin(x, static_cast<int>(m));
    modes.push_back(meshes_[m].model.Classify(k));
  }
  return modes;
}

void Drivetrain::Rhs(double, std::span<const double> x, const Modes& modes, const Piece& piece, const HeldInput& held,
                     std::span<double> dx) const {
  const std::size_t n = size();
  // eta'' summed in a contiguous row, written into dx's odd slots at the end: the same sums in
  // the same order element by element (so the same bits), but loops the compiler can vectorise
  constexpr std::size_t kStackEta = 96;
  double stack[kStackEta];
  thread_local std::vector<double> heap;  // a larger train's row, kept: no allocation per call
  double* acc = stack;
  if (n_eta_ > kStackEta) {
    if (heap.size() < n_eta_) heap.resize(n_eta_);
    acc = heap.data();
  }
  for (std::size_t i = 0; i < n_eta_; ++i) acc[i] = 0.0;
  auto push = [&](const std::vector<double>& a, double f) {
    const double* ai = a.data();
    for (std::size_t i = 0; i < n_eta_; ++i) acc[i] += f * ai[i];
  };
  const double w = x[n - 1];
  if (single_) {
    // one mesh deflection and nothing else: Eq. 4 as the article writes it,
    // (F_load + F_c - F_mesh) / m_eq, so the two spellings of the pair agree bit for bit
    const MeshSlot& s = meshes_[0];
    const MeshState k = Kin(x, 0);
    double k_t, x_gap, x_gap_rate, trial;
    const double F_mesh = s.model.Force(k, modes[0], &k_t, &x_gap, &x_gap_rate, &trial);
    double F_in = LoadForce(0, k.omega_avg_rad_per_s);
    for (std::size_t i = 0; i < actuators_.size(); ++i)
      if (actuators_[i].mesh == 0) F_in += Input(held, i);
    acc[0] = (F_in - F_mesh) / s.m_eq_kg;  // a body's torque actuators: below, as on every drivetrain
  } else {
    for (std::size_t m = 0; m < meshes_.size(); ++m) {
      const MeshSlot& s = meshes_[m];
      const MeshState k = Kin(x, static_cast<int>(m));
      double k_t, x_gap, x_gap_rate, trial;
      const double F_mesh = s.model.Force(k, modes[m], &k_t, &x_gap, &x_gap_rate, &trial);
      double F_pair = LoadForce(static_cast<int>(m), s.load_ratio * w);
      for (std::size_t i = 0; i < actuators_.size(); ++i)
        if (actuators_[i].mesh == static_cast<int>(m)) F_pair += Input(held, i);
      // the mesh force and the line-of-action loads act on the same two bodies
      const double *af = s.a_force.data(), *ap = s.a_pair.data();
      for (std::size_t i = 0; i < n_eta_; ++i) acc[i] += F_mesh * af[i] + F_pair * ap[i];
    }
  }
  for (const auto* springs : {&shafts_, &bearings_})
    for (const Spring& s : *springs)
      push(s.a_force, s.offset == 0.0 ? s.k * s.phi.Of(x, 0) + s.c * s.phi.Of(x, 1)
                                      : s.k * (s.phi.Of(x, 0) - s.offset) + s.c * s.phi.Of(x, 1));
  for (const auto& l : torque_loads_) push(l.a_torque, -WithSpeed(l.T0, l.Cv, l.Ca, l.ratio * w));
  for (std::size_t i = 0; i < actuators_.size(); ++i)
    if (actuators_[i].mesh < 0) push(actuators_[i].a_torque, Input(held, i));
  const double a = stage_accel_[static_cast<std::size_t>(piece.stage)] + held.a_extra_rad_per_s2;
  if (p_.drive == DrivetrainParams::Drive::kBody) push(a_rigid_, a);
  for (std::size_t i = 0; i < n_eta_; ++i) {
    dx[2 * i] = x[2 * i + 1];
    dx[2 * i + 1] = acc[i];
  }
  dx[n - 2] = x[n - 1];
  dx[n - 1] = a;
}

void Drivetrain::EvalWitnesses(std::span<const double> x, const Modes& modes, std::span<double> g) const {
  for (std::size_t m = 0; m < meshes_.size(); ++m) {
    const MeshState k = Kin(x, static_cast<int>(m));
    PerSurface<double> w;
    meshes_[m].model.Witnesses(k, modes[m], &w);
    for (Surface s : kSurfaces) g[WitnessIndex(static_cast<int>(m), s)] = w[s];
  }
}

void Drivetrain::Directions(const Modes& modes, std::span<Direction> dir) const {
  for (std::size_t m = 0; m < meshes_.size(); ++m) {
    const auto d = meshes_[m].model.Directions(modes[m]);
    for (Surface s : kSurfaces) dir[WitnessIndex(static_cast<int>(m), s)] = d[s];
  }
}

Impact Drivetrain::ImpactAt(std::span<const double> x, int m, Flank flank) const {
  const MeshState k = Kin(x, m);
  Impact i;
  i.approach_velocity_m_per_s =
      mesh(m).ApproachVelocity(k, flank);
  i.impact_energy_J = 0.5 * meshes_[static_cast<std::size_t>(m)].impact_mass_kg * i.approach_velocity_m_per_s *
                      i.approach_velocity_m_per_s;
  return i;
}

// the held force's direction in eta, scaled so its own mesh's coordinate moves by x_c
SplitReference Drivetrain::Reference() const {
  if (!split_input_) return {};  // several inputs, or one that is not this mesh's force: direct coordinates
  const MeshSlot& s = meshes_[static_cast<std::size_t>(controlled_)];
  const double own = PairResponse(s);  // delta'' per unit held force
  if (single_) {
    // the paper's pair spelled as a drivetrain: its reference, following the stiffness as the pair's
    SplitReference r{s.m_eq_kg, s.model.gear().mesh_stiffness_N_per_m, s.model.gear().contact_damping_N_s_per_m,
                     {{0, 1.0}}, {}};
    r.along = StiffnessAlongTask(s.model.gear(), s.model.derived(), x_bias_m_, task_.Segments(), task_.horizon_s,
                                 s.phase_ratio, s.phase_offset_rad);
    return r;
  }
  SplitReference r{1.0 / own, s.model.gear().mesh_stiffness_N_per_m, s.model.gear().contact_damping_N_s_per_m, {}, {}};
  for (std::size_t i = 0; i < n_eta_; ++i)
    if (s.a_pair[i] != 0.0) r.direction.push_back({i, s.a_pair[i] / own});
  return r;
}

double Drivetrain::G_yu_kN_per_um() const { return mesh(controlled_).derived().G_yu_kN_per_um; }

std::pair<double, double> Drivetrain::ControlledRadii() const {
  const MeshSlot& s = meshes_[static_cast<std::size_t>(controlled_)];
  return {s.r_p, s.r_g};
}

void Drivetrain::Generalised(std::span<const double> x, std::vector<double>* q, std::vector<double>* qdot) const {
  const std::size_t n = size();
  q->assign(n_q_, 0.0);
  qdot->assign(n_q_, 0.0);
  for (std::size_t i = 0; i < n_q_; ++i) {
    double a = rigid_[i] * x[n - 2], b = rigid_[i] * x[n - 1];
    for (std::size_t j = 0; j < n_eta_; ++j) {
      a += B_[i][j] * x[2 * j];
      b += B_[i][j] * x[2 * j + 1];
    }
    (*q)[i] = a;
    (*qdot)[i] = b;
  }
}

void Drivetrain::ReserveRecord(std::size_t n, Trace* trace) const {
  trace->Reserve(n);
  trace->meshes.resize(meshes_.size());
  for (std::size_t m = 0; m < meshes_.size(); ++m) {
    trace->meshes[m].name = p_.meshes[m].name;
    trace->meshes[m].Reserve(n);
  }
  trace->bodies.resize(p_.bodies.size());
  for (std::size_t b = 0; b < p_.bodies.size(); ++b) {
    BodyTrace& bt = trace->bodies[b];
    bt.name = p_.bodies[b].name;
    bt.theta_rad.reserve(n);
    bt.omega_rad_per_s.reserve(n);
    if (x_dof_[b] >= 0) {
      bt.x_m.reserve(n);
      bt.y_m.reserve(n);
    }
  }
  trace->shafts.resize(shafts_.size());
  for (std::size_t s = 0; s < shafts_.size(); ++s) {
    trace->shafts[s].name = p_.shafts[s].name;
    trace->shafts[s].torque_N_m.reserve(n);
  }
}

void Drivetrain::Record(double t, std::span<const double> x, const Modes& modes, double F_c_N, Trace* trace) const {
  if (trace->meshes.size() != meshes_.size()) ReserveRecord(0, trace);
  for (std::size_t m = 0; m < meshes_.size(); ++m) {
    const MeshState k = Kin(x, static_cast<int>(m));
    Observation o{};
    meshes_[m].model.Observe(k, modes[m], &o);
    MeshTrace& mt = trace->meshes[m];
    mt.x_rel_m.push_back(k.x_rel_m);
    mt.v_rel_m_per_s.push_back(k.v_rel_m_per_s);
    mt.x_gap_m.push_back(o.x_gap_m);
    mt.e_m.push_back(o.e_m);
    mt.k_t_N_per_m.push_back(o.k_t_N_per_m);
    mt.F_n_N.push_back(o.F_n_N);
    mt.F_mesh_N.push_back(o.F_mesh_N);
    mt.I_c.push_back(o.I_c);
    mt.s_c.push_back(o.s_c);
    mt.theta_avg_rad.push_back(k.theta_avg_rad);
    mt.omega_avg_rad_per_s.push_back(k.omega_avg_rad_per_s);
    if (static_cast<int>(m) == controlled_) {
      o.F_load_N = LoadForce(controlled_, meshes_[m].load_ratio * x[size() - 1]);
      o.F_c_N = F_c_N;
      trace->Append(t, k.x_rel_m, k.v_rel_m_per_s, k.theta_avg_rad, k.omega_avg_rad_per_s, o);
    }
  }
  thread_local std::vector<double> q, qdot;  // kept between samples: no allocation per sample
  Generalised(x, &q, &qdot);
  for (std::size_t b = 0; b < p_.bodies.size(); ++b) {
    BodyTrace& bt = trace->bodies[b];
    bt.theta_rad.push_back(q[static_cast<std::size_t>(theta_dof_[b])]);
    bt.omega_rad_per_s.push_back(qdot[static_cast<std::size_t>(theta_dof_[b])]);
    if (x_dof_[b] >= 0) {
      bt.x_m.push_back(q[static_cast<std::size_t>(x_dof_[b])]);
      bt.y_m.push_back(q[static_cast<std::size_t>(x_dof_[b] + 1)]);
    }
  }
  for (std::size_t s = 0; s < shafts_.size(); ++s)
    trace->shafts[s].torque_N_m.push_back(shafts_[s].k * shafts_[s].phi.Of(x, 0) + shafts_[s].c * shafts_[s].phi.Of(x, 1));
}

std::string Drivetrain::Describe(std::span<const double> x, const Modes& modes) const {
  std::ostringstream o;
  o.precision(9);
  o << "state";
  for (std::size_t m = 0; m < meshes_.size(); ++m) {
    const MeshState k = Kin(x, static_cast<int>(m));
    o << (m ? ", " : " ") << p_.meshes[m].name << " x_rel = " << k.x_rel_m * 1e6 << " um (v_rel " << k.v_rel_m_per_s
      << " m/s, flank " << (m < modes.size() ? static_cast<int>(modes[m].flank) : 0)
      << (m < modes.size() && modes[m].clipped ? " clipped" : "") << ")";
  }
  o << "; task angle " << x[size() - 2] << " rad, speed " << x[size() - 1] << " rad/s";
  return o.str();
}

}  // namespace gearilc
