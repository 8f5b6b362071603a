#pragma once
// VLA and world-model (WM) sample builders: token ids, labels, loss kinds, segments.
//
// VLA sample (policy), frames oldest first, t-M+1 .. t (fewer at the start of an episode):
//   [bos] text [state] {img front, img wrist} x M  {action block} x K  [eos]
//   text = ids of vla_prompt(task) = "What action should the robot take to <task>?"
// WM sample (world model, one round):
//   [bos] text {img front, img wrist}_t  {action block}_t  {img front, img wrist}_{t+1}  [eos]
//   text = ids of kWmPrompt (no task text)
// Blocks:
//   image  = [img_start, (H, W grid-size tokens if grid_size_tokens), (row codes [+ row_break]) x rows, img_end]
//            (reference: [img_start, H, W, (row + newline) x rows, img_end]; its H, W count 32-px patches,
//            rynn's count code rows/cols)
//   action = [act_start, D action bins, act_end]
//   state  = [state_start, S state bins, state_end]
// Brackets mark the switches of SequenceConfig ([x] = optional; wrist images are dropped when wrist=false).
//
// Labels (next-token convention of Hugging Face, NOT shifted): labels[i] is the target for the token AT
// position i, i.e. the model computes CE(logits[i], labels[i + 1]) for i in [0, T-1); labels[0] is never
// used. labels[i] = ids[i] where supervised, -100 elsewhere. loss_kind[i] (same alignment) says which loss
// labels[i] belongs to: 0 none, 1 action CE, 2 image CE.
//   VLA: every token of every action block (act_start, bins, act_end) and eos -> kind 1.
//   WM:  every token of the t+1 image blocks (img_start ... img_end, incl. grid sizes, row breaks) and
//        eos -> kind 2. The input action block and t images are unsupervised.
//   Text, state and input images: -100, kind 0.
// prefix_len: index of the first act_start (the positions the continuous action head reads; VLA).
// action_target (VLA): (K, D) the clipped normalised chunk in [-1, 1], or its bin centres when
//   target_bin_centres (the reference's L1 target). WM: the normalised (1, D) input action.
#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "tokenizers/bins.h"
#include "tokenizers/image_codes.h"
#include "tokenizers/vocab.h"

namespace rynn::tok {

constexpr int32_t kIgnoreLabel = -100;
extern const char* const kWmPrompt;  // "Generate the next frame based on the current image and the action."
std::string vla_prompt(const std::string& task);  // "What action should the robot take to <task>?"

enum class SampleKind : uint8_t { kVla, kWm };
enum class LossKind : uint8_t { kNone = 0, kAction = 1, kImage = 2 };
enum class SegmentKind : uint8_t { kBos, kText, kState, kImage, kAction, kEos };
const char* segment_kind_name(SegmentKind k);

struct Segment {
  std::string name;  // "text", "state", "front t-1", "wrist t", "action 0", "front t+1", ...
  SegmentKind kind;
  int32_t begin, end;  // [begin, end) positions
  int32_t size() const { return end - begin; }
};

struct Sample {
  SampleKind kind = SampleKind::kVla;
  std::vector<int32_t> ids;        // (T)
  std::vector<int32_t> labels;     // (T), kIgnoreLabel where unsupervised
  std::vector<uint8_t> loss_kind;  // (T), LossKind values
  std::vector<Segment> segments;   // in order, covering [0, T)
  int32_t prefix_len = 0;
  int32_t chunk = 0, action_dim = 0;  // shape of action_target
  std::vector<float> action_target;   // (chunk, action_dim)
  std::vector<float> state;           // VLA with the state block: (S) clipped normalised state, else empty
  int32_t size() const { return int32_t(ids.size()); }
};

struct SequenceConfig {
  bool wrist = true;               // wrist camera images after each front image
  bool state = true;               // state block after the text (VLA only)
  std::vector<int32_t> state_drop{};  // state dims held at their range's midpoint (normalised 0): not seen
  int32_t history = 2;             // M: frames per VLA sample (fewer given at the start of an episode)
  int32_t chunk = 5;               // K: action blocks per VLA sample
  bool row_breaks = true;          // row_break after each row of codes
  bool grid_size_tokens = false;   // H, W tokens after img_start (needs Vocab max_grid >= rows, cols)
  bool bos = true;
  bool eos = true;                 // appended and supervised
  bool target_bin_centres = false; // action_target = bin centres instead of the normalised raw chunk
};

struct Frame {
  CodeGrid front;
  CodeGrid wrist;  // ignored when SequenceConfig::wrist is false
};

struct VlaInput {
  std::vector<int32_t> prompt;  // text ids of vla_prompt(task)
  std::vector<float> state;     // (S) raw state; ignored when SequenceConfig::state is false
  std::vector<Frame> frames;    // 1..M frames, oldest first, the last is time t
  std::vector<float> actions;   // (K, D) raw actions a_t .. a_{t+K-1}, row-major
};

struct WmInput {
  std::vector<int32_t> prompt;  // text ids of kWmPrompt
  Frame current;                // time t
  std::vector<float> action;    // (D) raw action a_t
  Frame next;                   // time t+1 (the supervised target)
};

class SequenceBuilder {
 public:
  // The builder keeps references: vocab and the bin tokenizers must outlive it. state_bins may be null
  // when cfg.state is false.
  SequenceBuilder(const Vocab& vocab, const SequenceConfig& cfg, const BinTokenizer* state_bins,
                  const BinTokenizer& action_bins);

  // Bad input (wrong frame count, wrong state/action size, a code outside the codebook, a prompt id
  // outside the text range): rynn::Error.
  Sample build_vla(const VlaInput& in) const;
  Sample build_wm(const WmInput& in) const;

  int32_t image_block_size(int32_t rows, int32_t cols) const;
  int32_t action_block_size() const { return action_bins_.dim() + 2; }
  // D action-bin ids (the inside of one action block) -> D raw actions (bin centres).
  std::vector<float> decode_action(const int32_t* bin_ids) const;
  const SequenceConfig& config() const { return cfg_; }

 private:
  struct Writer;
  void add_text(Writer& w, const std::vector<int32_t>& prompt) const;
  void add_image(Writer& w, const CodeGrid& g, const std::string& name, LossKind loss) const;
  void add_frame(Writer& w, const Frame& f, const std::string& when, LossKind loss) const;
  void add_action(Writer& w, const float* a, const std::string& name, LossKind loss) const;

  const Vocab& vocab_;
  SequenceConfig cfg_;
  const BinTokenizer* state_bins_;
  const BinTokenizer& action_bins_;
};

// For inspection (`rynn data tokens`): {"kind", "length", "prefix_len", "supervised",
// "segments": [{"name", "kind", "begin", "end", "length", "ids": "first..last described", "supervised"}]}
nlohmann::json sample_layout_json(const Sample& s, const Vocab& vocab);

}  // namespace rynn::tok
