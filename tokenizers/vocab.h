#pragma once
// The one vocabulary shared by text, image codes, state bins and action bins.
//
// Layout (contiguous ranges, in this order, each [begin, end)):
//   text         [0, text_size)                    ids of the text tokenizer, unchanged (HF ids stay valid)
//   special      10 ids: bos, eos, pad, img_start, img_end, row_break, act_start, act_end, state_start,
//                state_end (eos doubles as the separator)
//   image_code   codebook_size ids: VQ code c -> image_code.begin + c
//   grid_size    max_grid ids: grid size n in [1, max_grid] -> grid_size.begin + n - 1 (0 = none)
//   state_bin    state_bins ids: bin b -> state_bin.begin + b
//   action_bin   action_bins ids: bin b -> action_bin.begin + b
//   reserved     up to `total` (when total > 0): unused ids that pad the embedding table
// VocabConfig::paper() is the 65536-id table of the paper: 8192 codes, 256 + 256 bins, 64 grid sizes,
// text gets what is left (56758). Chameleon's own checkpoint places image codes elsewhere (as BPE
// tokens inside its text range); loading its embeddings for image codes would need a translation table.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

namespace rynn::tok {

enum class Special : int {
  kBos,
  kEos,
  kPad,
  kImgStart,
  kImgEnd,
  kRowBreak,
  kActStart,
  kActEnd,
  kStateStart,
  kStateEnd,
  kCount
};
constexpr int kNumSpecial = int(Special::kCount);
static_assert(kNumSpecial == 10, "a new special token needs a name in special_name() and docs/tokens.md");
const char* special_name(Special s);  // "bos", "eos", ...

enum class RangeKind : int { kText, kSpecial, kImageCode, kGridSize, kStateBin, kActionBin, kReserved, kCount };
constexpr int kNumRanges = int(RangeKind::kCount);
static_assert(kNumRanges == 7, "a new range needs a name in range_name()");
const char* range_name(RangeKind k);  // "text", "special", "image_code", ...

struct VocabConfig {
  int32_t text_size = 1024;     // ids [0, text_size) belong to the text tokenizer (Bpe::size())
  int32_t codebook_size = 512;  // VQ codebook entries
  int32_t state_bins = 256;
  int32_t action_bins = 256;
  int32_t max_grid = 0;  // grid-size tokens for 1..max_grid (needed when image blocks carry H, W tokens)
  int32_t total = 0;     // 0: exactly the sum of the ranges; else the table size (>= the sum)
  static VocabConfig paper();
};

struct IdRange {
  RangeKind kind;
  int32_t begin, end;
  int32_t size() const { return end - begin; }
  bool contains(int32_t id) const { return id >= begin && id < end; }
};

class Vocab {
 public:
  explicit Vocab(const VocabConfig& cfg = {});  // rynn::Error on a negative size or a total that is too small

  const VocabConfig& config() const { return cfg_; }
  int32_t size() const { return size_; }
  const IdRange& range(RangeKind k) const { return ranges_[int(k)]; }
  RangeKind kind_of(int32_t id) const;  // RYNN_CHECK that 0 <= id < size()

  int32_t special(Special s) const { return range(RangeKind::kSpecial).begin + int(s); }
  Special special_of(int32_t id) const;  // RYNN_CHECK that id is special

  // code/bin <-> id; the *_of functions RYNN_CHECK that the id is in the range.
  int32_t image_code(int32_t code) const { return to_id(RangeKind::kImageCode, code); }
  int32_t code_of(int32_t id) const { return of_id(RangeKind::kImageCode, id); }
  int32_t state_bin(int32_t bin) const { return to_id(RangeKind::kStateBin, bin); }
  int32_t state_bin_of(int32_t id) const { return of_id(RangeKind::kStateBin, id); }
  int32_t action_bin(int32_t bin) const { return to_id(RangeKind::kActionBin, bin); }
  int32_t action_bin_of(int32_t id) const { return of_id(RangeKind::kActionBin, id); }
  int32_t grid_size(int32_t n) const { return to_id(RangeKind::kGridSize, n - 1); }
  int32_t grid_size_of(int32_t id) const { return of_id(RangeKind::kGridSize, id) + 1; }

  // "text 17", "img_start", "code 5", "grid 8", "state_bin 3", "action_bin 255", "reserved 65530".
  std::string describe(int32_t id) const;
  // {"size": N, "ranges": [{"name", "begin", "end"}...], "special": {"bos": id, ...}}
  nlohmann::json to_json() const;

 private:
  int32_t to_id(RangeKind k, int32_t i) const;
  int32_t of_id(RangeKind k, int32_t id) const;
  VocabConfig cfg_;
  int32_t size_ = 0;
  std::array<IdRange, kNumRanges> ranges_;
};

}  // namespace rynn::tok
