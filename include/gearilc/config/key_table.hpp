#pragma once
// The one table of config keys. Each entry is a key's YAML path, the struct member it sets
// (a binding), its unit and conversion to the member's SI unit, its range, whether it is
// required, one line of documentation and the nominal value's provenance; the default is
// the struct member's own. The reader, the resolved-YAML writer, the range checks,
// docs/config.md and docs/gearsim.schema.json all come from this table, so adding a key
// is one entry here plus the struct member.

#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "gearilc/model/invalid.hpp"

namespace gearilc {
struct Config;
}

namespace gearilc::config {

// kPath: a file the config names (a CSV table), relative to the config file's folder;
// kName: a name the config gives (a body, a mesh), letters, digits, _ and -; kSection: a
// mapping inside a list element that holds keys of top-level sections (a drivetrain mesh's
// geometry, stiffness, transmission_error and contact), read by those sections' keys
enum class Kind { kNumber, kInteger, kBoolean, kChoice, kList, kPath, kName, kSection };

// how a number in the file becomes the member: the file says mm, the member holds m
enum class Conversion { kNone, kMilli, kMicro, kDegree, kRpm, kGiga };
double ToMember(Conversion c, double file_value);
double ToFile(Conversion c, double member_value);
const char* MemberUnit(Conversion c);  // "m", "rad", "rad/s"; "" for kNone

// a member's value: numbers as double, integers and the index of an enum choice as int64,
// booleans, and the word of a choice held as a string
using Value = std::variant<double, std::int64_t, bool, std::string>;

// closed or open bounds, in the file's units
struct Range {
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  bool min_open = false, max_open = false;
  bool Contains(double v) const;
  std::string Describe() const;  // "must be positive", "must lie in (0, 1]", ...
};

struct Key {
  std::string path;          // YAML path: "contact.half_backlash_um"; list fields are "stiffness.harmonics[].order"
  Kind kind = Kind::kNumber;
  std::string unit;          // the file's unit (UDUNITS spelling, "1" for ratios), "" for words and booleans
  Conversion conversion = Conversion::kNone;
  std::string symbol;        // the paper's symbol, named in range messages
  Range range;
  std::string range_note;    // appended to a range message
  std::string sanity_note;   // the reason of an upper bound no real gear reaches (named when it is passed)
  std::string sanity_note_low;  // the reason of a lower bound no real gear goes below
  bool required = false;
  std::vector<std::string> choices;  // kChoice: the words, in the enum's order
  std::string doc;           // one line
  std::string provenance;    // where the nominal value comes from (P, D, C, A and why)
  std::vector<std::string> aliases;  // deprecated spellings of the whole path, warned once
  // the key matters only when this holds (task.speed_rpm when task.profile is constant):
  // required then, and a warning names it when it is given but does not matter
  bool (*applies)(const Config&, std::size_t element) = nullptr;
  std::string applies_when;  // "task.profile is constant", for messages and docs

  // kPath: the CSV's columns, how its rows enter the config (fill converts to the member's
  // units), the model's check of the rows, and the rows' bytes for the config hash
  std::vector<std::string> csv_columns;
  // per column, the key whose range (and sanity bounds) its values obey ("" none): a table
  // replaces those keys, so it is no looser than they are
  std::vector<std::string> csv_bounds;
  void (*fill)(Config&, std::size_t element, const std::vector<std::vector<double>>& rows) = nullptr;
  std::optional<TableProblem> (*check_rows)(const Config&, std::size_t element) = nullptr;
  std::string (*digest)(const Config&, std::size_t element) = nullptr;

  // the binding; element is the list index for list fields, 0 otherwise
  Value (*get)(const Config&, std::size_t element) = nullptr;
  void (*set)(Config&, std::size_t element, const Value&) = nullptr;
  // kList: the element count, resize, and the fields of one element
  std::size_t (*size)(const Config&) = nullptr;
  void (*resize)(Config&, std::size_t) = nullptr;
  std::vector<Key> fields;
  // kSection: the top-level section whose keys it holds ("gear" for a mesh's geometry)
  std::string section_of;

  std::string Name() const;  // the last path component
  // whether the key matters in c: its own condition, and the drivetrain's rule (with
  // drivetrain bodies the sections gear, stiffness, transmission_error, contact and load do
  // not apply; without them no drivetrain key does)
  bool Applies(const Config& c, std::size_t element) const;
  std::string AppliesWhen(const Config& c) const;  // when it would, for a message
};

// every key, in the order of the resolved YAML
const std::vector<Key>& Keys();
// the key at a path (a deprecated alias resolves to its key), or nullptr
const Key* FindKey(std::string_view path);
// a numeric key's value in a config, in the file's units; the path may index a list
// ("stiffness.harmonics[1].phase_rad"); nullopt for a path that is not a numeric key or an
// element that is not there
std::optional<double> FileValue(const Config& config, std::string_view path);
// a drivetrain mesh's key path ("drivetrain.meshes[1].geometry.module_mm", or with "[]") as
// the path of the section key it is read by ("gear.module_mm"); nullopt for any other path
std::optional<std::string> MeshSectionPath(std::string_view path);
// the other way: a section key's path ("gear.module_mm", "stiffness.mean_N_per_m") as the
// path of mesh i ("drivetrain.meshes[1].geometry.module_mm")
std::string MeshKeyPath(std::size_t mesh, std::string_view section_path);
// a key of the sections a drivetrain mesh holds (gear's geometry keys, stiffness,
// transmission_error, contact); a table path
bool IsMeshSectionKey(std::string_view table_path);

// the one key-path parser: "stiffness.harmonics[1].phase_rad" is the table path
// "stiffness.harmonics[].phase_rad" with the indices {1}; a drivetrain mesh's nested path
// "drivetrain.meshes[1].stiffness.harmonics[0].order" has {1, 0}. nullopt: an unclosed '[' or
// an index that is not a whole number
struct KeyPath {
  std::string table_path;
  std::vector<std::size_t> indices;
};
std::optional<KeyPath> ParseKeyPath(std::string_view path);
// the numeric (number or integer) key at a path with its indices, or nullptr
const Key* NumericKeyAt(std::string_view path);

}  // namespace gearilc::config
