// Vocabulary layout: contiguous named ranges, the 65536-id paper table, id <-> code/bin maps.
#include "tokenizers/vocab.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "core/check.h"

using namespace rynn::tok;

TEST(Vocab, SmallLayoutByHand) {
  Vocab v({.text_size = 100, .codebook_size = 16, .state_bins = 256, .action_bins = 256, .max_grid = 4});
  EXPECT_EQ(v.size(), 100 + 10 + 16 + 4 + 256 + 256);
  EXPECT_EQ(v.range(RangeKind::kText).begin, 0);
  EXPECT_EQ(v.range(RangeKind::kText).end, 100);
  EXPECT_EQ(v.special(Special::kBos), 100);
  EXPECT_EQ(v.special(Special::kEos), 101);
  EXPECT_EQ(v.special(Special::kPad), 102);
  EXPECT_EQ(v.special(Special::kImgStart), 103);
  EXPECT_EQ(v.special(Special::kImgEnd), 104);
  EXPECT_EQ(v.special(Special::kRowBreak), 105);
  EXPECT_EQ(v.special(Special::kActStart), 106);
  EXPECT_EQ(v.special(Special::kActEnd), 107);
  EXPECT_EQ(v.special(Special::kStateStart), 108);
  EXPECT_EQ(v.special(Special::kStateEnd), 109);
  EXPECT_EQ(v.image_code(0), 110);
  EXPECT_EQ(v.image_code(15), 125);
  EXPECT_EQ(v.grid_size(1), 126);
  EXPECT_EQ(v.grid_size(4), 129);
  EXPECT_EQ(v.state_bin(0), 130);
  EXPECT_EQ(v.action_bin(0), 386);
  EXPECT_EQ(v.action_bin(255), 641);
  EXPECT_EQ(v.range(RangeKind::kReserved).size(), 0);
  EXPECT_EQ(v.describe(105), "row_break");
  EXPECT_EQ(v.describe(117), "code 7");
  EXPECT_EQ(v.describe(127), "grid 2");
  EXPECT_EQ(v.describe(131), "state_bin 1");
  EXPECT_EQ(v.describe(641), "action_bin 255");
  EXPECT_EQ(v.describe(42), "text 42");
}

TEST(Vocab, RangesTileAndRoundTrip) {
  Vocab v({.text_size = 37, .codebook_size = 64, .state_bins = 32, .action_bins = 256, .max_grid = 8, .total = 512});
  // Every id belongs to exactly the range kind_of() names, and the ranges tile [0, size).
  int32_t at = 0;
  for (int k = 0; k < kNumRanges; ++k) {
    const IdRange& r = v.range(RangeKind(k));
    EXPECT_EQ(r.begin, at) << range_name(RangeKind(k));
    at = r.end;
    for (int32_t id = r.begin; id < r.end; ++id) ASSERT_EQ(v.kind_of(id), RangeKind(k)) << id;
  }
  EXPECT_EQ(at, 512);
  EXPECT_EQ(v.range(RangeKind::kReserved).size(), 512 - (37 + 10 + 64 + 8 + 32 + 256));
  for (int c = 0; c < 64; ++c) EXPECT_EQ(v.code_of(v.image_code(c)), c);
  for (int b = 0; b < 32; ++b) EXPECT_EQ(v.state_bin_of(v.state_bin(b)), b);
  for (int b = 0; b < 256; ++b) EXPECT_EQ(v.action_bin_of(v.action_bin(b)), b);
  for (int n = 1; n <= 8; ++n) EXPECT_EQ(v.grid_size_of(v.grid_size(n)), n);
  for (int s = 0; s < kNumSpecial; ++s) EXPECT_EQ(v.special_of(v.special(Special(s))), Special(s));
  auto j = v.to_json();
  EXPECT_EQ(j["size"], 512);
  EXPECT_EQ(j["special"]["act_start"], v.special(Special::kActStart));
  EXPECT_EQ(j["ranges"][2]["name"], "image_code");
}

TEST(Vocab, PaperTableIs65536) {
  Vocab v(VocabConfig::paper());
  EXPECT_EQ(v.size(), 65536);
  EXPECT_EQ(v.range(RangeKind::kText).size(), 65536 - 10 - 8192 - 64 - 256 - 256);
  EXPECT_EQ(v.range(RangeKind::kImageCode).size(), 8192);
  EXPECT_EQ(v.range(RangeKind::kReserved).size(), 0);
  EXPECT_EQ(v.action_bin(255), 65535);
  EXPECT_EQ(v.kind_of(65535), RangeKind::kActionBin);
}

TEST(Vocab, Errors) {
  EXPECT_THROW(Vocab({.text_size = 1000, .codebook_size = 8192, .total = 4096}), rynn::Error);
  EXPECT_THROW(Vocab({.text_size = -1}), rynn::Error);
  Vocab v({.text_size = 10, .codebook_size = 4});
  EXPECT_THROW(v.image_code(4), rynn::InternalError);
  EXPECT_THROW(v.code_of(v.state_bin(0)), rynn::InternalError);
  EXPECT_THROW(v.kind_of(v.size()), rynn::InternalError);
  EXPECT_THROW(v.grid_size(1), rynn::InternalError);  // max_grid 0: no grid tokens
}
