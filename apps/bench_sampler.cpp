// needs: train data
// rynn bench sampler CONFIG [key=value ...]: samples/s the mixed VLA/WM sampler (data/sampler.h) delivers at a
// config, built on one thread, against samples/s the config's training step consumes (issue 6: the sampler
// must be faster than the trainer). The setup is the trainer's: episodes, split, tokenizers, frames encoded once.
#include <algorithm>
#include <time.h>

#include <chrono>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "apps/command.h"
#include "core/check.h"
#include "core/optim.h"
#include "core/rng.h"
#include "core/threading.h"
#include "data/preprocess.h"
#include "data/sampler.h"
#include "train/dataset.h"
#include "train/run_config.h"
#include "train/tokenizer_set.h"
#include "train/trainer.h"

namespace {

using clock_type = std::chrono::steady_clock;
double since(clock_type::time_point t) { return std::chrono::duration<double>(clock_type::now() - t).count(); }
// CPU seconds of this process (all threads) or of the calling thread: figures a busy machine inflates less.
double cpu_s(clockid_t which) {
  timespec ts;
  clock_gettime(which, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

int run(const std::vector<std::string>& argv) {
  rynn::app::Args a("bench sampler", argv, {"--batches", "--train-steps"});
  if (a.positional().empty()) rynn::throw_error("rynn bench sampler: missing CONFIG (see rynn bench sampler --help)");
  const long batches = a.get_int("--batches", 20), train_steps = a.get_int("--train-steps", 3);
  if (batches < 1 || train_steps < 0) rynn::throw_error("rynn bench sampler: --batches must be >= 1, --train-steps >= 0");
  std::vector<std::string> overrides(a.positional().begin() + 1, a.positional().end());
  const auto cfg = rynn::train::load_run_config(a.positional()[0], overrides);
  rynn::set_num_threads((int)cfg.train.threads);

  auto t = clock_type::now();
  rynn::train::ensure_dataset(cfg.data, "config");
  auto eps = rynn::train::load_episodes(cfg.data);
  auto split = rynn::data::split_episodes((int64_t)eps.size(), (uint64_t)cfg.data.split_seed, cfg.data.val_fraction);
  std::vector<rynn::data::Episode> train_eps;
  for (auto i : split.train) train_eps.push_back(eps.at(i));
  if (train_eps.empty()) rynn::throw_error("config: data: no training episodes after the validation split");
  const double load_s = since(t);
  auto tok = rynn::train::TokenizerSet::build(cfg, train_eps, rynn::train::image_tokenizer_for(cfg, &train_eps));
  t = clock_type::now();
  std::vector<rynn::data::TokenizedEpisode> tokenized;
  for (auto& e : train_eps) tokenized.push_back(tok.encode(e, cfg.sequence.wrist));
  const double encode_s = since(t);

  rynn::data::SamplerConfig sc;
  sc.wm_ratio = cfg.train.wm_ratio;
  sc.batch = cfg.train.batch;
  sc.seed = (uint64_t)cfg.train.seed;
  sc.vla_mask = cfg.sequence.action_mask ? rynn::tok::MaskKind::kAction : rynn::tok::MaskKind::kCausal;
  sc.wm_prompt = tok.wm_prompt;
  const int32_t pad = tok.vocab->special(rynn::tok::Special::kPad);

  // The sampler alone, on the caller's thread (prefetch 0): what its one background thread can deliver.
  sc.prefetch = 0;
  double build_s = 0, build_cpu_s = 0, tokens = 0, max_len = 0;
  {
    rynn::data::Sampler s(tokenized, *tok.builder, pad, sc);
    t = clock_type::now();
    const double c0 = cpu_s(CLOCK_THREAD_CPUTIME_ID);
    for (long i = 0; i < batches; ++i) {
      rynn::data::Batch b = s.next();
      tokens += (double)b.tokens;
      max_len = std::max(max_len, (double)b.T);
    }
    build_s = since(t);
    build_cpu_s = cpu_s(CLOCK_THREAD_CPUTIME_ID) - c0;
  }
  nlohmann::json j;
  j["config"] = a.positional()[0];
  j["batch"] = cfg.train.batch;
  j["episodes"] = (int64_t)train_eps.size();
  j["load_s"] = load_s;
  j["encode_frames_s"] = encode_s;
  j["sampler_batches"] = batches;
  j["sampler_batch_ms"] = 1e3 * build_s / batches;
  j["sampler_samples_per_s"] = (double)batches * cfg.train.batch / build_s;
  j["sampler_cpu_ms_per_batch"] = 1e3 * build_cpu_s / batches;
  j["tokens_per_sample"] = tokens / ((double)batches * cfg.train.batch);
  j["max_padded_length"] = max_len;

  // The trainer's consumption: forward, backward, clip and AdamW step of the config's model on batches from
  // the background sampler (as rynn train does), with the time spent waiting in next() measured separately.
  if (train_steps > 0) {
    sc.prefetch = 2;
    rynn::data::Sampler s(tokenized, *tok.builder, pad, sc);
    rynn::Rng init((uint64_t)cfg.train.seed), drop((uint64_t)cfg.train.seed + 17);
    rynn::nn::ActionWorldModel model(rynn::train::model_config(cfg, *tok.vocab, train_eps[0].action_dim, train_eps[0].state_dim), init);
    model.train();
    std::vector<rynn::Tensor> params = model.parameters();
    rynn::AdamWConfig ac;
    ac.lr = (float)cfg.train.lr;
    rynn::AdamW optim({rynn::ParamGroup{params, (float)cfg.train.weight_decay}}, ac);
    double wait_s = 0, step_s = 0, step_cpu_s = 0;
    for (long i = 0; i <= train_steps; ++i) {  // step 0 warms up (pools, first-touch) and is not counted
      auto t0 = clock_type::now();
      const double c0 = cpu_s(CLOCK_PROCESS_CPUTIME_ID);
      rynn::data::Batch b = s.next();
      auto t1 = clock_type::now();
      rynn::nn::ActionWorldModelBatch mb = rynn::train::model_batch(b);
      optim.zero_grad();
      auto L = model.forward(mb, drop);
      L.total.backward();
      rynn::clip_grad_norm(params, (float)cfg.train.clip);
      optim.step(ac.lr);
      if (i > 0) {
        wait_s += std::chrono::duration<double>(t1 - t0).count();
        step_s += since(t0);
        step_cpu_s += cpu_s(CLOCK_PROCESS_CPUTIME_ID) - c0;
      }
    }
    j["train_steps"] = train_steps;
    j["threads"] = rynn::num_threads();
    j["train_step_ms"] = 1e3 * step_s / train_steps;
    j["train_step_cpu_ms"] = 1e3 * step_cpu_s / train_steps;  // all threads, the sampler's included
    j["trainer_samples_per_s"] = (double)train_steps * cfg.train.batch / step_s;
    j["data_wait_ms_per_step"] = 1e3 * wait_s / train_steps;
    j["data_wait_fraction"] = wait_s / step_s;
    j["sampler_over_trainer"] = j["sampler_samples_per_s"].get<double>() / j["trainer_samples_per_s"].get<double>();
  }
  std::printf("%s\n", j.dump().c_str());
  return 0;
}

RYNN_COMMAND("bench sampler", "samples/s of the VLA/WM sampler against samples/s the trainer consumes",
             "usage: rynn bench sampler CONFIG [key.sub=value ...] [--batches 20] [--train-steps 3]\n"
             "Prepares the config's data as rynn train does (episodes, split, tokenizers, every frame encoded),\n"
             "then times --batches batches built by the sampler on one thread (sampler_samples_per_s: what its\n"
             "background thread can deliver) and --train-steps training steps of the config's model fed by the\n"
             "background sampler (trainer_samples_per_s, data_wait_fraction; 0 skips them; one warm-up step is\n"
             "not counted). *_cpu_ms: CPU time (a busy machine inflates it less than wall time). Demos and the\n"
             "image tokenizer are made on first use, as for rynn train.\n"
             "Prints one JSON object.",
             run);

}  // namespace
