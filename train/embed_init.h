#pragma once
// Structured initial token embeddings (model.embed_init: structured). A model trained from scratch starts with
// an independent random vector per id, so it must learn from few updates that state bin 120 lies between 119
// and 121, or that two VQ codes look alike. Here, instead:
//   image codes: the VQ codebook vectors (Kc, C), standardised per channel, through a fixed random projection
//                (C, d): codes close in the codebook start close;
//   state / action bins: features of the bin's place t in [0, 1] (t and 16 Gaussian bumps along [0, 1]) through
//                a fixed random projection: neighbouring bins start close, far bins apart.
// Every row is then scaled to the RMS of the random init (init_std), so nothing else changes scale.
// Text and special ids keep their random rows. The projections draw from their own Rng(seed), not the model's.
#include <cstdint>

#include "core/tensor.h"
#include "tokenizers/image_codes.h"
#include "tokenizers/vocab.h"

namespace rynn::train {

// weight (V, d) with V = vocab.size(); image: a tok::VqImageTokenizer (others: rynn::Error), or null to leave
// the image rows alone.
void init_structured_embeddings(Tensor& weight, const tok::Vocab& vocab, const tok::ImageTokenizer* image,
                                float init_std, uint64_t seed);

}  // namespace rynn::train
