#include "train/config_io.h"

#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "core/check.h"

namespace rynn::train {

namespace fs = std::filesystem;

namespace {

std::string join(const std::string& prefix, const std::string& key) { return prefix.empty() ? key : prefix + "." + key; }

// Records the origin of every key under `node`.
void record_origins(const YAML::Node& node, const std::string& prefix, const std::string& file,
                    std::map<std::string, std::string>& origin) {
  if (!node.IsMap()) return;
  for (auto it = node.begin(); it != node.end(); ++it) {
    std::string key = join(prefix, it->first.as<std::string>());
    origin[key] = file + ":" + std::to_string(it->first.Mark().line + 1);
    record_origins(it->second, key, file, origin);
  }
}

// dst <- src, maps merged recursively, everything else replaced.
YAML::Node merge(const YAML::Node& dst, const YAML::Node& src) {
  if (!dst.IsMap() || !src.IsMap()) return YAML::Clone(src);
  YAML::Node out = YAML::Clone(dst);
  for (auto it = src.begin(); it != src.end(); ++it) {
    std::string k = it->first.as<std::string>();
    if (out[k] && out[k].IsMap() && it->second.IsMap())
      out[k] = merge(out[k], it->second);
    else
      out[k] = YAML::Clone(it->second);
  }
  return out;
}

YAML::Node parse_text(const std::string& text, const std::string& name) {
  try {
    YAML::Node n = YAML::Load(text);
    if (n.IsNull()) return YAML::Node(YAML::NodeType::Map);
    if (!n.IsMap()) throw_error(name, ": top level must be a map of sections");
    return n;
  } catch (const YAML::Exception& e) {
    throw_error(name, ":", e.mark.line + 1, ": YAML syntax error: ", e.msg);
  }
}

ConfigTree load_rec(const std::string& text, const std::string& name, const fs::path& dir, int depth) {
  if (depth > 16) throw_error(name, ": base: chain deeper than 16 (a cycle?)");
  YAML::Node n = parse_text(text, name);
  ConfigTree t;
  if (n["base"]) {
    if (!n["base"].IsScalar()) throw_error(name, ":", n["base"].Mark().line + 1, ": base: must be a file name");
    fs::path b = n["base"].as<std::string>();
    if (b.is_relative()) b = dir / b;
    std::ifstream in(b);
    if (!in) throw_error(name, ":", n["base"].Mark().line + 1, ": base: cannot open ", b.string());
    std::stringstream ss;
    ss << in.rdbuf();
    t = load_rec(ss.str(), b.string(), b.parent_path(), depth + 1);
    n.remove("base");
  } else {
    t.root = YAML::Node(YAML::NodeType::Map);
  }
  record_origins(n, "", name, t.origin);
  t.root = merge(t.root, n);
  return t;
}

void apply_override(ConfigTree& t, const std::string& ov) {
  auto eq = ov.find('=');
  if (eq == std::string::npos || eq == 0) throw_error("command line: override '", ov, "' must look like key.sub=value");
  std::string key = ov.substr(0, eq), value = ov.substr(eq + 1);
  YAML::Node v;
  try {
    v = YAML::Load(value);
  } catch (const YAML::Exception& e) {
    throw_error("command line: override ", key, ": cannot parse value '", value, "'");
  }
  std::vector<std::string> parts;
  std::stringstream ss(key);
  for (std::string p; std::getline(ss, p, '.');) parts.push_back(p);
  // Walk/create maps down to the parent, then set the leaf (yaml-cpp nodes are handles into the tree).
  std::vector<YAML::Node> chain{t.root};
  for (size_t i = 0; i + 1 < parts.size(); ++i) {
    YAML::Node cur = chain.back();
    if (cur[parts[i]] && !cur[parts[i]].IsMap())
      throw_error("command line: override ", key, ": ", parts[i], " is not a section");
    if (!cur[parts[i]]) cur[parts[i]] = YAML::Node(YAML::NodeType::Map);
    chain.push_back(cur[parts[i]]);
  }
  chain.back()[parts.back()] = v;
  t.origin[key] = "command line " + ov;
}

std::string type_error(const std::string& where, const std::string& key, const char* want, const YAML::Node& n) {
  std::string got = n.IsScalar() ? "'" + n.Scalar() + "'" : n.IsSequence() ? "a list" : n.IsMap() ? "a map" : "null";
  return where + ": " + key + ": expected " + want + ", got " + got;
}

class Reader : public ConfigVisitor {
 public:
  Reader(const YAML::Node& node, const std::string& prefix, const ConfigTree& tree)
      : node_(node), prefix_(prefix), tree_(tree) {}

  void finish() {
    if (!node_.IsMap()) return;
    for (auto it = node_.begin(); it != node_.end(); ++it) {
      std::string k = it->first.as<std::string>();
      if (!seen_.count(k)) {
        std::string known;
        for (auto& s : order_) known += (known.empty() ? "" : ", ") + s;
        throw_error(where(k), ": unknown key ", join(prefix_, k), " (known here: ", known, ")");
      }
    }
  }

  void field(const char* key, bool& v, const char*) override {
    if (auto n = get(key)) {
      try {
        v = n.as<bool>();
      } catch (const YAML::Exception&) {
        throw Error(type_error(where(key), join(prefix_, key), "true or false", n));
      }
    }
  }
  void field(const char* key, int64_t& v, const char*, Range r) override { integer(key, v, r); }
  void field(const char* key, int32_t& v, const char*, Range r) override {
    int64_t x = v;
    integer(key, x, r);
    v = (int32_t)x;
  }
  void field(const char* key, double& v, const char*, Range r) override { real(key, v, r); }
  void field(const char* key, float& v, const char*, Range r) override {
    double x = v;
    real(key, x, r);
    v = (float)x;
  }
  void field(const char* key, std::string& v, const char*) override {
    if (auto n = get(key)) {
      if (!n.IsScalar()) throw Error(type_error(where(key), join(prefix_, key), "a string", n));
      v = n.Scalar();
    }
  }
  void choice(const char* key, std::string& v, const std::vector<std::string>& choices, const char* h) override {
    field(key, v, h);
    for (auto& c : choices)
      if (c == v) return;
    std::string all;
    for (auto& c : choices) all += (all.empty() ? "" : ", ") + c;
    throw_error(where(key), ": ", join(prefix_, key), ": '", v, "' is not one of ", all);
  }
  void field(const char* key, std::vector<int64_t>& v, const char*) override {
    if (auto n = get(key)) {
      if (!n.IsSequence()) throw Error(type_error(where(key), join(prefix_, key), "a list of integers", n));
      v.clear();
      for (auto e : n) {
        try {
          v.push_back(e.as<int64_t>());
        } catch (const YAML::Exception&) {
          throw Error(type_error(where(key), join(prefix_, key), "a list of integers", e));
        }
      }
    }
  }
  void field(const char* key, std::vector<std::string>& v, const char*) override {
    if (auto n = get(key)) {
      if (!n.IsSequence()) throw Error(type_error(where(key), join(prefix_, key), "a list of strings", n));
      v.clear();
      for (auto e : n) v.push_back(e.as<std::string>());
    }
  }
  void section(const char* key, const char*, const std::function<void(ConfigVisitor&)>& body) override {
    auto n = get(key);
    if (n && !n.IsMap()) throw Error(type_error(where(key), join(prefix_, key), "a section (map)", n));
    Reader sub(n ? n : YAML::Node(YAML::NodeType::Map), join(prefix_, key), tree_);
    body(sub);
    sub.finish();
  }

 private:
  YAML::Node get(const char* key) {
    seen_.insert(key);
    order_.push_back(key);
    if (!node_.IsMap()) return YAML::Node();
    YAML::Node n = node_[key];
    if (n && n.IsNull()) return YAML::Node();
    return n;
  }
  std::string where(const std::string& key) const {
    auto it = tree_.origin.find(join(prefix_, key));
    return it == tree_.origin.end() ? "config" : it->second;
  }
  void check_range(const char* key, double x, Range r) {
    bool ok = (r.lo_open ? x > r.lo : x >= r.lo) && (r.hi_open ? x < r.hi : x <= r.hi);
    if (!ok) {
      std::ostringstream os;
      os << where(key) << ": " << join(prefix_, key) << ": " << x << " is out of range ";
      os << (r.lo_open ? "(" : "[") << r.lo << ", ";
      if (r.hi >= 1e300)
        os << "inf)";
      else
        os << r.hi << (r.hi_open ? ")" : "]");
      throw Error(os.str());
    }
  }
  void integer(const char* key, int64_t& v, Range r) {
    if (auto n = get(key)) {
      try {
        v = n.as<int64_t>();
      } catch (const YAML::Exception&) {
        throw Error(type_error(where(key), join(prefix_, key), "an integer", n));
      }
      check_range(key, (double)v, r);
    }
  }
  void real(const char* key, double& v, Range r) {
    if (auto n = get(key)) {
      try {
        v = n.as<double>();
      } catch (const YAML::Exception&) {
        throw Error(type_error(where(key), join(prefix_, key), "a number", n));
      }
      check_range(key, v, r);
    }
  }

  YAML::Node node_;
  std::string prefix_;
  const ConfigTree& tree_;
  std::set<std::string> seen_;
  std::vector<std::string> order_;
};

class Writer : public ConfigVisitor {
 public:
  explicit Writer(YAML::Emitter& e) : e_(e) {}
  void field(const char* k, bool& v, const char*) override { e_ << YAML::Key << k << YAML::Value << v; }
  void field(const char* k, int64_t& v, const char*, Range) override { e_ << YAML::Key << k << YAML::Value << v; }
  void field(const char* k, int32_t& v, const char*, Range) override { e_ << YAML::Key << k << YAML::Value << v; }
  void field(const char* k, double& v, const char*, Range) override {
    e_ << YAML::Key << k << YAML::Value << YAML::Precision(17) << v;
  }
  void field(const char* k, float& v, const char*, Range) override {
    e_ << YAML::Key << k << YAML::Value << YAML::Precision(9) << v;
  }
  void field(const char* k, std::string& v, const char*) override {
    e_ << YAML::Key << k << YAML::Value << YAML::DoubleQuoted << v;
  }
  void choice(const char* k, std::string& v, const std::vector<std::string>&, const char* h) override { field(k, v, h); }
  void field(const char* k, std::vector<int64_t>& v, const char*) override {
    e_ << YAML::Key << k << YAML::Value << YAML::Flow << v;
  }
  void field(const char* k, std::vector<std::string>& v, const char*) override {
    e_ << YAML::Key << k << YAML::Value << YAML::Flow << v;
  }
  void section(const char* k, const char*, const std::function<void(ConfigVisitor&)>& body) override {
    e_ << YAML::Key << k << YAML::Value << YAML::BeginMap;
    body(*this);
    e_ << YAML::EndMap;
  }

 private:
  YAML::Emitter& e_;
};

class Describer : public ConfigVisitor {
 public:
  std::ostringstream os;
  std::string prefix;
  template <class T>
  void line(const char* k, const char* type, const T& def, const char* help) {
    os << "  " << join(prefix, k) << " (" << type << ", default " << def << "): " << help << "\n";
  }
  void field(const char* k, bool& v, const char* h) override { line(k, "bool", v ? "true" : "false", h); }
  void field(const char* k, int64_t& v, const char* h, Range) override { line(k, "int", v, h); }
  void field(const char* k, int32_t& v, const char* h, Range) override { line(k, "int", v, h); }
  void field(const char* k, double& v, const char* h, Range) override { line(k, "number", v, h); }
  void field(const char* k, float& v, const char* h, Range) override { line(k, "number", v, h); }
  void field(const char* k, std::string& v, const char* h) override { line(k, "string", "\"" + v + "\"", h); }
  void choice(const char* k, std::string& v, const std::vector<std::string>& c, const char* h) override {
    std::string all;
    for (auto& s : c) all += (all.empty() ? "" : "|") + s;
    line(k, all.c_str(), v, h);
  }
  void field(const char* k, std::vector<int64_t>& v, const char* h) override {
    std::string s = "[";
    for (size_t i = 0; i < v.size(); ++i) s += (i ? "," : "") + std::to_string(v[i]);
    line(k, "int list", s + "]", h);
  }
  void field(const char* k, std::vector<std::string>& v, const char* h) override {
    line(k, "string list", v.size(), h);
  }
  void section(const char* k, const char* h, const std::function<void(ConfigVisitor&)>& body) override {
    os << join(prefix, k) << ": " << h << "\n";
    std::string saved = prefix;
    prefix = join(prefix, k);
    body(*this);
    prefix = saved;
  }
};

}  // namespace

ConfigTree parse_config_tree(const std::string& text, const std::string& name, const std::vector<std::string>& overrides) {
  ConfigTree t = load_rec(text, name, fs::path(name).parent_path(), 0);
  for (auto& o : overrides) apply_override(t, o);
  return t;
}

ConfigTree load_config_tree(const std::string& path, const std::vector<std::string>& overrides) {
  std::ifstream in(path);
  if (!in) throw_error(path, ": cannot open config file");
  std::stringstream ss;
  ss << in.rdbuf();
  return parse_config_tree(ss.str(), path, overrides);
}

void read_config(const ConfigTree& tree, const std::function<void(ConfigVisitor&)>& visit) {
  Reader r(tree.root, "", tree);
  visit(r);
  r.finish();
}

std::string write_config(const std::function<void(ConfigVisitor&)>& visit) {
  YAML::Emitter e;
  e << YAML::BeginMap;
  Writer w(e);
  visit(w);
  e << YAML::EndMap;
  return std::string(e.c_str()) + "\n";
}

std::set<std::string> config_keys(const std::function<void(ConfigVisitor&)>& visit) {
  struct Keys : ConfigVisitor {
    std::set<std::string> k;
    void field(const char* key, bool&, const char*) override { k.insert(key); }
    void field(const char* key, int64_t&, const char*, Range) override { k.insert(key); }
    void field(const char* key, int32_t&, const char*, Range) override { k.insert(key); }
    void field(const char* key, double&, const char*, Range) override { k.insert(key); }
    void field(const char* key, float&, const char*, Range) override { k.insert(key); }
    void field(const char* key, std::string&, const char*) override { k.insert(key); }
    void choice(const char* key, std::string&, const std::vector<std::string>&, const char*) override { k.insert(key); }
    void field(const char* key, std::vector<int64_t>&, const char*) override { k.insert(key); }
    void field(const char* key, std::vector<std::string>&, const char*) override { k.insert(key); }
    void section(const char* key, const char*, const std::function<void(ConfigVisitor&)>&) override { k.insert(key); }
  } keys;
  visit(keys);
  return keys.k;
}

std::string describe_config(const std::function<void(ConfigVisitor&)>& visit) {
  Describer d;
  visit(d);
  return d.os.str();
}

}  // namespace rynn::train
