#pragma once
// The files of a perturb output folder: the journal (cases/case_NNNNNN.json, one finished
// case each, written whole or not at all), cases.csv, and the merge of shard folders into
// the folder of the whole batch.

#include <string>
#include <vector>

#include "gearilc/experiments/batch.hpp"
#include "gearilc/io/summary_json.hpp"

namespace gearilc::io {

Json CaseToJson(const CaseRecord& r);
CaseRecord CaseFromJson(const Json& j);
std::string CasesCsv(const std::vector<CaseRecord>& records);
// one journal file: the batch key and the record
std::string JournalEntry(const std::string& key, const CaseRecord& r);

// the journal of an output folder as a CaseStore
class FolderJournal : public CaseStore {
 public:
  FolderJournal(std::string dir, std::string key);
  std::vector<CaseRecord> Load() override;
  void Save(const CaseRecord& r) override;

 private:
  std::string dir_, key_;
};

// read the journal of an output folder; throws BatchMismatch for another batch's entries
std::vector<CaseRecord> ReadJournal(const std::string& dir, const std::string& expected_key);

// shards of one batch combined: the whole-run summary and every record, by index. Throws
// BatchMismatch when the folders belong to different batches, disagree on a case, or
// leave cases missing.
struct MergedBatch {
  Json summary;
  std::vector<CaseRecord> records;
  std::string key;
};
MergedBatch MergeFolders(const std::vector<std::string>& dirs, const Invocation& inv);

}  // namespace gearilc::io
