// docs/config.md and docs/gearsim.schema.json from the key table.

#include "gearilc/io/key_docs.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>

#include "gearilc/io/config.hpp"
#include "gearilc/io/keys.hpp"
#include "gearilc/model/plausibility.hpp"

namespace gearilc::config {

namespace {

using Json = nlohmann::ordered_json;

// one paragraph per section, above its table
const std::map<std::string, std::string>& SectionIntros() {
  static const std::map<std::string, std::string> m = {
      {"gear", "The gear pair (Eq. 2): module, tooth counts, pressure angle and inertias give the base radii "
               "r_p, r_g and the equivalent mass m_eq."},
      {"stiffness", "Time-varying mesh stiffness in mechanical phase (Eq. 5-7): k_raw(phi_k) = k_m + sum_i A_i "
                    "cos(n_i phi_k + psi_i), phi_k = Z_p (theta_avg + x_rel / (r_p + r_g)), floored at k_min."},
      {"transmission_error", "The static transmission error e = e_a sin(Z_p theta_avg) (Eq. 8); its rate "
                             "enters the gap rate (Eq. 9)."},
      {"contact", "Backlash dead zone and contact law (Eq. 10-14)."},
      {"load", "The equivalent line-of-action load F_load = F_static + C_v omega + C_a omega |omega| (Eq. 3)."},
      {"drivetrain", "A drivetrain of bodies, shafts, bearings and meshes in place of the paper's pair "
                     "(docs/model.md, \"Drivetrains\"). With one, the sections gear, stiffness, transmission_error, "
                     "contact and load do not apply: each mesh holds its own geometry, stiffness, "
                     "transmission_error and contact, read by those sections' keys, and the loads are "
                     "drivetrain.loads. Names are a letter, then letters, digits and _, or such names joined by dots "
                     "(what a planetary set names its planets and meshes, ps1.sun_planet1). "
                     "`configs/examples/drivetrain_nominal.yaml` is the paper's pair spelled this way."},
      {"task", "The prescribed three-stage mean-speed task (Eq. 15): accelerate to omega_h by t_1, brake to "
               "omega_l by t_2, hold omega_l to T."},
      {"sampling", "The uniform grid on which inputs, traces and metrics live."},
      {"windows", "Evaluation windows (Sec. 3.1): metrics are taken over the mid-transient window, the input "
                  "cost C_u over the steady window."},
      {"terms", "Switches for the ablations of Table 2: each false removes one term of the model."},
      {"numerics", "How the plant is integrated: CVODE with root-finding on every switching surface, or the "
                   "fixed-step RK4 cross-check."},
      {"check", "The convergence check of --check: every trial repeated with tightened tolerances."},
      {"output", "What is written besides summary.json."},
      {"learning", "CF-ILC (Sec. 2.2, Algorithm 1): update, projections, acceptance and selection."},
      {"measurement", "The DTE feedback the learner sees: y_j = dte_um - x_bias_um (x_rel 1e6 - x_bias 1e6, as a rig reports it) plus optional noise."},
      {"perturb", "The paired Monte Carlo batch (Sec. 3.6): case i scales each factor group by "
                  "f = max(1 + sigma xi, floor), xi ~ N(0, 1) drawn from the stream (seed, i). The paper gives "
                  "no spreads, only that damping, load and resistance get wider ones."},
      {"compare", "The speed-channel PID comparators of Sec. 3.5 (gearsim compare): gains on e = -DTE in um, "
                  "output an acceleration added to a_cmd."},
  };
  return m;
}

std::string Num(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

std::string Section(const Key& k) { return k.path.substr(0, k.path.find('.')); }

// the default in the file's spelling
std::string DefaultText(const Key& k, const Config& c, std::size_t element = 0) {
  if (k.required) return k.applies ? "required when " + k.applies_when : "required";
  if (k.kind == Kind::kList) return k.size(c) ? std::to_string(k.size(c)) + " entries" : "none";
  if (k.kind == Kind::kSection && k.numbers) return "null";
  if (k.kind == Kind::kSection && k.section_of == "(mesh)") return "required";
  if (k.kind == Kind::kSection) return "that section's";
  const Value v = k.get(c, element);
  switch (k.kind) {
    case Kind::kNumber: return Num(ToFile(k.conversion, std::get<double>(v)));
    case Kind::kInteger: return std::to_string(std::get<std::int64_t>(v));
    case Kind::kBoolean: return std::get<bool>(v) ? "true" : "false";
    case Kind::kName: return std::get<std::string>(v).empty() ? "none" : "`" + std::get<std::string>(v) + "`";
    case Kind::kChoice:
      if (auto w = std::get_if<std::string>(&v)) return "`" + *w + "`";
      return "`" + k.choices.at(static_cast<std::size_t>(std::get<std::int64_t>(v))) + "`";
    default: return "";
  }
}

std::string RangeText(const Key& k) {
  if (k.kind == Kind::kBoolean) return "true, false";
  if (k.kind == Kind::kChoice) {
    std::string s;
    for (const auto& c : k.choices) s += (s.empty() ? "" : ", ") + ("`" + c + "`");
    return s;
  }
  if (k.kind == Kind::kList) return "up to " + Num(k.range.max) + " entries";
  if (k.kind == Kind::kName) return "a name: a letter, then letters, digits, _; names joined by dots";
  if (k.kind == Kind::kSection && k.numbers)
    return "null, or one number per planet, each in [" + Num(k.range.min) + ", " + Num(k.range.max) + "]";
  if (k.kind == Kind::kSection && k.section_of == "(mesh)")
    return "the sections `stiffness`, `transmission_error`, `contact` and their keys";
  if (k.kind == Kind::kSection) return "the keys of section `" + k.section_of + "`";
  if (k.kind == Kind::kPath) {
    std::string cols;
    for (const auto& c : k.csv_columns) cols += (cols.empty() ? "" : ",") + c;
    return "CSV `" + cols + "`";
  }
  const Range& r = k.range;
  const bool lo = std::isfinite(r.min), hi = std::isfinite(r.max);
  std::string s = "any finite";
  if (lo && hi) s = std::string(r.min_open ? "(" : "[") + Num(r.min) + ", " + Num(r.max) + (r.max_open ? ")" : "]");
  else if (lo) s = std::string(r.min_open ? "> " : ">= ") + Num(r.min);
  else if (hi) s = std::string(r.max_open ? "< " : "<= ") + Num(r.max);
  if (k.kind == Kind::kInteger) s = "integer " + s;
  if (!k.range_note.empty()) s += " (" + k.range_note + ")";
  if (!k.sanity_note_low.empty()) s += " (lower: " + k.sanity_note_low + ")";
  if (!k.sanity_note.empty()) s += " (upper: " + k.sanity_note + ")";
  return s;
}

std::string UnitText(const Key& k, bool member = true) {
  if (k.kind == Kind::kPath) return "file";
  if (k.kind == Kind::kName) return "name";
  if (k.kind == Kind::kSection && k.numbers) return "list of " + k.unit;
  if (k.kind == Kind::kSection) return "mapping";
  if (k.unit.empty()) return k.kind == Kind::kBoolean ? "bool" : (k.kind == Kind::kChoice ? "word" : "");
  if (k.kind == Kind::kInteger) return "count";
  std::string u = k.unit;
  if (member && k.conversion != Conversion::kNone) u += " (held in " + std::string(MemberUnit(k.conversion)) + ")";
  return u;
}

void Row(std::ostringstream& md, const Key& k, const Config& defaults, const std::string& name) {
  std::string doc = k.doc;
  if (k.applies && !k.required) doc += " (used when " + k.applies_when + ")";
  if (!k.aliases.empty()) {
    doc += ". Deprecated spelling, still read:";
    for (const auto& a : k.aliases) doc += " `" + a + "`";
  }
  md << "| `" << name << "` | " << UnitText(k) << " | " << DefaultText(k, defaults) << " | " << RangeText(k)
     << " | " << doc << " | " << k.provenance << " |\n";
}

Json SchemaOf(const Key& k, const Config& defaults) {
  Json s;
  std::string desc = k.doc;
  if (!k.unit.empty() && k.unit != "1") desc += " [" + k.unit + "]";
  if (!k.provenance.empty()) desc += " (source: " + k.provenance + ")";
  s["description"] = desc;
  switch (k.kind) {
    case Kind::kNumber:
    case Kind::kInteger:
      s["type"] = k.kind == Kind::kNumber ? "number" : "integer";
      if (std::isfinite(k.range.min)) s[k.range.min_open ? "exclusiveMinimum" : "minimum"] = k.range.min;
      if (std::isfinite(k.range.max)) s[k.range.max_open ? "exclusiveMaximum" : "maximum"] = k.range.max;
      break;
    case Kind::kBoolean: s["type"] = "boolean"; break;
    case Kind::kChoice: s["enum"] = k.choices; break;
    case Kind::kPath:
    case Kind::kWord: s["type"] = "string"; break;
    case Kind::kName:
      s["type"] = "string";
      s["pattern"] = "^[A-Za-z_][A-Za-z0-9_]*([.][A-Za-z_][A-Za-z0-9_]*)*$";
      break;
    case Kind::kSection:
      if (k.numbers) {
        s["type"] = Json::array({"array", "null"});
        s["items"] = Json{{"type", "number"}, {"minimum", k.range.min}, {"maximum", k.range.max}};
        return s;
      }
      if (k.section_of == "(mesh)") {
        s["type"] = "object";
        s["additionalProperties"] = false;
        for (const char* sec : {"stiffness", "transmission_error", "contact"})
          s["properties"][sec] = Json{{"$ref", std::string("#/properties/") + sec}};
        return s;
      }
      s["$ref"] = "#/properties/" + k.section_of;
      return s;
    case Kind::kList: {
      Json item{{"type", "object"}, {"additionalProperties", false}};
      Json props = Json::object(), req = Json::array();
      Config one = defaults;  // a field's default is that of a default element
      k.resize(one, 1);
      // a field inside a mapping of the element ("planets.count") is a property of an object
      // property; each object's required fields are its own
      std::map<std::string, Json> req_in;
      for (const auto& f : k.fields) {
        const std::string name = f.FieldName();
        Json* at = &props;
        std::string inner = name, path;
        for (auto dot = inner.find('.'); dot != std::string::npos; dot = inner.find('.')) {
          const std::string sec = inner.substr(0, dot);
          Json& sub = (*at)[sec];
          if (sub.is_null()) sub = Json{{"type", "object"}, {"additionalProperties", false}, {"properties", Json::object()}};
          path += (path.empty() ? "" : ".") + sec;
          at = &sub["properties"];
          inner = inner.substr(dot + 1);
        }
        (*at)[inner] = SchemaOf(f, one);
        if (f.required) {
          if (path.empty()) req.push_back(inner);
          else req_in[path].push_back(inner);
        }
      }
      for (auto& [path, names] : req_in) {
        Json* obj = &props;
        std::string rest = path;
        Json* target = nullptr;
        while (true) {
          const auto dot = rest.find('.');
          target = &(*obj)[rest.substr(0, dot)];
          if (dot == std::string::npos) break;
          obj = &(*target)["properties"];
          rest = rest.substr(dot + 1);
        }
        (*target)["required"] = names;
        if (path.find('.') == std::string::npos && std::find(req.begin(), req.end(), path) == req.end()) req.push_back(path);
      }
      item["properties"] = props;
      if (!req.empty()) item["required"] = req;
      s["type"] = "array";
      s["maxItems"] = k.range.max;
      s["items"] = item;
      return s;
    }
  }
  if (!k.required && k.kind != Kind::kList) {
    const Value v = k.get(defaults, 0);
    if (k.kind == Kind::kNumber) s["default"] = ToFile(k.conversion, std::get<double>(v));
    if (k.kind == Kind::kInteger) s["default"] = std::get<std::int64_t>(v);
    if (k.kind == Kind::kBoolean) s["default"] = std::get<bool>(v);
    if (k.kind == Kind::kPath || k.kind == Kind::kName) s["default"] = std::get<std::string>(v);
    if (k.kind == Kind::kChoice)
      s["default"] = std::holds_alternative<std::string>(v)
                         ? std::get<std::string>(v)
                         : k.choices.at(static_cast<std::size_t>(std::get<std::int64_t>(v)));
  }
  return s;
}

}  // namespace

// defaults, with one default element in every list (the default of a list's field)
Config WithElements() {
  Config c;
  for (const auto& k : Keys())
    if (k.kind == Kind::kList) k.resize(c, 1);
  return c;
}

std::string KeysMarkdown() {
  const Config defaults, elements = WithElements();
  std::ostringstream md;
  md << "# gearsim config reference\n\n"
     << "<!-- generated by `gearsim keys --markdown` from the key table (src/io/keys.cpp); "
        "do not edit: a test fails when this page is stale -->\n\n"
     << "A config is one YAML document of the sections below; `configs/nominal.yaml` is the paper's gear "
        "pair and task. Every key is checked for its type and range as it is read, and an error names the "
        "file, line and column, the key path and what is wrong (`file:line:col: key.path: message`). Any key "
        "can be overridden on the command line with `--set key.path=value` (repeatable; the value is YAML). "
        "Numbers are plain decimals (no quotes, no octal); the unit of a key is part of its name. An editor "
        "with a YAML language server can check a config against `docs/gearsim.schema.json`: put "
        "`# yaml-language-server: $schema=../docs/gearsim.schema.json` on its first line.\n\n"
     << "Source letters: P = stated in the paper, D = derived from the paper's numbers, C = calibrated so "
        "the uncontrolled rows of the paper's Table 2 are reproduced, A = assumed (with the reason).\n";
  std::string current;
  for (const auto& k : Keys()) {
    const std::string sec = Section(k);
    if (sec != current) {
      current = sec;
      md << "\n## `" << sec << "`\n\n";
      auto it = SectionIntros().find(sec);
      if (it != SectionIntros().end()) md << it->second << "\n\n";
      md << "| key | unit | default | allowed | meaning | source |\n|---|---|---|---|---|---|\n";
    }
    Row(md, k, defaults, sec == k.path ? k.path : k.path.substr(sec.size() + 1));  // a top-level list: itself
    if (k.kind == Kind::kList) {
      for (const auto& f : k.fields) Row(md, f, elements, k.Name() + "[]." + f.FieldName());
    }
  }
  // the plausibility checks every command runs after loading (model/plausibility.hpp)
  md << "\n## Plausibility checks\n\n"
     << "After a config loads, every command prints the derived quantities (`derived: f_n ..., damping ratio ..., "
        "static deflection ... against the half backlash, mesh frequency ... Hz`; not `gearsim config`, whose "
        "output is the config) "
        "and warns on stderr where they are implausible for a gear pair, naming the key and the likely cause. "
        "The values still run (the ranges above are what is refused); `--strict` makes each warning an error "
        "(exit 2).\n\n"
     << "| check | key named | warns when | why |\n|---|---|---|---|\n";
  for (const auto& r : PlausibilityRules())
    md << "| " << r.name << " | `" << r.key << "` | " << r.threshold << " | " << r.reason << " |\n";
  return md.str();
}

std::string KeysJsonSchema() {
  const Config defaults;
  Json root{{"$schema", "http://json-schema.org/draft-07/schema#"},
            {"$id", "https://gearsim.invalid/gearsim.schema.json"},
            {"title", "gearsim config"},
            {"description", "A gearsim config (generated from the key table; see docs/config.md)."},
            {"type", "object"},
            {"additionalProperties", false}};
  Json props = Json::object();
  std::map<std::string, std::vector<std::string>> required;
  for (const auto& k : Keys()) {
    auto add = [&](const std::string& path, Json schema, bool req) {
      if (path.find('.') == std::string::npos) {  // a top-level list (actuators)
        props[path] = std::move(schema);
        return;
      }
      const std::string sec = path.substr(0, path.find('.'));
      const std::string name = path.substr(sec.size() + 1);
      if (!props.contains(sec))
        props[sec] = Json{{"type", "object"}, {"additionalProperties", false}, {"properties", Json::object()}};
      auto it = SectionIntros().find(sec);
      if (it != SectionIntros().end()) props[sec]["description"] = it->second;
      props[sec]["properties"][name] = std::move(schema);
      if (req) required[sec].push_back(name);
    };
    add(k.path, SchemaOf(k, defaults), k.required);
    for (const auto& a : k.aliases) {
      Json s = SchemaOf(k, defaults);
      s["description"] = "deprecated: write " + k.path + ". " + s["description"].get<std::string>();
      s["deprecated"] = true;
      add(a, std::move(s), false);
    }
  }
  Json req_top = Json::array();
  for (auto& [sec, names] : required) {
    props[sec]["required"] = names;
    req_top.push_back(sec);
  }
  root["properties"] = props;
  root["required"] = req_top;
  return root.dump(2) + "\n";
}

std::string KeysText() {
  const Config defaults, elements = WithElements();
  std::ostringstream os;
  char buf[512];
  std::snprintf(buf, sizeof buf, "%-42s %-14s %-14s %s\n", "key", "unit", "default", "allowed");
  os << buf;
  auto line = [&](const Key& k, const std::string& path, const Config& c) {
    std::snprintf(buf, sizeof buf, "%-42s %-14s %-14s %s\n", path.c_str(), UnitText(k, false).c_str(),
                  DefaultText(k, c).c_str(), RangeText(k).c_str());
    os << buf;
  };
  for (const auto& k : Keys()) {
    line(k, k.path, defaults);
    for (const auto& f : k.fields) line(f, f.path, elements);
  }
  return os.str();
}

}  // namespace gearilc::config
