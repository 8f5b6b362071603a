// The mixed VLA/WM sampler: exact ratio, determinism, resume, MPI slices, padding and shifted targets.
#include <gtest/gtest.h>

#include <map>
#include <memory>
#include <set>

#include "data/sampler.h"
#include "tokenizers/bins.h"
#include "tokenizers/vocab.h"

using namespace rynn;

namespace {
struct Fixture {
  tok::Vocab vocab{tok::VocabConfig{300, 16, 256, 256, 0, 0}};
  tok::BinTokenizer state_bins{tok::BinStats{"state", {}, {-1, -1}, {1, 1}}};
  tok::BinTokenizer action_bins{tok::BinStats{"action", {}, {-1, -1, -1}, {1, 1, 1}}};
  tok::SequenceConfig seq;
  std::unique_ptr<tok::SequenceBuilder> builder;
  std::vector<data::TokenizedEpisode> eps;
  Fixture() {
    seq.history = 2;
    seq.chunk = 3;
    builder = std::make_unique<tok::SequenceBuilder>(vocab, seq, &state_bins, action_bins);
    for (int e = 0; e < 3; ++e) {
      data::TokenizedEpisode ep;
      ep.vla_prompt = {5, 6, 7 + e};
      ep.state_dim = 2;
      ep.action_dim = 3;
      int T = 4 + e;
      for (int t = 0; t < T; ++t) {
        tok::CodeGrid g{2, 2, {t % 16, e, 1, 2}};
        ep.front.push_back(g);
        ep.wrist.push_back(g);
        ep.state.insert(ep.state.end(), {0.1f * t, -0.1f * e});
        ep.actions.insert(ep.actions.end(), {0.2f * t - 0.5f, 0.3f, -0.1f * e});
      }
      eps.push_back(ep);
    }
  }
  data::SamplerConfig cfg(int prefetch = 0) {
    data::SamplerConfig c;
    c.batch = 4;
    c.seed = 7;
    c.prefetch = prefetch;
    c.wm_prompt = {9, 10};
    return c;
  }
};
}  // namespace

TEST(Sampler, ExactMixAndEveryItemOncePerPass) {
  Fixture f;
  data::Sampler s(f.eps, *f.builder, f.vocab.special(tok::Special::kPad), f.cfg());
  EXPECT_EQ(s.vla_items(), 4 + 5 + 6);
  EXPECT_EQ(s.wm_items(), 3 + 4 + 5);
  int wm = 0;
  std::set<std::vector<int32_t>> seen;
  for (int i = 0; i < 30; ++i) {  // 15 VLA items: one full pass
    auto smp = s.sample(i);
    wm += smp.kind == tok::SampleKind::kWm;
    if (smp.kind == tok::SampleKind::kVla) seen.insert(smp.ids);
  }
  EXPECT_EQ(wm, 15);
  EXPECT_EQ((int)seen.size(), 15);  // every (episode, t) once
}

TEST(Sampler, EarlyStepsAreRepeatedInTheVlaPool) {
  Fixture f;
  auto c = f.cfg();
  c.early_steps = 2;
  c.early_repeat = 3;
  data::Sampler s(f.eps, *f.builder, f.vocab.special(tok::Special::kPad), c);
  // t = 0, 1 of each of the 3 episodes three times, the rest (2 + 3 + 4) once.
  EXPECT_EQ(s.vla_items(), 3 * 2 * 3 + 2 + 3 + 4);
  EXPECT_EQ(s.wm_items(), 3 + 4 + 5);  // world-model pool untouched
  std::map<std::vector<int32_t>, int> count;
  int vla = 0;
  for (int i = 0; vla < s.vla_items(); ++i) {  // one full pass over the VLA pool
    auto smp = s.sample(i);
    if (smp.kind != tok::SampleKind::kVla) continue;
    ++vla;
    ++count[smp.ids];
  }
  EXPECT_EQ((int)count.size(), 15);  // still every (episode, t), now 6 of them three times
  int thrice = 0, once = 0;
  for (auto& [ids, n] : count) {
    thrice += n == 3;
    once += n == 1;
  }
  EXPECT_EQ(thrice, 6);
  EXPECT_EQ(once, 9);
  c.early_repeat = 0;
  EXPECT_THROW(data::Sampler(f.eps, *f.builder, f.vocab.special(tok::Special::kPad), c), std::exception);
}

static std::vector<uint8_t> bytes_u8(const Tensor& t) { return std::vector<uint8_t>(t.data_u8(), t.data_u8() + t.numel()); }

TEST(Sampler, BackgroundThreadResumeAndRanksGiveTheSameStream) {
  Fixture f;
  int32_t pad = f.vocab.special(tok::Special::kPad);
  data::Sampler a(f.eps, *f.builder, pad, f.cfg(2));
  std::vector<data::Batch> first;
  for (int i = 0; i < 5; ++i) first.push_back(a.next());
  EXPECT_EQ(a.position().step, 5);
  // Resuming from a saved position continues with the same batches.
  data::Sampler resumed(f.eps, *f.builder, pad, f.cfg(2), data::SamplerPosition{3});
  data::Batch b3 = resumed.next();
  EXPECT_EQ(b3.ids.to_vector_i64(), first[3].ids.to_vector_i64());
  EXPECT_EQ(bytes_u8(b3.mask), bytes_u8(first[3].mask));
  EXPECT_EQ(b3.action_target.to_vector(), first[3].action_target.to_vector());
  // Two ranks: each gets half of the same global batch.
  auto c0 = f.cfg(), c1 = f.cfg();
  c0.world = c1.world = 2;
  c1.rank = 1;
  data::Sampler r0(f.eps, *f.builder, pad, c0), r1(f.eps, *f.builder, pad, c1);
  data::Batch g = a.build(1), h0 = r0.build(1), h1 = r1.build(1);
  ASSERT_EQ(h0.B, 2);
  for (int i = 0; i < 2; ++i) {
    EXPECT_EQ(h0.length[i], g.length[i]);
    EXPECT_EQ(h1.length[i], g.length[2 + i]);
    EXPECT_EQ(h0.ids.slice(0, i, i + 1).slice(1, 0, h0.length[i]).to_vector_i64(),
              g.ids.slice(0, i, i + 1).slice(1, 0, g.length[i]).to_vector_i64());
  }
}

TEST(Sampler, LabelsAlignWithIdsAndPaddingIsInert) {
  Fixture f;
  int32_t pad = f.vocab.special(tok::Special::kPad);
  data::Sampler s(f.eps, *f.builder, pad, f.cfg());
  data::Batch b = s.build(0);
  for (int64_t i = 0; i < b.B; ++i) {
    tok::Sample smp = s.sample(i);
    auto ids = b.ids.to_vector_i64();
    auto tg = b.labels.to_vector_i64();
    for (int64_t p = 0; p < b.T; ++p) {
      if (p < smp.size()) {
        EXPECT_EQ(ids[i * b.T + p], smp.ids[p]);
        EXPECT_EQ(tg[i * b.T + p], smp.labels[p]);
      } else {
        EXPECT_EQ(ids[i * b.T + p], pad);
        EXPECT_EQ(tg[i * b.T + p], -100);
      }
    }
    EXPECT_EQ(b.is_vla[i], smp.kind == tok::SampleKind::kVla);
    if (b.is_vla[i]) {
      EXPECT_EQ(b.prefix_len[i], smp.prefix_len);
    }
  }
  // Some sample is shorter than the batch: its padding rows attend only to themselves.
  const uint8_t* m = b.mask.data_u8();
  for (int64_t i = 0; i < b.B; ++i)
    for (int64_t q = b.length[i]; q < b.T; ++q)
      for (int64_t k = 0; k < b.T; ++k) EXPECT_EQ(m[(i * b.T + q) * b.T + k], q == k ? 1 : 0);
}
