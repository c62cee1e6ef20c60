// The reader on a key table of its own (no gearsim table): a document's shape, its values
// by kind and range, positions in every message, deprecated spellings, lists, --set.

#include <catch2/catch.hpp>

#include <string>
#include <vector>

#include "gearilc/config/reader.hpp"

using namespace gearilc;
using namespace gearilc::config;

namespace {

// a small table: a number with a range and an alias, an integer, a choice, a list of words
struct Table {
  KeySpec rate, count, mode, items, item_name, item_weight;
  Shape shape;
  Table() {
    rate.path = "sampling.rate_Hz";
    rate.range = Range{0, 1e6, true, false};
    rate.symbol = "f_s";
    rate.aliases = {"sampling.rate"};
    count.path = "sampling.count";
    count.kind = Kind::kInteger;
    count.range = Range{1, 10};
    mode.path = "mode";
    mode.kind = Kind::kChoice;
    mode.choices = {"fast", "slow"};
    items.path = "items";
    items.kind = Kind::kList;
    item_name.path = "items[].name";
    item_name.kind = Kind::kWord;
    item_weight.path = "items[].weight";
    item_weight.range = Range{0, 1};
    for (const KeySpec* k : {&rate, &count, &mode, &items}) shape.Add(*k);
    shape.AddField(items, item_name);
    shape.AddField(items, item_weight);
  }
};

// the one-line message a document fails with ("" when it reads)
std::string ErrorOf(const std::string& text, const std::vector<std::string>& sets = {}) {
  const Table t;
  try {
    Reading r("d.yaml");
    YAML::Node root = ParseYamlDocuments(text, "d.yaml").at(0);
    std::map<std::string, std::string> assigned;
    for (const auto& s : sets) ApplyOverride(root, s, &assigned);
    r.Scan(t.shape, root, "", "", "", assigned);
    for (const KeySpec* k : {&t.rate, &t.count, &t.mode}) (void)r.Read(*k, k->path);
    for (std::size_t i = 0; r.Has("items") && i < r.values.at("items").size(); ++i) {
      (void)r.Read(t.item_name, "items[" + std::to_string(i) + "].name");
      (void)r.Read(t.item_weight, "items[" + std::to_string(i) + "].weight");
    }
    r.RequirePresent("sampling.rate_Hz");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("reader: a document's values by kind, in the file's units, choices as their index", "[reader]") {
  const Table t;
  Reading r("d.yaml");
  r.Scan(t.shape, ParseYamlDocuments("sampling: {rate_Hz: 2500, count: 3}\nmode: slow\nitems:\n  - {name: \"a.b[1]\", weight: 0.5}\n",
                                     "d.yaml")
                      .at(0),
         "", "");
  CHECK(std::get<double>(*r.Read(t.rate, "sampling.rate_Hz")) == 2500.0);
  CHECK(std::get<std::int64_t>(*r.Read(t.count, "sampling.count")) == 3);
  CHECK(std::get<std::int64_t>(*r.Read(t.mode, "mode")) == 1);
  CHECK(std::get<std::string>(*r.Read(t.item_name, "items[0].name")) == "a.b[1]");
  CHECK(std::get<double>(*r.Read(t.item_weight, "items[0].weight")) == 0.5);
  CHECK_FALSE(r.Read(t.item_weight, "items[1].weight"));  // not in the document
  CHECK(r.OriginOf("items[0].weight").mark.line == 3);
  CHECK(r.Where(r.OriginOf("mode")) == "d.yaml:2:7");
}

TEST_CASE("reader: every failure is one line at the node's position", "[reader]") {
  CHECK(ErrorOf("sampling: {rate_Hz: 0}\n") == "d.yaml:1:21: sampling.rate_Hz: f_s must lie in (0, 1000000]");
  CHECK(ErrorOf("sampling: {rate_Hz: '10'}\n") ==
        "d.yaml:1:21: sampling.rate_Hz: expected a number, got the string '10' (quoted or tagged)");
  CHECK(ErrorOf("sampling: {rate_Hz: 1, count: 011}\n") ==
        "d.yaml:1:31: sampling.count: expected a decimal integer, got '011' (a leading zero would read as octal)");
  CHECK(ErrorOf("sampling: {rate_Hz: 1, count: 11}\n") == "d.yaml:1:31: sampling.count: must lie in [1, 10]");
  CHECK(ErrorOf("sampling: {rate_Hz: 1}\nmode: quick\n") == "d.yaml:2:7: mode: expected one of fast, slow, got 'quick'");
  CHECK(ErrorOf("sampling: {rate_Hz: 1}\nitems: [{name: x, weight: 2}]\n") ==
        "d.yaml:2:27: items[0].weight: must lie in [0, 1]");
  CHECK(ErrorOf("sampling: {rate_Hz: 1}\nitems: [{name: [x]}]\n") == "d.yaml:2:16: items[0].name: expected a word, got a sequence");
}

TEST_CASE("reader: the shape: unknown keys with the nearest, keys given twice, lists, sections", "[reader]") {
  CHECK(ErrorOf("sampling: {rate_hz: 1}\n") == "d.yaml:1:12: sampling.rate_hz: unknown key (did you mean 'rate_Hz'?)");
  CHECK(ErrorOf("sampling: {rate_Hz: 1}\nmod: fast\n") == "d.yaml:2:1: mod: unknown key (did you mean 'mode'?)");
  CHECK(ErrorOf("sampling: {rate_Hz: 1}\nzzzzzz: 1\n") == "d.yaml:2:1: zzzzzz: unknown key");
  CHECK(ErrorOf("sampling:\n  rate_Hz: 1\n  rate_Hz: 2\n") == "d.yaml:3:3: sampling.rate_Hz: given twice (first at line 2)");
  CHECK(ErrorOf("sampling: 3\n") == "d.yaml:1:11: sampling: expected a mapping, got '3'");
  CHECK(ErrorOf("sampling: {rate_Hz: 1}\nitems: {name: x}\n") == "d.yaml:2:8: items: expected a sequence, got a mapping");
  CHECK(ErrorOf("sampling: {rate_Hz: 1}\nitems: [{nam: x}]\n") == "d.yaml:2:10: items[0].nam: unknown key (did you mean 'name'?)");
  // a required key names the outermost piece missing, at no position when it is the top
  CHECK(ErrorOf("mode: fast\n") == "d.yaml: sampling: missing required key");
  CHECK(ErrorOf("sampling: {count: 2}\n") == "d.yaml:1:11: sampling.rate_Hz: missing required key");
}

TEST_CASE("reader: a deprecated spelling reads as its key, and both spellings are one key", "[reader]") {
  CHECK(ErrorOf("sampling: {rate: 5}\n").empty());
  CHECK(ErrorOf("sampling: {rate: 5, rate_Hz: 5}\n").rfind("d.yaml:1:21: sampling.rate_Hz: given twice", 0) == 0);
}

TEST_CASE("reader: --set replaces or adds a node, and its failures name the assignment", "[reader]") {
  CHECK(ErrorOf("sampling: {rate_Hz: 1}\n", {"sampling.count=4"}).empty());
  CHECK(ErrorOf("sampling: {rate_Hz: 1}\n", {"sampling.count=40"}) == "--set sampling.count=40: must lie in [1, 10]");
  CHECK(ErrorOf("sampling: {rate_Hz: 1}\nitems: [{name: x}]\n", {"items[0].weight=3"}) ==
        "--set items[0].weight=3: must lie in [0, 1]");
  CHECK(ErrorOf("sampling: {rate_Hz: 1}\n", {"items[2].weight=0.5"}) ==
        "--set items[2].weight=0.5: there is no element 2 to set");
  CHECK(ErrorOf("sampling: {rate_Hz: 1}\n", {"sampling.count"}) == "--set sampling.count: expected key.path=value");
}

TEST_CASE("reader: a later check's failure points at the key, or names the value it took", "[reader]") {
  const Table t;
  Reading r("d.yaml");
  r.Scan(t.shape, ParseYamlDocuments("sampling: {rate_Hz: 5}\n", "d.yaml").at(0), "", "");
  auto took = [](const std::string& path) -> std::optional<double> {
    return path == "sampling.count" ? std::optional<double>(1.0) : std::nullopt;
  };
  try {
    r.Fail(Invalid{"sampling.rate_Hz", "too slow for the task"}, took);
  } catch (const ConfigError& e) {
    CHECK(std::string(e.what()) == "d.yaml:1:21: sampling.rate_Hz: too slow for the task");
  }
  try {
    r.Fail(Invalid{"sampling.count", "too few"}, took);
  } catch (const ConfigError& e) {
    CHECK(std::string(e.what()) == "d.yaml: sampling.count (not in the file; it took 1): too few");
  }
  // paths shown as the user wrote them (a drivetrain mesh's sections)
  r.ShowWith([](const std::string& k) { return "outer." + k; });
  CHECK_THROWS_WITH(r.Fail(Origin{}, "mode", "x"), "d.yaml: outer.mode: x");
}

TEST_CASE("reader: the value rules alone, for a caller's own nodes", "[reader]") {
  auto fail = [](const std::string& m) { throw ConfigError(m); };
  CHECK(ReadYamlNumber(YAML::Load("2.5e3"), fail) == 2500.0);
  CHECK_THROWS_WITH(ReadYamlNumber(YAML::Load("'2'"), fail), "expected a number, got the string '2' (quoted or tagged)");
  CHECK_THROWS_WITH(ReadYamlNumber(YAML::Load(".inf"), fail), Catch::Contains("expected a number"));
  CHECK(ReadYamlInteger(YAML::Load("-12"), fail) == -12);
  CHECK(ReadYamlBoolean(YAML::Load("true"), fail));
  CHECK_THROWS_WITH(ReadYamlBoolean(YAML::Load("yes please"), fail), "expected true or false, got 'yes please'");
  CHECK(NearestWord("wieght", {"weight", "value"}) == "weight");
  CHECK(NearestWord("qqqqqq", {"weight", "value"}).empty());
}
