#include "nn/vq/vqgan_config.h"

namespace rynn::nn::vq {

namespace {
int64_t conv(int64_t i, int64_t o, int64_t k) { return o * i * k * k + o; }
int64_t gn(int64_t c) { return 2 * c; }
int64_t resblock(int64_t i, int64_t o) { return gn(i) + conv(i, o, 3) + gn(o) + conv(o, o, 3) + (i != o ? conv(i, o, 1) : 0); }
int64_t attn(int64_t c) { return gn(c) + 4 * conv(c, c, 1); }
}  // namespace

int64_t VqGanConfig::num_parameters() const {
  const int64_t n = channel_mult.size(), ch = channels;
  int64_t p = conv(in_channels, ch, 3);  // encoder
  int64_t cin = ch;
  for (int64_t i = 0; i < n; ++i) {
    int64_t cout = ch * channel_mult[i];
    for (int64_t r = 0; r < res_blocks; ++r) {
      p += resblock(cin, cout);
      cin = cout;
      if (attention && i == n - 1) p += attn(cout);
    }
    if (i != n - 1) p += conv(cout, cout, 3);
  }
  p += 2 * resblock(cin, cin) + (attention ? attn(cin) : 0) + gn(cin) + conv(cin, z_channels, 3);
  p += conv(z_channels, code_dim, 1) + codebook * code_dim + conv(code_dim, z_channels, 1);
  int64_t top = ch * channel_mult[n - 1];  // decoder
  p += conv(z_channels, top, 3) + 2 * resblock(top, top) + (attention ? attn(top) : 0);
  cin = top;
  for (int64_t i = n - 1; i >= 0; --i) {
    int64_t cout = ch * channel_mult[i];
    for (int64_t r = 0; r < res_blocks + 1; ++r) {
      p += resblock(cin, cout);
      cin = cout;
      if (attention && i == n - 1) p += attn(cout);
    }
    if (i != 0) p += conv(cout, cout, 3);
  }
  p += gn(cin) + conv(cin, in_channels, 3);
  return p;
}

}  // namespace rynn::nn::vq
