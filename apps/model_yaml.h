#pragma once
// YAML -> model config structs for the `model info` and `bench infer` commands (schema: docs/model.md).
// Reads model:, sequence:, vq:, data.image_size and train.batch; unknown keys under model: are errors (the known
// ones are train::ModelConfig's, from its visit function, and this schema's own).
// Defaults are those of train/run_config.h (the small tier) where that file has the key. The file may inherit
// (`base: other.yaml`) and take `key.sub=value` overrides, as `rynn train` does (train/config_io.h).
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "core/check.h"
#include "nn/action_head.h"
#include "nn/decoder_config.h"
#include "nn/vq/vqgan_config.h"
#include "train/config_io.h"
#include "train/run_config.h"

namespace rynn::app {

namespace fs = std::filesystem;

struct Reader {
  std::string file;
  YAML::Node root;
  std::map<std::string, std::string> origin;  // "section.key" -> "file:line" or "command line ..." (ConfigTree)
  std::string where(const std::string& section, const std::string& key) const {
    auto it = origin.find(section + "." + key);
    return it == origin.end() ? file : it->second;
  }
  // Every key of `section` must be in `known` (others are errors naming the file and key).
  void check_keys(const char* section, const std::set<std::string>& known) const {
    YAML::Node s = root[section];
    if (!s) return;
    if (!s.IsMap()) rynn::throw_error(file, ": ", section, ": must be a map");
    for (auto it = s.begin(); it != s.end(); ++it) {
      std::string k = it->first.as<std::string>();
      if (!known.count(k))
        rynn::throw_error(where(section, k), ": ", section, ".", k, ": unknown key (docs/model.md)");
    }
  }
  template <class T>
  T get(const char* section, const char* key, T def) const {
    YAML::Node s = root[section];
    if (!s || !s[key]) return def;
    try {
      return s[key].as<T>();
    } catch (const YAML::Exception&) {
      rynn::throw_error(where(section, key), ": ", section, ".", key, ": wrong type");
    }
  }
  // model.<key> must be one of `choices`; the error names the file (line) and lists them.
  void check_choice(const char* key, const std::string& v, const std::vector<std::string>& choices) const {
    if (std::find(choices.begin(), choices.end(), v) != choices.end()) return;
    std::string list;
    for (const auto& c : choices) list += (list.empty() ? "" : ", ") + c;
    rynn::throw_error(where("model", key), ": model.", key, ": one of ", list, ", got '", v, "'");
  }
  int64_t pos(const char* section, const char* key, int64_t def) const {
    int64_t v = get<int64_t>(section, key, def);
    if (v <= 0) rynn::throw_error(where(section, key), ": ", section, ".", key, ": must be > 0, got ", v);
    return v;
  }
};

// Everything `model info` and `bench infer` need from a config.
struct ModelSpec {
  rynn::nn::DecoderConfig d;
  rynn::nn::ActionHeadConfig h;
  bool use_head = true;
  rynn::nn::vq::VqGanConfig v;
  int64_t grid = 0, image = 0, cams = 2, M = 2, K = 5, D = 7, S = 8, vla = 0, wm = 0, T = 0, B = 8;
  int64_t text = 24, wm_text = 16, pb = 4, ab = 4;
  bool state = true;
  std::string head_context = "prefix";  // model.head_context: prefix | act_start (+ the first action start token)
  std::string vocab_source;  // where d.vocab came from (read_model_spec)
};

inline ModelSpec read_model_spec(const std::string& file, const std::vector<std::string>& overrides = {}) {
  rynn::train::ConfigTree tree = rynn::train::load_config_tree(file, overrides);  // base: chain, then overrides
  Reader r{file, tree.root, tree.origin};
  ModelSpec m;
  auto& d = m.d;
  auto& h = m.h;
  auto& v = m.v;
  // Every key `rynn train` reads (so a run's config.yaml is always accepted), plus the schema's own.
  rynn::train::ModelConfig run_model;
  std::set<std::string> known = rynn::train::config_keys([&](rynn::train::ConfigVisitor& v) { run_model.visit(v); });
  known.insert({"vocab", "head_dim", "rms_eps", "rope_theta", "qk_norm", "head_mlp_hidden", "head_mlp_blocks",
                "action_dim", "state_dim", "text_tokens", "wm_text_tokens", "param_bytes", "act_bytes"});
  r.check_keys("model", known);

  d.d_model = r.pos("model", "d_model", 256);
  d.layers = r.pos("model", "layers", 6);
  d.heads = r.pos("model", "heads", 8);
  d.ffn = r.pos("model", "ffn", 688);
  // The vocabulary: model.vocab when given; else a run's own (<run>/tokenizer/vocab.json beside its config.yaml,
  // written by rynn train); else the largest the run's tokenizers can make: sequence.text_vocab BPE ids + 10 special
  // + vq.codebook codes + 256 state and 256 action bins (train/tokenizer_set.cpp; a BPE trained on few
  // instructions stops short of text_vocab, so a run's table is smaller).
  const fs::path run_vocab = fs::path(file).parent_path() / "tokenizer" / "vocab.json";
  if (r.root["model"] && r.root["model"]["vocab"]) {
    d.vocab = r.pos("model", "vocab", 0);
    m.vocab_source = "model.vocab";
  } else if (fs::exists(run_vocab)) {
    try {
      std::ifstream in(run_vocab);
      d.vocab = nlohmann::json::parse(in).at("size").get<int64_t>();
    } catch (const std::exception& e) {
      rynn::throw_error(run_vocab.string(), ": size: ", e.what());
    }
    if (d.vocab <= 0) rynn::throw_error(run_vocab.string(), ": size: must be > 0, got ", d.vocab);
    m.vocab_source = run_vocab.string();
  } else {
    d.vocab = r.pos("sequence", "text_vocab", rynn::train::SequenceCfg{}.text_vocab) + 10 +
              r.pos("vq", "codebook", 512) + 2 * 256;
    m.vocab_source = "upper bound: sequence.text_vocab + 10 special + vq.codebook + 2 x 256 bins";
  }
  d.head_dim = r.get<int64_t>("model", "head_dim", 0);
  d.qk_norm = r.get<bool>("model", "qk_norm", true);
  if (d.head_dim == 0 && d.d_model % d.heads) rynn::throw_error(r.file, ": model.d_model must be a multiple of model.heads");

  bool use_head = r.get<std::string>("model", "head", "continuous") == "continuous";
  h.d_model = d.d_model;
  h.d_head = r.pos("model", "head_d", 128);
  h.layers = r.pos("model", "head_layers", 2);
  h.heads = r.pos("model", "head_heads", 4);
  h.ffn = r.pos("model", "head_ffn", 512);
  h.mlp_hidden = r.pos("model", "head_mlp_hidden", h.d_head);
  h.mlp_blocks = r.get<int64_t>("model", "head_mlp_blocks", 2);
  // The choices are rynn train's own lists (train::ModelConfig), so model info / bench infer accept the same.
  std::string q = r.get<std::string>("model", "head_queries", "per_step");
  r.check_choice("head_queries", q, rynn::train::ModelConfig::kHeadQueries);
  h.query_per_scalar = q == "per_scalar";
  m.head_context = r.get<std::string>("model", "head_context", "prefix");
  r.check_choice("head_context", m.head_context, rynn::train::ModelConfig::kHeadContexts);
  h.chunk = r.pos("sequence", "chunk", 5);
  h.action_dim = r.pos("model", "action_dim", 7);
  h.state_dim = r.get<bool>("model", "head_state", false) ? r.pos("model", "state_dim", 8) : 0;  // state_proj
  h.text = r.get<bool>("model", "head_text", false);                                           // text_proj

  v.resolution = r.pos("data", "image_size", 64);
  v.channels = r.pos("vq", "channels", 64);
  v.channel_mult = r.get<std::vector<int64_t>>("vq", "channel_mult", {1, 2, 2, 2});
  v.res_blocks = r.pos("vq", "res_blocks", 1);
  v.attention = r.get<bool>("vq", "attention", false);
  v.codebook = r.pos("vq", "codebook", 512);
  v.code_dim = r.pos("vq", "code_dim", 64);
  v.z_channels = r.pos("vq", "z_channels", v.code_dim);
  int64_t grid = r.pos("vq", "grid", v.grid());
  if (grid != v.grid())
    rynn::throw_error(r.file, ": vq.grid ", grid, " disagrees with data.image_size / 2^(len(vq.channel_mult)-1) = ", v.grid());

  // model.image_pos: learned_2d adds two (grid, d) tables. Their block-marker ids come from a run's vocabulary
  // (train::model_config); here they stay -1, so `bench infer` times the scan and the two lookups but adds zeros.
  const std::string image_pos = r.get<std::string>("model", "image_pos", "none");
  r.check_choice("image_pos", image_pos, rynn::train::ModelConfig::kImagePos);
  if (image_pos == "learned_2d") d.image_pos.max_grid = grid;

  // Tokens per sample (reference layout): image [start, H, W, rows x (codes + newline), end],
  // state [start, S values, end], action [start, D values, end], one BOS.
  const bool row_breaks = r.get<bool>("sequence", "row_breaks", true), wrist = r.get<bool>("sequence", "wrist", true),
             state = r.get<bool>("sequence", "state", true);
  const int64_t M = r.pos("sequence", "history", 2), K = h.chunk, D = h.action_dim;
  const int64_t S = r.pos("model", "state_dim", 8);
  const int64_t image = 4 + grid * (grid + (row_breaks ? 1 : 0));
  const int64_t cams = wrist ? 2 : 1;
  const int64_t vla = 1 + r.pos("model", "text_tokens", 24) + (state ? S + 2 : 0) + M * cams * image + K * (D + 2);
  const int64_t wm = 1 + r.pos("model", "wm_text_tokens", 16) + cams * image + (D + 2) + cams * image;
  const int64_t T = std::max(vla, wm), B = r.pos("train", "batch", 8);

  m.use_head = use_head;
  m.grid = grid;
  m.image = image;
  m.cams = cams;
  m.M = M;
  m.K = K;
  m.D = D;
  m.S = S;
  m.vla = vla;
  m.wm = wm;
  m.T = T;
  m.B = B;
  m.state = state;
  m.text = r.pos("model", "text_tokens", 24);
  m.wm_text = r.pos("model", "wm_text_tokens", 16);
  m.pb = r.pos("model", "param_bytes", 4);
  m.ab = r.pos("model", "act_bytes", 4);
  return m;
}

}  // namespace rynn::app
