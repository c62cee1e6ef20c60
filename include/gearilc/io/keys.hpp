#pragma once
// The config file's key table. Each entry is a key's description (config/key_table.hpp's
// KeySpec: path, unit and conversion, range, documentation, provenance) and its binding: the
// member of Config it sets. The default is the member's own. The reader, the resolved-YAML
// writer, the range checks, docs/config.md and docs/gearsim.schema.json all come from this
// table, so adding a key is one entry here plus the member in its stage's options.

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "gearilc/config/key_table.hpp"
#include "gearilc/model/invalid.hpp"

namespace gearilc {
struct Config;
struct GearParams;
}

namespace gearilc::config {

struct Key : KeySpec {
  // the key matters only when this holds (task.speed_rpm when task.profile is constant):
  // required then, and a warning names it when it is given but does not matter
  bool (*applies)(const Config&, std::size_t element) = nullptr;

  // kPath: how the CSV's rows enter the config (fill converts to the member's units), the
  // model's check of the rows, and the rows' bytes for the config hash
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
  // kList: an element the config generated (a planetary set's planet or mesh), shown in the
  // resolved YAML by what generated it (and hashed with it)
  bool (*generated)(const Config&, std::size_t element) = nullptr;
  // kSection of mesh sections (section_of "(mesh)", or a drivetrain mesh's geometry,
  // stiffness, ...): the mesh model it is read into
  const GearParams& (*mesh)(const Config&, std::size_t element) = nullptr;
  // kSection of numbers (section_of "(numbers)"): the sequence, in the member's unit (the
  // key's conversion gives the file's)
  const std::vector<double>& (*numbers)(const Config&, std::size_t element) = nullptr;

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
// a drivetrain mesh's key path ("drivetrain.meshes[1].geometry.module_mm", or with "[]"), or a
// planetary set's ("drivetrain.planetary_sets[0].sun_planet.contact.half_backlash_um"), as
// the path of the section key it is read by ("gear.module_mm"); nullopt for any other path
// (the other way is MeshKeyPath, model/drivetrain.hpp)
std::optional<std::string> MeshSectionPath(std::string_view path);
// a key of the sections a drivetrain mesh holds (gear's geometry keys, stiffness,
// transmission_error, contact); a table path
bool IsMeshSectionKey(std::string_view table_path);
// the numeric (number or integer) key at a path with its indices, or nullptr
const Key* NumericKeyAt(std::string_view path);

}  // namespace gearilc::config
