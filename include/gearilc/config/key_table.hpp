#pragma once
// The vocabulary of a key table: what a key of a YAML file is (its path, kind, unit and the
// conversion to its member's unit, its range, documentation and provenance), and key paths
// with list indices. A file gearsim reads is described by a table of these and read by the
// one reader (reader.hpp); the config file's own table, bound to its members, is
// io/keys.hpp, and the targets file of gearsim calibrate has one too (io/targets.cpp).
// Nothing here knows a stage.

#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

namespace gearilc::config {

// kPath: a file the document names (a CSV table), relative to the document's folder;
// kName: a name the document gives (a body, a mesh), letters, digits, _ and -; kWord: any
// plain word (a key path, a metric's name); kSection: a mapping inside a list element that
// holds keys of top-level sections (a drivetrain mesh's geometry, stiffness,
// transmission_error and contact), read by those sections' keys
enum class Kind { kNumber, kInteger, kBoolean, kChoice, kList, kPath, kName, kSection, kWord };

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

// a key as the reader, the docs and the range checks see it (no binding)
struct KeySpec {
  std::string path;          // YAML path: "contact.half_backlash_um"; list fields are "stiffness.harmonics[].order"
  Kind kind = Kind::kNumber;
  std::string unit;          // the file's unit (UDUNITS spelling, "1" for ratios), "" for words and booleans
  Conversion conversion = Conversion::kNone;
  std::string symbol;        // the paper's symbol, named in range messages
  Range range;               // a number's; a list's entry count
  std::string range_note;    // appended to a range message
  std::string sanity_note;   // the reason of an upper bound no real gear reaches (named when it is passed)
  std::string sanity_note_low;  // the reason of a lower bound no real gear goes below
  bool required = false;
  std::vector<std::string> choices;  // kChoice: the words, in the enum's order
  std::string doc;           // one line
  std::string provenance;    // where the nominal value comes from (P, D, C, A and why)
  std::vector<std::string> aliases;  // deprecated spellings of the whole path, warned once
  std::string applies_when;  // "task.profile is constant": when a conditional key matters, for messages and docs
  // kPath: the CSV's columns; per column, the key whose range (and sanity bounds) its values
  // obey ("" none): a table replaces those keys, so it is no looser than they are
  std::vector<std::string> csv_columns;
  std::vector<std::string> csv_bounds;
  // kSection: the top-level section whose keys it holds ("gear" for a mesh's geometry)
  std::string section_of;

  std::string Name() const;  // the last path component
  // a list field's path inside its element ("planets.count" of
  // "drivetrain.planetary_sets[].planets.count"); other keys: Name()
  std::string FieldName() const;
  bool Ranged() const { return kind == Kind::kNumber || kind == Kind::kInteger; }
};

// a range failure's sentence, for the side that failed: "b_half must be >= 0", or past a
// sanity bound "b_half must be <= 10000 (a sanity bound: ...)"
std::string RangeMessage(const KeySpec& key, double file_value);
// a numeric key's value (in the file's units) against the key's own range, in those words;
// nullopt inside it (or for a key that is not numeric)
std::optional<std::string> RangeProblem(const KeySpec& key, double file_value);

// the one key-path parser: "stiffness.harmonics[1].phase_rad" is the table path
// "stiffness.harmonics[].phase_rad" with the indices {1}; a drivetrain mesh's nested path
// "drivetrain.meshes[1].stiffness.harmonics[0].order" has {1, 0}. nullopt: an unclosed '[' or
// an index that is not a whole number
struct KeyPath {
  std::string table_path;
  std::vector<std::size_t> indices;
};
std::optional<KeyPath> ParseKeyPath(std::string_view path);

}  // namespace gearilc::config
