#include "tokenizers/vocab.h"

#include <nlohmann/json.hpp>

#include "core/check.h"

namespace rynn::tok {

const char* special_name(Special s) {
  static const char* names[] = {"bos",     "eos",       "pad",         "img_start", "img_end",
                                "row_break", "act_start", "act_end", "state_start", "state_end"};
  static_assert(sizeof(names) / sizeof(names[0]) == kNumSpecial);
  RYNN_CHECK(int(s) >= 0 && int(s) < kNumSpecial) << "special " << int(s);
  return names[int(s)];
}

const char* range_name(RangeKind k) {
  static const char* names[] = {"text", "special", "image_code", "grid_size", "state_bin", "action_bin", "reserved"};
  static_assert(sizeof(names) / sizeof(names[0]) == kNumRanges);
  RYNN_CHECK(int(k) >= 0 && int(k) < kNumRanges) << "range " << int(k);
  return names[int(k)];
}

VocabConfig VocabConfig::paper() {
  VocabConfig c;
  c.codebook_size = 8192;
  c.state_bins = 256;
  c.action_bins = 256;
  c.max_grid = 64;
  c.total = 65536;
  c.text_size = c.total - kNumSpecial - c.codebook_size - c.max_grid - c.state_bins - c.action_bins;
  return c;
}

Vocab::Vocab(const VocabConfig& cfg) : cfg_(cfg) {
  const std::pair<RangeKind, int64_t> sizes[] = {
      {RangeKind::kText, cfg.text_size},         {RangeKind::kSpecial, kNumSpecial},
      {RangeKind::kImageCode, cfg.codebook_size}, {RangeKind::kGridSize, cfg.max_grid},
      {RangeKind::kStateBin, cfg.state_bins},    {RangeKind::kActionBin, cfg.action_bins}};
  int64_t at = 0;
  for (auto [kind, n] : sizes) {
    if (n < 0) throw_error("vocab: ", range_name(kind), " size ", n, " < 0");
    ranges_[int(kind)] = {kind, int32_t(at), int32_t(at + n)};
    at += n;
    if (at > INT32_MAX) throw_error("vocab: layout exceeds 2^31 ids");
  }
  if (cfg.total != 0 && cfg.total < at)
    throw_error("vocab: total ", cfg.total, " is smaller than the layout (", at, " ids: text ", cfg.text_size,
                " + special ", kNumSpecial, " + codes ", cfg.codebook_size, " + grid ", cfg.max_grid, " + state ",
                cfg.state_bins, " + action ", cfg.action_bins, ")");
  size_ = cfg.total != 0 ? cfg.total : int32_t(at);
  ranges_[int(RangeKind::kReserved)] = {RangeKind::kReserved, int32_t(at), size_};
}

RangeKind Vocab::kind_of(int32_t id) const {
  RYNN_CHECK(id >= 0 && id < size_) << "token id " << id << " outside the vocabulary [0, " << size_ << ")";
  for (const auto& r : ranges_)
    if (r.contains(id)) return r.kind;
  RYNN_CHECK(false) << "id " << id << " in no range";
  return RangeKind::kReserved;
}

Special Vocab::special_of(int32_t id) const {
  RYNN_CHECK(range(RangeKind::kSpecial).contains(id)) << "id " << id << " is " << describe(id) << ", not special";
  return Special(id - range(RangeKind::kSpecial).begin);
}

int32_t Vocab::to_id(RangeKind k, int32_t i) const {
  const IdRange& r = range(k);
  RYNN_CHECK(i >= 0 && i < r.size()) << range_name(k) << " index " << i << " outside [0, " << r.size() << ")";
  return r.begin + i;
}

int32_t Vocab::of_id(RangeKind k, int32_t id) const {
  const IdRange& r = range(k);
  RYNN_CHECK(r.contains(id)) << "id " << id << " is not in range " << range_name(k) << " [" << r.begin << ", "
                             << r.end << ")";
  return id - r.begin;
}

std::string Vocab::describe(int32_t id) const {
  if (id < 0 || id >= size_) return "invalid " + std::to_string(id);
  RangeKind k = kind_of(id);
  switch (k) {
    case RangeKind::kSpecial: return special_name(special_of(id));
    case RangeKind::kImageCode: return "code " + std::to_string(code_of(id));
    case RangeKind::kGridSize: return "grid " + std::to_string(grid_size_of(id));
    case RangeKind::kStateBin: return "state_bin " + std::to_string(state_bin_of(id));
    case RangeKind::kActionBin: return "action_bin " + std::to_string(action_bin_of(id));
    default: return std::string(range_name(k)) + " " + std::to_string(id);
  }
}

nlohmann::json Vocab::to_json() const {
  nlohmann::json ranges = nlohmann::json::array();
  for (const auto& r : ranges_) ranges.push_back({{"name", range_name(r.kind)}, {"begin", r.begin}, {"end", r.end}});
  nlohmann::json special = nlohmann::json::object();
  for (int s = 0; s < kNumSpecial; ++s) special[special_name(Special(s))] = this->special(Special(s));
  return {{"size", size_}, {"ranges", ranges}, {"special", special}};
}

}  // namespace rynn::tok
