#include "core/text_file.h"

#include <fstream>
#include <sstream>

#include "core/check.h"

namespace rynn {

std::string read_text_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw_error(path, ": cannot open");
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace rynn
