#pragma once
// The files of a rig folder (gearsim rig): config.yaml (the resolved config the session
// learns with), rig.json (its identity), next_input.csv (t_s,u_kN on the learning grid: what
// the rig runs next), records/trial_NNNN.csv (each reported trial's record on the grid, as
// the learner read it) and trials.jsonl (one line per judged trial, flushed and fsynced
// before the next input is written, so a crash never loses a decision; a last line cut by a
// crash is dropped when the journal is read, a damaged line elsewhere refused). Every file but the journal is written to a temporary
// name, fsynced and renamed.

#include <optional>
#include <string>
#include <vector>

#include "gearilc/experiments/rig.hpp"
#include "gearilc/io/summary_json.hpp"

namespace gearilc::io {

// t_s,u_kN, one row per grid sample
std::string RigInputCsv(const std::vector<double>& u_kN, double rate_Hz);
// t_s,dte_um[,mesh_force_kN] on the grid
std::string RigRecordCsv(const RigRecord& r, double rate_Hz);

// a measured record: the columns t_s and dte_um (mesh_force_kN where the header has it), on
// the grid or resampled onto it (linear interpolation; warning says so); the record must
// span the grid. Errors are ConfigErrors at file:line:col.
RigRecord ReadRigRecord(const std::string& path, std::size_t samples, double rate_Hz, std::string* warning);
// {"contact_loss_pct", "reengagements", "mesh_force_peak_kN"}; ConfigError naming what is wrong
RigMeasures ReadRigMeasures(const std::string& path);

// one journal line: the trial, retained, the decision, its metrics, what was estimated,
// the record's file and the fingerprint of the input written after it
Json RigTrialJson(const RigTrial& t, const std::optional<RigMeasures>& measures, const std::string& record,
                  const std::string& next_input_fnv);
// the measures a journal line was reported with (none: estimated)
std::optional<RigMeasures> RigMeasuresOf(const Json& line);

// the journal's whole lines: a last line without its newline (cut by a crash) is dropped, and
// truncated away by the next append; any other line that does not parse is damage, and a
// std::runtime_error names it (nothing is changed)
std::vector<Json> ReadRigJournal(const std::string& dir);
// append one line, flushed and fsynced
void AppendRigJournal(const std::string& dir, const Json& line);
// a file written whole or not at all: a temporary name, fsync, rename, the folder fsynced
void WriteDurably(const std::string& path, const std::string& text);

}  // namespace gearilc::io
