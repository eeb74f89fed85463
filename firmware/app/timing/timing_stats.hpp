// firmware/app/timing — statistics and text output of wbc-timing: order statistics
// of latency samples, a text histogram, a minimal JSON writer.
//
// Room: host / robot-computer tool code (std::vector, std::string allowed); never
// reached by the tick. Header-only so tests can check it against their own
// reference computation.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>
#include <utility>
#include <vector>

namespace wbc::timing {

/// Order statistics of a sample of durations [ns]. Quantiles are nearest-rank:
/// q-quantile = the ceil(q n)-th smallest sample (so p99.9 of 1e5 samples is the
/// 99 900th smallest: 100 samples are larger or equal).
struct Summary {
  std::size_t count = 0;
  std::int64_t min_ns = 0, median_ns = 0, p99_ns = 0, p999_ns = 0, max_ns = 0;
  double mean_ns = 0;
};

/// Nearest-rank quantile of an ascending-sorted sample (q in (0, 1]).
inline std::int64_t nearestRank(const std::vector<std::int64_t>& sorted, double q) {
  if (sorted.empty()) return 0;
  const double r = std::ceil(q * static_cast<double>(sorted.size()));
  const std::size_t i = r < 1 ? 0 : static_cast<std::size_t>(r) - 1;
  return sorted[std::min(i, sorted.size() - 1)];
}

inline Summary summarize(std::vector<std::int64_t> v) {
  Summary s;
  s.count = v.size();
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  s.min_ns = v.front();
  s.max_ns = v.back();
  s.median_ns = nearestRank(v, 0.5);
  s.p99_ns = nearestRank(v, 0.99);
  s.p999_ns = nearestRank(v, 0.999);
  double sum = 0;
  for (std::int64_t x : v) sum += static_cast<double>(x);
  s.mean_ns = sum / static_cast<double>(v.size());
  return s;
}

/// Histogram with fixed-width bins from 0: bin i counts samples in [i w, (i+1) w).
struct Histogram {
  std::int64_t bin_ns = 1000;
  std::vector<std::uint64_t> counts;  ///< bins [0, n w); the last one also takes everything above
  std::int64_t overflow_from_ns = 0;  ///< lower edge of the last (open) bin
};

/// `bins` bins of `bin_ns`, the last one open-ended.
inline Histogram histogram(const std::vector<std::int64_t>& v, std::int64_t bin_ns, int bins) {
  Histogram h;
  h.bin_ns = bin_ns > 0 ? bin_ns : 1;
  h.counts.assign(static_cast<std::size_t>(bins > 1 ? bins : 2), 0);
  h.overflow_from_ns = h.bin_ns * static_cast<std::int64_t>(h.counts.size() - 1);
  for (std::int64_t x : v) {
    const std::int64_t i = x < 0 ? 0 : x / h.bin_ns;
    h.counts[std::min(static_cast<std::size_t>(i), h.counts.size() - 1)]++;
  }
  return h;
}

/// Text histogram: rows of width `row_ns` (a multiple of the bin width) from the first
/// non-empty row to `to_ns`, then one row for everything above; bars on a log scale
/// (a single sample is still visible).
inline std::string textHistogram(const std::vector<std::int64_t>& v, std::int64_t row_ns,
                                 std::int64_t to_ns) {
  std::string out;
  if (v.empty() || row_ns <= 0) return "  (no samples)\n";
  const int rows = static_cast<int>(std::max<std::int64_t>(1, to_ns / row_ns));
  const Histogram h = histogram(v, row_ns, rows + 1);
  std::uint64_t peak = 1;
  for (std::uint64_t c : h.counts) peak = std::max(peak, c);
  std::size_t first = 0;
  while (first + 1 < h.counts.size() && h.counts[first] == 0) ++first;
  char line[200];
  for (std::size_t i = first; i < h.counts.size(); ++i) {
    const std::uint64_t c = h.counts[i];
    const int bar =
        c == 0 ? 0
               : 1 + static_cast<int>(49.0 * std::log10(static_cast<double>(c)) /
                                      std::max(1e-9, std::log10(static_cast<double>(peak))));
    const double lo = static_cast<double>(static_cast<std::int64_t>(i) * h.bin_ns) * 1e-3;
    if (i + 1 == h.counts.size())
      std::snprintf(line, sizeof line, "  >= %7.1f us  %9llu  ", lo,
                    static_cast<unsigned long long>(c));
    else
      std::snprintf(line, sizeof line, "  %7.1f-%-7.1f %9llu  ", lo,
                    lo + static_cast<double>(h.bin_ns) * 1e-3, static_cast<unsigned long long>(c));
    out += line;
    out += std::string(static_cast<std::size_t>(bar), '#');
    out += '\n';
  }
  return out;
}

// ---- minimal JSON text builder (values are already-serialised JSON) ----
inline std::string jstr(const std::string& s) {
  std::string o = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') {
      o += '\\';
      o += c;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      char b[8];
      std::snprintf(b, sizeof b, "\\u%04x", static_cast<unsigned>(static_cast<unsigned char>(c)));
      o += b;
    } else {
      o += c;
    }
  }
  return o + "\"";
}
inline std::string jnum(double v) {
  if (!std::isfinite(v)) return "null";
  char b[40];
  std::snprintf(b, sizeof b, "%.10g", v);
  return b;
}
inline std::string jint(long long v) { return std::to_string(v); }
inline std::string jbool(bool b) { return b ? "true" : "false"; }
using JFields = std::vector<std::pair<std::string, std::string>>;
inline std::string jobj(const JFields& f) {
  std::string o = "{";
  for (std::size_t i = 0; i < f.size(); ++i) {
    if (i > 0) o += ", ";
    o += jstr(f[i].first) + ": " + f[i].second;
  }
  return o + "}";
}
inline std::string jarr(const std::vector<std::string>& a) {
  std::string o = "[";
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (i > 0) o += ", ";
    o += a[i];
  }
  return o + "]";
}
/// A Summary as JSON, in microseconds.
inline std::string jsummary(const Summary& s) {
  return jobj({{"count", jint(static_cast<long long>(s.count))},
               {"min_us", jnum(static_cast<double>(s.min_ns) * 1e-3)},
               {"median_us", jnum(static_cast<double>(s.median_ns) * 1e-3)},
               {"p99_us", jnum(static_cast<double>(s.p99_ns) * 1e-3)},
               {"p999_us", jnum(static_cast<double>(s.p999_ns) * 1e-3)},
               {"max_us", jnum(static_cast<double>(s.max_ns) * 1e-3)},
               {"mean_us", jnum(s.mean_ns * 1e-3)}});
}

}  // namespace wbc::timing
