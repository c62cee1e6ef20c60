// Cost of the FMU's co-simulation (gearsim fmu) against the same trial in SimulateTrial: the
// FMU's library loaded as an importer loads it (dlopen, the fmi2 functions), driven at one
// sample per communication step with its outputs read at every step, beside one trial of
// the same plant and input (the target: a co-simulation step at most 1.5x the same
// interval in simulate). Prints median CPU times of the thread over repeats, and the DTE AC
// RMS of both at the communication points so accuracy is read beside cost. online_ms is
// SimulateTrial with the input decided sample by sample (an OnlineController), as a master
// decides it: the stepper stops at every decision there too.
//   build/release/bench_fmu build/release/fmu/gearsim.so [configs/nominal.yaml] [repeats]

#include <dlfcn.h>
#include <time.h>

#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "fmi2Functions.h"
#include "gearilc/experiments/trial.hpp"
#include "gearilc/metrics/metrics.hpp"
#include "gearilc/io/config.hpp"
#include "gearilc/io/fmu_archive.hpp"

using namespace gearilc;

namespace {

// this thread's CPU time: a shared machine's other load does not enter it
double CpuNow() {
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}


void Logger(fmi2ComponentEnvironment, fmi2String name, fmi2Status, fmi2String, fmi2String message, ...) {
  va_list ap;
  va_start(ap, message);
  std::fprintf(stderr, "%s: ", name);
  std::vfprintf(stderr, message, ap);
  std::fprintf(stderr, "\n");
  va_end(ap);
}

template <class F>
F Sym(void* lib, const char* name) {
  void* p = dlsym(lib, name);
  if (!p) {
    std::fprintf(stderr, "bench_fmu: %s not exported\n", name);
    std::exit(1);
  }
  return reinterpret_cast<F>(p);
}

// the input decided sample by sample, as a co-simulation master decides it
class Replay : public OnlineController {
 public:
  explicit Replay(const std::vector<double>* u) : u_(u) {}
  void Reset() override {}
  void Act(long k, double, const MeshState&, HeldInput* held) override {
    held->F_c_N = u_->empty() ? 0.0 : 1000.0 * (*u_)[static_cast<std::size_t>(k)];
  }

 private:
  const std::vector<double>* u_;
};

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: bench_fmu FMU_LIBRARY.so [config.yaml] [repeats]\n");
    return 2;
  }
  const std::string so = argv[1];
  const std::string path = argc > 2 ? argv[2] : "configs/nominal.yaml";
  const int repeats = argc > 3 ? std::max(1, std::stoi(argv[3])) : 5;
  const Config cfg = LoadConfig(path);
  const long n = std::lround(cfg.task.horizon_s * cfg.sampling.rate_Hz);
  // the FMU's resources folder, as an importer unpacks it
  const auto dir = std::filesystem::temp_directory_path() / ("bench_fmu_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "config.yaml") << io::CarriedResources(cfg).config_yaml;
  const std::string uri = "file://" + dir.string();
  const std::string guid = io::FmuGuid(LoadConfig((dir / "config.yaml").string()));

  void* lib = dlopen(so.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!lib) {
    std::fprintf(stderr, "bench_fmu: %s\n", dlerror());
    return 1;
  }
  auto instantiate = Sym<fmi2InstantiateTYPE*>(lib, "fmi2Instantiate");
  auto setup = Sym<fmi2SetupExperimentTYPE*>(lib, "fmi2SetupExperiment");
  auto enter = Sym<fmi2EnterInitializationModeTYPE*>(lib, "fmi2EnterInitializationMode");
  auto exit_init = Sym<fmi2ExitInitializationModeTYPE*>(lib, "fmi2ExitInitializationMode");
  auto do_step = Sym<fmi2DoStepTYPE*>(lib, "fmi2DoStep");
  auto set_real = Sym<fmi2SetRealTYPE*>(lib, "fmi2SetReal");
  auto get_real = Sym<fmi2GetRealTYPE*>(lib, "fmi2GetReal");
  auto free_instance = Sym<fmi2FreeInstanceTYPE*>(lib, "fmi2FreeInstance");
  const auto vars = FmuVariables(cfg);
  fmi2ValueReference vr_u = 0, vr_out[2] = {0, 0};
  for (const auto& v : vars) {
    if (v.name == "u_kN") vr_u = v.value_reference;
    if (v.name == "dte_um") vr_out[0] = v.value_reference;
    if (v.name == "mesh_force_kN") vr_out[1] = v.value_reference;
  }
  fmi2CallbackFunctions cb{Logger, nullptr, nullptr, nullptr, nullptr};

  // inputs: none, and a held sine over the learning window (a learned input's shape)
  std::vector<double> sine(static_cast<std::size_t>(n) + 1, 0.0);
  for (long k = 0; k <= n; ++k) {
    const double t = static_cast<double>(k) / cfg.sampling.rate_Hz;
    if (t >= 0.2 && t <= 1.6) sine[static_cast<std::size_t>(k)] = 0.3 * std::sin(2 * M_PI * 300.0 * t);
  }
  std::printf("co-simulation (%s, %ld steps of %g s, outputs read at every step) against SimulateTrial, "
              "median thread CPU time of %d runs\n", path.c_str(), n, 1.0 / cfg.sampling.rate_Hz, repeats);
  std::printf("%-18s %9s %9s %11s %9s %8s %8s %14s %14s\n", "input, step", "init_ms", "steps_ms", "simulate_ms",
              "online_ms", "ratio", "ratio_on", "fmu_DTE_AC_um", "sim_DTE_AC_um");
  const auto system = MakeSystem(cfg);
  for (int which = 0; which < 4; ++which) {
    const bool held = which % 2 == 1;
    const long every = which < 2 ? 1 : 10;  // samples per communication step
    std::vector<double> t_fmu, t_sim, t_init_all, t_online;
    double ac_fmu = 0, ac_sim = 0;
    for (int r = 0; r < repeats; ++r) {
      const double t0 = CpuNow();
      fmi2Component c = instantiate("bench", fmi2CoSimulation, guid.c_str(), uri.c_str(), &cb, fmi2False, fmi2False);
      if (!c || setup(c, fmi2False, 0.0, 0.0, fmi2True, cfg.task.horizon_s) != fmi2OK || enter(c) != fmi2OK ||
          exit_init(c) != fmi2OK)
        return 1;
      const double t_init = CpuNow();
      std::vector<double> dte;
      dte.reserve(static_cast<std::size_t>(n) + 1);
      double out[2];
      get_real(c, vr_out, 2, out);
      dte.push_back(out[0]);
      for (long k = 0; k < n; k += every) {
        const double u = held ? sine[static_cast<std::size_t>(k)] : 0.0;
        set_real(c, &vr_u, 1, &u);
        const double h = static_cast<double>(every) / cfg.sampling.rate_Hz;
        if (do_step(c, static_cast<double>(k) / cfg.sampling.rate_Hz, h, fmi2True) != fmi2OK) return 1;
        get_real(c, vr_out, 2, out);
        dte.push_back(out[0]);
      }
      free_instance(c);
      const double t1 = CpuNow();
      TrialInput in;
      if (held) {
        in.u_kN = sine;
        for (long k = 0; k <= n; ++k) in.u_kN[static_cast<std::size_t>(k)] = sine[static_cast<std::size_t>(k - k % every)];
      }
      const TrialResult res = SimulateTrial(*system, cfg.sampling, cfg.numerics, in);
      const double t2 = CpuNow();
      static const std::vector<double> none;
      Replay replay(held ? &in.u_kN : &none);
      TrialInput online;
      online.controller = &replay;
      const double t3 = CpuNow();
      SimulateTrial(*system, cfg.sampling, cfg.numerics, online);
      t_online.push_back(CpuNow() - t3);
      t_fmu.push_back(t1 - t0);
      t_init_all.push_back(t_init - t0);
      t_sim.push_back(t2 - t1);
      ac_fmu = AcRms(dte);
      // both at the communication points
      std::vector<double> d;
      for (std::size_t i = 0; i < res.trace.x_rel_m.size(); i += static_cast<std::size_t>(every))
        d.push_back(1e6 * res.trace.x_rel_m[i]);
      ac_sim = AcRms(d);
    }
    const double f = Median(t_fmu), s = Median(t_sim);
    const double init = Median(t_init_all), on = Median(t_online);
    char label[64];
    std::snprintf(label, sizeof label, "%s, %g ms", held ? "sine 0.3 kN" : "u = 0", 1e3 * every / cfg.sampling.rate_Hz);
    std::printf("%-18s %9.2f %9.2f %11.2f %9.2f %8.2f %8.2f %14.9f %14.9f\n", label, 1e3 * init, 1e3 * (f - init), 1e3 * s, 1e3 * on, (f - init) / s, (f - init) / on, ac_fmu, ac_sim);
  }
  dlclose(lib);
  std::filesystem::remove_all(dir);
  return 0;
}
