#pragma once
// An image as the metrics see it: H x W x C floats in [0, 1], row-major, channel innermost
// (the layout of skimage / numpy arrays with channel_axis=-1).
#include <cstdint>
#include <string>
#include <vector>

namespace rynn::eval {

struct Image {
  int h = 0, w = 0, c = 0;
  std::vector<float> px;  // (H, W, C)

  Image() = default;
  Image(int h_, int w_, int c_, float fill = 0.f) : h(h_), w(w_), c(c_), px(size_t(h_) * w_ * c_, fill) {}
  float& at(int y, int x, int ch) { return px[(size_t(y) * w + x) * c + ch]; }
  float at(int y, int x, int ch) const { return px[(size_t(y) * w + x) * c + ch]; }
  std::string size_str() const;  // "64x48x3" (H x W x C)
};

// A video clip: T frames of the same size.
using Clip = std::vector<Image>;

// Reads an 8-bit (or 16-bit) PNG/JPEG/BMP as RGB scaled to [0, 1]; grey is replicated to 3 channels and
// alpha dropped. Throws rynn::Error naming the file when it is missing or not an image.
Image load_image(const std::string& path);

// Writes an RGB (or grey) image as 8-bit PNG, values rounded and clipped to [0, 255].
void save_png(const std::string& path, const Image& img);

// Throws rynn::Error "<name_b>: size HxWxC differs from <name_a>: HxWxC" when the shapes differ.
void check_same_size(const Image& a, const std::string& name_a, const Image& b, const std::string& name_b);

}  // namespace rynn::eval
