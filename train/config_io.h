#pragma once
// YAML <-> config structs, in one place (STYLE.md 5). A config struct lists its fields once, in a
// `visit(ConfigVisitor&)` function, with its defaults written in the struct; the same list reads YAML
// (unknown keys, wrong types and out-of-range values are errors naming the file, line and key), writes the
// resolved config back to YAML, and documents it (`rynn train --help-config`).
//
// Files may inherit: `base: other.yaml` (relative to the file) is loaded first and deep-merged under the file.
// Overrides `key.sub=value` from the command line are applied last, parsed as YAML scalars or flow sequences.
#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <functional>
#include <map>
#include <set>
#include <string>
#include <vector>

namespace rynn::train {

struct Range {
  double lo = -1e300, hi = 1e300;
  bool lo_open = false;  // lo excluded
  bool hi_open = false;  // hi excluded
};
inline Range positive() { return {0.0, 1e300, true}; }
inline Range non_negative() { return {0.0, 1e300, false}; }
inline Range unit_interval() { return {0.0, 1.0, false}; }
inline Range at_least(double lo) { return {lo, 1e300, false}; }
inline Range fraction_below_one() { return {0.0, 1.0, false, true}; }  // [0, 1)

class ConfigVisitor {
 public:
  virtual ~ConfigVisitor() = default;
  virtual void field(const char* key, bool& v, const char* help) = 0;
  virtual void field(const char* key, int64_t& v, const char* help, Range r = {}) = 0;
  virtual void field(const char* key, int32_t& v, const char* help, Range r = {}) = 0;
  virtual void field(const char* key, double& v, const char* help, Range r = {}) = 0;
  virtual void field(const char* key, float& v, const char* help, Range r = {}) = 0;
  virtual void field(const char* key, std::string& v, const char* help) = 0;
  // A string restricted to a set of choices.
  virtual void choice(const char* key, std::string& v, const std::vector<std::string>& choices, const char* help) = 0;
  virtual void field(const char* key, std::vector<int64_t>& v, const char* help) = 0;
  virtual void field(const char* key, std::vector<std::string>& v, const char* help) = 0;
  // A nested map.
  virtual void section(const char* key, const char* help, const std::function<void(ConfigVisitor&)>& body) = 0;
};

// A merged YAML tree and where each key came from ("a.b" -> "configs/x.yaml:12" or "command line a.b=3").
struct ConfigTree {
  YAML::Node root;
  std::map<std::string, std::string> origin;
};

// Loads `path` (following `base:`), applies `overrides` ("a.b=value"). Errors (rynn::Error) name file and line.
ConfigTree load_config_tree(const std::string& path, const std::vector<std::string>& overrides = {});
// The same from YAML text (tests, configs saved in checkpoints); `name` stands in for the file name.
ConfigTree parse_config_tree(const std::string& text, const std::string& name,
                             const std::vector<std::string>& overrides = {});

// Reads `tree` into a struct through its visit function; unknown keys, wrong types and out-of-range values
// are rynn::Error "file:line: key: problem".
void read_config(const ConfigTree& tree, const std::function<void(ConfigVisitor&)>& visit);

// The resolved config as YAML text (every field, defaults included).
std::string write_config(const std::function<void(ConfigVisitor&)>& visit);

// The keys a visit function names at its top level (a section counts as one key).
std::set<std::string> config_keys(const std::function<void(ConfigVisitor&)>& visit);

// Human-readable reference of every key: "section.key (type, default): help".
std::string describe_config(const std::function<void(ConfigVisitor&)>& visit);

}  // namespace rynn::train
