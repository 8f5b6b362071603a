#pragma once
// A progress bar with rate and ETA on stderr, for long work (demo generation, training, evaluation).
// On a terminal it redraws one line; otherwise (logs, CI) it prints a plain line every `log_every_s` seconds
// and at the end, so logs stay readable.
#include <chrono>
#include <cstdint>
#include <string>

namespace rynn {

class Progress {
 public:
  // `start`: units already done before this process began (a resumed run); rate and ETA count from there.
  Progress(std::string label, int64_t total, int64_t start = 0, double log_every_s = 10.0);
  ~Progress();
  // Sets the count of finished units and an optional status text ("loss 2.31").
  void update(int64_t done, const std::string& status = "");
  void finish(const std::string& status = "");
  static std::string format_duration(double seconds);  // "1h02m", "3m05s", "12s"
  // The line as drawn without a terminal: "train 1010/5000 (20%) 1.00/s elapsed 10s ETA 1h06m  loss 2.3".
  static std::string line(const std::string& label, int64_t done, int64_t total, int64_t start, double elapsed_s,
                          bool final, const std::string& status, const std::string& bar = "");

 private:
  void draw(bool final);
  std::string label_;
  int64_t total_, start_, done_;
  std::string status_;
  bool tty_, finished_ = false;
  double log_every_s_;
  std::chrono::steady_clock::time_point t0_, last_draw_;
};

}  // namespace rynn
