// Number text of the reproduction report (report_detail.h).
#include <cmath>
#include <cstdio>
#include <sstream>

#include "pipeline/report_detail.h"

namespace granudrag::pipeline::report_detail {

// ---- number text ------------------------------------------------------------

std::string sig(double v, int digits) {
  if (std::isnan(v)) return "nan";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*g", digits, v);
  return buf;
}

std::string signed_sig(double v, int digits) {
  if (std::isnan(v)) return "nan";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%+.*g", digits, v);
  return buf;
}

std::string fixed(double v, int decimals) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

std::string plus_minus(double v, double e, int digits) {
  if (!(e > 0)) return sig(v, digits);
  return sig(v, digits) + " ± " + sig(e, 2);
}

std::string percent(double relative) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%+.2g%%", 100.0 * relative);
  return buf;
}

std::string join(const std::vector<std::string>& parts, const std::string& sep) {
  std::string out;
  for (const auto& p : parts) out += (out.empty() ? "" : sep) + p;
  return out;
}

std::string force_list(const std::vector<double>& forces) {
  std::vector<std::string> parts;
  for (double f : forces) parts.push_back(sig(f, 4));
  return join(parts, ", ");
}

// Agreement of an interval [lo, hi] of ours with the paper's value known to
// within +-paper_tolerance (half a unit of its last printed digit): they
// agree when the intervals meet; otherwise the verdict gives the relative
// difference ours/paper - 1 of our central value (negative: smaller in
// magnitude than the paper's, whatever the sign).
std::string numeric_verdict(double ours, double lo, double hi, double paper,
                            double paper_tolerance) {
  if (std::isnan(ours)) return "not resolved";
  if (std::isnan(lo) || std::isnan(hi)) lo = hi = ours;
  if (hi >= paper - paper_tolerance && lo <= paper + paper_tolerance) return "agrees";
  return "differs by " + percent((ours - paper) / paper);
}

}  // namespace granudrag::pipeline::report_detail
