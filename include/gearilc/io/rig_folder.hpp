#pragma once
// The files of a rig folder (gearsim rig): config.yaml (the resolved config the session
// learns with), rig.json (its identity), next_input.csv (t_s and one column per actuator on
// the learning grid: what the rig runs next), records/trial_NNNN.csv (each reported trial's
// record on the grid, as the learner read it) and trials.jsonl (one line per judged trial,
// flushed and fsynced before the next input is written, so a crash never loses a decision; a
// last line cut by a crash is dropped when the journal is read, a damaged line elsewhere
// refused). Every file but the journal is written to a temporary name, fsynced and renamed.

#include <optional>
#include <string>
#include <vector>

#include "gearilc/experiments/rig.hpp"
#include "gearilc/io/summary_json.hpp"

namespace gearilc::io {

// meshes: RigSession::meshes() (one unnamed for a single mesh, whose columns are unprefixed);
// columns: RigSession::input_columns()

// t_s and one column per input, one row per grid sample
std::string RigInputCsv(const learner::Signals& u, const std::vector<std::string>& columns, double rate_Hz);
// t_s, then per mesh [<mesh>.]dte_um[,[<mesh>.]mesh_force_kN] on the grid
std::string RigRecordCsv(const RigRecord& r, const std::vector<std::string>& meshes, double rate_Hz);

// a measured record: the columns t_s and each mesh's dte_um (its mesh_force_kN where the
// header has it; other columns are ignored, so a trace.csv of gearsim run reads), on the grid
// or resampled onto it (linear interpolation; warning says so); the record must span the
// grid. Errors are ConfigErrors at file:line:col.
RigRecord ReadRigRecord(const std::string& path, std::size_t samples, double rate_Hz,
                        const std::vector<std::string>& meshes, std::string* warning);
// one mesh: {"contact_loss_pct", "reengagements", "mesh_force_peak_kN"}; several: one such
// object per mesh, by its name; ConfigError naming what is wrong
std::vector<RigMeasures> ReadRigMeasures(const std::string& path, const std::vector<std::string>& meshes);

// one journal line: the trial, retained, the decision, its metrics (every mesh's for
// several), what was estimated, the record's file and the fingerprint of the input written
// after it
Json RigTrialJson(const RigTrial& t, const std::vector<RigMeasures>& measures, const std::vector<std::string>& meshes,
                  const std::string& record, const std::string& next_input_fnv);
// the measures a journal line was reported with (none: estimated)
std::vector<RigMeasures> RigMeasuresOf(const Json& line, const std::vector<std::string>& meshes);

// the journal's whole lines: a last line without its newline (cut by a crash) is dropped, and
// truncated away by the next append; any other line that does not parse is damage, and a
// std::runtime_error names it (nothing is changed)
std::vector<Json> ReadRigJournal(const std::string& dir);
// append one line, flushed and fsynced
void AppendRigJournal(const std::string& dir, const Json& line);
// a file written whole or not at all: a temporary name, fsync, rename, the folder fsynced
void WriteDurably(const std::string& path, const std::string& text);

}  // namespace gearilc::io
