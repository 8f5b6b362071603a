#include "train/trainer.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/autograd.h"
#include "core/check.h"
#include "core/text_file.h"
#include "core/ops/elementwise.h"
#include "core/optim.h"
#include "core/progress.h"
#include "core/safetensors.h"
#include "core/threading.h"
#include "data/preprocess.h"
#include "train/checkpoint.h"
#include "train/dataset.h"
#include "train/distributed.h"
#include "train/embed_init.h"
#include "train/plot.h"
#include "train/vq_trainer.h"
#include "tokenizers/vq_image_tokenizer.h"

namespace rynn::train {

namespace fs = std::filesystem;

nn::ActionWorldModelConfig model_config(const RunConfig& cfg, const tok::Vocab& vocab, int action_dim, int state_dim) {
  nn::ActionWorldModelConfig m;
  m.decoder.vocab = vocab.size();
  m.decoder.d_model = cfg.model.d_model;
  m.decoder.layers = cfg.model.layers;
  m.decoder.heads = cfg.model.heads;
  m.decoder.ffn = cfg.model.ffn;
  m.decoder.dropout = (float)cfg.model.dropout;
  if (cfg.model.image_pos == "learned_2d") {
    nn::ImagePositionConfig& ip = m.decoder.image_pos;
    ip.max_grid = cfg.vq.grid;
    ip.img_start = vocab.special(tok::Special::kImgStart);
    ip.img_end = vocab.special(tok::Special::kImgEnd);
    ip.row_break = vocab.special(tok::Special::kRowBreak);
    ip.code_lo = vocab.range(tok::RangeKind::kImageCode).begin;
    ip.code_hi = vocab.range(tok::RangeKind::kImageCode).end;
  }
  m.head.d_model = cfg.model.d_model;
  m.head.d_head = cfg.model.head_d;
  m.head.layers = cfg.model.head_layers;
  m.head.heads = cfg.model.head_heads;
  m.head.ffn = cfg.model.head_ffn;
  m.head.dropout = (float)cfg.model.head_dropout;
  m.head.chunk = cfg.sequence.chunk;
  m.head.action_dim = action_dim;
  m.head.query_per_scalar = cfg.model.head_queries == "per_scalar";
  m.head.mlp_hidden = cfg.model.head_d;
  m.head.state_dim = cfg.model.head_state ? state_dim : 0;
  m.head.text = cfg.model.head_text;
  m.use_head = true;
  m.alpha = (float)cfg.model.alpha;
  m.head_mse = cfg.model.head_loss == "mse";
  m.z_loss = (float)cfg.model.z_loss;
  m.image_class_weight = (float)cfg.model.image_weight;
  const auto& r = vocab.range(tok::RangeKind::kImageCode);
  m.image_id_lo = r.begin;
  m.image_id_hi = r.end;
  const auto& t = vocab.range(tok::RangeKind::kText);
  m.text_id_lo = t.begin;
  m.text_id_hi = t.end;
  m.act_start_id = cfg.model.head_context == "act_start" ? vocab.special(tok::Special::kActStart) : -1;
  return m;
}

namespace {

bool no_decay(const std::string& name, const Tensor& p) {
  return p.dim() < 2 || name.find("norm") != std::string::npos || name.find("embed_tokens") != std::string::npos ||
         name.find("image_pos") != std::string::npos ||
         name.find("queries") != std::string::npos;
}

// Keeps the lines of metrics.jsonl with step <= last_step (a resumed run rewrites what came after).
void truncate_metrics(const fs::path& path, int64_t last_step) {
  if (!fs::exists(path)) return;
  std::ifstream in(path);
  std::string line, kept;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    try {
      auto j = nlohmann::json::parse(line);
      if (j.value("step", (int64_t)0) <= last_step) kept += line + "\n";
    } catch (const std::exception&) {
      break;  // a torn last line from a kill
    }
  }
  write_file_atomic(path.string(), kept);
}

// plots/loss.png (the four losses) and plots/l1_per_dim.png (loss_l1_dim, one line per action dimension, each
// point the mean of 10 logged lines: a single batch's per-dimension L1 is noisy).
void write_loss_plot(const fs::path& run_dir) {
  std::ifstream in(run_dir / "metrics.jsonl");
  std::vector<Series> s{{"loss", {}, {}}, {"loss_action", {}, {}}, {"loss_image", {}, {}}, {"loss_l1", {}, {}}};
  std::vector<Series> dims;
  std::vector<double> acc;
  double acc_step = 0;
  int acc_n = 0;
  std::string line;
  while (std::getline(in, line)) {
    try {
      auto j = nlohmann::json::parse(line);
      for (auto& ser : s)
        if (j.contains(ser.name) && j[ser.name].is_number()) {
          ser.x.push_back(j["step"].get<double>());
          ser.y.push_back(j[ser.name].get<double>());
        }
      // (a line whose batch held no VLA row has zeros there: left out of the means)
      if (!j.contains("loss_l1_dim") || !j["loss_l1_dim"].is_array() || j["loss_l1_dim"].empty() ||
          !(j.value("loss_l1", 0.0) > 0))
        continue;
      const auto& v = j["loss_l1_dim"];
      if (dims.empty()) {
        static const char* kNames[7] = {"x", "y", "z", "rot x", "rot y", "rot z", "gripper"};
        for (size_t d = 0; d < v.size(); ++d)
          dims.push_back({v.size() == 7 ? kNames[d] : "dim " + std::to_string(d), {}, {}});
        acc.assign(v.size(), 0.0);
      }
      if (v.size() != dims.size()) continue;
      for (size_t d = 0; d < v.size(); ++d) acc[d] += v[d].get<double>();
      acc_step = j["step"].get<double>();
      if (++acc_n == 10) {
        for (size_t d = 0; d < dims.size(); ++d) {
          dims[d].x.push_back(acc_step);
          dims[d].y.push_back(acc[d] / acc_n);
          acc[d] = 0;
        }
        acc_n = 0;
      }
    } catch (const std::exception&) {
    }
  }
  fs::create_directories(run_dir / "plots");
  line_plot((run_dir / "plots" / "loss.png").string(), s, {"training loss", "step", "loss", true});
  if (!dims.empty() && !dims[0].x.empty())
    line_plot((run_dir / "plots" / "l1_per_dim.png").string(), dims,
              {"chunk L1 per action dimension (mean of 10 log lines)", "step", "L1", true});
}

nlohmann::json rng_state(const Rng& r) {
  uint64_t s[4];
  r.get_state(s);
  return {std::to_string(s[0]), std::to_string(s[1]), std::to_string(s[2]), std::to_string(s[3])};
}
void set_rng_state(Rng& r, const nlohmann::json& j) {
  uint64_t s[4];
  for (int i = 0; i < 4; ++i) s[i] = std::stoull(j.at(i).get<std::string>());
  r.set_state(s);
}

}  // namespace

TrainResult run_training(const RunConfig& cfg, const TrainOptions& opt) {
  auto t_start = std::chrono::steady_clock::now();
  Distributed& dist = Distributed::get();
  set_num_threads((int)cfg.train.threads);
  const fs::path run_dir = opt.run_dir.empty() ? fs::path(cfg.out_dir) / cfg.name : fs::path(opt.run_dir);
  auto latest = latest_checkpoint(run_dir.string());
  if (!opt.resume && latest)
    throw_error(run_dir.string(), ": already holds checkpoints; pass --resume to continue it or choose another name");
  if (opt.resume && !latest) throw_error(run_dir.string(), ": --resume but no checkpoint found");
  // A run started from another one's weights (train.init_from) takes that run's text BPE and state / action bins
  // too, so every embedding and output row keeps the token it was trained for: new instructions are encoded
  // with the old merges (bytes where none fits), states and actions with the old bin edges. Built afresh from
  // other data they would give the same ids other meanings, or another vocabulary size. Checked before any data
  // is generated or read.
  const bool inherit = !opt.resume && !cfg.train.init_from.empty();
  const fs::path tok_dir = opt.resume ? run_dir / "tokenizer" : fs::path(cfg.train.init_from) / "tokenizer";
  if (inherit && !fs::exists(tok_dir / "tokenizer.json"))
    throw_error("train.init_from: ", cfg.train.init_from, " has no tokenizer/tokenizer.json (not a run directory?)");
  // The image tokenizer must be the one the weights were trained on (the source's, or this run's own on resume).
  if (inherit || opt.resume)
    check_image_tokenizer_record(tok_dir.string(), vq_dir(cfg),
                                 inherit ? "train.init_from: " + cfg.train.init_from : run_dir.string());

  // Data (rank 0 generates, everyone reads).
  if (dist.is_root()) ensure_dataset(cfg.data, opt.config_file);
  dist.barrier();
  std::vector<data::Episode> eps = load_episodes(cfg.data);
  data::Split split;
  if (opt.resume && fs::exists(run_dir / "split.json")) {
    split = data::split_from_json(nlohmann::json::parse(read_text_file((run_dir / "split.json").string())), (run_dir / "split.json").string());
  } else {
    split = data::split_episodes((int64_t)eps.size(), (uint64_t)cfg.data.split_seed, cfg.data.val_fraction);
  }
  std::vector<data::Episode> train_eps;
  for (auto i : split.train) train_eps.push_back(eps.at(i));
  if (train_eps.empty()) throw_error(opt.config_file, ": data: no training episodes after the validation split");
  // run_config.cpp checks state_drop's lower bound; its upper one is the data's state size, known only now.
  for (int64_t d : cfg.sequence.state_drop)
    if (d >= train_eps[0].state_dim)
      throw_error(opt.config_file, ": sequence.state_drop: dim ", d, " is outside the state's 0..", train_eps[0].state_dim - 1,
                  " (", cfg.data.path, ")");

  // Tokenizers.
  auto image = image_tokenizer_for(cfg, &train_eps);
  TokenizerSet tok = opt.resume || inherit ? TokenizerSet::load(cfg, tok_dir.string(), image)
                                           : TokenizerSet::build(cfg, train_eps, image);
  if (inherit && cfg.train.init_bins == "widen") {
    const std::vector<std::string> widened = tok.widen_bins(cfg, train_eps);
    if (!opt.quiet && dist.is_root()) {
      std::printf("train.init_bins: widen: %s\n", widened.empty() ? "the bins of train.init_from cover the data" : "");
      for (auto& w : widened) std::printf("  %s\n", w.c_str());
    }
  }
  std::vector<data::TokenizedEpisode> tokenized;
  {
    Progress bar("encode frames", (int64_t)train_eps.size());
    for (size_t i = 0; i < train_eps.size(); ++i) {
      tokenized.push_back(tok.encode(train_eps[i], cfg.sequence.wrist));
      if (!opt.quiet && dist.is_root()) bar.update((int64_t)i + 1);
    }
  }
  const int action_dim = train_eps[0].action_dim;

  // Model and optimizer.
  Rng init_rng((uint64_t)cfg.train.seed);
  const nn::ActionWorldModelConfig mcfg = model_config(cfg, *tok.vocab, action_dim, train_eps[0].state_dim);
  nn::ActionWorldModel model(mcfg, init_rng);
  if (cfg.model.embed_init == "structured")  // (a resumed run overwrites it with the checkpoint below)
    init_structured_embeddings(model.decoder.model.embed_tokens.weight, *tok.vocab, tok.image.get(),
                               mcfg.decoder.init_std, (uint64_t)cfg.train.seed + 29);
  model.train();
  ParamGroup decay{{}, (float)cfg.train.weight_decay}, plain{{}, 0.0f};
  for (auto& [name, p] : model.named_parameters()) (no_decay(name, p) ? plain : decay).params.push_back(p);
  std::vector<Tensor> params = model.parameters();
  AdamWConfig ac;
  ac.lr = (float)cfg.train.lr;
  ac.beta1 = (float)cfg.train.beta1;
  ac.beta2 = (float)cfg.train.beta2;
  AdamW optim({decay, plain}, ac);
  LrSchedule sched;
  sched.kind = cfg.train.schedule == "cosine" ? LrSchedule::Kind::Cosine : LrSchedule::Kind::Constant;
  sched.base_lr = (float)cfg.train.lr;
  sched.warmup_steps = cfg.train.warmup;
  sched.total_steps = cfg.train.steps;
  sched.min_lr = (float)cfg.train.min_lr;

  Rng drop_rng((uint64_t)cfg.train.seed + 17);
  int64_t start = 0, bad_steps = 0;
  if (opt.resume) {
    Checkpoint c = load_checkpoint(*latest);
    model.load_state_dict(c.weights, true, *latest);
    optim.load_state(c.optimizer);
    set_rng_state(drop_rng, c.trainer.at("drop_rng"));
    bad_steps = c.trainer.value("bad_steps", (int64_t)0);
    start = c.step;
  } else if (!cfg.train.init_from.empty()) {
    Checkpoint c = load_checkpoint(cfg.train.init_from, false);
    model.load_state_dict(c.weights, true, cfg.train.init_from);
  }

  data::SamplerConfig sc;
  sc.wm_ratio = cfg.train.wm_ratio;
  sc.early_steps = cfg.train.early_steps;
  sc.early_repeat = cfg.train.early_repeat;
  sc.batch = cfg.train.batch;
  sc.seed = (uint64_t)cfg.train.seed;
  sc.vla_mask = cfg.sequence.action_mask ? tok::MaskKind::kAction : tok::MaskKind::kCausal;
  sc.rank = dist.rank();
  sc.world = dist.world();
  sc.wm_prompt = tok.wm_prompt;
  data::Sampler sampler(tokenized, *tok.builder, tok.vocab->special(tok::Special::kPad), sc, {start});

  // The run directory is written only once everything above has accepted the config (a rejected config, e.g.
  // a batch that does not split over the ranks, leaves an existing run as it was).
  const std::string config_yaml = to_yaml(cfg);
  if (dist.is_root()) {
    fs::create_directories(run_dir);
    write_file_atomic((run_dir / "config.yaml").string(), config_yaml);
    write_file_atomic((run_dir / "split.json").string(), data::split_to_json(split).dump(2) + "\n");
    if (!opt.resume) {
      tok.save((run_dir / "tokenizer").string());
      save_image_tokenizer_record((run_dir / "tokenizer").string(), vq_dir(cfg));
    }
    truncate_metrics(run_dir / "metrics.jsonl", start);
  }

  std::ofstream metrics;
  if (dist.is_root()) metrics.open(run_dir / "metrics.jsonl", std::ios::app);
  Progress bar("train " + cfg.name, cfg.train.steps, start);
  TrainResult result;
  result.run_dir = run_dir.string();
  double loss_value = 0;
  int64_t step = start;
  // Where the loop's time goes: waiting for the sampler, the step itself (forward, backward, all-reduce,
  // optimizer), metrics + progress bar, checkpoints. Everything but compute is the trainer's own overhead.
  double data_s = 0, compute_s = 0, log_s = 0, io_s = 0;
  const auto t_loop = std::chrono::steady_clock::now();
  for (; step < cfg.train.steps; ++step) {
    if (opt.stop_after > 0 && step - start >= opt.stop_after) break;
    auto t0 = std::chrono::steady_clock::now();
    data::Batch b = sampler.next();
    auto t1 = std::chrono::steady_clock::now();

    nn::ActionWorldModelBatch mb = model_batch(b);
    optim.zero_grad();
    nn::ActionWorldModelLosses L = model.forward(mb, drop_rng);
    // Each cross-entropy is a class-weighted mean sum(w nll) / sum(w); with the global weight sums every rank's
    // mean is rescaled to its share of the global mean, so R ranks give the gradient of one process (exact).
    double wa = 0, wi = 0;
    {
      const int64_t* lab = b.labels.data_i64();
      const int64_t* kind = b.loss_kind.data_i64();
      const auto& img = tok.vocab->range(tok::RangeKind::kImageCode);
      for (int64_t i = 0; i < b.B * b.T; ++i) {
        if (lab[i] < 0 || i % b.T == 0) continue;
        double w = img.contains((int32_t)lab[i]) ? cfg.model.image_weight : 1.0;
        if (kind[i] == 1) wa += w;
        if (kind[i] == 2) wi += w;
      }
    }
    std::vector<double> counts{wa, wi, (double)L.l1_samples, (double)b.tokens, (double)L.action_tokens, (double)L.image_tokens};
    dist.allreduce_sum(counts);
    auto share = [&](double n, double total) { return total > 0 ? (float)(n / total) : 0.0f; };
    Tensor loss = add(add(scale(L.action_ce, (float)cfg.train.action_weight * share(wa, counts[0])),
                          scale(L.image_ce, (float)cfg.train.image_weight * share(wi, counts[1]))),
                      scale(L.l1, (float)cfg.model.alpha * share((double)L.l1_samples, counts[2])));
    loss.backward();
    std::vector<Tensor> grads;
    for (auto& p : params) {
      if (!p.grad().defined()) p.set_grad(Tensor::zeros(p.shape()));
      grads.push_back(p.grad());
    }
    dist.allreduce_sum(grads);
    // Loss figures for the log: global means.
    // ... and the chunk's L1 per action dimension (global mean over the VLA rows: which dimension is not learnt).
    std::vector<double> parts{L.action_ce.item() * wa, L.image_ce.item() * wi, L.l1.item() * L.l1_samples};
    for (int64_t d = 0; d < b.action_dim; ++d) parts.push_back(d < (int64_t)L.l1_dim.size() ? L.l1_dim[d] * L.l1_samples : 0.0);
    dist.allreduce_sum(parts);
    double la = counts[0] > 0 ? parts[0] / counts[0] : 0, li = counts[1] > 0 ? parts[1] / counts[1] : 0,
           ll = counts[2] > 0 ? parts[2] / counts[2] : 0;
    std::vector<double> l1_dim(parts.begin() + 3, parts.end());
    for (auto& v : l1_dim) v = counts[2] > 0 ? v / counts[2] : 0.0;
    double total = cfg.train.action_weight * la + cfg.train.image_weight * li + cfg.model.alpha * ll;
    float gnorm = clip_grad_norm(params, (float)cfg.train.clip);
    float lr = sched.at(step);
    if (!std::isfinite(total) || !std::isfinite(gnorm)) {
      ++bad_steps;
      std::fprintf(stderr, "warning: step %lld: non-finite loss or gradient (loss %g, grad norm %g); step skipped\n",
                   (long long)step + 1, total, gnorm);
      if (bad_steps > cfg.train.max_bad_steps) {
        auto last = latest_checkpoint(run_dir.string());
        throw_error("training stopped: ", bad_steps, " non-finite steps (train.max_bad_steps = ", cfg.train.max_bad_steps,
                    "); last good checkpoint: ", last ? *last : std::string("none"));
      }
    } else {
      optim.step(lr);
    }
    loss_value = total;
    auto t2 = std::chrono::steady_clock::now();
    data_s += std::chrono::duration<double>(t1 - t0).count();
    compute_s += std::chrono::duration<double>(t2 - t1).count();
    double step_s = std::chrono::duration<double>(t2 - t0).count();

    const int64_t done = step + 1;
    if (dist.is_root() && (done % cfg.train.log_every == 0 || done == cfg.train.steps)) {
      nlohmann::json j{{"step", done},   {"loss", total},      {"loss_action", la}, {"loss_image", li},
                       {"loss_l1", ll},  {"loss_l1_dim", l1_dim}, {"lr", lr}, {"grad_norm", gnorm},
                       {"tokens_per_s", counts[3] / step_s},  {"step_ms", 1000 * step_s},
                       {"data_ms", 1000 * std::chrono::duration<double>(t1 - t0).count()},
                       {"action_tokens", (int64_t)counts[4]}, {"image_tokens", (int64_t)counts[5]}};
      metrics << j.dump() << "\n";
      metrics.flush();
    }
    log_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t2).count();
    if (done % cfg.train.ckpt_every == 0 || done == cfg.train.steps) {
      auto t3 = std::chrono::steady_clock::now();
      if (dist.is_root()) {
        Checkpoint c;
        c.step = done;
        c.weights = model.state_dict();
        c.optimizer = optim.state();
        c.trainer = {{"drop_rng", rng_state(drop_rng)}, {"bad_steps", bad_steps}, {"sampler", sampler.position().to_json()},
                     {"world", dist.world()}};
        c.config_yaml = config_yaml;
        save_checkpoint(run_dir.string(), c, cfg.train.keep_last);
      }
      dist.barrier();
      io_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t3).count();
    }
    if (!opt.quiet && dist.is_root()) {
      auto t4 = std::chrono::steady_clock::now();
      char st[96];
      std::snprintf(st, sizeof st, "loss %.4f lr %.2e", total, lr);
      bar.update(done, st);
      log_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t4).count();
    }
  }
  const double loop_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_loop).count();
  if (dist.is_root()) {
    metrics.close();
    write_loss_plot(run_dir);
  }
  result.steps = step;
  result.final_loss = loss_value;
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  if (!opt.quiet && dist.is_root() && loop_s > 0)
    std::fprintf(stderr,
                 "train: %lld steps in %.1f s, %.1f%% trainer overhead (data wait %.2f%%, logging %.2f%%, "
                 "checkpoints %.2f%%, other %.2f%%)\n",
                 (long long)(step - start), loop_s, 100 * (1 - compute_s / loop_s), 100 * data_s / loop_s,
                 100 * log_s / loop_s, 100 * io_s / loop_s,
                 100 * (loop_s - compute_s - data_s - log_s - io_s) / loop_s);
  return result;
}

}  // namespace rynn::train

namespace rynn::train {

nn::ActionWorldModelBatch model_batch(const data::Batch& b) {
  nn::ActionWorldModelBatch mb;
  mb.ids = b.ids;
  mb.labels = b.labels;
  mb.loss_kind = b.loss_kind;
  mb.mask = b.mask;
  mb.actions = b.action_target;
  mb.state = b.state;
  for (int64_t i = 0; i < b.B; ++i) mb.prefix_len.push_back(b.is_vla[i] ? b.prefix_len[i] : 0);
  return mb;
}

std::string vq_dir(const RunConfig& cfg) {
  if (!cfg.vq.dir.empty()) return cfg.vq.dir;
  fs::path d = fs::path(cfg.data.path);
  std::string base = d.filename().string();
  if (base.empty()) base = d.parent_path().filename().string();
  std::string name = "tokenizer_" + base + "_" + std::to_string(cfg.data.image_size);
  if (!cfg.data.crop.whole()) {  // a cropped view gets a tokenizer of its own, not the whole frame's
    char box[96];
    std::snprintf(box, sizeof box, "_crop%g-%g-%g-%g", cfg.data.crop.top, cfg.data.crop.left, cfg.data.crop.height,
                  cfg.data.crop.width);
    name += box;
  }
  return (d.parent_path() / name).string();
}

bool image_tokenizer_present(const RunConfig& cfg) { return fs::exists(fs::path(vq_dir(cfg)) / "vq.json"); }

std::shared_ptr<const tok::ImageTokenizer> image_tokenizer_for(const RunConfig& cfg, const std::vector<data::Episode>* eps) {
  std::string dir = vq_dir(cfg);
  if (!image_tokenizer_present(cfg)) {
    if (!eps) throw_error(dir, ": no image tokenizer (run `rynn tokenizer train CONFIG` first)");
    Distributed& dist = Distributed::get();
    if (dist.is_root()) {
      std::fprintf(stderr, "tokenizer: %s has no VQ-GAN; training it on the run's frames first\n", dir.c_str());
      train_vq(cfg, *eps, dir, {true, false});
    }
    dist.barrier();
  }
  auto t = tok::VqImageTokenizer::load(dir);
  // A tokenizer trained on other front-camera crops still encodes these frames, only less well: said, not refused.
  const fs::path summary = fs::path(dir) / "vq_train.json";
  if (fs::exists(summary) && Distributed::get().is_root()) {
    const nlohmann::json j = nlohmann::json::parse(read_text_file(summary.string()), nullptr, false);
    const nlohmann::json want = data::crop_to_json(cfg.data.crop);
    const nlohmann::json had = j.is_object() && j.contains("front_crop") ? j["front_crop"] : data::crop_to_json({});
    if (had != want)
      std::fprintf(stderr, "tokenizer: warning: %s was trained on front frames cropped to %s; this run crops them to %s "
                   "(data.crop)\n", dir.c_str(), had.dump().c_str(), want.dump().c_str());
  }
  if (t->image_height() != cfg.data.image_size)
    throw_error(dir, ": the image tokenizer takes ", t->image_height(), " px images, the config's data.image_size is ",
                cfg.data.image_size);
  return t;
}

RunConfig load_run_dir_config(const std::string& run_dir) {
  const fs::path cfg_path = fs::path(run_dir) / "config.yaml";
  if (!fs::exists(cfg_path)) throw_error(run_dir, ": not a run directory (no config.yaml)");
  return load_run_config(cfg_path.string());
}

LoadedRun load_run(const std::string& run_dir) {
  LoadedRun r;
  r.dir = run_dir;
  r.cfg = load_run_dir_config(run_dir);
  auto ck = latest_checkpoint(run_dir);
  if (!ck) throw_error(run_dir, ": no checkpoint (checkpoints/step_*/) to evaluate");
  Checkpoint c = load_checkpoint(*ck, false);
  r.step = c.step;
  check_image_tokenizer_record((fs::path(run_dir) / "tokenizer").string(), vq_dir(r.cfg), run_dir);
  r.tok = TokenizerSet::load(r.cfg, (fs::path(run_dir) / "tokenizer").string(), image_tokenizer_for(r.cfg, nullptr));
  Rng rng(0);
  r.model = std::make_unique<nn::ActionWorldModel>(model_config(r.cfg, *r.tok.vocab, r.tok.action_bins->dim(), r.tok.state_bins ? r.tok.state_bins->dim() : 0), rng);
  r.model->load_state_dict(c.weights, true, *ck);
  r.model->eval();
  if (fs::exists(fs::path(run_dir) / "split.json")) {
    auto s = data::split_from_json(nlohmann::json::parse(read_text_file((fs::path(run_dir) / "split.json").string())),
                                   (fs::path(run_dir) / "split.json").string());
    r.train_episodes = s.train;
    r.val_episodes = s.val;
  }
  return r;
}

}  // namespace rynn::train
