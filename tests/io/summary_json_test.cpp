// summary.json: the header every command writes, and the run summary's structure on a
// short learning run (values are the structs', by their stable names).

#include <catch2/catch.hpp>

#include <regex>
#include <set>

#include "gearilc/experiments/calibrate.hpp"
#include "gearilc/io/summary_json.hpp"
#include "gearilc/version.hpp"
#include "test_support.hpp"

using namespace gearilc;

TEST_CASE("the header: schema, version, command line, UTC time, config identity", "[io][summary]") {
  const Config c = LoadConfig(testing::SourcePath("configs/nominal.yaml"), {"contact.damping_N_s_per_m=5000"});
  const auto h = io::SummaryHeader({"run", {"gearsim", "run", "x.yaml"}}, c);
  CHECK(h["schema_version"] == io::kSummarySchemaVersion);
  CHECK(h["gearsim_version"] == kVersion);
  CHECK(h["command"] == "run");
  CHECK(h["invocation"]["argv"][2] == "x.yaml");
  CHECK(std::regex_match(h["invocation"]["created_utc"].get<std::string>(),
                         std::regex(R"(\d{4}-\d\d-\d\dT\d\d:\d\d:\d\dZ)")));
  CHECK(h["config_hash"] == ConfigHash(c));
  CHECK(h["overrides"][0] == "contact.damping_N_s_per_m=5000");
  CHECK(h["derived"]["natural_frequency_Hz"].get<double>() == Approx(748.6).margin(0.05));
}

TEST_CASE("the run summary names each trial, the selection and the audit", "[io][summary]") {
  Config c = testing::Nominal();
  c.learning.trials = 2;
  const LearningRun run = RunLearning(c);
  const auto s = io::RunSummary({"run", {}}, c, run);
  REQUIRE(s["trials"].size() == 3);
  CHECK(s["trials"][0]["name"] == "baseline");
  CHECK(s["trials"][0]["dte_ac_rms_um"] == run.baseline.metrics.dte_ac_rms_um);
  CHECK(s["trials"][2]["gamma"] == run.trials[1].decision.gamma_used);
  CHECK(s["trials"][2]["C_u"] == run.trials[1].scores.C_u);
  CHECK(s["selected"]["tradeoff"]["trial"] == run.selection.tradeoff);
  CHECK(s["audit"]["unsafe_executed"] == run.unsafe_executed);
  CHECK(s["input_bounds"]["all_ok"] == true);
  CHECK(s["terminal"]["trial"] == run.terminal_trial);
}

TEST_CASE("batch statistics serialise every field by name", "[io][summary]") {
  BatchStatistics st;
  st.cases = 3;
  st.completed = 2;
  st.dte_suppression_pct.median = 11.5;
  st.selected_trial_histogram = {0, 1, 1};
  st.norollback_unsafe_executed = 4;
  const auto j = io::StatisticsJson(st);
  CHECK(j["cases"] == 3);
  CHECK(j["dte_suppression_pct"]["median"] == 11.5);
  CHECK(j["selected_trial_histogram"]["2"] == 1);
  CHECK(j["audit"]["norollback_unsafe_executed"] == 4);
}

TEST_CASE("every per-trial metric of the descriptor table is in the summary, with its value", "[summary_json]") {
  // distinct values in every field, so a metric written from the wrong member fails too
  TrialMetrics m;
  m.dte_ac_rms_um = 1.5, m.mesh_force_ac_rms_kN = 2.5, m.dte_p2p_um = 3.5, m.mesh_force_p2p_kN = 4.5;
  m.mesh_force_peak_kN = 5.5, m.contact_loss_pct = 6.5, m.reengagements = 7, m.impacts_in_window = 8;
  m.impact_velocity_max_m_per_s = 9.5, m.impact_velocity_mean_m_per_s = 10.5, m.impact_energy_max_J = 11.5;
  m.dte_order_um = {12.5, 13.5, 14.5};
  m.force_order_kN = {15.5, 16.5, 17.5};
  const io::Json j = io::MetricsJson(m);
  std::set<double> seen;
  for (const auto& d : MetricDescriptors()) {
    INFO(d.name);
    const std::string name = d.name;
    double written = -1;
    // the order amplitudes are arrays under order_amplitudes: dte_order_k_um is dte_um[k - 1]
    if (name.rfind("dte_order_", 0) == 0) written = j["order_amplitudes"]["dte_um"][name[10] - '1'].get<double>();
    else if (name.rfind("force_order_", 0) == 0) written = j["order_amplitudes"]["mesh_force_kN"][name[12] - '1'].get<double>();
    else if (j.contains(name)) written = j[name].get<double>();
    CHECK(written == d.get(m));
    seen.insert(d.get(m));
  }
  CHECK(seen.size() == MetricDescriptors().size());  // the table reads every field once
  // and calibrate's targets may name every one of them
  CHECK(MetricNames().size() == MetricDescriptors().size());
}
