// needs: nn
// rynn model score: mean next-token NLL of a Hugging Face Chameleon checkpoint over id sequences.
#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "apps/command.h"
#include "core/autograd.h"
#include "core/check.h"
#include "core/ops/shape_ops.h"
#include "core/safetensors.h"
#include "core/threading.h"
#include "nn/attention_mask.h"
#include "nn/decoder.h"

namespace {

rynn::nn::DecoderConfig read_hf_config(const std::string& path, bool* tied) {
  std::ifstream f(path);
  if (!f) rynn::throw_error(path, ": cannot open");
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(f);
  } catch (const std::exception& e) {
    rynn::throw_error(path, ": not valid JSON: ", e.what());
  }
  auto need = [&](const char* k) -> int64_t {
    if (!j.contains(k) || !j[k].is_number_integer()) rynn::throw_error(path, ": ", k, ": missing or not an integer");
    int64_t v = j[k];
    if (v <= 0) rynn::throw_error(path, ": ", k, ": must be > 0");
    return v;
  };
  rynn::nn::DecoderConfig c;
  c.d_model = need("hidden_size");
  c.layers = need("num_hidden_layers");
  c.heads = need("num_attention_heads");
  c.ffn = need("intermediate_size");
  c.vocab = need("vocab_size");
  if (j.contains("num_key_value_heads") && j["num_key_value_heads"] != c.heads)
    rynn::throw_error(path, ": num_key_value_heads ", j["num_key_value_heads"].dump(),
                      " != num_attention_heads: grouped-query attention is not supported");
  if (j.value("swin_norm", false)) rynn::throw_error(path, ": swin_norm = true (Chameleon-30B layout) is not supported");
  if (c.d_model % c.heads) rynn::throw_error(path, ": hidden_size is not a multiple of num_attention_heads");
  c.rms_eps = j.value("rms_norm_eps", 1e-5);
  c.qk_norm_eps = c.rms_eps;
  c.rope_theta = j.value("rope_theta", 10000.0);
  *tied = j.value("tie_word_embeddings", false);
  return c;
}

std::vector<std::vector<int64_t>> read_ids(const std::string& path, int64_t vocab) {
  std::ifstream f(path);
  if (!f) rynn::throw_error(path, ": cannot open");
  std::vector<std::vector<int64_t>> seqs;
  std::string line;
  for (int ln = 1; std::getline(f, line); ++ln) {
    std::istringstream is(line);
    std::vector<int64_t> s;
    std::string tok;
    while (is >> tok) {
      char* end = nullptr;
      long long v = std::strtoll(tok.c_str(), &end, 10);
      if (*end || v < 0 || v >= vocab)
        rynn::throw_error(path, ":", ln, ": '", tok, "' is not a token id in [0, ", vocab, ")");
      s.push_back(v);
    }
    if (!s.empty()) seqs.push_back(std::move(s));
  }
  if (seqs.empty()) rynn::throw_error(path, ": no id sequences");
  return seqs;
}

int run(const std::vector<std::string>& argv) {
  rynn::app::Args args("model score", argv, {"--hf-config", "--weights", "--tokens", "--threads"});
  rynn::set_num_threads((int)args.get_int("--threads", 0));
  bool tied = false;
  const std::string cfg_path = args.require("--hf-config"), wpath = args.require("--weights");
  rynn::nn::DecoderConfig cfg = read_hf_config(cfg_path, &tied);
  auto seqs = read_ids(args.require("--tokens"), cfg.vocab);
  auto all = rynn::load_safetensors(wpath);
  // HF Chameleon checkpoints also hold the VQ image tokenizer: not part of the decoder.
  std::map<std::string, rynn::Tensor> w;
  for (auto& [n, t] : all)
    if (n.rfind("model.vqmodel.", 0) != 0) w[n] = t;
  if (tied && !w.count("lm_head.weight") && w.count("model.embed_tokens.weight"))
    w["lm_head.weight"] = w["model.embed_tokens.weight"];
  rynn::Rng rng(0);
  rynn::nn::Decoder model(cfg, rng);
  model.load_state_dict(w, true, wpath);
  model.eval();

  rynn::NoGradGuard ng;
  double total = 0;
  int64_t count = 0;
  for (auto& s : seqs) {
    int64_t T = s.size();
    if (T < 2) continue;
    auto out = model.forward(rynn::Tensor::from_i64(s, {1, T}), rynn::nn::causal_mask(1, T));
    rynn::Tensor lg = out.logits.contiguous();
    const float* p = lg.data();
    for (int64_t t = 0; t + 1 < T; ++t) {
      const float* row = p + t * cfg.vocab;
      double mx = row[0];
      for (int64_t v = 1; v < cfg.vocab; ++v) mx = std::max(mx, (double)row[v]);
      double se = 0;
      for (int64_t v = 0; v < cfg.vocab; ++v) se += std::exp(row[v] - mx);
      total += mx + std::log(se) - row[s[t + 1]];
      ++count;
    }
  }
  if (count == 0) rynn::throw_error(args.require("--tokens"), ": no sequence has two or more tokens");
  nlohmann::json j;
  j["nll"] = total / count;
  j["tokens"] = count;
  j["threads"] = rynn::num_threads();
  std::printf("%s\n", j.dump().c_str());
  return 0;
}

}  // namespace

RYNN_COMMAND("model score", "mean next-token NLL of an HF Chameleon checkpoint over id sequences",
             "usage: rynn model score --hf-config config.json --weights model.safetensors[.index.json] --tokens IDS.txt [--threads N]\n\n"
             "config.json: a Hugging Face ChameleonConfig (hidden_size, num_hidden_layers, num_attention_heads,\n"
             "intermediate_size, vocab_size, rms_norm_eps, rope_theta). Weights in safetensors (F32/F16/BF16; an\n"
             "index.json loads every shard); model.vqmodel.* tensors are ignored. IDS.txt: one whitespace-separated\n"
             "id sequence per line, each scored causally from its first token. --threads N: 0 (the default) uses every\n"
             "core. Prints {\"nll\", \"tokens\", \"threads\"}.",
             run);
