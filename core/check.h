#pragma once
// Two kinds of failure (STYLE.md 6):
//  - RYNN_CHECK(cond) << "hint": a programmer error; throws rynn::InternalError with file, line and message.
//  - throw rynn::Error(...): a user-facing problem (bad file, bad config, sim fault); the CLI prints its message
//    as one line and exits non-zero.
#include <sstream>
#include <stdexcept>
#include <string>

namespace rynn {

// A problem the user can fix: message names the file and field.
struct Error : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// A broken invariant inside rynn.
struct InternalError : std::logic_error {
  using std::logic_error::logic_error;
};

namespace detail {
// Collects the streamed message and throws when destroyed (end of the RYNN_CHECK statement).
class CheckFailure {
 public:
  CheckFailure(const char* file, int line, const char* cond) {
    os_ << file << ":" << line << ": check failed: " << cond << ": ";
  }
  [[noreturn]] ~CheckFailure() noexcept(false) { throw InternalError(os_.str()); }
  template <class T>
  CheckFailure& operator<<(const T& v) {
    os_ << v;
    return *this;
  }

 private:
  std::ostringstream os_;
};

template <class... Args>
std::string cat(const Args&... args) {
  std::ostringstream os;
  (os << ... << args);
  return os.str();
}
}  // namespace detail

// User error with a message built from pieces: throw_error("file.yaml: train.lr: must be > 0").
template <class... Args>
[[noreturn]] void throw_error(const Args&... args) {
  throw Error(detail::cat(args...));
}

}  // namespace rynn

#define RYNN_CHECK(cond) \
  if (cond) {            \
  } else                 \
    ::rynn::detail::CheckFailure(__FILE__, __LINE__, #cond)
