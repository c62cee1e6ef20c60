#!/usr/bin/env python3
"""Mutation testing of gearsim: apply each mutant below (a plausible wrong implementation) to a
fresh clone of the committed tree, rebuild the Catch2 suite, run the tests that should catch it,
and report which mutants the suite kills. A mutant survives when its tests still pass.

    tests/mutation/run.sh [--only 'SUBSTRING|SUBSTRING...'] [--keep] [--check]

--only runs the mutants whose names contain one of the substrings; --keep leaves the clone;
--check only looks for every original text in the committed files (HEAD), building nothing.
A mutant whose original text is not in its file once (the code moved), or that does not
build, has failed: it is reported, the run goes on, and it counts against the score.

Outside the default ctest: the 101 mutants (148 since) took 46 minutes with one build job (measured
2026-12-18 on two shared cores, with ccache): 38 of them for the 22 mutants of headers that
20-67 files include (contact_law, mesh, the learner's), 8 for the 79 others; cloning,
building and running the suite once adds 2 minutes with a warm ccache, 6 with a cold one.
Builds use one job (ninja -j1) and ccache when installed. Target: >= 95 % killed; every
survivor must be listed in EQUIVALENT with why the suite cannot (or need not) tell it from
the real code. Exit 0 when the target holds, every survivor is listed and no mutant failed.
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
    # the order-1 TE rate now takes cos(phi_e) from TeSinCos (remembered per phase)
    ("gap rate without the TE rate", "src/model/mesh_model.cpp",
     "*x_gap_rate = k.v_rel_m_per_s - gear_.te_amplitude_m * gear_.teeth_pinion * omega * cos_e;",
     "*x_gap_rate = k.v_rel_m_per_s;", "[closed_form],[plant],[invariants],[mesh_model]"),
    ("TVMS phase without the x_rel correction", "include/gearilc/model/mesh.hpp",
     "return g.teeth_pinion * (theta_avg + x_rel / (d.base_radius_pinion_m + d.base_radius_gear_m));",
     "return g.teeth_pinion * theta_avg;", "[closed_form],[mesh],[experiment]"),
    ("held force with the wrong sign", "src/model/plant.cpp",
     "(F_load + held.F_c_N - F_mesh)", "(F_load - held.F_c_N - F_mesh)", "[integrator],[segment_driver],[input_response]"),
    ("floor witness directions swapped", "src/model/mesh_model.cpp",
     "d[Surface::kFloor] = mode.floored ? Direction::kRising : Direction::kFalling;",
     "d[Surface::kFloor] = mode.floored ? Direction::kFalling : Direction::kRising;", "[closed_form],[plant]"),
    ("zero-width dead zone: no flank switch", "src/model/mesh_model.cpp",
     "m.flank = mode.flank == Flank::kPositive ? Flank::kNegative : Flank::kPositive;",
     "m.flank = Flank::kNone;", "[plant],[integrator]"),
    ("speed resistance with the wrong sign", "include/gearilc/model/mesh.hpp",
     "return g.static_load_N + g.speed_linear_N_s_per_rad * omega_avg +",
     "return g.static_load_N - g.speed_linear_N_s_per_rad * omega_avg +", "[experiment],[plant]"),
    ("equivalent mass with the radii swapped", "src/model/params.cpp",
     "Jp * Jg / (Jp * rg * rg + Jg * rp * rp)", "Jp * Jg / (Jp * rp * rp + Jg * rg * rg)", "[params]"),
    ("x_bias without the static deflection", "src/model/params.cpp",
     "(g.half_backlash_m + std::fabs(g.static_load_N) / k)", "(g.half_backlash_m)", "[params]"),
    # no_tvms now also resets a table or ISO 6336 stiffness model to the harmonics (k_raw = k_m)
    ("ablation: TVMS never removed", "src/model/params.cpp",
     "  if (!terms.tvms) {\n", "  if (false) {\n", "[ablation],[closed_form]"),
    ("braking stage over the wrong time", "src/model/params.cpp",
     "(low_speed_rad_per_s - high_speed_rad_per_s) / (brake_end_s - accel_end_s)",
     "(low_speed_rad_per_s - high_speed_rad_per_s) / brake_end_s", "[params],[closed_form]"),
    # the segment driver and the integrators
    ("a crossing landing on zero not counted", "src/integrate/segment_driver.cpp",
     "c[i] = g0[i] < 0.0 && g1[i] >= 0.0;", "c[i] = g0[i] < 0.0 && g1[i] > 0.0;", "[segment_driver],[traps]"),
    ("settle ignores a witness exactly on its surface", "src/integrate/segment_driver.cpp",
     "zero = zero || (dir[i] != Direction::kInactive && g[i] == 0.0);", "zero = false;", "[traps],[integrator]"),
    ("a dead-zone crossing logs the clip too", "src/integrate/segment_driver.cpp",
     "if (!c[s] || (s == Surface::kTrialForce && gap)) continue;", "if (!c[s]) continue;",
     "[traps],[integrator]"),
    ("no chattering guard", "src/integrate/segment_driver.cpp",
     "recent_.back() - recent_.front() <= numerics_.chatter_window_s)", "recent_.back() - recent_.front() < 0.0)",
     "[traps]"),
    ("ZOH response with a sign slip", "include/gearilc/integrate/input_response.hpp",
     "*x = xe + e * (d0 * co + (v0 + sigma_ * d0) / wd_ * si);", "*x = xe + e * (d0 * co - (v0 + sigma_ * d0) / wd_ * si);",
     "[input_response]"),
    ("RK4 with a wrong stage weight", "src/integrate/rk4_stepper.cpp",
     "(k1_[i] + 2.0 * k2_[i] + 2.0 * k3_[i] + k4_[i])", "(k1_[i] + 2.0 * k2_[i] + k3_[i] + 2.0 * k4_[i])",
     "[rk4_stepper],[closed_form]"),
    # the drivetrain
    ("drivetrain mesh row without the gear's radius", "src/model/drivetrain.cpp",
     "r.d[static_cast<std::size_t>(theta_dof_[static_cast<std::size_t>(slot.gear)])] -= slot.r_g;",
     "r.d[static_cast<std::size_t>(theta_dof_[static_cast<std::size_t>(slot.gear)])] -= slot.r_p;", "[drivetrain]"),
    ("drivetrain bearing translation off the line of action", "src/model/drivetrain.cpp",
     "r.d[static_cast<std::size_t>(xp + 1)] += ny;", "r.d[static_cast<std::size_t>(xp)] += ny;", "[drivetrain]"),
    ("body drive without the task's inertial load", "src/model/drivetrain.cpp",
     "if (p_.drive == DrivetrainParams::Drive::kBody) push(a_rigid_, a);", "(void)a;", "[drivetrain]"),
    ("drivetrain mesh phase on the gear's ratio", "src/model/drivetrain.cpp",
     "    s.phase_ratio = Ratio(s.pinion);\n    if (const int c", "    s.phase_ratio = Ratio(s.gear);\n    if (const int c",
     "[drivetrain]"),
    ("a torque load that drives", "src/model/drivetrain.cpp",
     "for (const auto& l : torque_loads_) push(l.a_torque, -WithSpeed(l.T0, l.Cv, l.Ca, l.ratio * w));",
     "for (const auto& l : torque_loads_) push(l.a_torque, WithSpeed(l.T0, l.Cv, l.Ca, l.ratio * w));", "[drivetrain]"),
    ("angle sums: sin(n phi) with the wrong sign", "src/model/mesh_stiffness.cpp",
     "sn[n] = sn[n - 1] * c + cn[n - 1] * s;", "sn[n] = sn[n - 1] * c - cn[n - 1] * s;", "[mesh_model]"),
    ("angle sums: the rotation's cosine to d^4 only", "src/model/mesh_model.cpp",
     "cd = 1 + d2 * (c2 + d2 * (c4 + d2 * (c6 + d2 * (c8 + d2 * (c10 + d2 * c12)))));",
     "cd = 1 + d2 * (c2 + d2 * c4);", "[mesh_model]"),
    ("a mesh's ablation case applied to the whole train", "src/experiments/ablate.cpp",
     "run.base->ApplyToMesh(&cfg, static_cast<std::size_t>(cfg.drivetrain.MeshIndex(run.mesh)));",
     "run.base->Apply(&cfg);", "[ablation]"),
    ("a mesh's cases compared with the terms as written, not in effect", "src/experiments/ablate.cpp",
     "std::vector<std::pair<ModelTerms, std::string>> seen = {{effective(now), g.contact_law}};",
     "std::vector<std::pair<ModelTerms, std::string>> seen = {{now, g.contact_law}};", "[ablation]"),
    ("the train's linear law only where the pair's differs", "src/experiments/ablate.cpp",
     "  if (law.empty()) return;", "  if (law.empty() || law == c->gear.contact_law) return;", "[ablation]"),
    ("no_contact_nonlinearity leaves a drivetrain's meshes unilateral", "src/experiments/ablate.cpp",
     "for (auto& m : c->drivetrain.meshes) m.params.contact_law = law;  // every mesh's law", "(void)0;",
     "[ablation]"),
    ("a shaft's twist held to the task's angle tolerances", "src/model/drivetrain.cpp",
     "CoordinateKind::kTwist, -1, static_cast<int>(s)};", "CoordinateKind::kAngle, -1, static_cast<int>(s)};",
     "[integrator]"),
    ("twist rate tolerance from the angle's", "src/integrate/integrator.cpp",
     "atol.push_back(numerics.atol_twist_rate_rad_per_s);", "atol.push_back(numerics.atol_omega_rad_per_s);",
     "[integrator]"),
    ("witnesses without the trial force in contact", "src/model/mesh_model.cpp",
     "if (on(Surface::kTrialForce)) Force(k, mode, &k_t, &x_gap, &x_gap_rate, &trial);",
     "if (false) Force(k, mode, &k_t, &x_gap, &x_gap_rate, &trial);", "[mesh_model],[plant],[integrator]"),
    ("events of every mesh counted for each", "src/metrics/metrics.cpp",
     "if (e.mesh == mesh || e.kind == EventKind::kStageSwitch) v.events.push_back(e);", "v.events.push_back(e);",
     "[drivetrain]"),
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
    # the mask is no longer a keep_[k] per bin: the highest bin kept, K, sets a Dirichlet kernel
    ("low-pass cutoff halved", "include/gearilc/learner/lowpass.hpp",
     "static_cast<double>(K + 1) * fs / static_cast<double>(n_) <= cutoff_Hz",
     "static_cast<double>(K + 1) * fs / static_cast<double>(n_) <= 0.5 * cutoff_Hz", "[lowpass],[selection]"),
    ("rollback keeps the rejected feedback", "include/gearilc/learner/supervisor.hpp",
     "    d.retained = d.safe || !o.rollback;\n", "    d.retained = d.safe || !o.rollback;\n    y_ = y_um;\n",
     "[supervisor]"),
    ("gain without its cap", "include/gearilc/learner/supervisor.hpp",
     "if (reward) return std::min(gamma * o.gamma_up, o.gamma_max);", "if (reward) return gamma * o.gamma_up;",
     "[supervisor]"),
    ("acceptance against the baseline", "include/gearilc/learner/supervisor.hpp",
     "      last_ = m;\n", "", "[supervisor]"),
    ("no gain decrease on a rollback", "include/gearilc/learner/supervisor.hpp",
     "  return gamma * o.gamma_down;", "  return gamma;", "[supervisor]"),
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
    # the floor now appears twice (physical and control groups): this one is the physical draws'
    ("no factor floor", "src/experiments/perturb.cpp",
     "g < kNumPhysicalGroups; ++g)\n    d.factor[static_cast<std::size_t>(g)] = std::max(1.0 + o.spread_scale * sigma[g] * "
     "rng.Normal(), o.factor_floor);",
     "g < kNumPhysicalGroups; ++g)\n    d.factor[static_cast<std::size_t>(g)] = 1.0 + o.spread_scale * sigma[g] * rng.Normal();",
     "[perturb]"),
    ("percentile without interpolation", "src/experiments/perturb.cpp",
     "return v[lo] + (pos - static_cast<double>(lo)) * (v[hi] - v[lo]);", "return v[lo];", "[perturb]"),
    ("both-positive counts zeros", "src/experiments/perturb.cpp",
     "if (c.dte_suppression_pct > 0 && c.force_suppression_pct > 0) ++st.both_positive;",
     "if (c.dte_suppression_pct >= 0 && c.force_suppression_pct >= 0) ++st.both_positive;", "[perturb]"),
    # shards and resume moved into the batch engine that perturb and sweep share
    ("shards that overlap", "include/gearilc/experiments/engine.hpp",
     "for (long i = shard_index - 1; i < items; i += shard_count) out.push_back(i);",
     "for (long i = shard_index - 1; i < items; i += 1) out.push_back(i);", "[batch]"),
    ("resume recomputes everything", "include/gearilc/experiments/engine.hpp",
     "if (done.count(i)) ++result.resumed;", "if (false) ++result.resumed;", "[batch]"),
    # the config
    ("um read as mm", "src/config/key_table.cpp",
     "case Conversion::kMicro: return v * 1e-6;", "case Conversion::kMicro: return v * 1e-3;", "[keys],[config]"),
    # the perturbation batch: the control groups (gain, retention, cutoff, bounds)
    ("control groups drawn before the noise", "include/gearilc/experiments/perturb.hpp",
     "inline constexpr int kNumPhysicalGroups = 9;", "inline constexpr int kNumPhysicalGroups = 13;", "[perturb]"),
    ("control factors without the floor", "src/experiments/perturb.cpp",
     "g < kNumFactorGroups; ++g)\n    d.factor[static_cast<std::size_t>(g)] = std::max(1.0 + sigma[g] * rng.Normal(), "
     "o.factor_floor);",
     "g < kNumFactorGroups; ++g)\n    d.factor[static_cast<std::size_t>(g)] = 1.0 + sigma[g] * rng.Normal();",
     "[perturb]"),
    ("gain cap not perturbed", "src/experiments/perturb.cpp",
     "  l.gamma_max *= f(FactorGroup::kGain);\n", "", "[perturb]"),
    ("retention factor scales q_f, not 1 - q_f", "src/experiments/perturb.cpp",
     "l.q_f = std::clamp(1.0 - (1.0 - l.q_f) * f(FactorGroup::kRetention), 0.0, 1.0);",
     "l.q_f = std::clamp(l.q_f * f(FactorGroup::kRetention), 0.0, 1.0);", "[perturb]"),
    ("cutoff not perturbed", "src/experiments/perturb.cpp",
     "  l.cutoff_Hz *= f(FactorGroup::kCutoff);\n", "", "[perturb]"),
    ("increment bound not perturbed", "src/experiments/perturb.cpp",
     "  l.du_max_kN *= f(FactorGroup::kBounds);\n", "", "[perturb]"),
    # CSV tables and periodic curves
    ("periodic spline without the Sherman-Morrison wrap", "src/model/periodic_curve.cpp",
     "m_[i] = yv[i] - vy / (1.0 + vz) * zv[i];", "m_[i] = yv[i];", "[periodic_curve],[tables]"),
    ("spline mean as the trapezoids", "src/model/periodic_curve.cpp",
     "area += 0.5 * h_[i] * (y_[i] + y_[in]) - h_[i] * h_[i] * h_[i] * (m_[i] + m_[in]) / 24.0;",
     "area += 0.5 * h_[i] * (y_[i] + y_[in]);", "[periodic_curve],[tables]"),
    ("linear interpolation from the wrong end", "src/model/periodic_curve.cpp",
     "return y_[i] + (y_[in] - y_[i]) * (s / h);", "return y_[i] + (y_[in] - y_[i]) * (r / h);",
     "[periodic_curve],[tables]"),
    ("spline extremes from the points only", "src/model/periodic_curve.cpp",
     "const int inner = interpolation == Interpolation::kCubic ? 16 : 0;", "const int inner = 0;",
     "[periodic_curve],[mesh_stiffness],[tables]"),
    ("a table over part of a period accepted", "src/model/periodic_curve.cpp",
     "if (gap > 1.5 * widest)", "if (gap > period)", "[periodic_curve],[tables]"),
    ("CR-only line ends not split", "src/config/table_file.cpp",
     "if (i < content.size() && content[i] != '\\n' && content[i] != '\\r') continue;",
     "if (i < content.size() && content[i] != '\\n') continue;", "[table_file],[tables]"),
    ("CRLF counted as two line ends", "src/config/table_file.cpp",
     "    if (i + 1 < content.size() && content[i] == '\\r' && content[i + 1] == '\\n') ++i;\n", "",
     "[table_file],[tables]"),
    ("columns by position, not by the header's names", "src/config/table_file.cpp",
     "        index.push_back(found);", "        index.push_back(static_cast<int>(index.size()));",
     "[table_file],[tables]"),
    ("a row with extra fields accepted", "src/config/table_file.cpp",
     "if (fields.size() != n_fields)", "if (fields.size() < n_fields)", "[table_file],[tables]"),
    # the token scanners
    ("no length bound on a number", "include/gearilc/config/lexical.hpp",
     "if (n == 0 || n > kMaxTokenChars) return false;", "if (n == 0) return false;", "[config],[table_file]"),
    ("an exponent without digits", "include/gearilc/config/lexical.hpp",
     "    if (digits() == 0) return false;\n", "    digits();\n", "[config],[table_file]"),
    ("an integer with a decimal point", "include/gearilc/config/lexical.hpp",
     "if (s[i] < '0' || s[i] > '9') return false;", "if ((s[i] < '0' || s[i] > '9') && s[i] != '.') return false;",
     "[config],[table_file]"),
    ("an empty index in a key path", "include/gearilc/config/lexical.hpp",
     "if (i == open || i == s.size() || s[i] != ']') return false;", "if (i == s.size() || s[i] != ']') return false;",
     "[config]"),
    # ISO 6336 stiffness
    ("working pressure angle from the pinion's shift alone", "src/model/iso6336.cpp",
     "2.0 * std::tan(al) * (g.profile_shift_pinion + g.profile_shift_gear)", "2.0 * std::tan(al) * (g.profile_shift_pinion)",
     "[iso6336],[mesh_stiffness]"),
    ("C_B with the pressure-angle term reversed", "src/model/iso6336.cpp",
     "(1.0 - 0.02 * (20.0 - alpha_deg))", "(1.0 + 0.02 * (20.0 - alpha_deg))", "[iso6336],[mesh_stiffness]"),
    ("c_gamma_alpha with the eps weights swapped", "src/model/iso6336.cpp",
     "r.c_prime_N_per_mm_um * (0.75 * s.eps_alpha + 0.25)", "r.c_prime_N_per_mm_um * (0.25 * s.eps_alpha + 0.75)",
     "[iso6336],[mesh_stiffness]"),
    ("period shape: the ramp out rises", "src/model/iso6336.cpp",
     "return hi + lo - rise(t - (d - h));", "return rise(t - (d - h));", "[iso6336],[mesh_stiffness]"),
    # load disturbances
    ("a pulse train that never ends", "src/model/disturbance.cpp",
     "return p.count > 0 ? std::min<long>(j, p.count - 1) : j;", "return j;", "[disturbance]"),
    ("a pulse lasts its whole period", "src/model/disturbance.cpp",
     "if (j >= 0 && t < d.time_s + j * d.period_s + d.width_s) F += d.amplitude_N;",
     "if (j >= 0) F += d.amplitude_N;", "[disturbance]"),
    ("harmonic disturbance without its phase", "src/model/disturbance.cpp",
     "F += d.amplitude_N * std::sin(phase + d.phase_rad);", "F += d.amplitude_N * std::sin(phase);", "[disturbance]"),
    ("a step is no restart stop", "src/model/disturbance.cpp",
     "    if (d.kind == DisturbanceKind::kStep) add(d.time_s, true);\n", "", "[disturbance]"),
    # the force channel: the actuator and the feedback u_fb
    ("actuator lag by forward Euler", "src/experiments/control.cpp",
     "1.0 - std::exp(-kTwoPi * o.bandwidth_Hz / fs)", "kTwoPi * o.bandwidth_Hz / fs", "[control]"),
    ("actuator delay one sample short", "src/experiments/control.cpp",
     "line_.assign(static_cast<std::size_t>(o_.delay_samples), 0.0);",
     "line_.assign(static_cast<std::size_t>(std::max(0L, o_.delay_samples - 1)), 0.0);", "[control]"),
    ("rate limit per second applied per sample", "src/experiments/control.cpp",
     "1000.0 * o.rate_limit_kN_per_s / fs", "1000.0 * o.rate_limit_kN_per_s", "[control]"),
    ("u_fb integral winds up", "src/experiments/control.cpp",
     "if (std::fabs(p + f.ki_kN_per_um_s * trial) <= f.bound_kN) integral_ = trial;", "integral_ = trial;",
     "[control]"),
    # the speed-channel PIDs
    ("positional PID integrates while saturated", "include/gearilc/experiments/pid.hpp",
     "if (sat == a) integral_ = trial_int;", "integral_ = trial_int;", "[pid]"),
    ("incremental PID with a first-difference D", "include/gearilc/experiments/pid.hpp",
     "g_.kd * (e - 2.0 * e1_ + e2_) / ts_", "g_.kd * (e - e1_) / ts_", "[pid]"),
    ("PID pushes with the DTE", "include/gearilc/experiments/pid.hpp",
     "const double e = -(x.x_rel_m - x_bias_) * 1e6;", "const double e = (x.x_rel_m - x_bias_) * 1e6;", "[pid]"),
    ("incremental PID starts from zero", "include/gearilc/experiments/pid.hpp",
     "a_ = std::clamp(g_.kp * e, -bound_, bound_);", "a_ = 0.0;", "[pid]"),
    # continuation sweeps
    ("sweep grid with the first axis fastest", "src/experiments/sweep.cpp",
     "for (std::size_t i = axes.size(); i-- > 0;) {", "for (std::size_t i = 0; i < axes.size(); ++i) {",
     "[sweep],[sweep_folder]"),
    ("down branch runs up", "src/experiments/sweep.cpp",
     "(spec.continuation == Continuation::kBoth && item == 1)", "(spec.continuation == Continuation::kBoth && item == 0)",
     "[sweep],[sweep_folder]"),
    ("continuation restarts every point", "src/experiments/sweep.cpp",
     "down ? 2 : 1, x, &pt);", "down ? 2 : 1, std::nullopt, &pt);", "[sweep],[sweep_folder]"),
    ("continuation carries the old speed", "src/experiments/sweep.cpp",
     "in.x0->back() = s.back();", "in.x0->back() = x0->back();",
     "[sweep],[sweep_folder]"),
    # order analysis
    ("order amplitude from the sine part only", "src/metrics/orders.cpp",
     "amp[i] = std::hypot(x[1 + 2 * i], x[2 + 2 * i]);", "amp[i] = std::fabs(x[1 + 2 * i]);", "[orders],[metrics]"),
    ("order spectrum not doubled", "src/metrics/orders.cpp",
     "(j == 0 ? 1.0 : 2.0) * std::abs(X[j])", "1.0 * std::abs(X[j])", "[orders],[metrics]"),
    ("order spectrum keeps the mean", "src/metrics/orders.cpp",
     "  for (double& v : r) v -= mean;\n", "", "[orders],[metrics]"),
    ("angle resampling without interpolation", "src/metrics/orders.cpp",
     "r[i] = ValueAtPhase(y, theta, k, a);", "r[i] = y[k];", "[orders],[metrics]"),
    # calibrate
    ("target weight not square-rooted", "src/experiments/calibrate.cpp",
     "e.residuals.push_back(std::sqrt(t.weight) * r);", "e.residuals.push_back(t.weight * r);", "[calibrate]"),
    ("log parameter mapped back linearly", "src/experiments/calibrate.cpp",
     "  if (p.log) return std::exp(std::log(p.min) + u * (std::log(p.max) - std::log(p.min)));\n", "",
     "[calibrate]"),
    ("trace target without interpolation", "src/experiments/calibrate.cpp",
     "const double s = sim[k] + f * (sim[k + 1] - sim[k]);", "const double s = sim[k];",
     "[calibrate],[calibration_files]"),
    ("covariance without the squared tolerance", "src/experiments/calibrate.cpp",
     "spec.target_tolerance * spec.target_tolerance * reg.ldlt()", "spec.target_tolerance * reg.ldlt()",
     "[calibrate],[calibration_files]"),
    # the output folder's claim
    ("a foreign folder replaced without --force", "src/io/output_stage.cpp",
     "    if (!force)\n      throw OutputRefused(\"--out \" + shown + \" \" + what",
     "    if (false)\n      throw OutputRefused(\"--out \" + shown + \" \" + what", "[stage]"),
    ("a user's file in the same command's folder replaced", "src/io/output_stage.cpp",
     "    if (!extra.empty())\n", "    if (false)\n", "[stage]"),
    ("the folder lock never refuses", "src/io/output_stage.cpp",
     "if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {", "if (false) {", "[stage]"),
    ("a staging look-alike's pid read", "src/io/output_stage.cpp",
     "const bool hidden_form = name[0] == '.' && j == name.size();", "const bool hidden_form = name[0] == '.';",
     "[stage]"),
    ("a pid we may not signal taken for dead", "src/io/output_stage.cpp",
     "::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH", "::kill(static_cast<pid_t>(pid), 0) != 0", "[stage]"),
    ("an unmarked staging look-alike reaped", "src/io/output_stage.cpp",
     "    if (!fs::is_empty(e.path(), ec) && !fs::exists(e.path() / kMark)) continue;\n", "", "[stage]"),
    # order analysis (issue 22): the interpolant, whole periods, the excited orders
    ("order spectrum with a linear interpolant", "src/metrics/orders.cpp",
     "if (y.size() < kStencil || theta.size() < kStencil) return y[k] + f0 * (y[k + 1] - y[k]);",
     "return y[k] + f0 * (y[k + 1] - y[k]);", "[orders]"),
    ("order spectrum over any whole revolutions", "src/metrics/orders.cpp",
     "if (period_revs > 1 && revs >= period_revs) revs -= revs % period_revs;", "(void)period_revs;", "[orders]"),
    ("a gear runout taken as a pinion order", "src/metrics/orders.cpp",
     "others.push_back(static_cast<double>(num) / static_cast<double>(den));",
     "others.push_back(static_cast<double>(t.order));", "[orders]"),
    ("the least-squares fit without the other excited orders", "src/metrics/metrics.cpp",
     "orders.insert(orders.end(), excited.others.begin(), excited.others.end());", "(void)excited.others;",
     "[orders],[metrics]"),
    # the actuator's interval mean
    ("interval mean from the state at the end of the sample", "src/experiments/control.cpp",
     "next = u - (u - s_) * mean_factor_;  // the mean over the sample, from the state at its start\n    s_ += alpha_ * (u - s_);",
     "s_ += alpha_ * (u - s_);\n    next = u - (u - s_) * mean_factor_;", "[control]"),
    # trace.h5's own chunk filter
    ("an incompressible chunk stored without its filter mask", "src/io/trace_h5.cpp",
     "p->mask = 1u << 1;  // the pipeline is shuffle (0), deflate (1)", "p->mask = 0;", "[h5]"),
    ("chunks stored unshuffled", "src/io/trace_h5.cpp",
     "shuffled[b * n + i] = p->raw[i * p->element + b];", "shuffled[i * p->element + b] = p->raw[i * p->element + b];",
     "[h5]"),
    # config defaults and messages (issue 22)
    ("a key not in the file shown at a position", "src/config/reader.cpp",
     "} else if (at.mark.is_null() || !located_) {", "} else if (!located_) {", "[config],[reader]"),
    ("a constant task's metric window not to the horizon", "src/io/config.cpp",
     "if (absent(\"windows.mid_end_s\")) c->windows.mid_end_s = std::round((horizon - settle) * 1e12) / 1e12;",
     "if (absent(\"windows.mid_end_s\")) c->windows.mid_end_s = horizon;", "[config]"),
    # the layering: a problem's own checks, the reader on a table of its own
    ("a drivetrain mesh's model check named by the section's path", "src/experiments/problem.cpp",
     "return Invalid{MeshKeyPath(i, bad->key), bad->message};", "return Invalid{bad->key, bad->message};",
     "[problem],[config]"),
    ("a list's fields not offered by did-you-mean", "src/config/reader.cpp",
     "  children_[section].insert(name.substr(start));\n", "", "[reader],[config]"),
    ("a planetary set's sun meshes phased by the ring's teeth", "src/model/planetary_set.cpp",
     "return PhaseCycles(*this, geometry.teeth_sun, k);",
     "return PhaseCycles(*this, geometry.teeth_ring, k);", "[planetary_set]"),
    ("a planetary set's ring mesh on the sun mesh's line of action", "src/model/planetary_set.cpp",
     "ring.line_of_action_rad = psi + alpha - 0.5 * kPi;", "ring.line_of_action_rad = psi - alpha + 0.5 * kPi;",
     "[planetary_set]"),
    ("a planetary set's pins at the sun's pitch radius", "src/model/planetary_set.cpp",
     "return geometry.module_m * static_cast<double>(geometry.teeth_sun + planets.teeth) / 2.0;",
     "return geometry.module_m * static_cast<double>(geometry.teeth_sun) / 2.0;",
     "[planetary_set]"),
    ("a planetary set's expansion shown in the resolved YAML", "src/io/config.cpp",
     "if (key.generated && key.generated(c, i) && !for_hash) continue;", "", "[planetary_set]"),
    ("a perturbed case's planetary set left as drawn", "src/experiments/perturb.cpp",
     "      mesh(ps.sun_planet);\n", "", "[planetary_set]"),
    ("the deflection source adds the TE instead of taking it out", "src/experiments/multichannel.cpp",
     "y[k] = net ? (mt.x_rel_m[k] - mt.e_m[k] - bias) * 1e6", "y[k] = net ? (mt.x_rel_m[k] + mt.e_m[k] - bias) * 1e6",
     "[multichannel]"),
    ("a read value's range unchecked", "src/config/reader.cpp",
     "if (key.Ranged() && !key.range.Contains(AsNumber(v))) Fail(OriginOf(path), path, RangeMessage(key, AsNumber(v)));",
     "", "[reader],[config],[targets]"),
    ("a targets weight of zero accepted", "src/io/targets.cpp",
     "\"the residual's weight\", Range{0.0, kInf, true, false});", "\"the residual's weight\", Range{0.0, kInf});",
     "[targets]"),
    ("a targets loss read without its words", "src/io/targets.cpp",
     "      (void)r.Read(T.loss, path + \".loss\");  // rms, the one loss\n", "", "[targets]"),
    ("the comparators run with a bound that is not positive", "include/gearilc/experiments/options.hpp",
     "if (!(std::isfinite(accel_bound_rad_per_s2) && accel_bound_rad_per_s2 > 0.0))",
     "if (!std::isfinite(accel_bound_rad_per_s2))", "[compare]"),
    ("a perturbation floor of zero accepted", "include/gearilc/experiments/options.hpp",
     "if (!(factor_floor > 0.0 && factor_floor <= 1.0))", "if (!(factor_floor >= 0.0 && factor_floor <= 1.0))",
     "[perturb]"),
    ("the learning window checked without learning", "src/experiments/problem.cpp",
     "  if (learning.trials > 0) {\n    char window[96];", "  if (true) {\n    char window[96];", "[config],[problem]"),
    # the memory rule (issue 26)
    ("a dropped record restored from the wrong trial's input", "src/experiments/multichannel.cpp",
     "return SimulateRecord(p, run.u_exec_kN[static_cast<std::size_t>(j)]);",
     "return SimulateRecord(p, run.u_exec_kN[static_cast<std::size_t>(j - 1)]);",
     "[memory]"),
    ("a varied trial's record restored on the nominal task", "src/experiments/multichannel.cpp",
     "    p.task = TrialTask(problem, j);  // a varied task's trial j", "    // (mutant)", "[angle_domain]"),
    ("every record kept past the rule", "src/experiments/learning.cpp",
     "const bool keep = budget->kept < kKeptRecords && budget->bytes + bytes <= budget->limit_bytes;",
     "const bool keep = true;",
     "[memory]"),
    ("the baseline's record kept past the rule", "src/experiments/learning.cpp",
     "  if (budget->bytes + bytes <= budget->limit_bytes) {\n    budget->bytes += bytes;\n    return;",
     "  if (true) {\n    budget->bytes += bytes;\n    return;",
     "[memory]"),
    ("the baseline's dropped record never restored", "src/experiments/learning.cpp",
     "    if (j < 0 || !run->Dropped(j)) continue;", "    if (j <= 0 || !run->Dropped(j)) continue;",
     "[memory]"),
    ("the baseline's sample times not kept", "src/experiments/learning.cpp",
     "  run->t_s = r.trace.t_s;", "  // (mutant)", "[memory]"),
    ("adams_newton left on the fixed-point iteration", "src/integrate/cvode_stepper.cpp",
     "    if (numerics_.method == CvodeMethod::kAdams) {", "    if (numerics_.method != CvodeMethod::kBdf) {",
     "[planetary]"),
    # the section 3.6 spread scale
    ("spread_scale scales the control spreads too", "src/experiments/perturb.cpp",
     "d.factor[static_cast<std::size_t>(g)] = std::max(1.0 + sigma[g] * rng.Normal(), o.factor_floor);\n  return d;",
     "d.factor[static_cast<std::size_t>(g)] = std::max(1.0 + o.spread_scale * sigma[g] * rng.Normal(), o.factor_floor);\n  return d;",
     "[perturb]"),
    # several channels (issue 24)
    ("joint projection clamps each channel alone", "include/gearilc/learner/multichannel.hpp",
     "        if (b != c) r += Q[c][b] * (v[b] - t[b]);", "        if (b != c && false) r += Q[c][b] * (v[b] - t[b]);",
     "[multichannel]"),
    ("joint gain from H instead of H'", "include/gearilc/learner/multichannel.hpp",
     "    for (std::size_t m = 0; m < M; ++m) X[a][m] = H[m][a];", "    for (std::size_t m = 0; m < M; ++m) X[a][m] = H[a][m];",
     "[multichannel]"),
    ("parallel gain on the first mesh", "include/gearilc/learner/multichannel.hpp",
     "      G[c][static_cast<std::size_t>(m)] = 1.0 / h;", "      G[c][0] = 1.0 / h;", "[multichannel]"),
    ("acceptance over the first mesh alone", "include/gearilc/learner/multichannel.hpp",
     "    for (std::size_t i = 0; i < op_.meshes(); ++i) {\n      const TrialMeasures& ref = refs[i];",
     "    for (std::size_t i = 0; i < 1; ++i) {\n      const TrialMeasures& ref = refs[i];", "[multichannel]"),
    ("encoder DTE with the pinion's radius twice", "src/experiments/multichannel.cpp",
     "r_p * (tp[k] - tp[0]) - r_g * (tg[k] - tg[0])", "r_p * (tp[k] - tp[0]) - r_p * (tg[k] - tg[0])", "[multichannel]"),
    ("gain matrix without damping", "src/model/drivetrain.cpp",
     "Z = K.cast<std::complex<double>>() + std::complex<double>(0.0, w) * C.cast<std::complex<double>>();",
     "Z = K.cast<std::complex<double>>();", "[multichannel]"),
    ("a torque actuator counted twice on the single-mesh drivetrain", "src/model/drivetrain.cpp",
     "    acc[0] = (F_in - F_mesh) / s.m_eq_kg;  // a body's torque actuators: below, as on every drivetrain",
     "    acc[0] = (F_in - F_mesh) / s.m_eq_kg;\n    for (std::size_t i = 0; i < actuators_.size(); ++i)\n"
     "      if (actuators_[i].mesh < 0) acc[0] += Input(held, i) * actuators_[i].a_torque[0];", "[drivetrain]"),
    ("an impact under a body drive meets the free bodies' m_eq", "src/model/drivetrain.cpp",
     "        slot.impact_mass_kg = 1.0 / PairResponse(slot);", "        slot.impact_mass_kg = slot.m_eq_kg;", "[drivetrain]"),
    ("the pair's start without its mesh's phase", "src/model/drivetrain.cpp",
     "    if (m.phase_offset_rad != 0.0) theta0 += m.phase_offset_rad;  // the rolling angle as Kin has it",
     "    (void)theta0;", "[drivetrain]"),
    ("a planet mesh's load on the rolling speed relative to the carrier", "src/model/drivetrain.cpp",
     "      double F_pair = LoadForce(static_cast<int>(m), s.load_ratio * w);",
     "      double F_pair = LoadForce(static_cast<int>(m), k.omega_avg_rad_per_s);", "[planetary_set]"),
    ("the flat trace's F_c from input 0 whatever it drives", "src/model/drivetrain.cpp",
     "      F = any ? F + Input(held, i) : Input(held, i);  // one actuator: its input's own bits",
     "      F = Input(held, 0);", "[stepped_trial]"),
    ("torque actuator with the wrong sign", "src/model/drivetrain.cpp",
     "    if (actuators_[i].mesh < 0) push(actuators_[i].a_torque, Input(held, i));",
     "    if (actuators_[i].mesh < 0) push(actuators_[i].a_torque, -Input(held, i));", "[multichannel]"),
    ("a further input's changes are no stop times", "src/integrate/segment_driver.cpp",
     "for (const auto& u : more) change = change || changes(u, k);", "for (const auto& u : more) (void)u;",
     "[multichannel]"),
    # planetary structures (issue 25)
    ("planet bearing's tangential row without the carrier's turn", "src/model/drivetrain.cpp",
     "if (axis == 1) r.d[static_cast<std::size_t>(theta_dof_[static_cast<std::size_t>(c)])] += db.radius_m;",
     "(void)c;", "[planetary]"),
    ("planet meshes without their phasing", "src/model/drivetrain.cpp",
     "  if (s.phase_offset_rad != 0.0) k.theta_avg_rad += s.phase_offset_rad;", "", "[planetary]"),
    ("a planet's ring mesh rolls with the planet alone", "src/model/drivetrain.cpp",
     "s.phase_ratio = Ratio(s.pinion) + Ratio(c2);", "s.phase_ratio = Ratio(s.pinion);", "[planetary]"),
    ("a pin's position error ignored", "src/model/drivetrain.cpp",
     "axis == 1 ? -db.position_error_m : 0.0", "0.0", "[planetary]"),
    # global sensitivity (issue 28)
    ("Sobol' recurrence without the x^s term", "src/experiments/sobol_sequence.cpp",
     "std::uint32_t x = m[static_cast<std::size_t>(k - p.s)] ^ (m[static_cast<std::size_t>(k - p.s)] << p.s);",
     "std::uint32_t x = m[static_cast<std::size_t>(k - p.s)];", "[sobol_sequence]"),
    ("Sobol' points in natural, not Gray-code, order", "src/experiments/sobol_sequence.cpp",
     "const auto gray = static_cast<std::uint64_t>(n ^ (n >> 1));", "const auto gray = static_cast<std::uint64_t>(n);",
     "[sobol_sequence]"),
    ("BA rows take B's column, not A's", "src/experiments/sensitivity.cpp",
     "u[static_cast<std::size_t>(j - 1 - D())] = base[static_cast<std::size_t>(j - 1 - D())];  // BA_j",
     "u[static_cast<std::size_t>(j - 1 - D())] = base[static_cast<std::size_t>(j - 1 - D()) + n];  // BA_j",
     "[sensitivity]"),
    ("first order without the A term (Sobol' 1993, not Saltelli 2010)", "src/experiments/sensitivity.cpp",
     "s += b.B[k] * (b.AB[j][k] - b.A[k]);", "s += b.B[k] * b.AB[j][k];", "[sensitivity]"),
    ("total order without the half", "src/experiments/sensitivity.cpp",
     "return 0.5 * s / static_cast<double>(n) / var;", "return s / static_cast<double>(n) / var;",
     "[sensitivity]"),
    ("Morris step of 1 / (p - 1)", "src/experiments/sensitivity.cpp",
     "double MorrisDelta(int levels) { return levels / (2.0 * (levels - 1)); }",
     "double MorrisDelta(int levels) { return 1.0 / (levels - 1); }", "[sensitivity]"),
    ("Morris effect without its direction", "src/experiments/sensitivity.cpp",
     "ee[c].push_back((u1[c] > u0[c] ? dy : -dy) / delta);", "ee[c].push_back(dy / delta);", "[sensitivity]"),
    # the rig learner (issue 27)
    ("rig force estimate without the input", "src/experiments/rig.cpp",
     "const double f = load + u_kN[k] * 1e3 - m_eq * a;", "const double f = load - m_eq * a;", "[rig]"),
    ("rig contact where the estimate is positive at all", "src/experiments/rig.cpp",
     "F[k] = f > kContactShareOfLoad * std::fabs(load) ? f : 0.0;", "F[k] = f > 0.0 ? f : 0.0;", "[rig]"),
    # a learning run holds the baseline's record once, in results[0]
    ("compare's no-control row without the baseline's record", "src/experiments/compare.cpp",
     "  none.result = out.learning.results[0];\n", "\n", "[compare]"),
    # several actuators and meshes on the rig
    ("rig channel written to its own index, not its actuator's column", "src/experiments/rig.cpp",
     "next_[static_cast<std::size_t>(channel_column_[c])] = u[c];", "next_[c] = u[c];", "[rig]"),
    ("rig mesh force estimate off the mesh's phase ratio", "src/experiments/rig.cpp",
     "ratio * problem_.task.AngleAt(t) + offset", "problem_.task.AngleAt(t) + offset", "[rig]"),
    ("rig estimated contact where the force is positive", "src/experiments/rig.cpp",
     "(*I_c)[k] = o.I_c;  // either flank", "(*I_c)[k] = o.F_mesh_N > 0.0 ? 1 : 0;", "[rig]"),
    ("multi-channel feedback formed as (x - bias) 1e6", "src/experiments/multichannel.cpp",
     "mt.x_rel_m[k] * 1e6 - bias * 1e6;", "(mt.x_rel_m[k] - bias) * 1e6;", "[rig]"),
    ("rig measures of several meshes taken in the file's order", "src/io/rig_folder.cpp",
     "out.push_back(MeasuresFrom(j.at(m), path, m + \".\"));",
     "out.push_back(MeasuresFrom(j.begin().value(), path, m + \".\"));", "[rig_folder]"),
    ("joint scores: the mesh mean weighted by the first mesh", "src/experiments/multichannel.cpp",
     "const double wgt = 1.0 / static_cast<double>(M);", "const double wgt = m == 0 ? 1.0 : 0.0;", "[rig],[multichannel]"),
    ("rig journal keeps a cut line", "src/io/rig_folder.cpp",
     "if (fs::exists(path, ec) && fs::file_size(path, ec) != whole) fs::resize_file(path, whole, ec);", "",
     "[rig_folder]"),
    ("rig record resampled at the midpoint", "src/io/rig_folder.cpp",
     "const double w = std::clamp((tk - a[0]) / (b[0] - a[0]), 0.0, 1.0);", "const double w = 0.5;", "[rig_folder]"),
    # the stepped trial and the FMU (issue 27, part 2)
    ("stepped trial: the rest of a cut segment keeps its old start", "src/integrate/segment_driver.cpp",
     "        seg.k_begin = k_from;\n", "", "[stepped_trial]"),
    ("stepped trial: the reference response a sample short", "src/integrate/segment_driver.cpp",
     "for (long j = k_from; j < k_to; ++j) response.Append(", "for (long j = k_from + 1; j < k_to; ++j) response.Append(",
     "[stepped_trial]"),
    # running ahead while the input stays (a held step, taken or rolled back)
    ("stepped trial: a held step taken though the input changed", "src/integrate/segment_driver.cpp",
     "      if (!stayed) {\n        driver->RollBack(k_from);", "      if (false) {\n        driver->RollBack(k_from);",
     "[stepped_trial]"),
    ("stepped trial: never runs ahead", "src/integrate/segment_driver.cpp",
     "      if (beyond && !stayed) {\n", "      if (beyond) {\n", "[stepped_trial]"),
    ("stepped trial: rolled back to the held step's end", "src/integrate/segment_driver.cpp",
     "    const double t = GridTime(k);\n    try {\n      stepper_->StateAt(t, &yk_);",
     "    const double t = GridTime(k);\n    try {\n      stepper_->StateAt(step_.t, &yk_);", "[stepped_trial]"),
    ("stepped trial: a held step's samples past the limit emitted", "src/integrate/segment_driver.cpp",
     "    if (limit_ >= 0) k_hi = std::min(k_hi, limit_);\n", "", "[stepped_trial]"),
    # the split reference that follows the stiffness (issue 26, target 2)
    ("reference series: the phase's acceleration term dropped", "include/gearilc/integrate/input_response.hpp",
     "const double wr = p1 * e[2 * J] + 2.0 * p2 * pr", "const double wr = p1 * e[2 * J] + 0.0 * p2 * pr",
     "[input_response]"),
    ("reference series: the damping left out", "include/gearilc/integrate/input_response.hpp",
     "(j == 0 ? ForceOf(i) : 0.0) - c_ * (j + 1) * s.x[static_cast<std::size_t>(j + 1)] - conv;",
     "(j == 0 ? ForceOf(i) : 0.0) - conv;", "[input_response]"),
    ("split push with the mean stiffness while x_c follows the task", "src/integrate/segment_driver.cpp",
     "const double push = (r.k * r.x + split_->c() * r.v) / split_->m();",
     "const double push = (split_->k() * r.x + split_->c() * r.v) / split_->m();", "[input_response]"),
    ("stiffness along the task without the bias's phase", "src/model/mesh_stiffness.cpp",
     "a.angle_offset_rad = offset_rad + bias_m / (d.base_radius_pinion_m + d.base_radius_gear_m);",
     "a.angle_offset_rad = offset_rad;", "[mesh_stiffness]"),
    ("reference: a remembered time kept past an append", "include/gearilc/integrate/input_response.hpp",
     "    at_t_ = std::numeric_limits<double>::quiet_NaN();  // a time past the last sample now reads this one\n", "",
     "[stepped_trial],[input_response]"),
    ("reference: held-on samples kept after another force", "include/gearilc/integrate/input_response.hpp",
     "        if (X_.size() > i + 1) X_.resize(i + 1), V_.resize(i + 1);\n", "", "[input_response]"),
    ("fmu: a step off the grid taken", "src/io/fmu_model.cpp",
     "if (!(h_s > 0.0) || std::fabs(steps - static_cast<double>(k_step)) > 1e-9 * std::max(1.0, steps) || k_step < 1)",
     "if (!(h_s > 0.0) || k_step < 1)", "[fmu_model]"),
    # the angle domain and the task's variation (issue 27, part 3)
    ("angle domain: the input mapped the wrong way", "src/experiments/learning.cpp",
     "std::vector<double> u = ResampleByAngle(u_angle, theta_ref, theta_trial);",
     "std::vector<double> u = ResampleByAngle(u_angle, theta_trial, theta_ref);", "[angle_domain]"),
    ("angle domain: nearest sample instead of linear", "src/experiments/learning.cpp",
     "const double w = (a - angles[i]) / (angles[i + 1] - angles[i]);", "const double w = 0.0;", "[angle_domain]"),
    ("variation: every trial the same draw", "src/experiments/learning.cpp",
     "Random rng(v.seed ^ 0x5441534B56415259ULL, static_cast<std::uint64_t>(trial));",
     "Random rng(v.seed ^ 0x5441534B56415259ULL, 0);", "[angle_domain]"),
    ("variation: braking drawn as a time, not a duration", "src/experiments/learning.cpp",
     "t.brake_end_s = std::min(on_grid(t.accel_end_s + braking * factor()), t.horizon_s);",
     "t.brake_end_s = std::max(std::min(on_grid(t.brake_end_s * factor()), t.horizon_s), t.accel_end_s + 1e-4);",
     "[angle_domain]"),
    ("angle domain: a slower trial's unreached angles learn from the held value", "src/experiments/learning.cpp",
     "      if (theta_ref[k] > theta.back()) r[k] = 0.0;\n", "", "[angle_domain]"),
    ("fmu: a summed master time refused (an absolute tolerance)", "src/io/fmu_model.cpp",
     "> 1e-9 * std::max(1.0, static_cast<double>(k_now)) + 1e-6)", "> 1e-6)", "[fmu_model]"),
    ("fmu: a torque input taken as kN m", "src/io/fmu_model.cpp",
     "held on the sampling grid\", -1, FmuQuantity::kNone, 1e-3));", "held on the sampling grid\", -1, FmuQuantity::kNone, 1.0));",
     "[fmu_model]"),
    ("fmu: parameters not applied", "src/io/fmu_model.cpp",
     "if (v.causality == FmuCausality::kParameter && values_[v.value_reference] != v.start)",
     "if (v.causality == FmuCausality::kParameter && false)", "[fmu_model]"),
    ("fmu: ModelStructure indices from 0", "src/io/fmu_archive.cpp",
     "feed-through)\n  for (const auto& v : variables)\n    if (v.causality == FmuCausality::kOutput)\n"
     "      x << \"      <Unknown index=\\\"\" << v.value_reference + 1",
     "feed-through)\n  for (const auto& v : variables)\n    if (v.causality == FmuCausality::kOutput)\n"
     "      x << \"      <Unknown index=\\\"\" << v.value_reference", "[fmu_archive]"),
    ("zip: central directory points at the first entry", "src/io/fmu_archive.cpp",
     "    Put32(&central, offset);\n", "    Put32(&central, 0);\n", "[fmu_archive]"),
]

# survivors that are equivalent or out of the suite's reach, with the reason
EQUIVALENT = {
    "a pid we may not signal taken for dead":
        "equivalent when the suite runs as root (as the measured run did): kill(pid, 0) never fails with EPERM "
        "for root, so dropping the errno == ESRCH test changes nothing; as any other user the reap test's live "
        "staging .run.tmp1 (pid 1, EPERM) kills it",
}


def sh(cmd, cwd, timeout, env=None):
    try:
        return subprocess.run(cmd, cwd=cwd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, timeout=timeout,
                              text=True, env=env).returncode
    except subprocess.TimeoutExpired:
        return 124


def check_patterns(src, mutants):
    """--check: each mutant's original text against the committed tree, nothing built."""
    bad = 0
    for name, rel, old, _, _ in mutants:
        shown = subprocess.run(["git", "show", f"HEAD:{rel}"], cwd=src, stdout=subprocess.PIPE,
                               stderr=subprocess.DEVNULL, text=True)
        count = shown.stdout.count(old) if shown.returncode == 0 else -1
        if count != 1:
            bad += 1
            print(f"  {name}: " + (f"no file {rel}" if count < 0 else f"the original text occurs {count} times in {rel}"))
    print(f"mutation: {len(mutants) - bad} of {len(mutants)} patterns found once in HEAD")
    return 0 if bad == 0 else 1


def main():
    src = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    only = sys.argv[sys.argv.index("--only") + 1].split("|") if "--only" in sys.argv else None
    mutants = [m for m in MUTANTS if not only or any(o in m[0] for o in only)]
    if not mutants:
        sys.exit("mutation: --only matches no mutant")
    if "--check" in sys.argv:
        sys.exit(check_patterns(src, mutants))
    work = tempfile.mkdtemp(prefix="gearsim_mutation_")
    print(f"mutation: cloning the committed tree into {work}", flush=True)
    subprocess.run(["git", "clone", "--quiet", "--no-hardlinks", src, work], check=True)
    commit = subprocess.run(["git", "rev-parse", "--short", "HEAD"], cwd=work, stdout=subprocess.PIPE,
                            text=True).stdout.strip()
    print(f"mutation: {len(mutants)} mutants of commit {commit}", flush=True)
    build = os.path.join(work, "build")
    # -O1: a mutant costs mostly its rebuild (a header reaches many files), and the tests
    # chosen for it run in seconds either way. One build job: the machine is shared.
    configure = ["cmake", "-S", work, "-B", build, "-G", "Ninja", "-DCMAKE_BUILD_TYPE=None", "-DCMAKE_CXX_FLAGS=-O1",
                 "-DGEARSIM_BUILD_BENCH=OFF"]
    # the optimised CVODE of the checkout (scripts/build_sundials.sh), which a clone lacks
    sundials = os.path.join(src, "build", "sundials")
    if os.path.isdir(sundials):
        configure.append(f"-DGEARSIM_SUNDIALS_PREFIX={sundials}")
    # ccache, when installed, makes restoring a mutated file a cache hit instead of a recompile
    env = dict(os.environ)
    if shutil.which("ccache"):
        configure.append("-DCMAKE_CXX_COMPILER_LAUNCHER=ccache")
        env["CCACHE_BASEDIR"] = work
    if sh(configure, work, 600, env) != 0:
        sys.exit("mutation: configure failed")
    tests = os.path.join(build, "tests", "gearsim_tests")
    ninja = ["ninja", "-j1", "-C", build, "gearsim_tests"]
    t0 = time.time()
    if sh(ninja, work, 3600, env) != 0:
        sys.exit("mutation: the unmutated build fails")
    filters = ",".join(sorted({f for m in mutants for f in m[4].split(",")}))
    if sh([tests, filters], work, 3600) != 0:
        sys.exit(f"mutation: the unmutated suite fails {filters}")
    print(f"mutation: the unmutated build and suite pass ({time.time() - t0:.0f} s)", flush=True)
    # broken: mutants that test nothing (their text is not in the file, or they do not build);
    # they count against the score like a survivor
    killed, survived, broken = [], [], []
    t0 = time.time()
    for i, (name, rel, old, new, flt) in enumerate(mutants, 1):
        t1 = time.time()
        path = os.path.join(work, rel)
        text = open(path).read() if os.path.exists(path) else None
        count = text.count(old) if text is not None else 0
        if text is None or count != 1:
            why = (f"no file {rel}" if text is None else
                   f"pattern not found: {old.strip()[:60]!r}" if count == 0 else
                   f"pattern occurs {count} times in {rel}: {old.strip()[:60]!r}")
            broken.append((name, why))
            verdict = "FAILED"
        else:
            open(path, "w").write(text.replace(old, new))
            try:
                if sh(ninja, work, 1800, env) != 0:
                    broken.append((name, "does not build"))
                    verdict = "FAILED"
                elif sh([tests, "--abort", flt], work, 900) != 0:  # the first failure is enough
                    killed.append(name)
                    verdict = "killed"
                else:
                    survived.append(name)
                    verdict = "SURVIVED" + (" (listed equivalent)" if name in EQUIVALENT else "")
            finally:
                open(path, "w").write(text)
        extra = f" ({broken[-1][1]})" if broken and broken[-1][0] == name else ""
        print(f"{i:3d}/{len(mutants)} {verdict:14s} {name}{extra}  [{flt}]  {time.time() - t1:.0f} s, "
              f"{time.time() - t0:.0f} s in all", flush=True)
    total = len(mutants)
    rate = 100.0 * len(killed) / total
    print(f"\nmutation: commit {commit}: {len(killed)} killed of {total} ({rate:.1f} %), {len(survived)} survived, "
          f"{len(broken)} failed to run; {time.time() - t0:.0f} s")
    for s in survived:
        print(f"  survivor: {s}: {EQUIVALENT.get(s, 'NOT LISTED: a gap in the suite')}")
    for name, why in broken:
        print(f"  FAILED: {name}: {why}")
    if "--keep" not in sys.argv:
        shutil.rmtree(work, ignore_errors=True)
    unlisted = [s for s in survived if s not in EQUIVALENT]
    sys.exit(0 if rate >= 95.0 and not unlisted and not broken else 1)


if __name__ == "__main__":
    main()
