// The reproduction report as Markdown and CSV (report.h).
#include <cmath>
#include <cstdio>
#include <sstream>

#include "pipeline/report.h"
#include "pipeline/report_detail.h"

namespace granudrag::pipeline {

namespace {

using namespace report_detail;

// ---- output ----------------------------------------------------------------------

std::string markdown_cell(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '|')
      out += "\\|";
    else if (c == '\n')
      out += ' ';
    else
      out += c;
  }
  return out;
}

std::string threads_text(const std::set<int>& threads) {
  std::vector<std::string> parts;
  for (int t : threads) parts.push_back(std::to_string(t));
  return join(parts, ", ");
}

std::string cost_text(const ReportRow& r) {
  const ComputeCost& c = r.cost;
  if (c.on_the_spot) return "on the spot (under 1 s)";
  if (c.tasks == 0 && c.unrecorded == 0) return "—";
  const double s = c.wall_seconds;
  std::string out = s >= 120.0 ? fixed(s / 60.0, 1) + " min" : sig(s, 3) + " s";
  out += ", " + std::to_string(c.tasks) + (c.tasks == 1 ? " task" : " tasks");
  if (!c.threads.empty())
    out += ", " + threads_text(c.threads) +
           (c.threads.size() == 1 && *c.threads.begin() == 1 ? " thread" : " threads");
  if (c.unrecorded > 0) out += " (+" + std::to_string(c.unrecorded) + " without a sidecar)";
  return out;
}

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

std::string csv_number(double v) {
  if (std::isnan(v)) return "";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  // Shortest text that parses back to the same double.
  for (int digits = 1; digits <= 17; ++digits) {
    char trial[64];
    std::snprintf(trial, sizeof trial, "%.*g", digits, v);
    if (std::strtod(trial, nullptr) == v) return trial;
  }
  return buf;
}

}  // namespace

std::string report_markdown(const Report& report) {
  std::ostringstream out;
  out << "**" << (report.profile.empty() ? "Config" : "Profile " + report.profile) << "** ("
      << report.config_path << "): read from the cached artifacts by `granudrag report`";
  if (!report.profile.empty()) out << " (`make report PROFILE=" << report.profile << "`)";
  out << "; generated, not typed: regenerate rather than edit.\n\n";
  out << "| quantity | paper | ours | verdict | compute |\n";
  out << "|---|---|---|---|---|\n";
  for (const auto& r : report.rows) {
    std::string q = r.quantity;
    if (r.note > 0) q += " [" + std::to_string(r.note) + "]";
    out << "| " << markdown_cell(q) << " | " << markdown_cell(r.paper) << " | "
        << markdown_cell(r.ours) << " | " << markdown_cell(r.verdict) << " | "
        << markdown_cell(cost_text(r)) << " |\n";
  }
  out << "\n";
  for (std::size_t i = 0; i < report.notes.size(); ++i)
    out << "[" << i + 1 << "] " << report.notes[i] << "\n\n";
  out << "Compute: the sum of `wall_seconds` in the provenance sidecars over the row's tasks "
         "and every task upstream of them, each once, with the thread counts recorded there "
         "(a yield search counts its probes, replayed from the cache, instead of its own "
         "time, which includes theirs).\n";
  return out.str();
}

std::string report_csv(const Report& report) {
  std::ostringstream out;
  out << "id,quantity,paper,paper_value,ours,ours_value,ours_lo,ours_hi,verdict,wall_s,threads,"
         "tasks,computed_on_the_spot\n";
  for (const auto& r : report.rows) {
    const bool costed = r.cost.on_the_spot || r.cost.tasks > 0;
    std::vector<std::string> threads;
    for (int t : r.cost.threads) threads.push_back(std::to_string(t));
    out << csv_field(r.id) << "," << csv_field(r.quantity) << "," << csv_field(r.paper) << ","
        << csv_number(r.paper_value) << "," << csv_field(r.ours) << "," << csv_number(r.ours_value)
        << "," << csv_number(r.ours_lo) << "," << csv_number(r.ours_hi) << ","
        << csv_field(r.verdict) << "," << (costed ? csv_number(r.cost.wall_seconds) : "") << ","
        << join(threads, ";") << "," << r.cost.tasks << "," << (r.cost.on_the_spot ? 1 : 0) << "\n";
  }
  return out.str();
}

}  // namespace granudrag::pipeline
