#pragma once
// The config reader's rules for one YAML value, for the other YAML files gearsim reads (the
// targets file of gearsim calibrate): one reader, so a number, an integer or a boolean is
// accepted or refused with the same words wherever it is typed. These are thin entry points
// to the readers of config.cpp:
//   a number:   a plain scalar (not quoted, not tagged) of decimal syntax (lexical.hpp), finite
//   an integer: a plain decimal integer without a leading zero (it would read as octal), in int64
//   a boolean:  a plain true or false
// Each calls fail with the sentence of what is wrong; the caller prefixes
// `file:line:col: key.path: `. fail must throw (one that returns is followed by a ConfigError
// of the bare sentence).

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace YAML {
class Node;
}

namespace gearilc::config {

struct Key;

using ScalarFail = std::function<void(const std::string& message)>;

double ReadYamlNumber(const YAML::Node& n, const ScalarFail& fail);
std::int64_t ReadYamlInteger(const YAML::Node& n, const ScalarFail& fail);
bool ReadYamlBoolean(const YAML::Node& n, const ScalarFail& fail);

// a node as a message quotes it: 'text' (one line, at most 60 characters), a mapping, a
// sequence, nothing
std::string DescribeYamlNode(const YAML::Node& n);

// the documents of a YAML text, parsed under the config reader's memory bound (yaml-cpp can
// allocate without end on malformed text); a syntax error is a ConfigError
// `source:line:col: (syntax): ...`
std::vector<YAML::Node> ParseYamlDocuments(const std::string& text, const std::string& source);

// the nearest of the names known, by the rule of the config reader's "did you mean" (a few
// edits, or a quarter of a long name); "" when none is near
std::string NearestWord(const std::string& name, const std::vector<std::string>& known);

// a numeric key's value (in the file's units) against the key's own range, in the config
// reader's words ("c_m must be >= 0", a sanity bound with its reason); nullopt inside it
std::optional<std::string> RangeProblem(const Key& key, double file_value);

}  // namespace gearilc::config
