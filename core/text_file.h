#pragma once
// Whole-file text reads (configs, JSON records, split files).
#include <string>

namespace rynn {

// The contents of `path`; throws rynn::Error "<path>: cannot open" when it cannot be read.
std::string read_text_file(const std::string& path);

}  // namespace rynn
