// Attention masks: a hand-written case, agreement with a naive per-cell rule on random layouts, the
// Fig. 5b properties on a real VLA sample, WM = causal, and the grey rendering.
#include "tokenizers/mask.h"

#include <gtest/gtest.h>

#include "core/rng.h"

using namespace rynn::tok;

namespace {
// The rule of Fig. 5b stated per cell, with nothing shared with action_mask(): find each position's
// segment by scanning, then apply "causal, and an action query never sees a different action segment".
uint8_t naive_cell(const std::vector<Segment>& segs, int q, int k) {
  auto seg_of = [&](int p) {
    for (size_t i = 0; i < segs.size(); ++i)
      if (p >= segs[i].begin && p < segs[i].end) return int(i);
    return -1;
  };
  if (k > q) return 0;
  int sq = seg_of(q), sk = seg_of(k);
  bool q_act = segs[sq].kind == SegmentKind::kAction, k_act = segs[sk].kind == SegmentKind::kAction;
  if (q_act && k_act && sq != sk) return 0;
  return 1;
}

std::vector<Segment> random_layout(rynn::Rng& rng) {
  std::vector<Segment> segs;
  int at = 0;
  auto add = [&](SegmentKind k, int len) {
    segs.push_back({"s", k, at, at + len});
    at += len;
  };
  add(SegmentKind::kText, 1 + int(rng.randint(6)));
  int n = 1 + int(rng.randint(10));
  for (int i = 0; i < n; ++i) {
    // Interleave everything, including images between action blocks (WM-like) and back-to-back actions.
    int r = int(rng.randint(4));
    SegmentKind k = r == 0 ? SegmentKind::kImage : r == 1 ? SegmentKind::kState : SegmentKind::kAction;
    add(k, 1 + int(rng.randint(7)));
  }
  if (rng.randint(2)) add(SegmentKind::kEos, 1);
  return segs;
}
}  // namespace

TEST(Mask, Causal) {
  auto m = causal_mask(3);
  EXPECT_EQ(m, (std::vector<uint8_t>{1, 0, 0, 1, 1, 0, 1, 1, 1}));
}

TEST(Mask, ActionMaskByHand) {
  // text(2) action(2) image(1) action(2)
  std::vector<Segment> segs = {{"text", SegmentKind::kText, 0, 2},
                               {"action 0", SegmentKind::kAction, 2, 4},
                               {"front", SegmentKind::kImage, 4, 5},
                               {"action 1", SegmentKind::kAction, 5, 7}};
  std::vector<uint8_t> want = {
      1, 0, 0, 0, 0, 0, 0,  //
      1, 1, 0, 0, 0, 0, 0,  //
      1, 1, 1, 0, 0, 0, 0,  // action 0
      1, 1, 1, 1, 0, 0, 0,  //
      1, 1, 1, 1, 1, 0, 0,  // image: causal, sees action 0
      1, 1, 0, 0, 1, 1, 0,  // action 1: not action 0
      1, 1, 0, 0, 1, 1, 1,  //
  };
  EXPECT_EQ(action_mask(segs, 7), want);
}

TEST(Mask, AgreesWithNaiveRuleOnRandomLayouts) {
  rynn::Rng rng(42);
  int blocked_total = 0;
  for (int trial = 0; trial < 300; ++trial) {
    auto segs = random_layout(rng);
    int T = segs.back().end;
    auto m = action_mask(segs, T);
    ASSERT_EQ(m.size(), size_t(T) * T);
    for (int q = 0; q < T; ++q)
      for (int k = 0; k < T; ++k) {
        ASSERT_EQ(m[size_t(q) * T + k], naive_cell(segs, q, k)) << "trial " << trial << " q " << q << " k " << k;
        blocked_total += k <= q && !m[size_t(q) * T + k];
      }
  }
  EXPECT_GT(blocked_total, 1000);  // the random layouts exercised the action rule, not only causality
}

TEST(Mask, VlaActionTokensSeeImagesNotEarlierBlocks) {
  Vocab vocab({.text_size = 50, .codebook_size = 8});
  BinTokenizer state(BinStats{"state", {}, std::vector<double>(8, -1), std::vector<double>(8, 1)});
  BinTokenizer action(BinStats{"action", {}, std::vector<double>(7, -1), std::vector<double>(7, 1)});
  SequenceBuilder b(vocab, {.history = 2, .chunk = 3}, &state, action);
  VlaInput in;
  in.prompt = {1, 2, 3, 4};
  in.state.assign(8, 0.25f);
  CodeGrid g{3, 3, {0, 1, 2, 3, 4, 5, 6, 7, 0}};
  in.frames = {{g, g}, {g, g}};
  in.actions.assign(21, 0.1f);
  Sample s = b.build_vla(in);
  auto m = build_mask(s, MaskKind::kAction);
  const int T = s.size();
  std::vector<const Segment*> actions, images;
  for (const auto& seg : s.segments) {
    if (seg.kind == SegmentKind::kAction) actions.push_back(&seg);
    if (seg.kind == SegmentKind::kImage) images.push_back(&seg);
  }
  ASSERT_EQ(actions.size(), 3u);
  ASSERT_EQ(images.size(), 4u);
  for (size_t a = 0; a < actions.size(); ++a)
    for (int q = actions[a]->begin; q < actions[a]->end; ++q) {
      for (const Segment* im : images)
        for (int k = im->begin; k < im->end; ++k) ASSERT_EQ(m[size_t(q) * T + k], 1) << q << " " << k;
      for (size_t e = 0; e < a; ++e)  // earlier blocks, act_start and act_end included
        for (int k = actions[e]->begin; k < actions[e]->end; ++k) ASSERT_EQ(m[size_t(q) * T + k], 0) << q << " " << k;
      for (int k = actions[a]->begin; k <= q; ++k) ASSERT_EQ(m[size_t(q) * T + k], 1);  // own block so far
      for (int k = 0; k < s.prefix_len; ++k) ASSERT_EQ(m[size_t(q) * T + k], 1);      // text, state, images
    }
  // Causal mask on the same sample lets action 2 see action 0.
  auto c = build_mask(s, MaskKind::kCausal);
  EXPECT_EQ(c[size_t(actions[2]->begin) * T + actions[0]->begin], 1);
  EXPECT_EQ(m[size_t(actions[2]->begin) * T + actions[0]->begin], 0);
}

// The K 1 rows of the chunk-length ablation (configs/sweeps/chunk_t0.yaml): with one action block in the
// sample the action mask has nothing to block, so "mask" and "causal" train the same model. From K 2 on they
// differ. Real VLA layout: history 2, wrist + front camera, state.
TEST(Mask, ChunkOfOneIsCausalUnderTheActionMask) {
  Vocab vocab({.text_size = 50, .codebook_size = 8});
  BinTokenizer state(BinStats{"state", {}, std::vector<double>(8, -1), std::vector<double>(8, 1)});
  BinTokenizer action(BinStats{"action", {}, std::vector<double>(7, -1), std::vector<double>(7, 1)});
  CodeGrid g{3, 3, {0, 1, 2, 3, 4, 5, 6, 7, 0}};
  for (int32_t K : {1, 2}) {
    SequenceBuilder b(vocab, {.history = 2, .chunk = K}, &state, action);
    VlaInput in;
    in.prompt = {1, 2, 3};
    in.state.assign(8, -0.5f);
    in.frames = {{g, g}, {g, g}};
    in.actions.assign(size_t(7 * K), 0.3f);
    Sample s = b.build_vla(in);
    auto m = build_mask(s, MaskKind::kAction), c = build_mask(s, MaskKind::kCausal);
    if (K == 1)
      EXPECT_EQ(m, c);
    else
      EXPECT_NE(m, c);
  }
}

TEST(Mask, WorldModelIsCausal) {
  Vocab vocab({.text_size = 50, .codebook_size = 8});
  BinTokenizer action(BinStats{"action", {}, std::vector<double>(7, -1), std::vector<double>(7, 1)});
  SequenceBuilder b(vocab, {.state = false}, nullptr, action);
  CodeGrid g{2, 2, {0, 1, 2, 3}};
  Sample s = b.build_wm({{1, 2}, {g, g}, std::vector<float>(7, 0.f), {g, g}});
  EXPECT_EQ(build_mask(s, MaskKind::kAction), causal_mask(s.size()));
  EXPECT_EQ(action_mask(s.segments, s.size()), causal_mask(s.size()));  // one action block: rule never fires
}

TEST(Mask, Render) {
  std::vector<Segment> segs = {{"a", SegmentKind::kAction, 0, 1}, {"b", SegmentKind::kAction, 1, 2}};
  auto m = action_mask(segs, 2);  // [[1,0],[0,1]]
  auto img = render_mask(m, 2, segs, 2);
  ASSERT_EQ(img.size(), 16u);
  EXPECT_EQ(img[0], 255);      // (q0, k0)
  EXPECT_EQ(img[2], 96);       // (q0, k1) blocked, on a segment boundary
  EXPECT_EQ(img[2 * 4 + 0], 96);  // (q1, k0)
  EXPECT_EQ(img[3 * 4 + 3], 255);
}
