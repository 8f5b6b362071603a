#include "nn/action_world_model.h"

#include <cmath>

#include "core/check.h"
#include "core/ops/elementwise.h"
#include "core/ops/loss.h"
#include "core/ops/matmul.h"
#include "core/ops/shape_ops.h"

namespace rynn::nn {

namespace {
ActionHeadConfig head_cfg(const ActionWorldModelConfig& c) {
  ActionHeadConfig h = c.head;
  h.d_model = c.decoder.d_model;
  return h;
}
}  // namespace

ActionWorldModel::ActionWorldModel(const ActionWorldModelConfig& c, Rng& rng) : cfg_(c), decoder(c.decoder, rng) {
  // The decoder's children are registered directly, so its names stay "model.*" and "lm_head.*".
  register_module("model", decoder.model);
  register_module("lm_head", decoder.lm_head);
  if (c.use_head) {
    action_head = std::make_unique<ActionHead>(head_cfg(c), rng);
    register_module("action_head", *action_head);
  }
  if (c.image_id_hi > c.image_id_lo) {
    RYNN_CHECK(c.image_id_lo >= 0 && c.image_id_hi <= c.decoder.vocab) << "image id range outside the vocabulary";
    class_weights_ = Tensor::ones({c.decoder.vocab});
    for (int64_t i = c.image_id_lo; i < c.image_id_hi; ++i) class_weights_.data()[i] = c.image_class_weight;
  }
}

Tensor ActionWorldModel::text_pool_weights(const Tensor& ids, const std::vector<int64_t>& rows,
                                           const std::vector<int64_t>& prefix_len, int64_t lo, int64_t hi) {
  RYNN_CHECK(ids.dim() == 2 && rows.size() == prefix_len.size()) << "text pool: ids " << to_string(ids.shape());
  const int64_t n = rows.size(), T = ids.size(1);
  Tensor c = ids.contiguous();
  Tensor w = Tensor::zeros({n, 1, T});
  for (int64_t i = 0; i < n; ++i) {
    RYNN_CHECK(rows[i] >= 0 && rows[i] < ids.size(0) && prefix_len[i] <= T) << "text pool: row " << rows[i];
    const int64_t* id = c.data_i64() + rows[i] * T;
    int64_t count = 0;
    for (int64_t t = 0; t < prefix_len[i]; ++t) count += id[t] >= lo && id[t] < hi;
    for (int64_t t = 0; t < prefix_len[i]; ++t)
      if (id[t] >= lo && id[t] < hi) w.data()[i * T + t] = 1.0f / (float)count;
  }
  return w;
}

Tensor ActionWorldModel::head_text(const Tensor& ids, const std::vector<int64_t>& rows,
                                   const std::vector<int64_t>& prefix_len, const Tensor& hidden) const {
  if (!cfg_.head.text) return Tensor();
  Tensor w = text_pool_weights(ids, rows, prefix_len, cfg_.text_id_lo, cfg_.text_id_hi);  // (n, 1, T)
  return reshape(matmul(w, hidden), {(int64_t)rows.size(), hidden.size(2)});              // (n, d_model)
}

ActionWorldModelLosses ActionWorldModel::forward(const ActionWorldModelBatch& b, Rng& drop_rng) const {
  const int64_t B = b.ids.size(0), T = b.ids.size(1), V = cfg_.decoder.vocab;
  RYNN_CHECK(b.labels.shape() == b.ids.shape() && b.loss_kind.shape() == b.ids.shape())
      << "action-world model: ids " << to_string(b.ids.shape()) << ", labels " << to_string(b.labels.shape())
      << ", loss_kind " << to_string(b.loss_kind.shape());
  DecoderOutput o = decoder.forward(b.ids, b.mask, b.positions, true, &drop_rng);
  Tensor flat = reshape(o.logits, {B * T, V});
  Tensor labels = b.labels.contiguous(), kind = b.loss_kind.contiguous();

  ActionWorldModelLosses L;
  CrossEntropyOptions ce;
  ce.z_loss = cfg_.z_loss;
  ce.class_weights = class_weights_;
  auto ce_for = [&](int64_t k, int64_t* count) {
    std::vector<int64_t> rows, tg;
    for (int64_t s = 0; s < B; ++s)
      for (int64_t t = 1; t < T; ++t) {
        int64_t lab = labels.data_i64()[s * T + t];
        if (kind.data_i64()[s * T + t] == k && lab != -100) {
          RYNN_CHECK(lab >= 0 && lab < V) << "label " << lab << " outside the vocabulary at (" << s << ", " << t << ")";
          rows.push_back(s * T + t - 1);
          tg.push_back(lab);
        }
      }
    *count = rows.size();
    if (rows.empty()) return Tensor::scalar(0.0f);
    int64_t n = rows.size();
    return cross_entropy(index_select(flat, 0, Tensor::from_i64(rows, {n})), Tensor::from_i64(tg, {n}), ce);
  };
  L.action_ce = ce_for(1, &L.action_tokens);
  L.image_ce = ce_for(2, &L.image_tokens);
  L.total = add(L.action_ce, L.image_ce);

  L.l1 = Tensor::scalar(0.0f);
  if (action_head) {
    std::vector<int64_t> rows, plen;
    for (int64_t s = 0; s < B; ++s)
      if (s < (int64_t)b.prefix_len.size() && b.prefix_len[s] > 0) {
        rows.push_back(s);
        plen.push_back(b.prefix_len[s]);
      }
    L.l1_samples = rows.size();
    if (!rows.empty()) {
      int64_t n = rows.size();
      Tensor idx = Tensor::from_i64(rows, {n});
      RYNN_CHECK(b.actions.dim() == 3 && b.actions.size(0) == B && b.actions.size(1) == cfg_.head.chunk &&
                 b.actions.size(2) == cfg_.head.action_dim)
          << "action-world model: actions " << to_string(b.actions.shape()) << ", expected (B, K, D) = ("
          << B << ", " << cfg_.head.chunk << ", " << cfg_.head.action_dim << ")";
      Tensor state;  // only a head with state_dim > 0 reads the state
      if (cfg_.head.state_dim > 0) {
        RYNN_CHECK(b.state.defined()) << "action-world model: the head takes the state, but the batch has none";
        state = index_select(b.state, 0, idx);
      }
      Tensor hidden = index_select(o.hidden, 0, idx);  // (n, T, d_model)
      Tensor pred = action_head->forward(hidden, head_context(b.ids, rows, plen), drop_rng, state,
                                         head_text(b.ids, rows, plen, hidden));
      Tensor target = index_select(b.actions, 0, idx);  // (n, K, D)
      L.l1 = cfg_.head_mse ? mse_loss(pred, target) : l1_loss(pred, target);
      {
        const int64_t K = cfg_.head.chunk, D = cfg_.head.action_dim;
        Tensor p = pred.contiguous(), t = target.contiguous();
        L.l1_dim.assign(D, 0.0);
        for (int64_t i = 0; i < n * K; ++i)
          for (int64_t d = 0; d < D; ++d) L.l1_dim[d] += std::abs(p.data()[i * D + d] - t.data()[i * D + d]);
        for (auto& v : L.l1_dim) v /= double(n * K);
      }
      L.total = add(L.total, scale(L.l1, cfg_.alpha));
    }
  }
  return L;
}

Tensor ActionWorldModel::predict_actions(const Tensor& ids, const Tensor& mask, const std::vector<int64_t>& prefix_len,
                                         Rng& rng, const Tensor& state) const {
  RYNN_CHECK(action_head) << "predict_actions: this model has no action head (use_head = false)";
  DecoderOutput o = decoder.forward(ids, mask, Tensor(), false);
  std::vector<int64_t> rows(ids.size(0));
  for (size_t i = 0; i < rows.size(); ++i) rows[i] = (int64_t)i;
  return action_head->forward(o.hidden, head_context(ids, rows, prefix_len), rng, state,
                              head_text(ids, rows, prefix_len, o.hidden));
}

std::vector<int64_t> ActionWorldModel::head_context(const Tensor& ids, const std::vector<int64_t>& rows,
                                                    const std::vector<int64_t>& prefix_len) const {
  if (cfg_.act_start_id < 0) return prefix_len;
  RYNN_CHECK(ids.dim() == 2 && rows.size() == prefix_len.size()) << "head context: ids " << to_string(ids.shape());
  const int64_t T = ids.size(1);
  Tensor c = ids.contiguous();
  std::vector<int64_t> n(prefix_len.size());
  for (size_t i = 0; i < rows.size(); ++i) {
    RYNN_CHECK(prefix_len[i] < T && c.data_i64()[rows[i] * T + prefix_len[i]] == cfg_.act_start_id)
        << "head context: row " << rows[i] << " has no action-start token (id " << cfg_.act_start_id
        << ") after its prefix of " << prefix_len[i] << " (ids " << to_string(ids.shape()) << ")";
    n[i] = prefix_len[i] + 1;
  }
  return n;
}

}  // namespace rynn::nn
