#include "tokenizers/sequence.h"

#include <algorithm>
#include <nlohmann/json.hpp>

#include "core/check.h"

namespace rynn::tok {

const char* const kWmPrompt = "Generate the next frame based on the current image and the action.";

std::string vla_prompt(const std::string& task) { return "What action should the robot take to " + task + "?"; }

const char* segment_kind_name(SegmentKind k) {
  switch (k) {
    case SegmentKind::kBos: return "bos";
    case SegmentKind::kText: return "text";
    case SegmentKind::kState: return "state";
    case SegmentKind::kImage: return "image";
    case SegmentKind::kAction: return "action";
    case SegmentKind::kEos: return "eos";
  }
  return "?";
}

// Appends tokens to a sample, one segment at a time.
struct SequenceBuilder::Writer {
  Sample& s;
  int32_t seg_begin = 0;
  void push(int32_t id, LossKind loss) {
    s.ids.push_back(id);
    s.labels.push_back(loss == LossKind::kNone ? kIgnoreLabel : id);
    s.loss_kind.push_back(uint8_t(loss));
  }
  void begin() { seg_begin = s.size(); }
  void end(std::string name, SegmentKind kind) { s.segments.push_back({std::move(name), kind, seg_begin, s.size()}); }
};

SequenceBuilder::SequenceBuilder(const Vocab& vocab, const SequenceConfig& cfg, const BinTokenizer* state_bins,
                                 const BinTokenizer& action_bins)
    : vocab_(vocab), cfg_(cfg), state_bins_(state_bins), action_bins_(action_bins) {
  if (cfg.history < 1) throw_error("sequence: history ", cfg.history, " < 1");
  if (cfg.chunk < 1) throw_error("sequence: chunk ", cfg.chunk, " < 1");
  if (cfg.state && !state_bins) throw_error("sequence: state is on but no state bin statistics were given");
  if (action_bins.n_bins() != vocab.range(RangeKind::kActionBin).size())
    throw_error("sequence: action bins (", action_bins.n_bins(), ") != vocab action_bins (",
                vocab.range(RangeKind::kActionBin).size(), ")");
  if (cfg.state && state_bins->n_bins() != vocab.range(RangeKind::kStateBin).size())
    throw_error("sequence: state bins (", state_bins->n_bins(), ") != vocab state_bins (",
                vocab.range(RangeKind::kStateBin).size(), ")");
  if (!cfg.state_drop.empty() && !cfg.state) throw_error("sequence: state_drop is set but the state block is off");
  for (int32_t d : cfg.state_drop)
    if (d < 0 || d >= state_bins->dim())
      throw_error("sequence: state_drop dim ", d, " is outside the state's 0..", state_bins->dim() - 1);
}

int32_t SequenceBuilder::image_block_size(int32_t rows, int32_t cols) const {
  return 2 + (cfg_.grid_size_tokens ? 2 : 0) + rows * (cols + (cfg_.row_breaks ? 1 : 0));
}

void SequenceBuilder::add_text(Writer& w, const std::vector<int32_t>& prompt) const {
  if (cfg_.bos) {
    w.begin();
    w.push(vocab_.special(Special::kBos), LossKind::kNone);
    w.end("bos", SegmentKind::kBos);
  }
  const IdRange& text = vocab_.range(RangeKind::kText);
  w.begin();
  for (size_t i = 0; i < prompt.size(); ++i) {
    if (!text.contains(prompt[i]))
      throw_error("sequence: prompt token ", i, " = ", prompt[i], " is outside the text range [0, ", text.end, ")");
    w.push(prompt[i], LossKind::kNone);
  }
  w.end("text", SegmentKind::kText);
}

void SequenceBuilder::add_image(Writer& w, const CodeGrid& g, const std::string& name, LossKind loss) const {
  check_code_grid(g, vocab_.range(RangeKind::kImageCode).size(), name);
  w.begin();
  w.push(vocab_.special(Special::kImgStart), loss);
  if (cfg_.grid_size_tokens) {
    int32_t max_grid = vocab_.range(RangeKind::kGridSize).size();
    if (g.rows > max_grid || g.cols > max_grid)
      throw_error(name, ": code grid ", g.rows, "x", g.cols, " needs grid-size tokens up to ",
                  std::max(g.rows, g.cols), " but the vocab has max_grid ", max_grid);
    w.push(vocab_.grid_size(g.rows), loss);
    w.push(vocab_.grid_size(g.cols), loss);
  }
  for (int32_t r = 0; r < g.rows; ++r) {
    for (int32_t c = 0; c < g.cols; ++c) w.push(vocab_.image_code(g.at(r, c)), loss);
    if (cfg_.row_breaks) w.push(vocab_.special(Special::kRowBreak), loss);
  }
  w.push(vocab_.special(Special::kImgEnd), loss);
  w.end(name, SegmentKind::kImage);
}

void SequenceBuilder::add_frame(Writer& w, const Frame& f, const std::string& when, LossKind loss) const {
  add_image(w, f.front, "front " + when, loss);
  if (cfg_.wrist) {
    if (f.wrist.empty()) throw_error("wrist ", when, ": wrist camera is on but the frame has no wrist image");
    add_image(w, f.wrist, "wrist " + when, loss);
  }
}

void SequenceBuilder::add_action(Writer& w, const float* a, const std::string& name, LossKind loss) const {
  std::vector<int32_t> bins = action_bins_.encode(a);
  w.begin();
  w.push(vocab_.special(Special::kActStart), loss);
  for (int32_t b : bins) w.push(vocab_.action_bin(b), loss);
  w.push(vocab_.special(Special::kActEnd), loss);
  w.end(name, SegmentKind::kAction);
}

static std::string time_name(int offset) {
  std::string s = "t";
  if (offset > 0) s.push_back('+');
  if (offset != 0) s.append(std::to_string(offset));
  return s;
}

Sample SequenceBuilder::build_vla(const VlaInput& in) const {
  const int32_t K = cfg_.chunk, D = action_bins_.dim();
  const int32_t n_frames = int32_t(in.frames.size());
  if (n_frames < 1 || n_frames > cfg_.history)
    throw_error("VLA sample: ", n_frames, " frames given, expected 1..", cfg_.history, " (history M)");
  if (in.actions.size() != size_t(K) * D)
    throw_error("VLA sample: action chunk has ", in.actions.size(), " values, expected K x D = ", K, " x ", D);
  Sample s;
  s.kind = SampleKind::kVla;
  Writer w{s};
  add_text(w, in.prompt);
  if (cfg_.state) {
    if (in.state.size() != size_t(state_bins_->dim()))
      throw_error("VLA sample: state has ", in.state.size(), " values, the state statistics have ",
                  state_bins_->dim());
    // (S) the state, its state_drop dims replaced by their range's midpoint: the same token whatever they were.
    std::vector<float> state = in.state;
    for (int32_t d : cfg_.state_drop) state[d] = float(state_bins_->unnormalise(0.0, d));
    std::vector<int32_t> bins = state_bins_->encode(state.data());
    s.state = state_bins_->normalised(state.data());
    w.begin();
    w.push(vocab_.special(Special::kStateStart), LossKind::kNone);
    for (int32_t b : bins) w.push(vocab_.state_bin(b), LossKind::kNone);
    w.push(vocab_.special(Special::kStateEnd), LossKind::kNone);
    w.end("state", SegmentKind::kState);
  }
  for (int32_t f = 0; f < n_frames; ++f) add_frame(w, in.frames[f], time_name(f - (n_frames - 1)), LossKind::kNone);
  s.prefix_len = s.size();
  for (int32_t k = 0; k < K; ++k) add_action(w, in.actions.data() + size_t(k) * D, "action " + std::to_string(k), LossKind::kAction);
  if (cfg_.eos) {
    w.begin();
    w.push(vocab_.special(Special::kEos), LossKind::kAction);
    w.end("eos", SegmentKind::kEos);
  }
  s.chunk = K;
  s.action_dim = D;
  s.action_target.reserve(size_t(K) * D);
  for (int32_t k = 0; k < K; ++k) {
    auto row = action_bins_.normalised(in.actions.data() + size_t(k) * D, cfg_.target_bin_centres);
    s.action_target.insert(s.action_target.end(), row.begin(), row.end());
  }
  return s;
}

Sample SequenceBuilder::build_wm(const WmInput& in) const {
  const int32_t D = action_bins_.dim();
  if (in.action.size() != size_t(D))
    throw_error("WM sample: action has ", in.action.size(), " values, the action statistics have ", D);
  Sample s;
  s.kind = SampleKind::kWm;
  Writer w{s};
  add_text(w, in.prompt);
  add_frame(w, in.current, "t", LossKind::kNone);
  s.prefix_len = s.size();
  add_action(w, in.action.data(), "action t", LossKind::kNone);
  add_frame(w, in.next, "t+1", LossKind::kImage);
  if (cfg_.eos) {
    w.begin();
    w.push(vocab_.special(Special::kEos), LossKind::kImage);
    w.end("eos", SegmentKind::kEos);
  }
  s.chunk = 1;
  s.action_dim = D;
  s.action_target = action_bins_.normalised(in.action.data(), cfg_.target_bin_centres);
  return s;
}

std::vector<float> SequenceBuilder::decode_action(const int32_t* bin_ids) const {
  std::vector<int32_t> bins(action_bins_.dim());
  for (int32_t d = 0; d < action_bins_.dim(); ++d) bins[d] = vocab_.action_bin_of(bin_ids[d]);
  return action_bins_.decode(bins.data());
}

nlohmann::json sample_layout_json(const Sample& s, const Vocab& vocab) {
  nlohmann::json segs = nlohmann::json::array();
  int64_t supervised_total = 0;
  for (const auto& seg : s.segments) {
    int64_t sup = 0;
    for (int32_t i = seg.begin; i < seg.end; ++i) sup += s.labels[i] != kIgnoreLabel;
    supervised_total += sup;
    std::string ids = seg.size() == 0 ? "" : vocab.describe(s.ids[seg.begin]);
    if (seg.size() > 1) ids += " .. " + vocab.describe(s.ids[seg.end - 1]);
    segs.push_back({{"name", seg.name},
                    {"kind", segment_kind_name(seg.kind)},
                    {"begin", seg.begin},
                    {"end", seg.end},
                    {"length", seg.size()},
                    {"ids", ids},
                    {"supervised", sup}});
  }
  return {{"kind", s.kind == SampleKind::kVla ? "vla" : "wm"},
          {"length", s.size()},
          {"prefix_len", s.prefix_len},
          {"supervised", supervised_total},
          {"segments", segs}};
}

}  // namespace rynn::tok
