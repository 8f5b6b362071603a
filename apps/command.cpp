#include "apps/command.h"

#include <algorithm>
#include <sstream>

#include "core/check.h"

namespace rynn::app {

std::map<std::string, Command>& registry() {
  static std::map<std::string, Command> r;
  return r;
}

Registrar::Registrar(Command c) { registry()[c.name] = std::move(c); }

Args::Args(const std::string& cmd, const std::vector<std::string>& argv, const std::vector<std::string>& known,
           const std::vector<std::string>& switches)
    : cmd_(cmd) {
  auto in = [](const std::vector<std::string>& v, const std::string& s) {
    return std::find(v.begin(), v.end(), s) != v.end();
  };
  for (size_t i = 0; i < argv.size(); ++i) {
    const std::string& a = argv[i];
    if (a.rfind("--", 0) != 0 || a == "--") {
      pos_.push_back(a);
      continue;
    }
    std::string key = a, val;
    bool has_val = false;
    if (auto eq = a.find('='); eq != std::string::npos) {
      key = a.substr(0, eq);
      val = a.substr(eq + 1);
      has_val = true;
    }
    if (in(switches, key)) {
      if (has_val) throw_error("rynn ", cmd_, ": ", key, " takes no value");
      kv_[key] = "1";
    } else if (in(known, key)) {
      if (!has_val) {
        if (i + 1 >= argv.size()) throw_error("rynn ", cmd_, ": ", key, " needs a value");
        val = argv[++i];
      }
      kv_[key] = val;
    } else {
      throw_error("rynn ", cmd_, ": unknown option ", key, " (see rynn ", cmd_, " --help)");
    }
  }
}

bool Args::has(const std::string& f) const { return kv_.count(f) > 0; }

std::string Args::get(const std::string& f, const std::string& def) const {
  auto it = kv_.find(f);
  return it == kv_.end() ? def : it->second;
}

std::string Args::require(const std::string& f) const {
  auto it = kv_.find(f);
  if (it == kv_.end()) throw_error("rynn ", cmd_, ": missing required option ", f);
  return it->second;
}

long Args::get_int(const std::string& f, long def) const {
  auto it = kv_.find(f);
  if (it == kv_.end()) return def;
  try {
    size_t n = 0;
    long v = std::stol(it->second, &n);
    if (n != it->second.size()) throw std::invalid_argument("");
    return v;
  } catch (const std::exception&) {
    throw_error("rynn ", cmd_, ": ", f, " expects an integer, got '", it->second, "'");
  }
}

std::vector<long> Args::get_int_list(const std::string& f) const {
  std::vector<long> out;
  auto it = kv_.find(f);
  if (it == kv_.end()) return out;
  std::stringstream ss(it->second);
  std::string item;
  while (std::getline(ss, item, ',')) {
    size_t n = 0;
    long v = 0;
    try {
      v = std::stol(item, &n);
    } catch (const std::exception&) {
      n = 0;
    }
    if (item.empty() || n != item.size())
      throw_error("rynn ", cmd_, ": ", f, ": '", item, "' is not an integer (expected a list like 0,3)");
    out.push_back(v);
  }
  return out;
}

std::vector<long> Args::get_int_list(const std::string& f, long lo, long hi, const std::string& range) const {
  std::vector<long> out = get_int_list(f);
  for (long v : out)
    if (v < lo || v > hi) throw_error("rynn ", cmd_, ": ", f, ": ", range, " ", lo, "..", hi, ", got ", v);
  return out;
}

double Args::get_double(const std::string& f, double def) const {
  auto it = kv_.find(f);
  if (it == kv_.end()) return def;
  try {
    size_t n = 0;
    double v = std::stod(it->second, &n);
    if (n != it->second.size()) throw std::invalid_argument("");
    return v;
  } catch (const std::exception&) {
    throw_error("rynn ", cmd_, ": ", f, " expects a number, got '", it->second, "'");
  }
}

}  // namespace rynn::app
