// VLA / WM sequence builders: an exact hand-computed layout (M=2, K=2, D=7, 2x2 codes), the switches,
// labels and loss kinds, action targets, and bad input.
#include "tokenizers/sequence.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "core/check.h"

using namespace rynn::tok;

namespace {
// ids: text [0,100) special [100,110) codes [110,126) grid [126,130) state [130,386) action [386,642)
constexpr int BOS = 100, EOS = 101, IS = 103, IE = 104, RB = 105, AS = 106, AE = 107, SS = 108, SE = 109;
constexpr int C0 = 110, G0 = 125, S0 = 130, A0 = 386;  // grid n -> G0 + n

struct Fixture {
  Vocab vocab{{.text_size = 100, .codebook_size = 16, .state_bins = 256, .action_bins = 256, .max_grid = 4}};
  BinTokenizer state{BinStats{"state", {}, std::vector<double>(8, 0.0), std::vector<double>(8, 2.0)}};
  BinTokenizer action{BinStats{"action", {}, std::vector<double>(7, -1.0), std::vector<double>(7, 1.0)}};
};

CodeGrid grid(int a, int b, int c, int d) { return {2, 2, {a, b, c, d}}; }

// Raw values chosen away from bin edges: action -1 -> 0, -0.5 -> 63, 0 -> 127, 0.5 -> 191, 1 -> 254.
VlaInput vla_input(int n_frames) {
  VlaInput in;
  in.prompt = {7, 8, 9};
  in.state = {0, 1, 2, 1, 1, 1, 1, 0};  // bins 0 127 254 127 127 127 127 0
  for (int f = 0; f < n_frames; ++f) in.frames.push_back({grid(f, 1, 2, 3), grid(4 + f, 5, 6, 7)});
  in.actions = {-1, -0.5f, 0, 0.5f, 1, 0, 0,     // step 0
                0.5f, 0.5f, 0.5f, -0.5f, -1, 1, 0};  // step 1
  return in;
}

std::vector<int32_t> image(int a, int b, int c, int d) { return {IS, C0 + a, C0 + b, RB, C0 + c, C0 + d, RB, IE}; }

template <class... V>
std::vector<int32_t> cat(const V&... parts) {
  std::vector<int32_t> out;
  (out.insert(out.end(), parts.begin(), parts.end()), ...);
  return out;
}

std::string expect_error(const std::function<void()>& fn) {
  try {
    fn();
  } catch (const rynn::Error& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected rynn::Error";
  return "";
}
}  // namespace

TEST(Sequence, VlaLayoutByHand) {
  Fixture fx;
  SequenceBuilder b(fx.vocab, {.history = 2, .chunk = 2}, &fx.state, fx.action);
  Sample s = b.build_vla(vla_input(2));
  std::vector<int32_t> want = cat(
      std::vector<int32_t>{BOS, 7, 8, 9},
      std::vector<int32_t>{SS, S0 + 0, S0 + 127, S0 + 254, S0 + 127, S0 + 127, S0 + 127, S0 + 127, S0 + 0, SE},
      image(0, 1, 2, 3), image(4, 5, 6, 7),  // t-1: front, wrist
      image(1, 1, 2, 3), image(5, 5, 6, 7),  // t
      std::vector<int32_t>{AS, A0 + 0, A0 + 63, A0 + 127, A0 + 191, A0 + 254, A0 + 127, A0 + 127, AE},
      std::vector<int32_t>{AS, A0 + 191, A0 + 191, A0 + 191, A0 + 63, A0 + 0, A0 + 254, A0 + 127, AE},
      std::vector<int32_t>{EOS});
  ASSERT_EQ(s.ids, want);
  EXPECT_EQ(s.size(), 65);
  EXPECT_EQ(s.kind, SampleKind::kVla);
  EXPECT_EQ(s.prefix_len, 46);  // 1 + 3 + 10 + 4 x 8
  for (int i = 0; i < s.size(); ++i) {
    bool sup = i >= 46;
    EXPECT_EQ(s.labels[i], sup ? s.ids[i] : kIgnoreLabel) << i;
    EXPECT_EQ(s.loss_kind[i], sup ? uint8_t(LossKind::kAction) : uint8_t(LossKind::kNone)) << i;
  }
  std::vector<std::tuple<std::string, SegmentKind, int, int>> segs;
  for (const auto& g : s.segments) segs.emplace_back(g.name, g.kind, g.begin, g.end);
  using K = SegmentKind;
  EXPECT_EQ(segs, (std::vector<std::tuple<std::string, SegmentKind, int, int>>{
                      {"bos", K::kBos, 0, 1},          {"text", K::kText, 1, 4},       {"state", K::kState, 4, 14},
                      {"front t-1", K::kImage, 14, 22}, {"wrist t-1", K::kImage, 22, 30}, {"front t", K::kImage, 30, 38},
                      {"wrist t", K::kImage, 38, 46},   {"action 0", K::kAction, 46, 55}, {"action 1", K::kAction, 55, 64},
                      {"eos", K::kEos, 64, 65}}));
  // Continuous target: the clipped normalised chunk, (K, D) = (2, 7).
  ASSERT_EQ(s.action_target.size(), 14u);
  EXPECT_EQ(s.chunk, 2);
  EXPECT_EQ(s.action_dim, 7);
  EXPECT_NEAR(s.action_target[0], -1.0, 1e-6);
  EXPECT_NEAR(s.action_target[3], 0.5, 1e-6);
  EXPECT_NEAR(s.action_target[12], 1.0, 1e-6);
  // The normalised state for a head that takes it (model.head_state): its bins above are 0, 127, 254, ...
  const auto in = vla_input(2);
  ASSERT_EQ(s.state.size(), 8u);
  EXPECT_EQ(s.state, fx.state.normalised(in.state.data()));
  EXPECT_NEAR(s.state[0], -1.0, 1e-6);
  EXPECT_NEAR(s.state[2], 1.0, 1e-6);
  EXPECT_NEAR(s.state[1], 0.0, 1e-2);
  auto j = sample_layout_json(s, fx.vocab);
  EXPECT_EQ(j["segments"][7]["ids"], "act_start .. act_end");
  EXPECT_EQ(j["supervised"], 19);
}

TEST(Sequence, FirstStepHasOneFrame) {
  Fixture fx;
  SequenceBuilder b(fx.vocab, {.history = 2, .chunk = 2}, &fx.state, fx.action);
  Sample s = b.build_vla(vla_input(1));
  EXPECT_EQ(s.size(), 65 - 16);
  EXPECT_EQ(s.prefix_len, 30);
  EXPECT_EQ(s.segments[3].name, "front t");
  EXPECT_EQ(s.segments[4].name, "wrist t");
  EXPECT_EQ(s.ids[30], AS);
}

TEST(Sequence, Switches) {
  Fixture fx;
  {  // no wrist, no state, no row breaks, no bos/eos
    SequenceBuilder b(fx.vocab, {.wrist = false, .state = false, .history = 2, .chunk = 2, .row_breaks = false,
                                 .bos = false, .eos = false},
                      nullptr, fx.action);
    Sample s = b.build_vla(vla_input(2));
    std::vector<int32_t> want = cat(std::vector<int32_t>{7, 8, 9}, std::vector<int32_t>{IS, C0, C0 + 1, C0 + 2, C0 + 3, IE},
                                    std::vector<int32_t>{IS, C0 + 1, C0 + 1, C0 + 2, C0 + 3, IE});
    EXPECT_EQ(std::vector<int32_t>(s.ids.begin(), s.ids.begin() + 15), want);
    EXPECT_EQ(s.size(), 15 + 18);
    EXPECT_EQ(s.prefix_len, 15);
    EXPECT_EQ(b.image_block_size(2, 2), 6);
  }
  {  // grid-size tokens, as the reference: [img_start, H, W, ...]
    SequenceBuilder b(fx.vocab, {.history = 1, .chunk = 1, .grid_size_tokens = true}, &fx.state, fx.action);
    VlaInput in = vla_input(1);
    in.actions.resize(7);
    Sample s = b.build_vla(in);
    EXPECT_EQ(std::vector<int32_t>(s.ids.begin() + 14, s.ids.begin() + 24),
              (std::vector<int32_t>{IS, G0 + 2, G0 + 2, C0, C0 + 1, RB, C0 + 2, C0 + 3, RB, IE}));
    EXPECT_EQ(b.image_block_size(16, 16), 276);  // the reference's 276 tokens at 16x16 codes
  }
  {  // bin-centre target (reference)
    SequenceBuilder b(fx.vocab, {.history = 2, .chunk = 2, .target_bin_centres = true}, &fx.state, fx.action);
    Sample s = b.build_vla(vla_input(2));
    EXPECT_NEAR(s.action_target[0], fx.action.centre(0), 1e-7);  // -1 + 1/255
    EXPECT_NEAR(s.action_target[4], fx.action.centre(254), 1e-7);
    EXPECT_NE(s.action_target[0], -1.0f);
  }
}

// sequence.state_drop: the dropped dims read as their range's midpoint (bin 127 of [0, 2]) whatever they hold,
// the others as before; the normalised state for the head says 0 there.
TEST(Sequence, StateDropHidesDims) {
  Fixture fx;
  SequenceBuilder b(fx.vocab, {.state_drop = {6, 7}, .history = 2, .chunk = 2}, &fx.state, fx.action);
  auto in = vla_input(2);
  in.state[6] = 0.1f;
  in.state[7] = 1.9f;
  Sample s = b.build_vla(in);
  // state block: SS at 4, the 8 bins at 5..12, SE at 13
  EXPECT_EQ(std::vector<int32_t>(s.ids.begin() + 4, s.ids.begin() + 14),
            (std::vector<int32_t>{SS, S0 + 0, S0 + 127, S0 + 254, S0 + 127, S0 + 127, S0 + 127, S0 + 127, S0 + 127, SE}));
  EXPECT_NEAR(s.state[6], 0.0, 1e-6);
  EXPECT_NEAR(s.state[7], 0.0, 1e-6);
  EXPECT_NEAR(s.state[2], 1.0, 1e-6);
  in.state[6] = 2.0f;  // another gripper: the same sequence
  in.state[7] = 0.0f;
  EXPECT_EQ(b.build_vla(in).ids, s.ids);
  in.state[0] = 2.0f;  // a kept dim still counts
  EXPECT_NE(b.build_vla(in).ids, s.ids);
  // without state_drop the gripper dims show
  SequenceBuilder plain(fx.vocab, {.history = 2, .chunk = 2}, &fx.state, fx.action);
  EXPECT_NE(plain.build_vla(vla_input(2)).ids[5 + 7], S0 + 127);
  EXPECT_NE(expect_error([&] { SequenceBuilder(fx.vocab, {.state_drop = {8}}, &fx.state, fx.action); })
                .find("state_drop dim 8 is outside the state's 0..7"),
            std::string::npos);
  EXPECT_NE(expect_error([&] { SequenceBuilder(fx.vocab, {.state = false, .state_drop = {6}}, nullptr, fx.action); })
                .find("state block is off"),
            std::string::npos);
}

TEST(Sequence, WorldModelLayoutByHand) {
  Fixture fx;
  SequenceBuilder b(fx.vocab, {}, &fx.state, fx.action);
  WmInput in;
  in.prompt = {3, 4};
  in.current = {grid(0, 1, 2, 3), grid(4, 5, 6, 7)};
  in.action = {0, 0, 0, 0, 0, 0, 1};
  in.next = {grid(8, 9, 10, 11), grid(12, 13, 14, 15)};
  Sample s = b.build_wm(in);
  std::vector<int32_t> act = {AS, A0 + 127, A0 + 127, A0 + 127, A0 + 127, A0 + 127, A0 + 127, A0 + 254, AE};
  std::vector<int32_t> want = cat(std::vector<int32_t>{BOS, 3, 4}, image(0, 1, 2, 3), image(4, 5, 6, 7), act,
                                  image(8, 9, 10, 11), image(12, 13, 14, 15), std::vector<int32_t>{EOS});
  ASSERT_EQ(s.ids, want);
  EXPECT_EQ(s.kind, SampleKind::kWm);
  EXPECT_EQ(s.prefix_len, 19);
  const int first_target = 3 + 16 + 9;  // 28: front t+1 starts here
  for (int i = 0; i < s.size(); ++i) {
    bool sup = i >= first_target;
    EXPECT_EQ(s.labels[i], sup ? s.ids[i] : kIgnoreLabel) << i;
    EXPECT_EQ(s.loss_kind[i], sup ? uint8_t(LossKind::kImage) : uint8_t(LossKind::kNone)) << i;
  }
  EXPECT_EQ(s.segments[4].name, "action t");
  EXPECT_EQ(s.segments[5].name, "front t+1");
  EXPECT_EQ(s.segments[6].name, "wrist t+1");
  EXPECT_EQ(s.action_target.size(), 7u);
}

TEST(Sequence, DecodeActionAndPrompts) {
  Fixture fx;
  SequenceBuilder b(fx.vocab, {.history = 2, .chunk = 2}, &fx.state, fx.action);
  Sample s = b.build_vla(vla_input(2));
  auto a = b.decode_action(&s.ids[47]);  // inside "action 0"
  std::vector<float> raw = {-1, -0.5f, 0, 0.5f, 1, 0, 0};
  for (int d = 0; d < 7; ++d) EXPECT_NEAR(a[d], raw[d], 1.0 / 255 + 1e-6) << d;
  EXPECT_EQ(vla_prompt("open the top drawer"), "What action should the robot take to open the top drawer?");
  EXPECT_STREQ(kWmPrompt, "Generate the next frame based on the current image and the action.");
}

TEST(Sequence, BadInput) {
  Fixture fx;
  SequenceBuilder b(fx.vocab, {.history = 2, .chunk = 2}, &fx.state, fx.action);
  EXPECT_NE(expect_error([&] { b.build_vla(vla_input(3)); }).find("3 frames given, expected 1..2"), std::string::npos);
  EXPECT_NE(expect_error([&] { b.build_vla(vla_input(0)); }).find("0 frames"), std::string::npos);
  VlaInput in = vla_input(2);
  in.actions.pop_back();
  EXPECT_NE(expect_error([&] { b.build_vla(in); }).find("K x D = 2 x 7"), std::string::npos);
  in = vla_input(2);
  in.frames[1].front.codes[2] = 16;
  EXPECT_NE(expect_error([&] { b.build_vla(in); }).find("front t: code 16 at (1, 0) outside the codebook"),
            std::string::npos);
  in = vla_input(2);
  in.frames[0].wrist = {};
  EXPECT_NE(expect_error([&] { b.build_vla(in); }).find("wrist t-1"), std::string::npos);
  in = vla_input(2);
  in.frames[0].front.rows = 3;
  EXPECT_NE(expect_error([&] { b.build_vla(in); }).find("3x2 but holds 4 codes"), std::string::npos);
  in = vla_input(2);
  in.prompt.push_back(100);  // bos id is not text
  EXPECT_NE(expect_error([&] { b.build_vla(in); }).find("outside the text range"), std::string::npos);
  in = vla_input(2);
  in.state.pop_back();
  EXPECT_NE(expect_error([&] { b.build_vla(in); }).find("state has 7 values"), std::string::npos);
  EXPECT_THROW(SequenceBuilder(fx.vocab, {.state = true}, nullptr, fx.action), rynn::Error);
  SequenceBuilder g(fx.vocab, {.history = 1, .chunk = 1, .grid_size_tokens = true}, &fx.state, fx.action);
  VlaInput big = vla_input(1);
  big.actions.resize(7);
  big.frames[0].front = {5, 1, {0, 1, 2, 3, 4}};
  EXPECT_NE(expect_error([&] { g.build_vla(big); }).find("max_grid 4"), std::string::npos);
}
