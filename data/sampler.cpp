#include "data/sampler.h"

#include <algorithm>
#include <cmath>
#include <map>

#include "core/check.h"
#include "core/rng.h"

namespace rynn::data {

namespace {
int64_t wm_before(int64_t i, double r) { return (int64_t)std::floor((double)i * r + 1e-9); }

// Permutation of 0..n-1 for one pass over a pool: Fisher-Yates with a seeded rynn::Rng.
std::vector<int32_t> permutation(int64_t n, uint64_t seed) {
  std::vector<int32_t> p(n);
  for (int64_t i = 0; i < n; ++i) p[i] = (int32_t)i;
  Rng rng(seed);
  for (int64_t i = n - 1; i > 0; --i) std::swap(p[i], p[rng.randint(i + 1)]);
  return p;
}

struct PermCache {
  std::mutex mu;
  std::map<std::pair<uint64_t, int64_t>, std::vector<int32_t>> perms;
};
}  // namespace

Sampler::Sampler(const std::vector<TokenizedEpisode>& episodes, const tok::SequenceBuilder& builder, int32_t pad_id,
                 SamplerConfig cfg, SamplerPosition start)
    : eps_(episodes), builder_(builder), pad_(pad_id), cfg_(cfg), next_step_(start.step), produced_(start.step) {
  RYNN_CHECK(cfg_.world >= 1 && cfg_.rank >= 0 && cfg_.rank < cfg_.world) << "sampler: bad rank/world";
  if (cfg_.batch % cfg_.world != 0)
    throw_error("train.batch ", cfg_.batch, " must be divisible by the number of MPI ranks ", cfg_.world);
  if (cfg_.early_steps < 0 || cfg_.early_repeat < 1)
    throw_error("sampler: early_steps must be >= 0 and early_repeat >= 1, got ", cfg_.early_steps, " and ",
                cfg_.early_repeat);
  for (int32_t e = 0; e < (int32_t)eps_.size(); ++e) {
    int64_t T = eps_[e].length();
    for (int32_t t = 0; t < T; ++t)
      for (int64_t r = 0; r < (t < cfg_.early_steps ? cfg_.early_repeat : 1); ++r) vla_.push_back({e, t});
    for (int32_t t = 0; t + 1 < T; ++t) wm_.push_back({e, t});
  }
  if (cfg_.wm_ratio < 1.0 && vla_.empty()) throw_error("sampler: no VLA samples (no episode has a frame)");
  if (cfg_.wm_ratio > 0.0 && wm_.empty()) throw_error("sampler: no world-model samples (episodes need >= 2 frames)");
  if (cfg_.prefetch > 0) worker_ = std::thread([this] { producer(); });
}

Sampler::~Sampler() {
  {
    std::lock_guard<std::mutex> g(mu_);
    stop_ = true;
  }
  cv_.notify_all();
  if (worker_.joinable()) worker_.join();
}

Sampler::Item Sampler::pick(const std::vector<Item>& pool, int64_t k, uint64_t salt) const {
  static PermCache cache;  // shared by samplers; keyed by seed and pass
  int64_t n = (int64_t)pool.size();
  int64_t pass = k / n, at = k % n;
  uint64_t key = cfg_.seed * 0x9e3779b97f4a7c15ULL ^ salt ^ (uint64_t)n << 40;
  std::lock_guard<std::mutex> g(cache.mu);
  auto it = cache.perms.find({key, pass});
  if (it == cache.perms.end()) {
    if (cache.perms.size() > 16) cache.perms.clear();
    it = cache.perms.emplace(std::make_pair(key, pass), permutation(n, key + (uint64_t)pass * 0x632be59bd9b4e019ULL)).first;
  }
  return pool[it->second[at]];
}

tok::Sample Sampler::sample(int64_t i) const {
  const double r = cfg_.wm_ratio;
  bool wm = wm_before(i + 1, r) > wm_before(i, r);
  const int M = builder_.config().history, K = builder_.config().chunk;
  if (wm) {
    Item it = pick(wm_, wm_before(i, r), 0x574d);
    const TokenizedEpisode& e = eps_[it.episode];
    tok::WmInput in;
    in.current.front = e.front[it.t];
    if (!e.wrist.empty()) in.current.wrist = e.wrist[it.t];
    in.next.front = e.front[it.t + 1];
    if (!e.wrist.empty()) in.next.wrist = e.wrist[it.t + 1];
    in.action.assign(e.actions.begin() + (size_t)it.t * e.action_dim, e.actions.begin() + (size_t)(it.t + 1) * e.action_dim);
    in.prompt = cfg_.wm_prompt;
    return builder_.build_wm(in);
  }
  Item it = pick(vla_, i - wm_before(i, r), 0x564c41);
  const TokenizedEpisode& e = eps_[it.episode];
  tok::VlaInput in;
  in.prompt = e.vla_prompt;
  if (e.state_dim > 0)
    in.state.assign(e.state.begin() + (size_t)it.t * e.state_dim, e.state.begin() + (size_t)(it.t + 1) * e.state_dim);
  for (int f = std::max(0, it.t - M + 1); f <= it.t; ++f) {
    tok::Frame fr;
    fr.front = e.front[f];
    if (!e.wrist.empty()) fr.wrist = e.wrist[f];
    in.frames.push_back(std::move(fr));
  }
  int64_t T = e.length();
  for (int k = 0; k < K; ++k) {
    int64_t t = std::min<int64_t>(it.t + k, T - 1);
    in.actions.insert(in.actions.end(), e.actions.begin() + t * e.action_dim, e.actions.begin() + (t + 1) * e.action_dim);
  }
  return builder_.build_vla(in);
}

Batch Sampler::build(int64_t step) const {
  const int64_t per_rank = cfg_.batch / cfg_.world;
  std::vector<tok::Sample> samples;
  for (int64_t j = 0; j < per_rank; ++j) samples.push_back(sample(step * cfg_.batch + cfg_.rank * per_rank + j));
  Batch b;
  b.step = step;
  b.B = per_rank;
  for (auto& s : samples) b.T = std::max<int64_t>(b.T, s.size());
  b.chunk = builder_.config().chunk;
  for (auto& s : samples)
    if (s.kind == tok::SampleKind::kVla) b.action_dim = s.action_dim;
  if (b.action_dim == 0 && !eps_.empty()) b.action_dim = eps_[0].action_dim;
  b.ids = Tensor::empty({b.B, b.T}, DType::I64);
  b.labels = Tensor::empty({b.B, b.T}, DType::I64);
  b.loss_kind = Tensor::zeros({b.B, b.T}, DType::I64);
  b.mask = Tensor::zeros({b.B, b.T, b.T}, DType::U8);
  b.action_target = Tensor::zeros({b.B, b.chunk, b.action_dim});
  int64_t state_dim = 0;
  for (auto& s : samples) state_dim = std::max<int64_t>(state_dim, (int64_t)s.state.size());
  if (state_dim > 0) b.state = Tensor::zeros({b.B, state_dim});
  int64_t* ids = b.ids.data_i64();
  int64_t* tg = b.labels.data_i64();
  int64_t* tk = b.loss_kind.data_i64();
  uint8_t* mk = b.mask.data_u8();
  for (int64_t i = 0; i < b.B; ++i) {
    const tok::Sample& s = samples[i];
    const int64_t L = s.size(), T = b.T;
    for (int64_t p = 0; p < T; ++p) {
      ids[i * T + p] = p < L ? s.ids[p] : pad_;
      tg[i * T + p] = p < L ? s.labels[p] : tok::kIgnoreLabel;
      tk[i * T + p] = p < L && s.labels[p] != tok::kIgnoreLabel ? s.loss_kind[p] : 0;
    }
    auto m = tok::build_mask(s, s.kind == tok::SampleKind::kVla ? cfg_.vla_mask : tok::MaskKind::kCausal);
    uint8_t* bm = mk + i * T * T;
    for (int64_t q = 0; q < L; ++q) std::copy(m.begin() + q * L, m.begin() + (q + 1) * L, bm + q * T);
    for (int64_t q = L; q < T; ++q) bm[q * T + q] = 1;  // padding attends to itself only
    b.length.push_back((int32_t)L);
    b.prefix_len.push_back(s.prefix_len);
    b.is_vla.push_back(s.kind == tok::SampleKind::kVla);
    if (s.kind == tok::SampleKind::kVla) {
      RYNN_CHECK((int64_t)s.action_target.size() == b.chunk * b.action_dim) << "sampler: action target size";
      std::copy(s.action_target.begin(), s.action_target.end(), b.action_target.data() + i * b.chunk * b.action_dim);
      if (!s.state.empty()) std::copy(s.state.begin(), s.state.end(), b.state.data() + i * state_dim);
    }
    b.tokens += L;
  }
  return b;
}

void Sampler::producer() {
  try {
    while (true) {
      int64_t step;
      {
        std::unique_lock<std::mutex> lk(mu_);
        cv_.wait(lk, [&] { return stop_ || (int64_t)ready_.size() < cfg_.prefetch; });
        if (stop_) return;
        step = produced_++;
      }
      Batch b = build(step);
      {
        std::lock_guard<std::mutex> g(mu_);
        ready_.push_back(std::move(b));
      }
      cv_.notify_all();
    }
  } catch (const std::exception& e) {
    std::lock_guard<std::mutex> g(mu_);
    worker_error_ = e.what();
    cv_.notify_all();
  }
}

Batch Sampler::next() {
  if (cfg_.prefetch <= 0) return build(next_step_++);
  std::unique_lock<std::mutex> lk(mu_);
  cv_.wait(lk, [&] { return !ready_.empty() || !worker_error_.empty(); });
  if (ready_.empty()) throw Error("sampler: " + worker_error_);
  Batch b = std::move(ready_.front());
  ready_.pop_front();
  lk.unlock();
  cv_.notify_all();
  RYNN_CHECK(b.step == next_step_) << "sampler: batches out of order";
  ++next_step_;
  return b;
}

SamplerPosition Sampler::position() const { return {next_step_}; }

}  // namespace rynn::data
