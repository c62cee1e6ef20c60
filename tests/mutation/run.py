#!/usr/bin/env python3
"""Mutation testing of gearsim: apply each mutant below (a plausible wrong implementation) to a
fresh clone of the committed tree, rebuild the Catch2 suite, run the tests that should catch it,
and report which mutants the suite kills. A mutant survives when its tests still pass.

    tests/mutation/run.sh [--only 'SUBSTRING|SUBSTRING...'] [--keep]

Outside the default ctest (it takes about half an hour on two cores). Target: >= 95 % killed;
every survivor must be listed in EQUIVALENT with why the suite cannot (or need not) tell it
from the real code. Exit 0 when the target holds and every survivor is listed.
"""
import os
import shutil
import subprocess
import sys
import tempfile
import time

# (name, file, original text, mutated text, Catch2 test filter)
MUTANTS = [
    # the contact law, the plant and the mesh law
    ("unilateral: no clip", "include/gearilc/model/contact_law.hpp",
     "return clipped ? 0.0 : s * *trial;", "return s * *trial;", "[contact_law],[plant]"),
    ("unilateral: backlash added", "include/gearilc/model/contact_law.hpp",
     "*trial = k_t * (s * x_gap - b)", "*trial = k_t * (s * x_gap + b)", "[contact_law],[plant]"),
    ("linear law: flank offset sign", "include/gearilc/model/contact_law.hpp",
     "return k_t * (x_gap - s * b) + c * x_gap_rate;", "return k_t * (x_gap + s * b) + c * x_gap_rate;",
     "[contact_law],[closed_form]"),
    ("gap rate without the TE rate", "src/model/plant.cpp",
     "*x_gap_rate = x[1] - gear_.te_amplitude_m * gear_.teeth_pinion * omega * std::cos(phi_e);",
     "*x_gap_rate = x[1];", "[closed_form],[plant],[invariants]"),
    ("TVMS phase without the x_rel correction", "include/gearilc/model/mesh.hpp",
     "return g.teeth_pinion * (theta_avg + x_rel / (d.base_radius_pinion_m + d.base_radius_gear_m));",
     "return g.teeth_pinion * theta_avg;", "[closed_form],[mesh],[experiment]"),
    ("held force with the wrong sign", "src/model/plant.cpp",
     "(F_load + held.F_c_N - F_mesh)", "(F_load - held.F_c_N - F_mesh)", "[integrator],[segment_driver],[input_response]"),
    ("floor witness directions swapped", "src/model/plant.cpp",
     "d[Surface::kFloor] = mode.floored ? Direction::kRising : Direction::kFalling;",
     "d[Surface::kFloor] = mode.floored ? Direction::kFalling : Direction::kRising;", "[closed_form],[plant]"),
    ("zero-width dead zone: no flank switch", "src/model/plant.cpp",
     "m.flank = mode.flank == Flank::kPositive ? Flank::kNegative : Flank::kPositive;",
     "m.flank = Flank::kNone;", "[plant],[integrator]"),
    ("speed resistance with the wrong sign", "include/gearilc/model/mesh.hpp",
     "return g.static_load_N + g.speed_linear_N_s_per_rad * omega_avg +",
     "return g.static_load_N - g.speed_linear_N_s_per_rad * omega_avg +", "[experiment],[plant]"),
    ("equivalent mass with the radii swapped", "src/model/params.cpp",
     "Jp * Jg / (Jp * rg * rg + Jg * rp * rp)", "Jp * Jg / (Jp * rp * rp + Jg * rg * rg)", "[params]"),
    ("x_bias without the static deflection", "src/model/params.cpp",
     "(g.half_backlash_m + std::fabs(g.static_load_N) / k)", "(g.half_backlash_m)", "[params]"),
    ("ablation: TVMS never removed", "src/model/params.cpp",
     "if (!terms.tvms) g.harmonics.clear();", "", "[ablation],[closed_form]"),
    ("braking stage over the wrong time", "src/model/params.cpp",
     "(low_speed_rad_per_s - high_speed_rad_per_s) / (brake_end_s - accel_end_s)",
     "(low_speed_rad_per_s - high_speed_rad_per_s) / brake_end_s", "[params],[closed_form]"),
    # the segment driver and the integrators
    ("a crossing landing on zero not counted", "src/integrate/segment_driver.cpp",
     "c[s] = g0[s] < 0.0 && g1[s] >= 0.0;", "c[s] = g0[s] < 0.0 && g1[s] > 0.0;", "[segment_driver],[traps]"),
    ("settle ignores a witness exactly on its surface", "src/integrate/segment_driver.cpp",
     "zero = zero || (dir[s] != Direction::kInactive && g[s] == 0.0);", "zero = false;", "[traps],[integrator]"),
    ("a dead-zone crossing logs the clip too", "src/integrate/segment_driver.cpp",
     "if (!crossed[s] || (s == Surface::kTrialForce && gap)) continue;", "if (!crossed[s]) continue;",
     "[traps],[integrator]"),
    ("no chattering guard", "src/integrate/segment_driver.cpp",
     "recent_.back() - recent_.front() <= numerics_.chatter_window_s)", "recent_.back() - recent_.front() < 0.0)",
     "[traps]"),
    ("ZOH response with a sign slip", "include/gearilc/integrate/input_response.hpp",
     "*x = xe + e * (d0 * co + (v0 + sigma_ * d0) / wd_ * si);", "*x = xe + e * (d0 * co - (v0 + sigma_ * d0) / wd_ * si);",
     "[input_response]"),
    ("RK4 with a wrong stage weight", "src/integrate/rk4_stepper.cpp",
     "(k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i])", "(k1[i] + 2.0 * k2[i] + k3[i] + 2.0 * k4[i])",
     "[rk4_stepper],[closed_form]"),
    # the metrics
    ("AC RMS as the sample standard deviation", "src/metrics/metrics.cpp",
     "return std::sqrt(sq / static_cast<double>(s.size()));", "return std::sqrt(sq / static_cast<double>(s.size() - 1));",
     "[metrics],[experiment]"),
    ("re-engagement as any contact sample", "src/metrics/metrics.cpp",
     "if (k > 0 && tr.I_c[i - 1] == 0 && tr.I_c[i] == 1) ++reeng;", "if (k > 0 && tr.I_c[i] == 1) ++reeng;",
     "[metrics],[experiment]"),
    ("the window misses its first sample", "src/metrics/metrics.cpp",
     "r.begin = std::max(0L, static_cast<long>(std::ceil(t_a * fs - eps)));",
     "r.begin = std::max(0L, static_cast<long>(std::ceil(t_a * fs + 0.5)));", "[metrics],[learner]"),
    ("contact loss over one sample too few", "src/metrics/metrics.cpp",
     "100.0 * static_cast<double>(lost) / static_cast<double>(w.count());",
     "100.0 * static_cast<double>(lost) / static_cast<double>(w.count() - 1);", "[metrics],[experiment]"),
    ("peak force as peak-to-peak", "src/metrics/metrics.cpp",
     "m.mesh_force_peak_kN = PeakAbs(force);", "m.mesh_force_peak_kN = PeakToPeak(force);", "[metrics],[learning]"),
    # the learner
    ("window ramps linear", "include/gearilc/learner/window.hpp",
     "return 0.5 * (1.0 - std::cos(kPi * (t - start) / ramp));", "return (t - start) / ramp;", "[window],[update]"),
    ("D_P removes half the mean", "include/gearilc/learner/dc_removal.hpp",
     "if (plateau[k]) u[k] -= mean;", "if (plateau[k]) u[k] -= 0.5 * mean;", "[dc],[update]"),
    ("Pi_V as a symmetric clip", "include/gearilc/learner/projection.hpp",
     "u[k] = std::clamp(u[k], u[k - 1] - dv, u[k - 1] + dv);", "u[k] = std::clamp(u[k], -dv, dv);",
     "[projection],[update]"),
    ("Eq. 19 without the retention factor", "include/gearilc/learner/update.hpp",
     "r[k] = op.options.q_f * u_kN[k] -", "r[k] = u_kN[k] -", "[update],[supervisor]"),
    ("Algorithm 1 line 3 dropped", "include/gearilc/learner/update.hpp",
     "for (std::size_t k = 0; k < u.size(); ++k) u[k] = op.window.w[k] * u_cand[k];",
     "for (std::size_t k = 0; k < u.size(); ++k) u[k] = u_cand[k];", "[update],[supervisor]"),
    ("no plateau DC removal", "include/gearilc/learner/update.hpp",
     "u = RemovePlateauMean(std::move(u), op.window.plateau);", "", "[update],[supervisor]"),
    ("low-pass cutoff halved", "include/gearilc/learner/lowpass.hpp",
     "keep_[k] = static_cast<double>(j) * fs / static_cast<double>(n) <= cutoff_Hz;",
     "keep_[k] = static_cast<double>(j) * fs / static_cast<double>(n) <= 0.5 * cutoff_Hz;", "[lowpass],[selection]"),
    ("rollback keeps the rejected feedback", "include/gearilc/learner/supervisor.hpp",
     "    d.retained = d.safe || !o.rollback;\n", "    d.retained = d.safe || !o.rollback;\n    y_ = y_um;\n",
     "[supervisor]"),
    ("gain without its cap", "include/gearilc/learner/supervisor.hpp",
     "gamma_ = std::min(gamma_ * o.gamma_up, o.gamma_max);", "gamma_ = gamma_ * o.gamma_up;", "[supervisor]"),
    ("acceptance against the baseline", "include/gearilc/learner/supervisor.hpp",
     "      last_ = m;\n", "", "[supervisor]"),
    ("no gain decrease on a rollback", "include/gearilc/learner/supervisor.hpp",
     "gamma_ = gamma_ * o.gamma_down;", "gamma_ = gamma_;", "[supervisor]"),
    ("S_RMS from the DTE alone", "include/gearilc/learner/selection.hpp",
     "s.S_rms = 0.5 * (s.I_dte_rms + s.I_force_rms);", "s.S_rms = 0.5 * (s.I_dte_rms + s.I_dte_rms);", "[selection]"),
    ("J_mid with the wrong p2p weight", "include/gearilc/learner/selection.hpp",
     "0.125 * (R(s.I_dte_p2p) + R(s.I_force_p2p))", "0.25 * (R(s.I_dte_p2p) + R(s.I_force_p2p))", "[selection]"),
    ("u_HF without the high-pass", "include/gearilc/learner/selection.hpp",
     "const double d = u_kN[k] - low[k];", "const double d = u_kN[k];", "[selection]"),
    ("jerk as a first difference", "include/gearilc/learner/selection.hpp",
     "const double j = (u_kN[k] - 2.0 * u_kN[k - 1] + u_kN[k - 2]) * fs * fs;",
     "const double j = (u_kN[k] - u_kN[k - 1]) * fs * fs;", "[selection]"),
    ("C_u weights swapped", "include/gearilc/learner/selection.hpp",
     "s->C_u = 0.60 * (hf_max", "s->C_u = 0.40 * (hf_max", "[selection]"),
    ("trade-off threshold ignored", "include/gearilc/learner/selection.hpp",
     "if (scores[i].S_rms < rms_fraction * best_rms) continue;", "", "[selection],[learning]"),
    # the perturbation batch
    ("TVMS amplitudes not scaled with k_m", "src/experiments/perturb.cpp",
     "for (auto& h : g.harmonics) h.amplitude_N_per_m *= f(FactorGroup::kStiffness);", "", "[perturb]"),
    ("no factor floor", "src/experiments/perturb.cpp",
     "std::max(1.0 + sigma[g] * rng.Normal(), o.factor_floor)", "1.0 + sigma[g] * rng.Normal()", "[perturb]"),
    ("percentile without interpolation", "src/experiments/perturb.cpp",
     "return v[lo] + (pos - static_cast<double>(lo)) * (v[hi] - v[lo]);", "return v[lo];", "[perturb]"),
    ("both-positive counts zeros", "src/experiments/perturb.cpp",
     "if (c.dte_suppression_pct > 0 && c.force_suppression_pct > 0) ++st.both_positive;",
     "if (c.dte_suppression_pct >= 0 && c.force_suppression_pct >= 0) ++st.both_positive;", "[perturb]"),
    ("shards that overlap", "src/experiments/batch.cpp",
     "for (long i = shard_index - 1; i < cases; i += shard_count) out.push_back(i);",
     "for (long i = shard_index - 1; i < cases; i += 1) out.push_back(i);", "[batch],[io]"),
    ("resume recomputes everything", "src/experiments/batch.cpp",
     "if (done.count(i)) ++result.resumed;", "if (false) ++result.resumed;", "[batch]"),
    # the config
    ("um read as mm", "src/config/key_table.cpp",
     "case Conversion::kMicro: return v * 1e-6;", "case Conversion::kMicro: return v * 1e-3;", "[keys],[config]"),
]

# survivors that are equivalent or out of the suite's reach, with the reason (none expected)
EQUIVALENT = {}


def sh(cmd, cwd, timeout):
    try:
        return subprocess.run(cmd, cwd=cwd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, timeout=timeout,
                              text=True).returncode
    except subprocess.TimeoutExpired:
        return 124


def main():
    src = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    only = sys.argv[sys.argv.index("--only") + 1].split("|") if "--only" in sys.argv else None
    work = tempfile.mkdtemp(prefix="gearsim_mutation_")
    print(f"mutation: cloning the committed tree into {work}", flush=True)
    subprocess.run(["git", "clone", "--quiet", "--no-hardlinks", src, work], check=True)
    build = os.path.join(work, "build")
    # -O1: a mutant costs mostly its rebuild (a header reaches many files), and the tests
    # chosen for it run in seconds either way
    if sh(["cmake", "-S", work, "-B", build, "-G", "Ninja", "-DCMAKE_BUILD_TYPE=None", "-DCMAKE_CXX_FLAGS=-O1",
           "-DGEARSIM_BUILD_BENCH=OFF"], work, 600) != 0:
        sys.exit("mutation: configure failed")
    tests = os.path.join(build, "tests", "gearsim_tests")
    if sh(["ninja", "-C", build, "gearsim_tests"], work, 1800) != 0:
        sys.exit("mutation: the unmutated build fails")
    mutants = [m for m in MUTANTS if not only or any(o in m[0] for o in only)]
    filters = ",".join(sorted({f for m in mutants for f in m[4].split(",")}))
    if sh([tests, filters], work, 1800) != 0:
        sys.exit(f"mutation: the unmutated suite fails {filters}")
    killed, survived, stillborn = [], [], []
    t0 = time.time()
    for i, (name, rel, old, new, flt) in enumerate(mutants, 1):
        path = os.path.join(work, rel)
        text = open(path).read()
        if text.count(old) != 1:
            sys.exit(f"mutation: '{name}': the original text occurs {text.count(old)} times in {rel}")
        open(path, "w").write(text.replace(old, new))
        if sh(["ninja", "-C", build, "gearsim_tests"], work, 900) != 0:
            stillborn.append(name)
            verdict = "does not build"
        elif sh([tests, flt], work, 600) != 0:
            killed.append(name)
            verdict = "killed"
        else:
            survived.append(name)
            verdict = "SURVIVED" + (f" (equivalent: {EQUIVALENT[name]})" if name in EQUIVALENT else "")
        open(path, "w").write(text)
        print(f"{i:3d}/{len(mutants)} {verdict:14s} {name}  [{flt}]  {time.time() - t0:.0f} s", flush=True)
    scored = len(killed) + len(survived)
    rate = 100.0 * len(killed) / scored if scored else 0.0
    print(f"\nmutation: {len(killed)} killed, {len(survived)} survived, {len(stillborn)} did not build; "
          f"kill rate {rate:.1f} % of {scored}")
    for s in survived:
        print(f"  survivor: {s}: {EQUIVALENT.get(s, 'NOT LISTED: a gap in the suite')}")
    if "--keep" not in sys.argv:
        shutil.rmtree(work, ignore_errors=True)
    unlisted = [s for s in survived if s not in EQUIVALENT]
    print(f"mutation: {len(killed)} passed, {len(survived)} failed")
    sys.exit(0 if rate >= 95.0 and not unlisted else 1)


if __name__ == "__main__":
    main()
