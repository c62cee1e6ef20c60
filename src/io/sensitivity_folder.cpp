#include "gearilc/io/sensitivity_folder.hpp"

#include <cstdio>

#include "gearilc/io/sweep_folder.hpp"

namespace gearilc::io {

namespace {

std::string Cell(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, ",%.17g", v);
  return buf;
}

}  // namespace

std::string SamplesCsv(const SweepSpec& spec, const std::vector<SweepPoint>& points) {
  std::string csv = SweepCsv(spec, points);
  return "sample" + csv.substr(csv.find(','));
}

std::string IndicesCsv(const SensitivityDesign& d, const std::vector<OutputIndices>& indices) {
  const bool sobol = d.method == SensitivityMethod::kSobol;
  std::string csv = sobol ? "metric,key,S1,S1_conf,ST,ST_conf" : "metric,key,mu_star,mu_star_conf,sigma,mu";
  if (sobol && d.second_order) {
    for (const auto& p : d.params) csv += ",S2:" + p.key;
    for (const auto& p : d.params) csv += ",S2_conf:" + p.key;
  }
  csv += "\n";
  for (const auto& o : indices) {
    if (!o.defined) continue;
    for (std::size_t j = 0; j < d.params.size(); ++j) {
      std::string row = o.metric + "," + d.params[j].key;
      if (sobol) {
        const auto& s = o.sobol;
        row += Cell(s.S1[j]) + Cell(s.S1_conf[j]) + Cell(s.ST[j]) + Cell(s.ST_conf[j]);
        if (d.second_order) {
          // a factor has no interaction with itself: its own cell is empty
          for (std::size_t k = 0; k < d.params.size(); ++k) row += k == j ? std::string(",") : Cell(s.S2[j][k]);
          for (std::size_t k = 0; k < d.params.size(); ++k) row += k == j ? std::string(",") : Cell(s.S2_conf[j][k]);
        }
      } else {
        const auto& m = o.morris;
        row += Cell(m.mu_star[j]) + Cell(m.mu_star_conf[j]) + Cell(m.sigma[j]) + Cell(m.mu[j]);
      }
      csv += row + "\n";
    }
  }
  return csv;
}

Json SensitivityJson(const SensitivityDesign& d, const std::vector<OutputIndices>& indices) {
  const bool sobol = d.method == SensitivityMethod::kSobol;
  Json outs = Json::array();
  for (const auto& o : indices) {
    Json j{{"metric", o.metric}, {"defined", o.defined}, {"blocks_used", o.blocks_used}};
    if (!o.defined) {
      j["reason"] = o.reason;
      outs.push_back(j);
      continue;
    }
    Json factors = Json::array();
    for (std::size_t k = 0; k < d.params.size(); ++k) {
      Json f{{"key", d.params[k].key}};
      if (sobol) {
        f["S1"] = o.sobol.S1[k];
        f["S1_conf"] = o.sobol.S1_conf[k];
        f["ST"] = o.sobol.ST[k];
        f["ST_conf"] = o.sobol.ST_conf[k];
        if (d.second_order) {
          Json s2 = Json::object(), c2 = Json::object();
          for (std::size_t m = 0; m < d.params.size(); ++m)
            if (m != k) {
              s2[d.params[m].key] = o.sobol.S2[k][m];
              c2[d.params[m].key] = o.sobol.S2_conf[k][m];
            }
          f["S2"] = s2;
          f["S2_conf"] = c2;
        }
      } else {
        f["mu_star"] = o.morris.mu_star[k];
        f["mu_star_conf"] = o.morris.mu_star_conf[k];
        f["sigma"] = o.morris.sigma[k];
        f["mu"] = o.morris.mu[k];
      }
      factors.push_back(f);
    }
    j["factors"] = factors;
    outs.push_back(j);
  }
  return {{"design", DesignToJson(d)}, {"outputs", outs}};
}

}  // namespace gearilc::io
