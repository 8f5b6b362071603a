#include "train/embed_init.h"

#include <cmath>
#include <vector>

#include "core/check.h"
#include "core/rng.h"
#include "tokenizers/vq_image_tokenizer.h"

namespace rynn::train {

namespace {
// rows (n, f) -> weight rows [begin, begin + n): rows @ P with P (f, d) ~ N(0, 1), each row scaled to RMS init_std.
void project_rows(Tensor& weight, int32_t begin, const std::vector<double>& rows, int64_t n, int64_t f, float init_std,
                  Rng& rng) {
  const int64_t d = weight.shape()[1];
  std::vector<double> P((size_t)(f * d));
  for (auto& p : P) p = rng.normal();
  float* w = weight.data();
  for (int64_t i = 0; i < n; ++i) {
    std::vector<double> out((size_t)d, 0.0);
    for (int64_t k = 0; k < f; ++k) {
      const double x = rows[(size_t)(i * f + k)];
      for (int64_t j = 0; j < d; ++j) out[(size_t)j] += x * P[(size_t)(k * d + j)];
    }
    double ss = 0;
    for (double v : out) ss += v * v;
    const double s = ss > 0 ? init_std / std::sqrt(ss / (double)d) : 0.0;
    for (int64_t j = 0; j < d; ++j) w[(begin + i) * d + j] = (float)(out[(size_t)j] * s);
  }
}

void bins_init(Tensor& weight, const tok::IdRange& r, float init_std, Rng& rng) {
  const int64_t n = r.end - r.begin;
  if (n <= 0) return;
  // Features of t = b / (n - 1) in [0, 1]: t itself and kCentres Gaussian bumps exp(-(t - c)^2 / (2 s^2)),
  // c = j / (kCentres - 1), s = the spacing of the centres: near bins share bumps, far bins none.
  constexpr int kCentres = 16;
  const double s = 1.0 / (kCentres - 1);
  const int64_t f = 1 + kCentres;
  std::vector<double> rows((size_t)(n * f));
  for (int64_t b = 0; b < n; ++b) {
    const double t = n > 1 ? (double)b / (double)(n - 1) : 0.5;
    double* x = rows.data() + b * f;
    x[0] = t - 0.5;
    for (int j = 0; j < kCentres; ++j) {
      const double z = (t - j * s) / s;
      x[1 + j] = std::exp(-0.5 * z * z);
    }
  }
  project_rows(weight, r.begin, rows, n, f, init_std, rng);
}
}  // namespace

void init_structured_embeddings(Tensor& weight, const tok::Vocab& vocab, const tok::ImageTokenizer* image,
                                float init_std, uint64_t seed) {
  RYNN_CHECK(weight.dim() == 2 && weight.shape()[0] == vocab.size())
      << "embedding of " << weight.dim() << " dims / " << (weight.dim() ? weight.shape()[0] : 0) << " rows for a vocabulary of "
      << vocab.size();
  Rng rng(seed);
  bins_init(weight, vocab.range(tok::RangeKind::kStateBin), init_std, rng);
  bins_init(weight, vocab.range(tok::RangeKind::kActionBin), init_std, rng);
  if (!image) return;
  const auto* vq = dynamic_cast<const tok::VqImageTokenizer*>(image);
  if (!vq) throw_error("model.embed_init: structured needs the VQ image tokenizer's codebook");
  Tensor cb = vq->model().quantize.embedding.weight.contiguous();  // (Kc, C)
  const int64_t kc = cb.shape()[0], c = cb.shape()[1];
  const auto& r = vocab.range(tok::RangeKind::kImageCode);
  if (kc != r.end - r.begin)
    throw_error("model.embed_init: the codebook has ", kc, " codes, the vocabulary ", r.end - r.begin, " image ids");
  std::vector<double> rows((size_t)(kc * c));
  const float* e = cb.data();
  for (int64_t k = 0; k < c; ++k) {  // standardise each channel over the codes
    double m = 0, v = 0;
    for (int64_t i = 0; i < kc; ++i) m += e[i * c + k] / (double)kc;
    for (int64_t i = 0; i < kc; ++i) v += (e[i * c + k] - m) * (e[i * c + k] - m) / (double)kc;
    const double s = v > 0 ? 1.0 / std::sqrt(v) : 0.0;
    for (int64_t i = 0; i < kc; ++i) rows[(size_t)(i * c + k)] = (e[i * c + k] - m) * s;
  }
  project_rows(weight, r.begin, rows, kc, c, init_std, rng);
}

}  // namespace rynn::train
