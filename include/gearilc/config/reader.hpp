#pragma once
// The one reader of gearsim's YAML files (the config, the targets file of gearsim calibrate),
// driven by a key table (key_table.hpp). Reading is passes: the document's shape against the
// table (unknown keys with the nearest known one, keys given twice, keys that are not plain
// words, deprecated spellings), then each key's value for its kind and syntax and range, then
// what the document's own checks relate. Every failure is one ConfigError line naming the
// file position (or the --set assignment), the key path and what is wrong:
//   configs/x.yaml:12:5: contact.half_backlash_um: b_half must be >= 0
//
// A value's rules, wherever it is typed:
//   a number:   a plain scalar (not quoted, not tagged) of decimal syntax (lexical.hpp), finite
//   an integer: a plain decimal integer without a leading zero (it would read as octal), in int64
//   a boolean:  a plain true or false
//   a choice:   one of its words; a name: letters, digits and _; a word or a path: a scalar
// yaml-cpp is a dependency of this header (the nodes being read).

#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "gearilc/config/error.hpp"
#include "gearilc/config/key_table.hpp"
#include "gearilc/model/invalid.hpp"

namespace gearilc::config {

// the shape a key table gives a document: which paths are keys, sections and lists
class Shape {
 public:
  // a key at its table path and its deprecated spellings; a list's fields are a section of
  // their own, "path[]". The keys must outlive the shape.
  void Add(const KeySpec& key);
  void AddField(const KeySpec& list, const KeySpec& field);
  const KeySpec* KeyAt(const std::string& table_path) const;  // nullptr: not a key
  bool IsSection(const std::string& table_path) const;
  // the nearest name known in a section: a few edits, or a quarter of a long name (a dropped
  // unit suffix); empty when none is near
  std::string NearestName(const std::string& section, const std::string& name) const;
  // the names known in a section, in order (an unknown key's message lists them when the
  // section is small and none is near, if the shape asks for it)
  std::vector<std::string> NamesIn(const std::string& section) const;
  bool list_names_when_none_near = false;  // the targets file's: a config's sections are large

 private:
  void AddPath(const std::string& path, const KeySpec* key);
  std::map<std::string, const KeySpec*> keys_;                     // table path (or alias) -> key
  std::set<std::string> sections_;                                  // "gear", "stiffness", "drivetrain", ...
  std::map<std::string, std::set<std::string>> children_;           // section -> names below it
};

// where a path's node came from: a file position, or a --set assignment
struct Origin {
  YAML::Mark mark = YAML::Mark::null_mark();  // null: no position (a key not in the file)
  std::string assignment;                      // non-empty: the --set text
};

// one document being read: its values by canonical path (aliases resolved), where each came
// from, and the sections present
class Reading {
 public:
  // file names the document in messages; "(dict)" (a Python dict as one line of JSON) has
  // columns that locate nothing for the user
  explicit Reading(std::string file);

  [[noreturn]] void Fail(const Origin& at, const std::string& key_path, const std::string& msg) const;
  // a failure of a key path found after reading: at the key if it was read; a key the file
  // does not have is named as such, with the value it took (took: a numeric key's value in
  // the file's units, or nullopt), at no position
  [[noreturn]] void Fail(const Invalid& bad, const std::function<std::optional<double>(const std::string&)>& took) const;

  // pass 1: the document's shape below node. section: the table path of the mapping; path:
  // its real path ("" at the top); assigned: the --set assignments by path, named as the
  // origin of what they set
  void Scan(const Shape& shape, const YAML::Node& node, const std::string& section, const std::string& path,
            const std::string& assignment = "", const std::map<std::string, std::string>& assigned = {});
  // pass 2: the value at path, for the key's kind and syntax, then a number's range (in the
  // file's units; a choice as its index); nullopt when the document does not have it
  std::optional<Value> Read(const KeySpec& key, const std::string& path) const;
  // the value for its kind and syntax only
  Value ReadValue(const KeySpec& key, const std::string& path, const YAML::Node& n) const;
  // a required key that is absent: names the outermost missing piece, at its parent
  void RequirePresent(const std::string& path, const std::string& when = "") const;

  bool Has(const std::string& path) const { return values.count(path) > 0; }
  void Remember(const std::string& path, const Origin& o) { origins_[path] = o; }
  const Origin& OriginOf(const std::string& path) const;
  // "file:line:col", or "--set text", or the file alone: a warning's place
  std::string Where(const Origin& o) const;
  // paths as the user wrote them: a drivetrain mesh's sections are read as the top-level
  // sections they hold, and shown under the mesh
  void ShowWith(std::function<std::string(const std::string&)> shown) { shown_ = std::move(shown); }
  std::string Shown(const std::string& key) const { return shown_ ? shown_(key) : key; }
  const std::string& file() const { return file_; }

  std::map<std::string, YAML::Node> values;
  std::set<std::string> sections;

 private:
  void ScanKey(const KeySpec& key, const std::string& table_child, const std::string& child,
               const Origin& key_origin, const Origin& value_origin, const YAML::Node& value, const Shape& shape,
               const std::map<std::string, std::string>& assigned);
  std::string file_;
  bool located_ = true;
  std::map<std::string, Origin> origins_;
  std::function<std::string(const std::string&)> shown_;
};

// the documents of a YAML text, parsed under a memory bound (yaml-cpp can allocate without
// end on malformed text); a syntax error is a ConfigError `source:line:col: (syntax): ...`
std::vector<YAML::Node> ParseYamlDocuments(const std::string& text, const std::string& source);
// --set key.path=value: the value (YAML) replaces or adds the node at the path; assigned
// records the assignment's text by its path
void ApplyOverride(YAML::Node root, const std::string& text, std::map<std::string, std::string>* assigned);
// a key given where it does not matter warns once per process (where: Reading::Where)
void WarnUnused(const std::string& where, const std::string& path, const std::string& when);
// a warning about a value that runs but is suspect, once per process per place and key
void WarnAt(const std::string& where, const std::string& path, const std::string& message);

// a value's rules alone, for a caller that walks its own nodes; each calls fail with the
// sentence of what is wrong (the caller prefixes `file:line:col: key.path: `). fail must
// throw (one that returns is followed by a ConfigError of the bare sentence)
using ScalarFail = std::function<void(const std::string& message)>;
double ReadYamlNumber(const YAML::Node& n, const ScalarFail& fail);
std::int64_t ReadYamlInteger(const YAML::Node& n, const ScalarFail& fail);
bool ReadYamlBoolean(const YAML::Node& n, const ScalarFail& fail);

// a node as a message quotes it: 'text' (one line, at most 60 characters), a mapping, a
// sequence, nothing
std::string DescribeYamlNode(const YAML::Node& n);
// the nearest of the names known: a few edits, or a quarter of a long name (Shape::NearestName's
// first rule, without its unit-suffix one); "" when none is near
std::string NearestWord(const std::string& name, const std::vector<std::string>& known);

}  // namespace gearilc::config
