// needs: nn train
// rynn bench infer --config CONFIG: inference speed of the action-world model at the config's dimensions
// (random weights): continuous chunks (Action Transformer), discrete chunks decoded block by block and in
// parallel (KV cache), and one world-model frame (greedy image tokens + VQ-GAN decode).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "apps/command.h"
#include "apps/model_yaml.h"
#include "core/autograd.h"
#include "core/check.h"
#include "core/ops/reduce.h"
#include "core/ops/shape_ops.h"
#include "core/threading.h"
#include "nn/action_decoding.h"
#include "nn/action_world_model.h"
#include "nn/attention_mask.h"
#include "nn/vq/vqgan.h"

namespace {

using clk = std::chrono::steady_clock;
double since(clk::time_point t0) { return std::chrono::duration<double>(clk::now() - t0).count(); }

// Median seconds of `reps` calls of f (after one untimed call).
template <class F>
double median_s(int reps, F f) {
  f();
  std::vector<double> s;
  for (int i = 0; i < reps; ++i) {
    auto t0 = clk::now();
    f();
    s.push_back(since(t0));
  }
  std::sort(s.begin(), s.end());
  return s[s.size() / 2];
}

int run(const std::vector<std::string>& argv) {
  rynn::app::Args args("bench infer", argv, {"--config", "--threads", "--reps", "--seed"});
  const auto spec = rynn::app::read_model_spec(args.require("--config"), args.positional());  // key=value overrides
  rynn::set_num_threads((int)args.get_int("--threads", 0));
  const int reps = std::max<long>(1, args.get_int("--reps", 3));
  rynn::nn::ActionWorldModelConfig c;
  c.decoder = spec.d;
  c.head = spec.h;
  c.use_head = true;
  const int64_t V = c.decoder.vocab, K = spec.K, D = spec.D;
  const int64_t act_start = V - 2;  // stand-in ids for the action block's start / end tokens
  if (spec.head_context == "act_start") c.act_start_id = act_start;
  const int64_t params = c.decoder.num_parameters() + c.head.num_parameters();
  if (params > 2'000'000'000)
    rynn::throw_error(args.require("--config"), ": ", params, " parameters: too large to allocate for a benchmark here");
  rynn::Rng rng(args.get_int("--seed", 0));
  rynn::nn::ActionWorldModel m(c, rng);
  m.eval();
  rynn::NoGradGuard ng;
  const int64_t P = spec.vla - K * (D + 2);  // VLA prompt: everything before the action blocks
  std::vector<int64_t> ids(P);
  for (auto& x : ids) x = rng.randint(V - 2);
  rynn::Tensor prompt = rynn::Tensor::from_i64(ids, {1, P});
  // The head's input: the prompt, and with model.head_context: act_start the first block's start token too.
  std::vector<int64_t> head_ids = ids;
  if (c.act_start_id >= 0) head_ids.push_back(act_start);
  const int64_t Ph = (int64_t)head_ids.size();
  rynn::Tensor head_prompt = rynn::Tensor::from_i64(head_ids, {1, Ph});

  double t_cont = median_s(reps, [&] { m.predict_actions(head_prompt, rynn::nn::causal_mask(1, Ph), {P}, rng); });
  rynn::nn::ActionDecodeSpec ds;
  ds.blocks = K;
  ds.dims = D;
  ds.start_id = act_start;
  ds.end_id = V - 1;
  double t_seq = median_s(reps, [&] {  // block by block, as a run trained with the causal mask acts
    rynn::nn::decode_actions(m.decoder, prompt, ds, rynn::nn::DecodeMode::Causal, true);
  });
  double t_par = median_s(reps, [&] {
    rynn::nn::decode_actions(m.decoder, prompt, ds, rynn::nn::DecodeMode::Parallel, true);
  });

  // World model: prompt (text, frames, action), then cams * image tokens greedily, then VQ-GAN decode.
  const int64_t Pw = spec.wm - spec.cams * spec.image, gen = spec.cams * spec.image;
  std::vector<int64_t> wids(Pw);
  for (auto& x : wids) x = rng.randint(V);
  rynn::nn::vq::VqGan vq(spec.v, rng);
  vq.eval();
  double t_wm = median_s(1, [&] {
    rynn::nn::KVCache cache;
    auto none = [](int64_t n) { return rynn::Tensor::from_i64(std::vector<int64_t>(n, -1), {1, n}); };
    std::vector<int64_t> pos(Pw);
    for (int64_t i = 0; i < Pw; ++i) pos[i] = i;
    auto o = m.decoder.forward_cached(rynn::Tensor::from_i64(wids, {1, Pw}), rynn::Tensor::from_i64(pos, {1, Pw}),
                                      none(Pw), cache);
    for (int64_t t = 0; t < gen; ++t) {
      int64_t last = o.logits.size(1) - 1;
      int64_t next = rynn::argmax(rynn::slice(o.logits, 1, last, last + 1), -1).to_vector_i64()[0];
      o = m.decoder.forward_cached(rynn::Tensor::from_i64({next}, {1, 1}), rynn::Tensor::from_i64({Pw + t}, {1, 1}),
                                   none(1), cache);
    }
    std::vector<int64_t> codes(spec.cams * spec.grid * spec.grid);
    for (auto& x : codes) x = rng.randint(spec.v.codebook);
    vq.decode(rynn::Tensor::from_i64(codes, {spec.cams, spec.grid, spec.grid}), rng);
  });

  nlohmann::json j;
  j["params"] = params;
  j["prompt_tokens"] = P;
  j["head_context"] = spec.head_context;
  j["head_context_tokens"] = Ph;
  j["chunk"] = K;
  j["continuous_hz"] = K / t_cont;
  j["discrete_block_by_block_hz"] = K / t_seq;
  j["discrete_parallel_hz"] = K / t_par;
  j["continuous_chunk_ms"] = t_cont * 1e3;
  j["discrete_block_by_block_chunk_ms"] = t_seq * 1e3;
  j["discrete_parallel_chunk_ms"] = t_par * 1e3;
  j["wm_frame_ms"] = t_wm * 1e3;
  j["wm_frame_tokens"] = gen;
  j["threads"] = rynn::num_threads();
  std::printf("%s\n", j.dump().c_str());
  return 0;
}

}  // namespace

RYNN_COMMAND("bench infer", "action frequency (Hz) of continuous / discrete chunks and world-model frame time",
             "usage: rynn bench infer --config CONFIG [key.sub=value ...] [--threads N] [--reps 3] [--seed 0]\n\n"
             "Builds the action-world model of CONFIG (docs/model.md; random weights) and times, on one prompt:\n"
             "a continuous chunk (decoder over the prompt + Action Transformer; with model.head_context: act_start the\n"
             "first block's start token too), a discrete chunk decoded block by\n"
             "block (causal mask, as a run trained without the action mask acts) and with all K blocks in parallel\n"
             "(action mask; both with a KV cache), and one world-model frame (greedy\n"
             "image tokens for every camera + VQ-GAN decode). Hz = K actions / chunk time.\n"
             "CONFIG may be a run config: base: is followed and key.sub=value overrides apply as for rynn train.\n"
             "The vocabulary (the rows of the embedding table) is model.vocab when given, else the run's own\n"
             "(tokenizer/vocab.json beside a run's config.yaml), else the largest its tokenizers can make\n"
             "(sequence.text_vocab + 10 + vq.codebook + 512; the configs/small/ runs have 1847-1902).",
             run);
