#include "gearilc/io/batch_folder.hpp"

// GCC 12 warns -Wrestrict inside std::string concatenation at -O2 (a known false positive,
// GCC bug 105329); the strings built here are ordinary
#pragma GCC diagnostic ignored "-Wrestrict"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <stdexcept>
#include <thread>
#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace gearilc {
// a case's window figures under their summary.json names (nlohmann's DEFINE_TYPE macros of
// Debian 12's 3.11.2 serve nlohmann::json only, not the ordered_json the summaries use)
void to_json(io::Json& j, const CaseRecord::Figures& f) {
  j = io::Json{{"dte_ac_rms_um", f.dte_ac_rms_um}, {"mesh_force_ac_rms_kN", f.mesh_force_ac_rms_kN},
               {"contact_loss_pct", f.contact_loss_pct}, {"reengagements", f.reengagements}};
}
void from_json(const io::Json& j, CaseRecord::Figures& f) {
  j.at("dte_ac_rms_um").get_to(f.dte_ac_rms_um);
  j.at("mesh_force_ac_rms_kN").get_to(f.mesh_force_ac_rms_kN);
  j.at("contact_loss_pct").get_to(f.contact_loss_pct);
  j.at("reengagements").get_to(f.reengagements);
}
}  // namespace gearilc

namespace gearilc::io {

namespace fs = std::filesystem;

Json CaseToJson(const CaseRecord& r) {
  Json f;
  for (int g = 0; g < kNumFactorGroups; ++g)
    f[FactorGroupName(static_cast<FactorGroup>(g))] = r.draw.factor[static_cast<std::size_t>(g)];
  return {{"case", r.index},
          {"factors", f},
          {"noise_um", r.draw.noise_um},
          {"failed", r.failed},
          {"failure", r.failure},
          {"baseline", r.baseline},
          {"selected_trial", r.selected_trial},
          {"selected", r.selected},
          {"dte_suppression_pct", r.dte_suppression_pct},
          {"force_suppression_pct", r.force_suppression_pct},
          {"rollbacks", r.rollbacks},
          {"unsafe_executed", r.unsafe_executed},
          {"unsafe_retained", r.unsafe_retained},
          {"norollback_unsafe_executed", r.nr_unsafe_executed},
          {"norollback_unsafe_retained", r.nr_unsafe_retained},
          {"wall_s", r.wall_s},
          {"integration_s", r.integration_s}};
}

CaseRecord CaseFromJson(const Json& j) {
  CaseRecord r;
  r.index = j.at("case").get<long>();
  for (int g = 0; g < kNumFactorGroups; ++g)
    r.draw.factor[static_cast<std::size_t>(g)] = j.at("factors").at(FactorGroupName(static_cast<FactorGroup>(g)));
  r.draw.noise_um = j.at("noise_um");
  r.failed = j.at("failed");
  r.failure = j.at("failure");
  r.baseline = j.at("baseline").get<CaseRecord::Figures>();
  r.selected_trial = j.at("selected_trial");
  r.selected = j.at("selected").get<CaseRecord::Figures>();
  r.dte_suppression_pct = j.at("dte_suppression_pct");
  r.force_suppression_pct = j.at("force_suppression_pct");
  r.rollbacks = j.at("rollbacks");
  r.unsafe_executed = j.at("unsafe_executed");
  r.unsafe_retained = j.at("unsafe_retained");
  r.nr_unsafe_executed = j.at("norollback_unsafe_executed");
  r.nr_unsafe_retained = j.at("norollback_unsafe_retained");
  r.wall_s = j.at("wall_s");
  r.integration_s = j.value("integration_s", 0.0);  // journals before 0.2.0's issue 26 work have none
  return r;
}

namespace {

std::string CasesCsvHeader() {
  std::string h = "case";
  for (int g = 0; g < kNumFactorGroups; ++g) h += std::string(",f_") + FactorGroupName(static_cast<FactorGroup>(g));
  h += ",noise_um,baseline_dte_um,baseline_force_kN,baseline_loss_pct,baseline_reeng,selected_trial,"
       "selected_dte_um,selected_force_kN,selected_loss_pct,selected_reeng,dte_suppression_pct,"
       "force_suppression_pct,rollbacks,unsafe_executed,unsafe_retained,norollback_unsafe_executed,"
       "norollback_unsafe_retained,fell_back,failure\n";
  return h;
}

std::string CaseCsvRow(const CaseRecord& r) {
  char buf[512];
  std::string row = std::to_string(r.index);
  for (double f : r.draw.factor) {
    std::snprintf(buf, sizeof buf, ",%.17g", f);
    row += buf;
  }
  std::snprintf(buf, sizeof buf, ",%.17g,%.17g,%.17g,%.17g,%ld,%d", r.draw.noise_um, r.baseline.dte_ac_rms_um,
                r.baseline.mesh_force_ac_rms_kN, r.baseline.contact_loss_pct, r.baseline.reengagements, r.selected_trial);
  row += buf;
  std::snprintf(buf, sizeof buf, ",%.17g,%.17g,%.17g,%ld,%.17g,%.17g", r.selected.dte_ac_rms_um,
                r.selected.mesh_force_ac_rms_kN, r.selected.contact_loss_pct, r.selected.reengagements, r.dte_suppression_pct, r.force_suppression_pct);
  row += buf;
  std::snprintf(buf, sizeof buf, ",%ld,%ld,%ld,%ld,%ld,%d", r.rollbacks, r.unsafe_executed, r.unsafe_retained,
                r.nr_unsafe_executed, r.nr_unsafe_retained, !r.failed && r.selected_trial == 0 ? 1 : 0);
  row += buf;
  // the failure text, quoted, with its quotes doubled
  std::string f = r.failure;
  std::string q = "\"";
  for (char ch : f) q += ch == '"' ? std::string("\"\"") : std::string(1, ch);
  q += "\"";
  row += "," + (r.failed ? q : std::string()) + "\n";
  return row;
}
}  // namespace

std::string CasesCsv(const std::vector<CaseRecord>& records) {
  std::string s = CasesCsvHeader();
  for (const auto& r : records) s += CaseCsvRow(r);
  return s;
}

std::string JournalEntry(const std::string& key, const CaseRecord& r) {
  return Json{{"batch", key}, {"record", CaseToJson(r)}}.dump(1) + "\n";
}

namespace {

std::string CasePath(const std::string& dir, long index) {
  char name[32];
  std::snprintf(name, sizeof name, "case_%06ld.json", index);
  return (fs::path(dir) / "cases" / name).string();
}

// write a file whole or not at all
void WriteAtomic(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp" + std::to_string(::getpid()) + "_" +
                          std::to_string(std::hash<std::thread::id>{}(std::this_thread::get_id()));
  {
    std::ofstream out(tmp, std::ios::binary);
    out << text;
    out.close();
    if (!out) {
      const int err = errno;
      std::error_code ec;
      fs::remove(tmp, ec);  // no empty or cut entry left behind
      throw std::runtime_error("cannot write " + path + ": " + std::strerror(err ? err : EIO));
    }
  }
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) {
    std::error_code ignored;
    fs::remove(tmp, ignored);
    throw std::runtime_error("cannot rename " + tmp + " to " + path + ": " + ec.message());
  }
}

Json ReadJson(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read " + path);
  return Json::parse(in);
}

}  // namespace

std::vector<Json> ReadJsonJournal(const std::string& dir, const std::string& sub, const std::string& expected_key,
                                  Corrupt policy, const std::function<void(const Json&)>& check) {
  std::vector<Json> out;
  const fs::path folder = fs::path(dir) / sub;
  if (!fs::exists(folder)) return out;
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(folder)) {
    const std::string name = e.path().filename().string();
    if (name.rfind(sub == "cases" ? "case_" : "item_", 0) == 0 && e.path().extension() == ".json")
      files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  for (const auto& f : files) {
    Json j;
    try {
      j = ReadJson(f.string());
      check(j.at("record"));
      (void)j.at("batch").get<std::string>();
    } catch (const std::exception& e) {
      const std::string what = f.string() + " is not a complete journal entry (" + e.what() + ")";
      if (policy == Corrupt::kFail) throw BatchMismatch(what);
      std::fprintf(stderr, "gearsim: warning: %s: the item will be computed again\n", what.c_str());
      continue;
    }
    if (j.at("batch").get<std::string>() != expected_key)
      throw BatchMismatch(f.string() + " belongs to another batch (" + j.at("batch").get<std::string>() +
                          ", expected " + expected_key + "): use a fresh output folder");
    out.push_back(std::move(j.at("record")));
  }
  return out;
}

void WriteJsonJournalEntry(const std::string& dir, const std::string& sub, long index, const std::string& key,
                           const Json& record) {
  char name[32];
  std::snprintf(name, sizeof name, "%s_%06ld.json", sub == "cases" ? "case" : "item", index);
  fs::create_directories(fs::path(dir) / sub);
  WriteAtomic((fs::path(dir) / sub / name).string(), Json{{"batch", key}, {"record", record}}.dump(1) + "\n");
}

std::vector<CaseRecord> ReadJournal(const std::string& dir, const std::string& expected_key, Corrupt policy) {
  std::vector<CaseRecord> out;
  for (const auto& j : ReadJsonJournal(dir, "cases", expected_key, policy, [](const Json& r) { (void)CaseFromJson(r); }))
    out.push_back(CaseFromJson(j));
  return out;
}

void RemoveCompletionMark(const std::string& dir) {
  std::error_code ec;
  fs::remove(fs::path(dir) / "summary.json", ec);
  if (ec) throw std::runtime_error("cannot remove " + (fs::path(dir) / "summary.json").string() + ": " + ec.message());
}

FolderJournal::FolderJournal(std::string dir, std::string key) : dir_(std::move(dir)), key_(std::move(key)) {
  fs::create_directories(fs::path(dir_) / "cases");
}

std::vector<CaseRecord> FolderJournal::Load() { return ReadJournal(dir_, key_); }

void FolderJournal::Save(const CaseRecord& r) { WriteAtomic(CasePath(dir_, r.index), JournalEntry(key_, r)); }

MergedBatch MergeFolders(const std::vector<std::string>& dirs, const Invocation& inv) {
  if (dirs.empty()) throw BatchMismatch("merge: no folders given");
  auto header_of = [](const std::string& dir) {
    const std::string path = (fs::path(dir) / "summary.json").string();
    if (!fs::exists(path))
      throw BatchMismatch(path + ": no summary.json (not a perturb output folder, or its run did not finish)");
    Json j;
    try {
      j = ReadJson(path);
    } catch (const std::exception& e) {
      throw BatchMismatch(path + ": not valid JSON (a truncated file?): " + e.what());
    }
    if (j.value("command", std::string()) != "perturb")
      throw BatchMismatch(path + ": the summary of a '" + j.value("command", std::string("?")) +
                          "' folder, not of a perturb batch");
    try {
      return BatchHeaderFromJson(j);
    } catch (const std::exception& e) {
      throw BatchMismatch(path + ": " + e.what());
    }
  };
  const BatchHeader first = header_of(dirs.front());
  MergedBatch m;
  m.key = BatchKey(first.config_hash, first.seed, first.gearsim_version);
  std::map<long, CaseRecord> all;
  for (const auto& dir : dirs) {
    const BatchHeader h = header_of(dir);
    // the config path may differ between machines: the hash says whether it is the same config
    if (h.config_hash != first.config_hash || h.seed != first.seed || h.gearsim_version != first.gearsim_version ||
        h.cases_requested != first.cases_requested || h.learning_trials != first.learning_trials)
      throw BatchMismatch(dir + ": the config hash, seed, gearsim version, case count or trial count differs from " + dirs.front() +
                          " (another batch)");
    for (auto& r : ReadJournal(dir, m.key, Corrupt::kFail)) {
      auto [it, fresh] = all.emplace(r.index, r);
      // the same case from two folders must agree in everything but its wall time
      auto content = [](const CaseRecord& c) {
        auto j = CaseToJson(c);
        j.erase("wall_s");
        j.erase("integration_s");
        return j.dump();
      };
      if (!fresh && content(it->second) != content(r))
        throw BatchMismatch(dir + ": case " + std::to_string(r.index) + " differs between folders");
    }
  }
  std::string missing;
  for (long i = 0; i < first.cases_requested; ++i) {
    auto it = all.find(i);
    if (it == all.end()) missing += (missing.empty() ? "" : ", ") + std::to_string(i);
    else m.records.push_back(it->second);
  }
  if (!missing.empty()) throw BatchMismatch("merge: cases missing from the folders: " + missing);
  // the whole-run summary: the shards' header without the shard, statistics over every case
  BatchHeader whole = first;
  whole.shard.clear();
  // a merged folder is a perturb folder: its summary is perturb's, its invocation the merge's
  m.summary = BatchSummary(Invocation{"perturb", inv.argv}, whole,
                           ComputeBatchStatistics(m.records, whole.learning_trials));
  return m;
}

}  // namespace gearilc::io
