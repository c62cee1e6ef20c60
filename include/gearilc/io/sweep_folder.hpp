#pragma once
// The files of a sweep output folder: the journal (items/item_NNNNNN.json, one finished item
// each: a point, or a continuation branch), sweep.csv (one row per point), summary.json, and
// the merge of shard folders into the folder of the whole sweep.

#include <string>
#include <vector>

#include "gearilc/experiments/engine.hpp"
#include "gearilc/experiments/sweep.hpp"
#include "gearilc/io/summary_json.hpp"

namespace gearilc::io {

Json SweepItemToJson(const SweepItem& item);
SweepItem SweepItemFromJson(const Json& j);
Json SweepSpecToJson(const SweepSpec& spec);
SweepSpec SweepSpecFromJson(const Json& j);
Json DesignToJson(const SensitivityDesign& d);
SensitivityDesign DesignFromJson(const Json& j);

// the identity every stored item must match: the config hash, the spec and the version
std::string SweepKey(const std::string& config_hash, const SweepSpec& spec, const std::string& version);

// the points of the items in output order: by item, then in the order each branch ran
std::vector<SweepPoint> PointsOf(const std::vector<SweepItem>& items);
std::string SweepCsv(const SweepSpec& spec, const std::vector<SweepPoint>& points);

// the summary: the config's header, the sweep's spec and shard, and every point
Json SweepSummary(const Json& header, const SweepSpec& spec, const std::string& shard,
                  const std::vector<SweepPoint>& points, double wall_s);

class SweepJournal : public ItemStore<SweepItem> {
 public:
  SweepJournal(std::string dir, std::string key);
  std::vector<SweepItem> Load() override;
  void Save(const SweepItem& item) override;

 private:
  std::string dir_, key_;
};

// shards of one sweep combined (BatchMismatch when they are not one sweep or leave items out)
struct MergedSweep {
  Json summary;
  std::string csv;
  std::string key;
  std::vector<SweepItem> items;
};
MergedSweep MergeSweepFolders(const std::vector<std::string>& dirs, const Invocation& inv);
// whether a folder's summary is a sweep's (or a sensitivity study's, which is a sweep over
// its design's rows)
bool IsSweepFolder(const std::string& dir);

}  // namespace gearilc::io
