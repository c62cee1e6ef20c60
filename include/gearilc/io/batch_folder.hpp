#pragma once
// The files of a perturb output folder: the journal (cases/case_NNNNNN.json, one finished
// case each, written whole or not at all), cases.csv, and the merge of shard folders into
// the folder of the whole batch.

#include <functional>
#include <string>
#include <vector>

#include "gearilc/experiments/batch.hpp"
#include "gearilc/io/output_stage.hpp"  // FolderLock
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

// read the journal of an output folder; throws BatchMismatch for another batch's entries. A
// corrupt or truncated entry (a kill mid-write on a file system without atomic rename, a
// full disk) is, with kSkip, reported on stderr and left out so the case is computed again;
// with kFail (merge) it is an error naming the file.
enum class Corrupt { kSkip, kFail };
std::vector<CaseRecord> ReadJournal(const std::string& dir, const std::string& expected_key,
                                    Corrupt policy = Corrupt::kSkip);
// the same journal of any record kind: DIR/SUB/{case,item}_NNNNNN.json, each {"batch": key,
// "record": ...}; check throws for a record that does not parse
std::vector<Json> ReadJsonJournal(const std::string& dir, const std::string& sub, const std::string& expected_key,
                                  Corrupt policy, const std::function<void(const Json&)>& check);
void WriteJsonJournalEntry(const std::string& dir, const std::string& sub, long index, const std::string& key,
                           const Json& record);

// a perturb folder's completion mark is its summary.json: a run removes it first
void RemoveCompletionMark(const std::string& dir);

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
