// Structured initial embeddings: neighbouring bins start close and far bins apart, codes close in the VQ
// codebook start close, every structured row has the RMS of the random init, text rows are untouched.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "core/check.h"
#include "core/rng.h"
#include "nn/init.h"
#include "tokenizers/vq_image_tokenizer.h"
#include "train/embed_init.h"

namespace {

using namespace rynn;

constexpr int64_t kD = 64;
constexpr float kStd = 0.02f;

double cosine(const Tensor& w, int32_t a, int32_t b) {
  const float* p = w.data();
  double ab = 0, aa = 0, bb = 0;
  for (int64_t j = 0; j < kD; ++j) {
    ab += (double)p[a * kD + j] * p[b * kD + j];
    aa += (double)p[a * kD + j] * p[a * kD + j];
    bb += (double)p[b * kD + j] * p[b * kD + j];
  }
  return ab / std::sqrt(aa * bb);
}

double rms(const Tensor& w, int32_t row) {
  double ss = 0;
  for (int64_t j = 0; j < kD; ++j) ss += (double)w.data()[row * kD + j] * w.data()[row * kD + j];
  return std::sqrt(ss / kD);
}

std::shared_ptr<tok::VqImageTokenizer> small_vq(int64_t codes) {
  nn::vq::VqGanConfig c;
  c.resolution = 16;
  c.channels = 8;
  c.channel_mult = {1, 2};
  c.z_channels = 8;
  c.codebook = codes;
  c.code_dim = 4;
  c.groups = 4;
  Rng rng(3);
  auto m = std::make_shared<nn::vq::VqGan>(c, rng);
  // Code 1 is code 0 plus a little noise; code 2 equals code 0; the rest as initialised (random).
  float* e = m->quantize.embedding.weight.data();
  for (int64_t k = 0; k < c.code_dim; ++k) {
    e[1 * c.code_dim + k] = e[k] * (1.0f + 1e-3f * (float)(k + 1));
    e[2 * c.code_dim + k] = e[k];
  }
  return std::make_shared<tok::VqImageTokenizer>(m);
}

tok::Vocab vocab_of(int32_t text, int32_t codes) {
  tok::VocabConfig vc;
  vc.text_size = text;
  vc.codebook_size = codes;
  return tok::Vocab(vc);
}

Tensor random_rows(const tok::Vocab& vocab) {
  Rng rng(1);
  return nn::init_normal({vocab.size(), kD}, rng, kStd);
}

TEST(EmbedInit, BinsAreOrdinalCodesFollowTheCodebookTextIsUntouched) {
  const tok::Vocab vocab = vocab_of(40, 16);
  Tensor w = random_rows(vocab);
  Tensor before = w.clone();
  auto vq = small_vq(16);
  train::init_structured_embeddings(w, vocab, vq.get(), kStd, 7);

  for (auto kind : {tok::RangeKind::kStateBin, tok::RangeKind::kActionBin}) {
    const auto& r = vocab.range(kind);
    ASSERT_EQ(r.size(), 256);
    double adjacent = 1.0;
    for (int32_t b = r.begin; b + 1 < r.end; ++b) adjacent = std::min(adjacent, cosine(w, b, b + 1));
    EXPECT_GT(adjacent, 0.9) << tok::range_name(kind);                 // every pair of neighbours
    EXPECT_LT(std::abs(cosine(w, r.begin, r.end - 1)), 0.5) << tok::range_name(kind);  // the two ends
    EXPECT_GT(cosine(w, r.begin + 100, r.begin + 104), cosine(w, r.begin + 100, r.begin + 140));
    for (int32_t b = r.begin; b < r.end; ++b) ASSERT_NEAR(rms(w, b), kStd, 1e-6) << b;
  }
  const auto& img = vocab.range(tok::RangeKind::kImageCode);
  EXPECT_GT(cosine(w, img.begin, img.begin + 1), 0.99);
  EXPECT_NEAR(cosine(w, img.begin, img.begin + 2), 1.0, 1e-9);
  double spread = 0;  // random codes do not start alike
  for (int32_t i = 3; i < 16; ++i) spread += std::abs(cosine(w, img.begin + i - 1, img.begin + i)) / 13;
  EXPECT_LT(spread, 0.6);
  for (int32_t i = img.begin; i < img.end; ++i) ASSERT_NEAR(rms(w, i), kStd, 1e-6) << i;
  for (auto kind : {tok::RangeKind::kText, tok::RangeKind::kSpecial}) {
    const auto& r = vocab.range(kind);
    for (int64_t i = (int64_t)r.begin * kD; i < (int64_t)r.end * kD; ++i)
      ASSERT_EQ(w.data()[i], before.data()[i]) << tok::range_name(kind);
  }
  // Deterministic for a seed, different for another.
  Tensor again = before.clone(), other = before.clone();
  train::init_structured_embeddings(again, vocab, vq.get(), kStd, 7);
  train::init_structured_embeddings(other, vocab, vq.get(), kStd, 8);
  int same = 0, differ = 0;
  for (int64_t i = 0; i < w.numel(); ++i) {
    same += again.data()[i] == w.data()[i];
    differ += other.data()[i] != w.data()[i];
  }
  EXPECT_EQ(same, w.numel());
  EXPECT_GT(differ, (vocab.range(tok::RangeKind::kStateBin).size() * 2 + 16) * kD / 2);
}

TEST(EmbedInit, ACodebookOfAnotherSizeIsAnError) {
  const tok::Vocab vocab = vocab_of(8, 32);
  Tensor w = random_rows(vocab);
  auto vq = small_vq(16);
  try {
    train::init_structured_embeddings(w, vocab, vq.get(), kStd, 7);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("the codebook has 16 codes, the vocabulary 32 image ids"), std::string::npos)
        << e.what();
  }
}

}  // namespace
