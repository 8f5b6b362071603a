#pragma once
// The four tokenizers of a run and their shared vocabulary, saved in <run>/tokenizer/:
//   tokenizer.json (byte-level BPE trained on the instructions and prompts), state_bins.json,
//   action_bins.json (statistics of the training episodes), vocab.json (the id layout, for inspection);
// the image tokenizer (VQ-GAN) lives in its own directory (vq.dir) and is shared by runs; image_tokenizer.json
// records which one the run's image codes came from (its directory and fingerprint).
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "data/episode.h"
#include "data/sampler.h"
#include "tokenizers/bins.h"
#include "tokenizers/bpe.h"
#include "tokenizers/image_codes.h"
#include "tokenizers/sequence.h"
#include "tokenizers/vocab.h"
#include "train/run_config.h"

namespace rynn::train {

struct TokenizerSet {
  tok::Bpe bpe;
  std::unique_ptr<tok::BinTokenizer> state_bins, action_bins;
  std::shared_ptr<const tok::ImageTokenizer> image;
  std::unique_ptr<tok::Vocab> vocab;
  std::unique_ptr<tok::SequenceBuilder> builder;
  std::vector<int32_t> wm_prompt;

  // Trains the BPE and computes the bin statistics from the training episodes.
  static TokenizerSet build(const RunConfig& cfg, const std::vector<data::Episode>& train_eps,
                            std::shared_ptr<const tok::ImageTokenizer> image);
  static TokenizerSet load(const RunConfig& cfg, const std::string& dir, std::shared_ptr<const tok::ImageTokenizer> image);
  void save(const std::string& dir) const;
  // Widens the state and action bins to the union of their range and the training episodes' (min/max per
  // dimension), for a run started from another one's tokenizers on data that reach past them. Returns one line per
  // widened dimension ("action[1]: max 0.7472925 -> 1"), empty when the bins already cover the data.
  std::vector<std::string> widen_bins(const RunConfig& cfg, const std::vector<data::Episode>& train_eps);

  // Every frame encoded by the image tokenizer, the prompt tokenized.
  data::TokenizedEpisode encode(const data::Episode& e, bool wrist) const;
  std::vector<int32_t> prompt_ids(const std::string& instruction) const;

 private:
  void finish(const RunConfig& cfg);
};

tok::SequenceConfig sequence_config(const RunConfig& cfg);

// Writes <tok_dir>/image_tokenizer.json: {"vq_dir": vq_dir, "fingerprint": VqImageTokenizer::fingerprint(vq_dir)}.
void save_image_tokenizer_record(const std::string& tok_dir, const std::string& vq_dir);
// Throws rynn::Error, starting with `what`, when <tok_dir>/image_tokenizer.json names another image tokenizer than
// the one in vq_dir (another fingerprint, or vq_dir holds none): the run's image-code embeddings and outputs were
// trained on that tokenizer's codes. A run without the record (made before 2026-12-23) is not checked.
void check_image_tokenizer_record(const std::string& tok_dir, const std::string& vq_dir, const std::string& what);

}  // namespace rynn::train
