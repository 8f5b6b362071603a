#include "core/progress.h"

#include <algorithm>

#include <unistd.h>

#include <cstdio>

namespace rynn {

Progress::Progress(std::string label, int64_t total, double log_every_s)
    : label_(std::move(label)), total_(total), tty_(::isatty(2)), log_every_s_(log_every_s) {
  start_ = last_draw_ = std::chrono::steady_clock::now();
}

Progress::~Progress() {
  if (!finished_ && done_ > 0) finish();
}

std::string Progress::format_duration(double s) {
  char buf[32];
  if (s < 0 || s != s) return "?";
  long t = (long)(s + 0.5);
  if (t >= 3600)
    std::snprintf(buf, sizeof buf, "%ldh%02ldm", t / 3600, (t % 3600) / 60);
  else if (t >= 60)
    std::snprintf(buf, sizeof buf, "%ldm%02lds", t / 60, t % 60);
  else
    std::snprintf(buf, sizeof buf, "%lds", t);
  return buf;
}

void Progress::update(int64_t done, const std::string& status) {
  if (start_done_ < 0) start_done_ = done_;  // resumed work: rate counts from here
  done_ = done;
  status_ = status;
  auto now = std::chrono::steady_clock::now();
  double since = std::chrono::duration<double>(now - last_draw_).count();
  if ((tty_ && since >= 0.1) || (!tty_ && since >= log_every_s_) || done_ >= total_) draw(false);
}

void Progress::finish(const std::string& status) {
  if (!status.empty()) status_ = status;
  finished_ = true;
  draw(true);
}

void Progress::draw(bool final) {
  auto now = std::chrono::steady_clock::now();
  last_draw_ = now;
  double el = std::chrono::duration<double>(now - start_).count();
  int64_t base = start_done_ < 0 ? 0 : start_done_;
  double rate = el > 0 ? (done_ - base) / el : 0;
  double eta = rate > 0 ? (total_ - done_) / rate : -1;
  double frac = total_ > 0 ? (double)done_ / total_ : 1.0;
  std::string bar;
  if (tty_) {
    const int w = 24;
    int fill = std::clamp((int)(frac * w), 0, w);  // done > total (a resumed count) must not underflow w - fill
    bar.reserve(w + 3);
    bar += '[';
    bar.append((size_t)fill, '#');
    bar.append((size_t)(w - fill), '.');
    bar += "] ";
  }
  std::fprintf(stderr, "%s%s %s%lld/%lld (%.0f%%) %.2f/s elapsed %s ETA %s%s%s", tty_ ? "\r\033[K" : "",
               label_.c_str(), bar.c_str(), (long long)done_, (long long)total_, 100 * frac, rate,
               format_duration(el).c_str(), final ? "0s" : format_duration(eta).c_str(),
               status_.empty() ? "" : "  ", status_.c_str());
  if (!tty_ || final) std::fprintf(stderr, "\n");
  std::fflush(stderr);
}

}  // namespace rynn
