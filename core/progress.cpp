#include "core/progress.h"

#include <algorithm>

#include <unistd.h>

#include <cstdio>

namespace rynn {

Progress::Progress(std::string label, int64_t total, int64_t start, double log_every_s)
    : label_(std::move(label)), total_(total), start_(start), done_(start), tty_(::isatty(2)), log_every_s_(log_every_s) {
  t0_ = last_draw_ = std::chrono::steady_clock::now();
}

Progress::~Progress() {
  if (!finished_ && done_ > start_) finish();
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

std::string Progress::line(const std::string& label, int64_t done, int64_t total, int64_t start, double el, bool final,
                           const std::string& status, const std::string& bar) {
  double rate = el > 0 ? (done - start) / el : 0;
  double eta = rate > 0 ? (total - done) / rate : -1;
  double frac = total > 0 ? (double)done / total : 1.0;
  char head[160];
  std::snprintf(head, sizeof head, "%lld/%lld (%.0f%%) %.2f/s elapsed ", (long long)done, (long long)total, 100 * frac, rate);
  return label + " " + bar + head + format_duration(el) + " ETA " + (final ? "0s" : format_duration(eta)) +
         (status.empty() ? "" : "  ") + status;
}

void Progress::draw(bool final) {
  auto now = std::chrono::steady_clock::now();
  last_draw_ = now;
  double el = std::chrono::duration<double>(now - t0_).count();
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
  std::fprintf(stderr, "%s%s", tty_ ? "\r\033[K" : "", line(label_, done_, total_, start_, el, final, status_, bar).c_str());
  if (!tty_ || final) std::fprintf(stderr, "\n");
  std::fflush(stderr);
}

}  // namespace rynn
