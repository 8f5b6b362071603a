#include "train/tokenizer_set.h"

#include <filesystem>
#include <iomanip>
#include <sstream>
#include <nlohmann/json.hpp>

#include "core/check.h"
#include "core/safetensors.h"
#include "core/text_file.h"
#include "tokenizers/vq_image_tokenizer.h"

namespace rynn::train {

namespace fs = std::filesystem;

tok::SequenceConfig sequence_config(const RunConfig& cfg) {
  tok::SequenceConfig s;
  s.wrist = cfg.sequence.wrist;
  s.state = cfg.sequence.state;
  s.state_drop.assign(cfg.sequence.state_drop.begin(), cfg.sequence.state_drop.end());
  s.history = (int32_t)cfg.sequence.history;
  s.chunk = (int32_t)cfg.sequence.chunk;
  s.row_breaks = cfg.sequence.row_breaks;
  s.target_bin_centres = cfg.sequence.target_bin_centres;
  return s;
}

void TokenizerSet::finish(const RunConfig& cfg) {
  tok::VocabConfig vc;
  vc.text_size = bpe.size();
  vc.codebook_size = image->codebook_size();
  vc.state_bins = 256;
  vc.action_bins = 256;
  vocab = std::make_unique<tok::Vocab>(vc);
  builder = std::make_unique<tok::SequenceBuilder>(*vocab, sequence_config(cfg), cfg.sequence.state ? state_bins.get() : nullptr,
                                                   *action_bins);
  wm_prompt = bpe.encode(tok::kWmPrompt);
}

namespace {

// The min/max statistics of every state and action of the episodes.
struct EpisodeBinStats {
  tok::BinStats state, action;
};

EpisodeBinStats episode_bin_stats(const std::vector<data::Episode>& eps) {
  std::vector<float> states, actions;
  int sd = eps.at(0).state_dim, ad = eps.at(0).action_dim;
  int64_t frames = 0;
  for (auto& e : eps) {
    if (e.state_dim != sd || e.action_dim != ad)
      throw_error("episodes disagree on state/action dimensions (", sd, "/", ad, " vs ", e.state_dim, "/", e.action_dim, ")");
    states.insert(states.end(), e.state.begin(), e.state.end());
    actions.insert(actions.end(), e.actions.begin(), e.actions.end());
    frames += e.length;
  }
  return {tok::compute_bin_stats(states.data(), frames, sd, {}, "state"),
          tok::compute_bin_stats(actions.data(), frames, ad, {}, "action")};
}

std::string short_number(double x) {
  std::ostringstream o;
  o << std::setprecision(7) << x;  // enough to tell apart bounds that move in the 6th digit (angles near pi)
  return o.str();
}

// `bins` widened to cover `data` too; one line per widened bound in `log`.
std::unique_ptr<tok::BinTokenizer> widened(const tok::BinTokenizer& bins, const tok::BinStats& data,
                                           std::vector<std::string>& log) {
  tok::BinStats s = bins.stats();
  if (data.dim() != s.dim())
    throw_error("train.init_bins: widen: the data have ", data.dim(), " ", s.name, " dimensions, the bins of "
                "train.init_from ", s.dim());
  for (int d = 0; d < s.dim(); ++d) {
    if (data.lo[d] < s.lo[d]) {
      log.push_back(s.name + "[" + std::to_string(d) + "]: min " + short_number(s.lo[d]) + " -> " + short_number(data.lo[d]));
      s.lo[d] = data.lo[d];
    }
    if (data.hi[d] > s.hi[d]) {
      log.push_back(s.name + "[" + std::to_string(d) + "]: max " + short_number(s.hi[d]) + " -> " + short_number(data.hi[d]));
      s.hi[d] = data.hi[d];
    }
  }
  return std::make_unique<tok::BinTokenizer>(s, bins.n_bins(), "train.init_bins");
}

}  // namespace

TokenizerSet TokenizerSet::build(const RunConfig& cfg, const std::vector<data::Episode>& train_eps,
                                 std::shared_ptr<const tok::ImageTokenizer> image) {
  TokenizerSet t;
  std::vector<std::string> corpus{tok::kWmPrompt};
  for (auto& e : train_eps) corpus.push_back(tok::vla_prompt(e.instruction));
  EpisodeBinStats stats = episode_bin_stats(train_eps);
  tok::BpeTrainConfig bc;
  bc.vocab_size = (int32_t)cfg.sequence.text_vocab;
  t.bpe = tok::Bpe::train(corpus, bc);
  t.state_bins = std::make_unique<tok::BinTokenizer>(stats.state);
  t.action_bins = std::make_unique<tok::BinTokenizer>(stats.action);
  t.image = std::move(image);
  t.finish(cfg);
  return t;
}

std::vector<std::string> TokenizerSet::widen_bins(const RunConfig& cfg, const std::vector<data::Episode>& train_eps) {
  EpisodeBinStats stats = episode_bin_stats(train_eps);
  std::vector<std::string> log;
  state_bins = widened(*state_bins, stats.state, log);
  action_bins = widened(*action_bins, stats.action, log);
  finish(cfg);  // the sequence builder holds the bins by reference (the vocabulary's sizes are unchanged)
  return log;
}

TokenizerSet TokenizerSet::load(const RunConfig& cfg, const std::string& dir, std::shared_ptr<const tok::ImageTokenizer> image) {
  TokenizerSet t;
  t.bpe = tok::Bpe::load((fs::path(dir) / "tokenizer.json").string());
  t.state_bins = std::make_unique<tok::BinTokenizer>(tok::BinTokenizer::load((fs::path(dir) / "state_bins.json").string()));
  t.action_bins = std::make_unique<tok::BinTokenizer>(tok::BinTokenizer::load((fs::path(dir) / "action_bins.json").string()));
  t.image = std::move(image);
  t.finish(cfg);
  return t;
}

void TokenizerSet::save(const std::string& dir) const {
  fs::create_directories(dir);
  bpe.save((fs::path(dir) / "tokenizer.json").string());
  state_bins->save((fs::path(dir) / "state_bins.json").string());
  action_bins->save((fs::path(dir) / "action_bins.json").string());
  write_file_atomic((fs::path(dir) / "vocab.json").string(), vocab->to_json().dump(2) + "\n");
}

std::vector<int32_t> TokenizerSet::prompt_ids(const std::string& instruction) const {
  return bpe.encode(tok::vla_prompt(instruction));
}

data::TokenizedEpisode TokenizerSet::encode(const data::Episode& e, bool wrist) const {
  data::TokenizedEpisode t;
  t.vla_prompt = prompt_ids(e.instruction);
  t.state_dim = e.state_dim;
  t.action_dim = e.action_dim;
  t.state = e.state;
  t.actions = e.actions;
  const size_t frame = (size_t)e.height * e.width * 3;
  std::vector<tok::ImageView> fv, wv;
  for (int64_t i = 0; i < e.length; ++i) {
    fv.push_back({e.front.data() + i * frame, e.height, e.width, 3});
    if (wrist) wv.push_back({e.wrist.data() + i * frame, e.height, e.width, 3});
  }
  if (auto* vq = dynamic_cast<const tok::VqImageTokenizer*>(image.get())) {  // one network pass per 32 frames
    t.front = vq->encode_batch(fv);
    if (wrist) t.wrist = vq->encode_batch(wv);
    return t;
  }
  for (auto& v : fv) t.front.push_back(image->encode(v));
  for (auto& v : wv) t.wrist.push_back(image->encode(v));
  return t;
}

void save_image_tokenizer_record(const std::string& tok_dir, const std::string& vq_dir) {
  const nlohmann::json j = {{"vq_dir", vq_dir}, {"fingerprint", tok::VqImageTokenizer::fingerprint(vq_dir)}};
  write_file_atomic((fs::path(tok_dir) / "image_tokenizer.json").string(), j.dump(2) + "\n");
}

void check_image_tokenizer_record(const std::string& tok_dir, const std::string& vq_dir, const std::string& what) {
  const fs::path rec = fs::path(tok_dir) / "image_tokenizer.json";
  if (!fs::exists(rec)) return;
  const nlohmann::json j = nlohmann::json::parse(read_text_file(rec.string()), nullptr, false);
  if (!j.is_object() || !j.contains("fingerprint") || !j["fingerprint"].is_string())
    throw_error(rec.string(), ": fingerprint: missing or not a string");
  const std::string had = j["fingerprint"], now = tok::VqImageTokenizer::fingerprint(vq_dir);
  if (had == now) return;
  const std::string was = j.value("vq_dir", std::string("?"));
  throw_error(what, " was trained with the image tokenizer ", was, " (fingerprint ", had, "); vq.dir ", vq_dir,
              now.empty() ? " holds none" : " holds another (fingerprint " + now + ")",
              ": its image-code embeddings would read other codes (point vq.dir at ", was, ")");
}

}  // namespace rynn::train
