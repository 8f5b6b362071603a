// needs: nn
// rynn bench train-step: times full AdamW training steps of a Chameleon-style decoder (causal mask,
// cross-entropy on every position). bench/torch_train_step.py is the same model in PyTorch.
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "apps/command.h"
#include "core/check.h"
#include "core/ops/loss.h"
#include "core/ops/shape_ops.h"
#include "core/optim.h"
#include "core/rng.h"
#include "core/threading.h"
#include "nn/attention_mask.h"
#include "nn/decoder.h"

namespace {

// Process CPU time (user + system, all threads) in ms.
double cpu_ms() {
  struct rusage ru;
  getrusage(RUSAGE_SELF, &ru);
  return (ru.ru_utime.tv_sec + ru.ru_stime.tv_sec) * 1e3 + (ru.ru_utime.tv_usec + ru.ru_stime.tv_usec) / 1e3;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

int run(const std::vector<std::string>& argv) {
  rynn::app::Args args("bench train-step", argv,
                       {"--d", "--layers", "--heads", "--ffn", "--vocab", "--seq", "--batch", "--threads", "--steps",
                        "--warmup", "--seed"});
  rynn::nn::DecoderConfig cfg;
  cfg.d_model = args.get_int("--d", 256);
  cfg.layers = args.get_int("--layers", 6);
  cfg.heads = args.get_int("--heads", 8);
  cfg.ffn = args.get_int("--ffn", 688);
  cfg.vocab = args.get_int("--vocab", 4096);
  const int64_t T = args.get_int("--seq", 352), B = args.get_int("--batch", 8);
  const int steps = (int)args.get_int("--steps", 5), warmup = (int)args.get_int("--warmup", 1);
  if (cfg.d_model % cfg.heads != 0) rynn::throw_error("rynn bench train-step: --d must be a multiple of --heads");
  if (steps < 1 || T < 2 || B < 1) rynn::throw_error("rynn bench train-step: --steps, --seq, --batch must be positive");
  rynn::set_num_threads((int)args.get_int("--threads", 0));

  rynn::Rng rng(args.get_int("--seed", 0));
  rynn::nn::Decoder model(cfg, rng);
  rynn::AdamWConfig ac;
  ac.lr = 1e-4f;
  ac.beta2 = 0.95f;
  ac.weight_decay = 0.1f;
  rynn::ParamGroup g;
  g.params = model.parameters();
  g.weight_decay = 0.1f;
  rynn::AdamW opt({g}, ac);

  std::vector<int64_t> ids(B * (T + 1));
  for (auto& x : ids) x = rng.randint(cfg.vocab);
  rynn::Tensor all = rynn::Tensor::from_i64(ids, {B, T + 1});
  rynn::Tensor inp = rynn::slice(all, 1, 0, T).contiguous();
  rynn::Tensor tgt = rynn::reshape(rynn::slice(all, 1, 1, T + 1).contiguous(), {B * T});
  rynn::Tensor mask = rynn::nn::causal_mask(B, T);

  std::vector<double> ms, cpu;
  float loss_first = 0, loss_last = 0;
  for (int s = 0; s < warmup + steps; ++s) {
    auto t0 = std::chrono::steady_clock::now();
    double c0 = cpu_ms();
    opt.zero_grad();
    auto out = model.forward(inp, mask);
    rynn::Tensor loss = rynn::cross_entropy(rynn::reshape(out.logits, {B * T, cfg.vocab}), tgt);
    loss.backward();
    opt.step(ac.lr);
    double dt = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    if (s == 0) loss_first = loss.item();
    loss_last = loss.item();
    if (s >= warmup) {
      ms.push_back(dt);
      cpu.push_back(cpu_ms() - c0);
    }
    std::fprintf(stderr, "step %d: %.1f ms, loss %.4f\n", s, dt, loss.item());
  }
  const double med = median(ms);
  struct rusage ru;
  getrusage(RUSAGE_SELF, &ru);
  nlohmann::json j;
  j["step_ms_median"] = med;
  j["tokens_per_s"] = B * T / (med / 1000.0);
  j["peak_rss_mb"] = ru.ru_maxrss / 1024.0;
  j["cpu_ms_median"] = median(cpu);  // CPU time of all threads per step (less sensitive to a busy machine)
  j["params"] = model.num_parameters();
  j["loss_first"] = loss_first;
  j["loss_last"] = loss_last;
  j["threads"] = rynn::num_threads();
  std::printf("%s\n", j.dump().c_str());
  return 0;
}

}  // namespace

RYNN_COMMAND("bench train-step", "time AdamW training steps of a Chameleon-style decoder",
             "usage: rynn bench train-step [--d 256] [--layers 6] [--heads 8] [--ffn 688] [--vocab 4096]\n"
             "                             [--seq 352] [--batch 8] [--threads N] [--steps 5] [--warmup 1] [--seed 0]\n\n"
             "Random token ids, causal mask, cross-entropy on every position, AdamW (lr 1e-4, betas 0.9/0.95,\n"
             "weight decay 0.1). Prints {\"step_ms_median\", \"tokens_per_s\", \"peak_rss_mb\", ...} over --steps\n"
             "timed steps after --warmup untimed ones. bench/torch_train_step.py is the same model in PyTorch.",
             run);
