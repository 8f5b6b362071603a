#include "tokenizers/bins.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/check.h"

namespace rynn::tok {

using nlohmann::json;

namespace {
constexpr double kEps = 1e-8;  // the reference's denominator guard

double percentile(std::vector<double>& col, double p) {
  std::sort(col.begin(), col.end());
  double pos = p / 100.0 * double(col.size() - 1);
  size_t i = size_t(std::floor(pos));
  if (i + 1 >= col.size()) return col.back();
  double f = pos - double(i);
  return col[i] + (col[i + 1] - col[i]) * f;
}

void validate(const BinStats& s, const std::string& src) {
  if (s.lo.size() != s.hi.size())
    throw_error(src, ": ", s.name, ": min has ", s.lo.size(), " dimensions, max has ", s.hi.size());
  if (s.lo.empty()) throw_error(src, ": ", s.name, ": no dimensions");
  for (size_t d = 0; d < s.lo.size(); ++d) {
    if (!std::isfinite(s.lo[d]) || !std::isfinite(s.hi[d]))
      throw_error(src, ": ", s.name, ": dimension ", d, ": min/max not finite");
    if (s.hi[d] == s.lo[d])
      throw_error(src, ": ", s.name, ": dimension ", d, ": max == min (", s.lo[d],
                  "); a constant dimension cannot be binned (drop it or widen its range)");
    if (s.hi[d] < s.lo[d])
      throw_error(src, ": ", s.name, ": dimension ", d, ": max ", s.hi[d], " < min ", s.lo[d]);
  }
}
}  // namespace

BinStats compute_bin_stats(const float* x, int64_t n, int64_t d, const BinStatsConfig& cfg, const std::string& name) {
  if (n <= 0 || d <= 0) throw_error("bin statistics: ", name, ": empty array (", n, " x ", d, ")");
  if (cfg.mode == BinStatsMode::kPercentile &&
      !(cfg.p_lo >= 0 && cfg.p_lo < cfg.p_hi && cfg.p_hi <= 100))
    throw_error("bin statistics: ", name, ": percentiles must satisfy 0 <= p_lo < p_hi <= 100 (got ", cfg.p_lo,
                ", ", cfg.p_hi, ")");
  BinStats s;
  s.name = name;
  s.config = cfg;
  s.lo.resize(d);
  s.hi.resize(d);
  std::vector<double> col(n);
  for (int64_t j = 0; j < d; ++j) {
    for (int64_t i = 0; i < n; ++i) {
      col[i] = x[i * d + j];
      if (!std::isfinite(col[i])) throw_error("bin statistics: ", name, ": row ", i, " dimension ", j, ": not finite");
    }
    if (cfg.mode == BinStatsMode::kMinMax) {
      auto [lo, hi] = std::minmax_element(col.begin(), col.end());
      s.lo[j] = *lo;
      s.hi[j] = *hi;
    } else {
      s.lo[j] = percentile(col, cfg.p_lo);
      s.hi[j] = percentile(col, cfg.p_hi);
    }
  }
  validate(s, "bin statistics");
  return s;
}

BinTokenizer::BinTokenizer(BinStats stats, int n_bins, const std::string& source)
    : stats_(std::move(stats)), n_bins_(n_bins) {
  if (n_bins < 2) throw_error(source, ": n_bins ", n_bins, " < 2");
  validate(stats_, source);
  edges_.resize(n_bins);
  const double step = 2.0 / (n_bins - 1);  // numpy linspace: i * step + start, last = stop
  for (int i = 0; i < n_bins; ++i) edges_[i] = double(i) * step + -1.0;
  edges_.back() = 1.0;
}

double BinTokenizer::normalise(double x, int d) const {
  RYNN_CHECK(d >= 0 && d < dim()) << "dimension " << d << " of " << dim();
  double u = 2.0 * (x - stats_.lo[d]) / (stats_.hi[d] - stats_.lo[d] + kEps) - 1.0;
  return std::clamp(u, -1.0, 1.0);
}

double BinTokenizer::unnormalise(double u, int d) const {
  RYNN_CHECK(d >= 0 && d < dim()) << "dimension " << d << " of " << dim();
  return (u + 1.0) / 2.0 * (stats_.hi[d] - stats_.lo[d] + kEps) + stats_.lo[d];
}

int32_t BinTokenizer::bin_of_normalised(double u) const {
  u = std::clamp(u, -1.0, 1.0);
  // digitize(right=False) = number of edges <= u; bin = that - 1.
  auto it = std::upper_bound(edges_.begin(), edges_.end(), u);
  return int32_t(it - edges_.begin()) - 1;
}

double BinTokenizer::centre(int32_t bin) const {
  RYNN_CHECK(bin >= 0 && bin < n_bins_) << "bin " << bin << " outside [0, " << n_bins_ << ")";
  int k = std::min(bin, n_bins_ - 2);
  return (edges_[k] + edges_[k + 1]) / 2.0;
}

std::vector<int32_t> BinTokenizer::encode(const float* x) const {
  std::vector<int32_t> out(dim());
  for (int d = 0; d < dim(); ++d) {
    if (!std::isfinite(x[d])) throw_error(stats_.name, ": dimension ", d, ": value is not finite");
    out[d] = bin_of_normalised(normalise(x[d], d));
  }
  return out;
}

std::vector<float> BinTokenizer::decode(const int32_t* bins) const {
  std::vector<float> out(dim());
  for (int d = 0; d < dim(); ++d) out[d] = float(unnormalise(centre(bins[d]), d));
  return out;
}

std::vector<float> BinTokenizer::normalised(const float* x, bool centres) const {
  std::vector<float> out(dim());
  for (int d = 0; d < dim(); ++d) {
    double u = normalise(x[d], d);
    out[d] = float(centres ? centre(bin_of_normalised(u)) : u);
  }
  return out;
}

json BinTokenizer::to_json() const {
  return {{"format", "rynn.bins"},
          {"version", 1},
          {"name", stats_.name},
          {"n_bins", n_bins_},
          {"mode", stats_.config.mode == BinStatsMode::kMinMax ? "min_max" : "percentile"},
          {"p_lo", stats_.config.p_lo},
          {"p_hi", stats_.config.p_hi},
          {"min", stats_.lo},
          {"max", stats_.hi}};
}

void BinTokenizer::save(const std::string& path) const {
  std::ofstream f(path, std::ios::binary);
  if (!f) throw_error(path, ": cannot open for writing");
  f << to_json().dump(1) << "\n";
  if (!f) throw_error(path, ": write failed");
}

BinTokenizer BinTokenizer::from_json(const json& j, const std::string& src) {
  try {
    return from_json_checked(j, src);
  } catch (const json::exception& e) {  // a field of the wrong JSON type
    throw_error(src, ": malformed bin statistics: ", e.what());
  }
}

BinTokenizer BinTokenizer::from_json_checked(const json& j, const std::string& src) {
  if (!j.is_object()) throw_error(src, ": expected a JSON object");
  if (j.value("format", "") != "rynn.bins") throw_error(src, ": format: expected \"rynn.bins\"");
  if (j.value("version", 0) != 1) throw_error(src, ": version: expected 1");
  BinStats s;
  s.name = j.value("name", "values");
  std::string mode = j.value("mode", "min_max");
  if (mode == "min_max") s.config.mode = BinStatsMode::kMinMax;
  else if (mode == "percentile") s.config.mode = BinStatsMode::kPercentile;
  else throw_error(src, ": mode: \"", mode, "\" (expected min_max or percentile)");
  s.config.p_lo = j.value("p_lo", 1.0);
  s.config.p_hi = j.value("p_hi", 99.0);
  for (const char* key : {"min", "max"}) {
    if (!j.contains(key) || !j[key].is_array()) throw_error(src, ": ", key, ": missing or not an array");
    for (size_t i = 0; i < j[key].size(); ++i)
      if (!j[key][i].is_number()) throw_error(src, ": ", key, "[", i, "]: not a number");
  }
  s.lo = j["min"].get<std::vector<double>>();
  s.hi = j["max"].get<std::vector<double>>();
  if (!j.contains("n_bins") || !j["n_bins"].is_number_integer()) throw_error(src, ": n_bins: missing");
  return BinTokenizer(std::move(s), j["n_bins"].get<int>(), src);
}

BinTokenizer BinTokenizer::load(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw_error(path, ": cannot open bin statistics");
  std::stringstream ss;
  ss << f.rdbuf();
  json j;
  try {
    j = json::parse(ss.str());
  } catch (const json::parse_error& e) {
    throw_error(path, ": not valid JSON: ", e.what());
  }
  return from_json(j, path);
}

}  // namespace rynn::tok
