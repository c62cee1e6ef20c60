// The paper's spur pair as a plain C++ program on the system CVODE: the yardstick of issue
// 26's first target (a gearsim trial against the same plant written the plain way). Only
// the config's numbers come from the file; the equations, the modes and the events are
// written out here, without gearsim's library:
//   x'' = (F_load(omega) - F_mesh) / m_eq, theta' = omega, omega' = the stage's acceleration,
//   F_mesh = s (k_t (s x_gap - b) + c s x_gap'), unless clipped; x_gap = x - e_a sin(Z_p theta),
//   k_t = k_m + sum a_n cos(n Z_p (theta + x / (r_bp + r_bg)) + psi_n) (never at its floor here).
// Adams with fixed-point iteration, the config's tolerances and maximum step, root-finding
// on the three switching surfaces (the gap at +b and -b, the trial force), a re-start at
// every event and every stage switch, the state read on the sampling grid (CV_NORMAL).
// Prints the median CPU ms of one trial and the trial's figures (mid window), for
// bench/speed.py to set beside gearsim's trial of the same config.
//   build/release/bench_plain_cvode [configs/nominal.yaml] [repeats]

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

constexpr double kPi = 3.14159265358979323846;

struct Harmonic {
  int order;
  double amplitude_N_per_m, phase_rad;
};

struct Pair {
  double m_eq_kg, r_sum_m;             // equivalent mass, r_bp + r_bg
  int z_p;                             // pinion teeth
  double k_mean_N_per_m, k_floor_N_per_m;
  std::vector<Harmonic> harmonics;
  double e_a_m, b_m, c_N_s_per_m;      // TE amplitude, half backlash, contact damping
  double F_static_N, C_v, C_a;         // load
  double t_stage[2], a_stage[3];       // stage ends and accelerations
  double horizon_s, fs_Hz, mid_start_s, mid_end_s;
  double rtol, atol[4], max_step_s;
  int flank = 1;                       // +1, 0 (in the backlash), -1
  bool clipped = false;                // on a flank with the trial force below 0
  int stage = 0;
};

double Num(const YAML::Node& root, const char* section, const char* key) {
  const YAML::Node sec = root[section];
  if (!sec || !sec[key]) throw std::runtime_error(std::string(section) + "." + key + " is missing");
  return sec[key].as<double>();
}

Pair Read(const std::string& path) {
  const YAML::Node y = YAML::LoadFile(path);
  if (y["drivetrain"]) throw std::runtime_error(path + ": a drivetrain; this program is the paper's pair");
  // what it writes out: the nominal model alone; anything else would be another plant
  auto refuse_unless = [&](const char* section, const char* key, const char* value) {
    const YAML::Node sec = y[section];
    if (!sec || !sec[key]) return;
    if (sec[key].as<std::string>() != value)
      throw std::runtime_error(std::string(section) + "." + key + " is not " + value + "; this program writes out only that");
  };
  refuse_unless("contact", "law", "unilateral");
  refuse_unless("stiffness", "model", "harmonics");
  refuse_unless("task", "profile", "three_stage");
  refuse_unless("numerics", "integrator", "cvode");
  refuse_unless("numerics", "method", "adams");
  const YAML::Node te = y["transmission_error"];
  for (const char* key : {"harmonics", "long_period", "table_file"})
    if (te && te[key] && (te[key].IsScalar() || te[key].size() > 0))
      throw std::runtime_error(std::string("transmission_error.") + key + " is given; this program has the order-1 TE alone");
  if (y["load"] && y["load"]["disturbance"]) throw std::runtime_error("load.disturbance is given; this program has none");
  if (y["terms"]) throw std::runtime_error("terms is given; this program has every term of the model");
  if (y["control"]) throw std::runtime_error("control is given; this program's trial is uncontrolled");
  Pair p{};
  const double deg = kPi / 180.0, rpm = 2.0 * kPi / 60.0;
  const double module_m = Num(y, "gear", "module_mm") * 1e-3, alpha = Num(y, "gear", "pressure_angle_deg") * deg;
  p.z_p = static_cast<int>(Num(y, "gear", "teeth_pinion"));
  const double z_g = Num(y, "gear", "teeth_gear");
  const double rp = module_m * p.z_p / 2.0 * std::cos(alpha), rg = module_m * z_g / 2.0 * std::cos(alpha);
  const double Jp = Num(y, "gear", "inertia_pinion_kg_m2"), Jg = Num(y, "gear", "inertia_gear_kg_m2");
  p.m_eq_kg = Jp * Jg / (Jp * rg * rg + Jg * rp * rp);
  p.r_sum_m = rp + rg;
  p.k_mean_N_per_m = Num(y, "stiffness", "mean_N_per_m");
  p.k_floor_N_per_m = Num(y, "stiffness", "min_ratio") * p.k_mean_N_per_m;
  double swing = 0.0;
  for (const auto& h : y["stiffness"]["harmonics"]) {
    p.harmonics.push_back({h["order"].as<int>(), h["amplitude_ratio"].as<double>() * p.k_mean_N_per_m,
                           h["phase_rad"].as<double>()});
    swing += std::fabs(p.harmonics.back().amplitude_N_per_m);
  }
  if (p.k_mean_N_per_m - swing <= p.k_floor_N_per_m)
    throw std::runtime_error("the stiffness can reach its floor; this program leaves the floor out");
  p.e_a_m = Num(y, "transmission_error", "amplitude_um") * 1e-6;
  p.b_m = Num(y, "contact", "half_backlash_um") * 1e-6;
  if (!(p.b_m > 0.0)) throw std::runtime_error("contact.half_backlash_um is not positive; this program needs a dead zone");
  p.c_N_s_per_m = Num(y, "contact", "damping_N_s_per_m");
  p.F_static_N = Num(y, "load", "static_N");
  p.C_v = Num(y, "load", "speed_linear_N_s_per_rad");
  p.C_a = Num(y, "load", "speed_quadratic_N_s2_per_rad2");
  const double w_hi = Num(y, "task", "high_speed_rpm") * rpm, w_lo = Num(y, "task", "low_speed_rpm") * rpm;
  p.t_stage[0] = Num(y, "task", "accel_end_s");
  p.t_stage[1] = Num(y, "task", "brake_end_s");
  p.a_stage[0] = w_hi / p.t_stage[0];
  p.a_stage[1] = (w_lo - w_hi) / (p.t_stage[1] - p.t_stage[0]);
  p.a_stage[2] = 0.0;
  p.horizon_s = Num(y, "task", "horizon_s");
  p.fs_Hz = Num(y, "sampling", "rate_Hz");
  p.mid_start_s = Num(y, "windows", "mid_start_s");
  p.mid_end_s = Num(y, "windows", "mid_end_s");
  p.rtol = Num(y, "numerics", "rtol");
  p.atol[0] = Num(y, "numerics", "atol_x_um") * 1e-6;
  p.atol[1] = Num(y, "numerics", "atol_v_m_per_s");
  p.atol[2] = Num(y, "numerics", "atol_theta_rad");
  p.atol[3] = Num(y, "numerics", "atol_omega_rad_per_s");
  p.max_step_s = Num(y, "numerics", "max_step_s");
  return p;
}

// the gap, its rate, the stiffness and the trial force on the current flank
void Mesh(const Pair& p, const double* y, double* x_gap, double* x_gap_rate, double* trial) {
  const double phase = p.z_p * y[2];
  *x_gap = y[0] - p.e_a_m * std::sin(phase);
  *x_gap_rate = y[1] - p.e_a_m * p.z_p * y[3] * std::cos(phase);
  const double phi_k = p.z_p * (y[2] + y[0] / p.r_sum_m);
  double k = p.k_mean_N_per_m;
  for (const auto& h : p.harmonics) k += h.amplitude_N_per_m * std::cos(h.order * phi_k + h.phase_rad);
  const double s = p.flank;
  *trial = k * (s * *x_gap - p.b_m) + p.c_N_s_per_m * s * *x_gap_rate;
}

double MeshForce(const Pair& p, const double* y) {
  if (p.flank == 0 || p.clipped) return 0.0;
  double g, gr, trial;
  Mesh(p, y, &g, &gr, &trial);
  return p.flank * trial;
}

int Rhs(double, N_Vector yv, N_Vector dv, void* user) {
  const Pair& p = *static_cast<Pair*>(user);
  const double* y = N_VGetArrayPointer(yv);
  double* d = N_VGetArrayPointer(dv);
  const double load = p.F_static_N + p.C_v * y[3] + p.C_a * y[3] * std::fabs(y[3]);
  d[0] = y[1];
  d[1] = (load - MeshForce(p, y)) / p.m_eq_kg;
  d[2] = y[3];
  d[3] = p.a_stage[p.stage];
  return 0;
}

// g0: gap - b, g1: gap + b, g2: the trial force; a surface the mode does not watch is 1
int Roots(double, N_Vector yv, double* g, void* user) {
  const Pair& p = *static_cast<Pair*>(user);
  double x_gap, rate, trial;
  Mesh(p, N_VGetArrayPointer(yv), &x_gap, &rate, &trial);
  g[0] = p.flank >= 0 ? x_gap - p.b_m : 1.0;
  g[1] = p.flank <= 0 ? x_gap + p.b_m : 1.0;
  g[2] = p.flank != 0 ? trial : 1.0;
  return 0;
}

// the crossing each surface watches in the current mode: +1 rising, -1 falling
void Directions(const Pair& p, int* dir) {
  dir[0] = p.flank == 0 ? 1 : -1;
  dir[1] = p.flank == 0 ? -1 : 1;
  dir[2] = p.clipped ? 1 : -1;
}

void Check(int flag, const char* what) {
  if (flag < 0) throw std::runtime_error(std::string(what) + " failed with flag " + std::to_string(flag));
}

struct Trial {
  std::vector<double> x_m, F_N;
  std::vector<int> contact;
  long steps = 0, events = 0;
};

Trial Run(Pair p) {
  SUNContext ctx;
  if (SUNContext_Create(nullptr, &ctx) != 0) throw std::runtime_error("SUNContext_Create failed");
  N_Vector y = N_VNew_Serial(4, ctx), atol = N_VNew_Serial(4, ctx);
  double* yp = N_VGetArrayPointer(y);
  // Eq. 16 at rest: the preload's deflection on the loaded flank, e(0) = 0
  const double sgn = p.F_static_N > 0 ? 1.0 : -1.0;
  yp[0] = sgn * (p.b_m + std::fabs(p.F_static_N) / p.k_mean_N_per_m);
  yp[1] = yp[2] = yp[3] = 0.0;
  p.flank = yp[0] > p.b_m ? 1 : (yp[0] < -p.b_m ? -1 : 0);
  for (int i = 0; i < 4; ++i) N_VGetArrayPointer(atol)[i] = p.atol[i];
  void* mem = CVodeCreate(CV_ADAMS, ctx);
  Check(CVodeInit(mem, Rhs, 0.0, y), "CVodeInit");
  Check(CVodeSetUserData(mem, &p), "CVodeSetUserData");
  Check(CVodeSVtolerances(mem, p.rtol, atol), "CVodeSVtolerances");
  Check(CVodeSetMaxStep(mem, p.max_step_s), "CVodeSetMaxStep");
  Check(CVodeSetMaxNumSteps(mem, 5000000), "CVodeSetMaxNumSteps");
  SUNNonlinearSolver nls = SUNNonlinSol_FixedPoint(y, 0, ctx);
  Check(CVodeSetNonlinearSolver(mem, nls), "CVodeSetNonlinearSolver");
  Check(CVodeRootInit(mem, 3, Roots), "CVodeRootInit");
  Check(CVodeSetNoInactiveRootWarn(mem), "CVodeSetNoInactiveRootWarn");
  int dir[3], found[3];
  Directions(p, dir);
  Check(CVodeSetRootDirection(mem, dir), "CVodeSetRootDirection");
  auto stop_of = [&](int stage) { return stage < 2 ? std::min(p.t_stage[stage], p.horizon_s) : p.horizon_s; };
  Check(CVodeSetStopTime(mem, stop_of(0)), "CVodeSetStopTime");

  Trial tr;
  const long n = static_cast<long>(std::llround(p.horizon_s * p.fs_Hz)) + 1;
  auto record = [&] {
    tr.x_m.push_back(yp[0]);
    tr.F_N.push_back(MeshForce(p, yp));
    tr.contact.push_back(p.flank != 0);
  };
  record();
  double t = 0.0;
  long steps = 0, s = 0;
  auto restart = [&] {
    CVodeGetNumSteps(mem, &s);
    steps += s;
    Check(CVodeReInit(mem, t, y), "CVodeReInit");
    Directions(p, dir);
    Check(CVodeSetRootDirection(mem, dir), "CVodeSetRootDirection");
    Check(CVodeSetStopTime(mem, stop_of(p.stage)), "CVodeSetStopTime");
  };
  for (long k = 1; k < n; ++k) {
    const double t_out = static_cast<double>(k) / p.fs_Hz;
    for (;;) {
      const int flag = CVode(mem, t_out, y, &t, CV_NORMAL);
      Check(flag, "CVode");
      if (flag == CV_ROOT_RETURN) {
        Check(CVodeGetRootInfo(mem, found), "CVodeGetRootInfo");
        ++tr.events;
        if (found[0] || found[1]) {
          p.flank = p.flank != 0 ? 0 : (found[0] ? 1 : -1);
          p.clipped = false;  // entering contact the trial force is c delta' >= 0
        } else if (found[2]) {
          p.clipped = !p.clipped;
        }
        restart();
        if (t < t_out) continue;
      } else if (flag == CV_TSTOP_RETURN && p.stage < 2 && t >= stop_of(p.stage) && t < p.horizon_s) {
        ++p.stage;
        restart();
        if (t < t_out) continue;
      }
      break;
    }
    record();
  }
  CVodeGetNumSteps(mem, &s);
  tr.steps = steps + s;
  CVodeFree(&mem);
  SUNNonlinSolFree(nls);
  N_VDestroy(y);
  N_VDestroy(atol);
  SUNContext_Free(&ctx);
  return tr;
}

double AcRms(const std::vector<double>& v) {
  double m = 0.0, sq = 0.0;
  for (double x : v) m += x;
  m /= static_cast<double>(v.size());
  for (double x : v) sq += (x - m) * (x - m);
  return std::sqrt(sq / static_cast<double>(v.size()));
}

double CpuMs() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return 1e3 * static_cast<double>(ts.tv_sec) + 1e-6 * static_cast<double>(ts.tv_nsec);
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const std::string path = argc > 1 ? argv[1] : "configs/nominal.yaml";
    const int repeats = argc > 2 ? std::max(1, std::stoi(argv[2])) : 5;
    const Pair p = Read(path);
    std::vector<double> ms;
    Trial tr;
    for (int i = 0; i < repeats; ++i) {
      const double t0 = CpuMs();
      tr = Run(p);
      ms.push_back(CpuMs() - t0);
    }
    std::sort(ms.begin(), ms.end());
    // the mid window's samples, both ends included
    const auto k0 = static_cast<std::size_t>(std::llround(p.mid_start_s * p.fs_Hz));
    const auto k1 = static_cast<std::size_t>(std::llround(p.mid_end_s * p.fs_Hz));
    std::vector<double> dte, force;
    long lost = 0;
    for (std::size_t k = k0; k <= k1; ++k) {
      dte.push_back(tr.x_m[k] * 1e6);
      force.push_back(tr.F_N[k] * 1e-3);
      lost += tr.contact[k] == 0;
    }
    std::printf("plain_trial_cpu_ms %.3f\n", ms[ms.size() / 2]);
    std::printf("plain_trial_steps %ld\n", tr.steps);
    std::printf("plain_trial_events %ld\n", tr.events);
    std::printf("figure trial.dte_ac_rms_um %.17g\n", AcRms(dte));
    std::printf("figure trial.mesh_force_ac_rms_kN %.17g\n", AcRms(force));
    std::printf("figure trial.contact_loss_pct %.17g\n", 100.0 * static_cast<double>(lost) / static_cast<double>(dte.size()));
    return 0;
  } catch (const std::exception& e) {  // YAML::Exception is one
    std::fprintf(stderr, "bench_plain_cvode: %s\n", e.what());
    return 1;
  }
}
