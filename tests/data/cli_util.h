#pragma once
// Runs a shell command and captures exit code, stdout and stderr (for CLI and tool tests).
#include <sys/wait.h>

#include <cstdlib>
#include <string>

#include "tests/data/test_util.h"

namespace rynn::data::test {

struct RunResult {
  int rc = -1;
  std::string out, err;
};

inline std::string slurp(const std::string& p) {
  auto b = read_file(p);
  return std::string(b.begin(), b.end());
}

inline RunResult run_cmd(const std::string& cmd, const ScratchDir& dir) {
  const std::string o = dir / "_stdout", e = dir / "_stderr";
  int status = std::system((cmd + " >" + o + " 2>" + e).c_str());
  RunResult r;
  r.rc = WIFEXITED(status) ? WEXITSTATUS(status) : 128;
  r.out = slurp(o);
  r.err = slurp(e);
  std::filesystem::remove(o);
  std::filesystem::remove(e);
  return r;
}

inline std::string rynn_bin() {
  const char* b = std::getenv("RYNN_BIN");
  return b ? b : "rynn";
}

}  // namespace rynn::data::test
