#include "tokenizers/image_codes.h"

#include "core/check.h"

namespace rynn::tok {

void check_code_grid(const CodeGrid& g, int32_t codebook_size, const std::string& what) {
  if (g.rows <= 0 || g.cols <= 0) throw_error(what, ": code grid is ", g.rows, "x", g.cols, " (empty)");
  if (g.codes.size() != size_t(g.rows) * g.cols)
    throw_error(what, ": code grid is ", g.rows, "x", g.cols, " but holds ", g.codes.size(), " codes");
  for (size_t i = 0; i < g.codes.size(); ++i)
    if (g.codes[i] < 0 || g.codes[i] >= codebook_size)
      throw_error(what, ": code ", g.codes[i], " at (", i / g.cols, ", ", i % g.cols, ") outside the codebook [0, ",
                  codebook_size, ")");
}

void ImageTokenizer::check_image(const ImageView& im, const std::string& what) const {
  if (!im.pixels || im.height != image_height() || im.width != image_width() || im.channels != 3)
    throw_error(what, ": image is ", im.height, "x", im.width, "x", im.channels, ", the image tokenizer takes ",
                image_height(), "x", image_width(), "x3");
}

}  // namespace rynn::tok
