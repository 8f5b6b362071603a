#include "tokenizers/bpe.h"

#include <algorithm>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/check.h"
#include "tokenizers/byte_level.h"

namespace rynn::tok {

using nlohmann::json;

namespace {
constexpr uint8_t kAbsent = 0, kModelToken = 1, kAddedOnly = 2;

std::string quoted(const std::string& s) { return json(s).dump(-1, ' ', true, json::error_handler_t::replace); }
}  // namespace

void Bpe::add_token(int32_t id, std::string bytes) {
  RYNN_CHECK(id >= 0) << "token id " << id;
  if (id >= int32_t(id_to_bytes_.size())) {
    id_to_bytes_.resize(id + 1);
    present_.resize(id + 1, kAbsent);
  }
  bytes_to_id_.emplace(bytes, id);
  id_to_bytes_[id] = std::move(bytes);
  present_[id] = kModelToken;
}

void Bpe::add_merge(int32_t left, int32_t right, int32_t merged) {
  // A repeated pair keeps its first (lowest) rank, as HF does.
  if (merge_rank_.emplace(pair_key(left, right), int32_t(merges_.size())).second)
    merges_.push_back({left, right, merged});
}

bool Bpe::has_id(int32_t id) const { return id >= 0 && id < size() && present_[id] != kAbsent; }

const std::string& Bpe::token_bytes(int32_t id) const {
  RYNN_CHECK(has_id(id)) << "BPE: id " << id << " is not in the vocabulary (size " << size() << ")";
  return id_to_bytes_[id];
}

int32_t Bpe::added_token_id(const std::string& content) const {
  for (const auto& a : added_)
    if (a.content == content) return a.id;
  return -1;
}

// ---- training ----

Bpe Bpe::train(const std::vector<std::string>& corpus, const BpeTrainConfig& cfg) {
  if (cfg.vocab_size < 256)
    throw_error("BPE training: vocab_size ", cfg.vocab_size, " < 256 (the byte alphabet alone needs 256 ids)");
  // Chunk -> count, in a sorted map so the word order (and thus everything after) is deterministic.
  std::map<std::string, int64_t> chunk_counts;
  for (const auto& line : corpus)
    for (auto c : split_gpt2(line)) ++chunk_counts[std::string(c)];
  if (chunk_counts.empty())
    throw_error("BPE training: empty corpus (", corpus.size(), " lines, none with text)");

  Bpe bpe;
  for (int b = 0; b < 256; ++b) {
    bpe.add_token(b, std::string(1, char(b)));
    bpe.byte_id_[b] = b;
  }
  std::vector<std::vector<int32_t>> words;
  std::vector<int64_t> counts;
  for (const auto& [chunk, n] : chunk_counts) {
    std::vector<int32_t> w;
    for (char c : chunk) w.push_back(uint8_t(c));
    words.push_back(std::move(w));
    counts.push_back(n);
  }

  while (bpe.size() < cfg.vocab_size) {
    std::unordered_map<uint64_t, int64_t> pair_counts;
    for (size_t w = 0; w < words.size(); ++w)
      for (size_t i = 0; i + 1 < words[w].size(); ++i) pair_counts[pair_key(words[w][i], words[w][i + 1])] += counts[w];
    uint64_t best = 0;
    int64_t best_n = 0;
    for (const auto& [key, n] : pair_counts) {
      if (n < best_n) continue;
      if (n == best_n) {  // tie: smallest (left bytes, right bytes)
        const auto& bl = bpe.id_to_bytes_[best >> 32];
        const auto& br = bpe.id_to_bytes_[best & 0xffffffffu];
        const auto& kl = bpe.id_to_bytes_[key >> 32];
        const auto& kr = bpe.id_to_bytes_[key & 0xffffffffu];
        if (std::tie(kl, kr) >= std::tie(bl, br)) continue;
      }
      best = key;
      best_n = n;
    }
    if (best_n < std::max<int64_t>(cfg.min_frequency, 1)) break;
    const int32_t left = int32_t(best >> 32), right = int32_t(best & 0xffffffffu);
    std::string merged_bytes = bpe.id_to_bytes_[left] + bpe.id_to_bytes_[right];
    auto it = bpe.bytes_to_id_.find(merged_bytes);
    int32_t merged = it != bpe.bytes_to_id_.end() ? it->second : bpe.size();
    if (merged == bpe.size()) bpe.add_token(merged, merged_bytes);
    bpe.add_merge(left, right, merged);
    for (auto& w : words) {
      size_t o = 0;
      for (size_t i = 0; i < w.size(); ++i) {
        if (i + 1 < w.size() && w[i] == left && w[i + 1] == right) {
          w[o++] = merged;
          ++i;
        } else {
          w[o++] = w[i];
        }
      }
      w.resize(o);
    }
  }
  return bpe;
}

// ---- encode / decode ----

void Bpe::encode_chunk(std::string_view chunk, std::vector<int32_t>* out) const {
  if (chunk.empty()) return;
  if (ignore_merges_) {
    auto it = bytes_to_id_.find(std::string(chunk));
    if (it != bytes_to_id_.end() && present_[it->second] == kModelToken) {
      out->push_back(it->second);
      return;
    }
  }
  std::vector<int32_t> sym;
  sym.reserve(chunk.size());
  for (char c : chunk) sym.push_back(byte_id_[uint8_t(c)]);
  while (sym.size() > 1) {
    int32_t best_rank = INT32_MAX;
    size_t best_pos = 0;
    for (size_t i = 0; i + 1 < sym.size(); ++i) {
      auto it = merge_rank_.find(pair_key(sym[i], sym[i + 1]));
      if (it != merge_rank_.end() && it->second < best_rank) {
        best_rank = it->second;
        best_pos = i;
      }
    }
    if (best_rank == INT32_MAX) break;
    sym[best_pos] = merges_[best_rank].merged;
    sym.erase(sym.begin() + best_pos + 1);
  }
  out->insert(out->end(), sym.begin(), sym.end());
}

std::vector<int32_t> Bpe::encode(std::string_view text) const {
  std::vector<int32_t> out;
  std::string prefixed;
  if (add_prefix_space_ && !text.empty() && text[0] != ' ') {
    prefixed.reserve(text.size() + 1);
    prefixed.push_back(' ');
    prefixed.append(text);
    text = prefixed;
  }
  if (use_regex_) {
    for (auto chunk : split_gpt2(text)) encode_chunk(chunk, &out);
  } else {
    encode_chunk(text, &out);
  }
  return out;
}

std::string Bpe::decode(const std::vector<int32_t>& ids) const {
  std::string out;
  for (int32_t id : ids) out += token_bytes(id);
  return out;
}

// ---- JSON ----

json Bpe::to_json() const {
  json vocab = json::object();
  for (int32_t id = 0; id < size(); ++id)
    if (present_[id] == kModelToken) vocab[bytes_to_unicode(id_to_bytes_[id])] = id;
  json merges = json::array();
  for (const auto& m : merges_)
    merges.push_back({bytes_to_unicode(id_to_bytes_[m.left]), bytes_to_unicode(id_to_bytes_[m.right])});
  json added = json::array();
  for (const auto& a : added_)
    added.push_back({{"id", a.id}, {"content", a.content}, {"single_word", false}, {"lstrip", false},
                     {"rstrip", false}, {"normalized", false}, {"special", a.special}});
  json byte_level = {{"type", "ByteLevel"}, {"add_prefix_space", add_prefix_space_}, {"trim_offsets", true},
                     {"use_regex", use_regex_}};
  return {{"version", "1.0"},
          {"truncation", nullptr},
          {"padding", nullptr},
          {"added_tokens", added},
          {"normalizer", nullptr},
          {"pre_tokenizer", byte_level},
          {"post_processor", nullptr},
          {"decoder", byte_level},
          {"model",
           {{"type", "BPE"},
            {"dropout", nullptr},
            {"unk_token", nullptr},
            {"continuing_subword_prefix", nullptr},
            {"end_of_word_suffix", nullptr},
            {"fuse_unk", false},
            {"byte_fallback", false},
            {"ignore_merges", ignore_merges_},
            {"vocab", vocab},
            {"merges", merges}}}};
}

void Bpe::save(const std::string& path) const {
  std::ofstream f(path, std::ios::binary);
  if (!f) throw_error(path, ": cannot open for writing");
  f << to_json().dump(1) << "\n";
  if (!f) throw_error(path, ": write failed");
}

Bpe Bpe::load(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw_error(path, ": cannot open tokenizer file");
  std::stringstream ss;
  ss << f.rdbuf();
  json j;
  try {
    j = json::parse(ss.str());
  } catch (const json::parse_error& e) {
    throw_error(path, ": not valid JSON: ", e.what());
  }
  return from_json(j, path);
}

Bpe Bpe::from_json(const json& j, const std::string& src) {
  try {
    return from_json_checked(j, src);
  } catch (const json::exception& e) {  // a field of the wrong JSON type
    throw_error(src, ": malformed tokenizer.json: ", e.what());
  }
}

Bpe Bpe::from_json_checked(const json& j, const std::string& src) {
  if (!j.is_object()) throw_error(src, ": expected a JSON object (a tokenizer.json)");
  if (!j.contains("model") || !j["model"].is_object()) throw_error(src, ": model: missing (not a tokenizer.json)");
  const json& m = j["model"];
  if (m.contains("type")) {
    if (!m["type"].is_string()) throw_error(src, ": model.type: expected a string");
    std::string type = m["type"];
    if (type != "BPE")
      throw_error(src, ": model.type: \"", type, "\" is not supported (only byte-level \"BPE\" tokenizers load)");
  } else if (!m.contains("merges")) {
    throw_error(src, ": model.type: missing and no model.merges (not a BPE model)");
  }
  auto opt_null_or = [&](const char* key, auto ok) {
    if (m.contains(key) && !m[key].is_null() && !ok(m[key]))
      throw_error(src, ": model.", key, ": ", m[key].dump(), " is not supported");
  };
  opt_null_or("continuing_subword_prefix", [](const json& v) { return v.is_string() && v.get<std::string>().empty(); });
  opt_null_or("end_of_word_suffix", [](const json& v) { return v.is_string() && v.get<std::string>().empty(); });
  opt_null_or("byte_fallback", [](const json& v) { return v.is_boolean() && !v.get<bool>(); });
  opt_null_or("dropout", [](const json& v) { return v.is_number() && v.get<double>() == 0.0; });

  Bpe bpe;
  if (m.contains("ignore_merges") && m["ignore_merges"].is_boolean()) bpe.ignore_merges_ = m["ignore_merges"];

  // normalizer
  if (j.contains("normalizer") && !j["normalizer"].is_null()) {
    const json& nz = j["normalizer"];
    if (!nz.is_object() || nz.value("type", "") != "NFC")
      throw_error(src, ": normalizer: ", nz.dump(), " is not supported (null or NFC)");
  }
  // pre_tokenizer: ByteLevel, or Sequence [..., ByteLevel]
  {
    const json* bl = nullptr;
    bool approximated = false;
    if (j.contains("pre_tokenizer") && j["pre_tokenizer"].is_object()) {
      const json& pt = j["pre_tokenizer"];
      std::string type = pt.value("type", "");
      if (type == "ByteLevel") {
        bl = &pt;
      } else if (type == "Sequence" && pt.contains("pretokenizers") && pt["pretokenizers"].is_array()) {
        for (const auto& step : pt["pretokenizers"]) {
          std::string st = step.is_object() ? step.value("type", "") : "";
          if (st == "ByteLevel") bl = &step;
          else if (st == "Split" || st == "Digits") approximated = true;
          else throw_error(src, ": pre_tokenizer.pretokenizers: step \"", st, "\" is not supported");
        }
      }
    }
    if (!bl) throw_error(src, ": pre_tokenizer: expected ByteLevel (a byte-level BPE); got ",
                         j.contains("pre_tokenizer") ? j["pre_tokenizer"].dump() : std::string("none"));
    bpe.add_prefix_space_ = bl->value("add_prefix_space", false);
    bpe.use_regex_ = bl->value("use_regex", true) || approximated;
    bpe.exact_pretokenizer_ = !approximated;
  }

  // added tokens first: their contents may not be in the byte alphabet.
  if (j.contains("added_tokens") && j["added_tokens"].is_array()) {
    for (size_t i = 0; i < j["added_tokens"].size(); ++i) {
      const json& a = j["added_tokens"][i];
      if (!a.is_object() || !a.contains("id") || !a["id"].is_number_integer() || !a.contains("content") ||
          !a["content"].is_string())
        throw_error(src, ": added_tokens[", i, "]: expected {id, content}");
      bpe.added_.push_back({a["id"].get<int32_t>(), a["content"].get<std::string>(), a.value("special", false)});
    }
  }

  if (!m.contains("vocab") || !m["vocab"].is_object()) throw_error(src, ": model.vocab: missing or not an object");
  std::unordered_map<std::string, int32_t> mapped_to_id;
  for (const auto& [key, val] : m["vocab"].items()) {
    if (!val.is_number_integer() || val.get<int64_t>() < 0 || val.get<int64_t>() > INT32_MAX)
      throw_error(src, ": model.vocab: ", quoted(key), ": id must be a non-negative integer");
    int32_t id = val.get<int32_t>();
    mapped_to_id[key] = id;
    std::string raw;
    if (!unicode_to_bytes(key, &raw)) {
      bool is_added = std::any_of(bpe.added_.begin(), bpe.added_.end(), [&](const Added& a) { return a.content == key; });
      if (is_added) continue;
      throw_error(src, ": model.vocab: token ", quoted(key),
                  " is not in the byte-level alphabet (not a byte-level BPE vocabulary)");
    }
    if (id < bpe.size() && bpe.present_[id] != kAbsent)
      throw_error(src, ": model.vocab: id ", id, " is used twice");
    bpe.add_token(id, raw);
  }
  for (int b = 0; b < 256; ++b) {
    auto it = bpe.bytes_to_id_.find(std::string(1, char(b)));
    if (it == bpe.bytes_to_id_.end())
      throw_error(src, ": model.vocab: no token for byte ", b, " (", quoted(byte_to_unicode(uint8_t(b))),
                  "); a byte-level BPE needs all 256");
    bpe.byte_id_[b] = it->second;
  }
  for (const auto& a : bpe.added_) {
    if (a.id < bpe.size() && bpe.present_[a.id] != kAbsent) continue;  // also a model token
    bpe.add_token(a.id, a.content);
    bpe.present_[a.id] = kAddedOnly;
  }
  // Added-only contents must not be reachable through encode's byte lookup.
  for (const auto& a : bpe.added_)
    if (bpe.present_[a.id] == kAddedOnly) bpe.bytes_to_id_.erase(a.content);

  if (!m.contains("merges") || !m["merges"].is_array()) throw_error(src, ": model.merges: missing or not an array");
  const json& merges = m["merges"];
  for (size_t i = 0; i < merges.size(); ++i) {
    const json& e = merges[i];
    std::string a, b;
    if (e.is_string()) {
      std::string s = e;
      size_t sp = s.find(' ');
      if (sp == std::string::npos || s.find(' ', sp + 1) != std::string::npos)
        throw_error(src, ": model.merges[", i, "]: ", quoted(s), ": expected \"left right\"");
      a = s.substr(0, sp);
      b = s.substr(sp + 1);
    } else if (e.is_array() && e.size() == 2 && e[0].is_string() && e[1].is_string()) {
      a = e[0];
      b = e[1];
    } else {
      throw_error(src, ": model.merges[", i, "]: expected \"left right\" or [left, right]");
    }
    auto ia = mapped_to_id.find(a), ib = mapped_to_id.find(b), ic = mapped_to_id.find(a + b);
    if (ia == mapped_to_id.end() || ib == mapped_to_id.end())
      throw_error(src, ": model.merges[", i, "]: ", quoted(a + " " + b), ": token not in model.vocab");
    if (ic == mapped_to_id.end())
      throw_error(src, ": model.merges[", i, "]: ", quoted(a + " " + b), ": merged token ", quoted(a + b),
                  " not in model.vocab");
    bpe.add_merge(ia->second, ib->second, ic->second);
  }
  return bpe;
}

}  // namespace rynn::tok
