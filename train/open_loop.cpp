#include "train/open_loop.h"

#include <algorithm>
#include <cmath>
#include <memory>

#include "core/check.h"

namespace rynn::train {

sim::Observation observation_at(const data::Episode& e, int64_t t, bool wrist) {
  RYNN_CHECK(t >= 0 && t < e.length) << "step " << t << " of an episode of " << e.length;
  sim::Observation o;
  o.height = e.height;
  o.width = e.width;
  const size_t fs = (size_t)e.height * e.width * 3;
  o.front.assign(e.front.begin() + t * fs, e.front.begin() + (t + 1) * fs);
  if (wrist) o.wrist.assign(e.wrist.begin() + t * fs, e.wrist.begin() + (t + 1) * fs);
  o.state.assign(e.state.begin() + t * e.state_dim, e.state.begin() + (t + 1) * e.state_dim);
  return o;
}

namespace {

// The comparison behind both errors: chunk_at(e, t) is the K x D raw chunk predicted for step t of episode e.
using ChunkAt = std::function<std::vector<std::vector<float>>(const data::Episode&, int64_t)>;

OpenLoopStats compare_chunks(const std::vector<data::Episode>& eps, const std::vector<int64_t>& ids,
                             const tok::BinTokenizer& bins, const OpenLoopOptions& opt, const ChunkAt& chunk_at) {
  RYNN_CHECK(opt.stride >= 1 && opt.chunk >= 1 && opt.history >= 1 && opt.until >= 0)
      << "stride " << opt.stride << ", chunk " << opt.chunk << ", history " << opt.history << ", until " << opt.until;
  const int D = bins.dim();
  const int64_t K = opt.chunk;
  OpenLoopStats s;
  s.stride = opt.stride;
  s.until = opt.until;
  s.l1_per_dim.assign(D, 0.0);
  double first = 0, agree = 0;
  for (int64_t id : ids) {
    const data::Episode& e = eps.at(id);
    RYNN_CHECK(e.action_dim == D) << "episode " << id << ": action_dim " << e.action_dim << ", the statistics' " << D;
    for (int64_t t = 0; t + K <= e.length && (opt.until == 0 || t < opt.until); t += opt.stride) {
      std::vector<std::vector<float>> pred = chunk_at(e, t);
      RYNN_CHECK((int64_t)pred.size() == K) << "chunk of " << pred.size() << ", expected " << K;
      for (int64_t k = 0; k < K; ++k) {
        RYNN_CHECK((int)pred[k].size() == D) << "action of " << pred[k].size() << " values, expected " << D;
        const float* truth = e.actions.data() + (t + k) * D;
        for (int d = 0; d < D; ++d) {
          const double err = std::abs(bins.normalise(pred[k][d], d) - bins.normalise(truth[d], d));
          s.l1_per_dim[d] += err;
          if (k == 0) first += err;
        }
        if (D == 7) agree += snap_gripper(pred[k][6], opt.gripper_levels) == snap_gripper(truth[6], opt.gripper_levels);
      }
      ++s.chunks;
      if (opt.keep_chunks) {
        ChunkRecord r{id, t, pred, {}};
        for (int64_t k = 0; k < K; ++k)
          r.truth.emplace_back(e.actions.begin() + (t + k) * D, e.actions.begin() + (t + k + 1) * D);
        s.records.push_back(std::move(r));
      }
    }
  }
  if (s.chunks == 0) return s;
  for (auto& v : s.l1_per_dim) v /= double(s.chunks * K);
  for (double v : s.l1_per_dim) s.l1 += v / D;
  s.l1_first = first / double(s.chunks * D);
  s.gripper_agree = D == 7 ? agree / double(s.chunks * K) : 0.0;
  return s;
}

}  // namespace

OpenLoopStats open_loop_error(const std::vector<data::Episode>& eps, const std::vector<int64_t>& ids,
                              const tok::BinTokenizer& bins, const OpenLoopOptions& opt,
                              const std::function<ChunkPredictor(const data::Episode&)>& make) {
  return compare_chunks(eps, ids, bins, opt, [&](const data::Episode& e, int64_t t) {
    ChunkPredictor p = make(e);
    std::vector<std::vector<float>> pred;
    for (int64_t u = std::max<int64_t>(0, t - opt.history + 1); u <= t; ++u) pred = p(observation_at(e, u, opt.wrist));
    return pred;
  });
}

OpenLoopStats median_trajectory_error(const std::vector<data::Episode>& eps, const std::vector<int64_t>& reference,
                                    const std::vector<int64_t>& ids, const tok::BinTokenizer& bins,
                                    const OpenLoopOptions& opt) {
  RYNN_CHECK(!reference.empty()) << "median trajectory: no reference episodes";
  const int D = bins.dim();
  int64_t longest = 0;
  for (int64_t r : reference) longest = std::max(longest, eps.at(r).length);
  // median[t * D + d] over the reference episodes that reach step t (normalised units)
  std::vector<double> median((size_t)longest * D);
  std::vector<double> v;
  for (int64_t t = 0; t < longest; ++t)
    for (int d = 0; d < D; ++d) {
      v.clear();
      for (int64_t r : reference) {
        const data::Episode& e = eps.at(r);
        if (t < e.length) v.push_back(bins.normalise(e.actions[t * D + d], d));
      }
      std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
      double m = v[v.size() / 2];
      if (v.size() % 2 == 0) m = (m + *std::max_element(v.begin(), v.begin() + v.size() / 2)) / 2;
      median[t * D + d] = m;
    }
  return compare_chunks(eps, ids, bins, opt, [&](const data::Episode&, int64_t t) {
    std::vector<std::vector<float>> chunk(opt.chunk, std::vector<float>(D));
    for (int64_t k = 0; k < opt.chunk; ++k)
      for (int d = 0; d < D; ++d) chunk[k][d] = (float)bins.unnormalise(median[std::min(t + k, longest - 1) * D + d], d);
    return chunk;
  });
}

OpenLoopOptions open_loop_options(const LoadedRun& run, int64_t stride, int64_t until,
                                  const std::vector<float>& gripper_levels) {
  OpenLoopOptions o;
  o.gripper_levels = gripper_levels;
  o.until = until;
  o.chunk = run.cfg.sequence.chunk;
  o.history = run.cfg.sequence.history;
  o.stride = stride;
  o.wrist = run.cfg.sequence.wrist;
  return o;
}

OpenLoopStats open_loop_actions(const LoadedRun& run, const std::vector<data::Episode>& eps,
                                const std::vector<int64_t>& ids, int64_t stride, const ModelPolicyOptions& opt,
                                int64_t until, bool keep_chunks) {
  OpenLoopOptions o = open_loop_options(run, stride, until, opt.gripper_levels);
  o.keep_chunks = keep_chunks;
  ModelPolicyOptions po = opt;
  po.episode_frames = true;  // eps went through load_episodes: cropped and resized once already
  return open_loop_error(eps, ids, *run.tok.action_bins, o, [&](const data::Episode& e) -> ChunkPredictor {
    auto p = std::make_shared<ModelPolicy>(run, e.instruction, po);
    return [p](const sim::Observation& obs) { return p->predict_chunk(obs); };
  });
}

std::vector<int64_t> spread_over_instructions(const std::vector<data::Episode>& eps, const std::vector<int64_t>& ids,
                                              int64_t n) {
  std::vector<std::string> order;                 // instructions, first seen first
  std::vector<std::vector<int64_t>> by;           // ids of each
  for (int64_t id : ids) {
    const std::string& ins = eps.at(id).instruction;
    auto it = std::find(order.begin(), order.end(), ins);
    if (it == order.end()) { order.push_back(ins); by.emplace_back(); it = order.end() - 1; }
    by[it - order.begin()].push_back(id);
  }
  std::vector<int64_t> out;
  for (size_t round = 0; (int64_t)out.size() < n; ++round) {
    bool any = false;
    for (size_t i = 0; i < by.size() && (int64_t)out.size() < n; ++i)
      if (round < by[i].size()) { out.push_back(by[i][round]); any = true; }
    if (!any) break;
  }
  return out;
}

nlohmann::json open_loop_json(const OpenLoopStats& s) {
  return {{"stride", s.stride}, {"until", s.until}, {"chunks", s.chunks}, {"l1", s.l1}, {"l1_first", s.l1_first}, {"l1_per_dim", s.l1_per_dim},
          {"gripper_agree", s.gripper_agree}};
}

}  // namespace rynn::train
