#pragma once
// The image side of the token interface: what an image tokenizer (the VQ-GAN of nn/, wrapped here
// later) hands to the sequence builders, and what it takes back.
//
//   image (H, W, 3) uint8, HWC row-major  --encode-->  CodeGrid (rows, cols) of codes in [0, codebook)
//   CodeGrid                              --decode-->  image (H, W, 3)
// A grid is row-major: codes[r * cols + c]. Vocab::image_code(c) turns a code into a token id.
#include <cstdint>
#include <string>
#include <vector>

namespace rynn::tok {

struct CodeGrid {
  int32_t rows = 0, cols = 0;
  std::vector<int32_t> codes;  // (rows, cols) row-major
  bool empty() const { return rows == 0 && cols == 0 && codes.empty(); }
  int32_t at(int32_t r, int32_t c) const { return codes[size_t(r) * cols + c]; }
};

// rynn::Error naming `what` ("front t-1") when the shape is inconsistent or a code is outside [0, codebook).
void check_code_grid(const CodeGrid& g, int32_t codebook_size, const std::string& what);

struct ImageView {
  const uint8_t* pixels = nullptr;  // (height, width, channels) row-major
  int32_t height = 0, width = 0, channels = 0;
};

// Implemented by the VQ-GAN image tokenizer. encode() must call check_image() first.
class ImageTokenizer {
 public:
  virtual ~ImageTokenizer() = default;
  virtual int32_t image_height() const = 0;
  virtual int32_t image_width() const = 0;
  virtual int32_t grid_rows() const = 0;
  virtual int32_t grid_cols() const = 0;
  virtual int32_t codebook_size() const = 0;
  virtual CodeGrid encode(const ImageView& image) const = 0;
  virtual std::vector<uint8_t> decode(const CodeGrid& grid) const = 0;  // (H, W, 3)

  // rynn::Error "<what>: image is 128x128x3, the image tokenizer takes 64x64x3" on a wrong size.
  void check_image(const ImageView& image, const std::string& what) const;
};

}  // namespace rynn::tok
