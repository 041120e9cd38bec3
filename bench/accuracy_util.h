// Helpers of bench_accuracy: wall-clock timing, the observed order of a
// convergence series, CSV tables, the log-log "error against run time" plot
// (src/render), and read-only access to a pipeline cache (artifacts opened
// with io::read_artifact_file, provenance sidecars parsed as JSON).
//
// Why read-only by hand instead of pipeline::ArtifactStore: the store removes
// an artifact it finds damaged and creates folders; the benchmark reads a
// cache that other runs are writing and must never change it.
#pragma once

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "io/artifact_file.h"
#include "render/render.h"

namespace granudrag::bench {

// Seconds of wall-clock time since construction.
class WallTimer {
 public:
  double seconds() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }

 private:
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

// Least-squares slope of log(y) against log(x) over the points where both are
// positive and finite: the observed order p of y ~ x^p. NaN with fewer than
// two such points.
inline double observed_order(const std::vector<double>& x, const std::vector<double>& y) {
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  int n = 0;
  for (std::size_t i = 0; i < x.size() && i < y.size(); ++i) {
    if (!(x[i] > 0 && y[i] > 0) || !std::isfinite(x[i]) || !std::isfinite(y[i])) continue;
    const double lx = std::log(x[i]), ly = std::log(y[i]);
    sx += lx;
    sy += ly;
    sxx += lx * lx;
    sxy += lx * ly;
    ++n;
  }
  if (n < 2) return std::nan("");
  const double den = n * sxx - sx * sx;
  return den != 0 ? (n * sxy - sx * sy) / den : std::nan("");
}

inline std::string fmt(double v, int digits = 3) {
  if (std::isnan(v)) return "nan";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*g", digits, v);
  return buf;
}

// A CSV table: a header row, then rows of cells (numbers written with 6
// significant digits, text as given; no cell may hold a comma).
class CsvTable {
 public:
  explicit CsvTable(std::vector<std::string> header) : header_(std::move(header)) {}
  void row(std::vector<std::string> cells) { rows_.push_back(std::move(cells)); }
  static std::string num(double v) { return std::isnan(v) ? "" : fmt(v, 6); }
  void write(const std::filesystem::path& path) const {
    std::ofstream out(path);
    auto line = [&](const std::vector<std::string>& cells) {
      for (std::size_t i = 0; i < cells.size(); ++i) out << (i ? "," : "") << cells[i];
      out << "\n";
    };
    line(header_);
    for (const auto& r : rows_) line(r);
    if (!out) throw std::runtime_error("cannot write " + path.string());
  }

 private:
  std::vector<std::string> header_;
  std::vector<std::vector<std::string>> rows_;
};

// One curve of an error-against-cost plot; default_index marks the point at
// the project's default setting (-1: none on this curve).
struct PlotSeries {
  std::string label;  // render markup
  std::vector<double> cost, error;
  int default_index = -1;
};

// Log-log plot of error against cost (both > 0; other points are skipped),
// one colour per series, lines through the points, the default setting
// circled by a larger open black diamond, the legend in a corner of the frame
// (top right by default, with a decade of head room above the data) and the
// title above the frame. Written as a PNG at 150 dpi.
inline void plot_error_against_cost(const std::filesystem::path& path, const std::string& title,
                                    const std::string& x_label, const std::string& y_label,
                                    const std::vector<PlotSeries>& series,
                                    render::Corner legend_corner = render::Corner::top_right) {
  using namespace render;
  double xlo = INFINITY, xhi = -INFINITY, ylo = INFINITY, yhi = -INFINITY;
  for (const auto& s : series)
    for (std::size_t i = 0; i < s.cost.size(); ++i)
      if (s.cost[i] > 0 && s.error[i] > 0 && std::isfinite(s.cost[i]) &&
          std::isfinite(s.error[i])) {
        xlo = std::min(xlo, s.cost[i]);
        xhi = std::max(xhi, s.cost[i]);
        ylo = std::min(ylo, s.error[i]);
        yhi = std::max(yhi, s.error[i]);
      }
  if (!(xlo <= xhi)) xlo = 1, xhi = 10;
  if (!(ylo <= yhi)) ylo = 1, yhi = 10;
  auto decades = [](double lo, double hi, double& out_lo, double& out_hi) {
    out_lo = std::pow(10.0, std::floor(std::log10(lo) - 0.05));
    out_hi = std::pow(10.0, std::ceil(std::log10(hi) + 0.05));
  };
  double x0, x1, y0, y1;
  decades(xlo, xhi, x0, x1);
  decades(ylo, yhi, y0, y1);
  if (legend_corner == render::Corner::top_right) y1 *= 10.0;  // room for the legend above the data

  Canvas canvas(5.0, 3.6, 150.0);
  const Rect page = canvas.bounds();
  canvas.text({0.5 * (page.x0 + page.x1), 4.0}, title, TextStyle(8.0, HAlign::center, VAlign::top));
  Panel p(canvas, page);
  p.x_axis(x0, x1, Scale::log).y_axis(y0, y1, Scale::log).x_label(x_label).y_label(y_label);
  p.fit_into(Rect{page.x0 + 3.0, page.y0 + 18.0, page.x1 - 6.0, page.y1 - 3.0});
  const Color palette[] = {colors::blue,   colors::red, colors::green, colors::orange,
                           colors::purple, colors::sky, colors::gray};
  const MarkerShape shapes[] = {MarkerShape::circle,      MarkerShape::square,
                                MarkerShape::triangle_up, MarkerShape::triangle_down,
                                MarkerShape::circle,      MarkerShape::square,
                                MarkerShape::triangle_up};
  std::vector<LegendEntry> legend;
  Marker def;
  def.shape = MarkerShape::diamond;
  def.size = 9.0;
  def.filled = false;
  def.open_fill = colors::transparent;
  def.line_width = 1.0;
  def.color = colors::black;
  bool any_default = false;
  for (std::size_t k = 0; k < series.size(); ++k) {
    const auto& s = series[k];
    std::vector<double> x, y;
    for (std::size_t i = 0; i < s.cost.size(); ++i)
      if (s.cost[i] > 0 && s.error[i] > 0 && std::isfinite(s.cost[i]) &&
          std::isfinite(s.error[i])) {
        x.push_back(s.cost[i]);
        y.push_back(s.error[i]);
      }
    const Color c = palette[k % 7];
    Marker m;
    m.shape = shapes[k % 7];
    m.size = 4.5;
    m.color = c;
    const Stroke line(c, 0.7);
    p.line(x, y, line);
    p.markers(x, y, m);
    if (s.default_index >= 0 && static_cast<std::size_t>(s.default_index) < s.cost.size()) {
      const double dx[1] = {s.cost[s.default_index]}, dy[1] = {s.error[s.default_index]};
      if (dx[0] > 0 && dy[0] > 0) {
        p.markers(dx, dy, def);
        any_default = true;
      }
    }
    legend.push_back({s.label, m, line});
  }
  if (any_default) legend.push_back({"default setting", def, std::nullopt});
  p.draw_axes();
  LegendStyle ls;
  ls.box = true;
  p.legend(legend, legend_corner, ls);
  Image img = canvas.render();
  img.dpi = canvas.dpi();
  write_png(img, path.string());
}

// Read-only view of a pipeline cache (<root>/<stage>/<key>.h5 and
// <key>.run.json). Nothing is ever written, locked or removed.
class CacheReader {
 public:
  explicit CacheReader(std::filesystem::path root) : root_(std::move(root)) {}
  const std::filesystem::path& root() const { return root_; }
  bool exists() const { return std::filesystem::is_directory(root_); }

  std::filesystem::path artifact(const std::string& stage, const std::string& key) const {
    return root_ / stage / (key + ".h5");
  }
  // Every artifact file of a stage (sorted by name).
  std::vector<std::filesystem::path> artifacts(const std::string& stage) const {
    std::vector<std::filesystem::path> out;
    std::error_code ec;
    for (const auto& e : std::filesystem::directory_iterator(root_ / stage, ec))
      if (e.path().extension() == ".h5") out.push_back(e.path());
    std::sort(out.begin(), out.end());
    return out;
  }
  static std::optional<io::ArtifactData> load(const std::filesystem::path& path) {
    try {
      return io::read_artifact_file(path.string());
    } catch (const std::exception&) {
      return std::nullopt;  // unreadable or being written: skipped, never touched
    }
  }
  static std::map<std::string, std::string> attributes(const std::filesystem::path& path) {
    try {
      return io::read_artifact_attributes(path.string());
    } catch (const std::exception&) {
      return {};
    }
  }
  static nlohmann::json json_attribute(const std::filesystem::path& path, const std::string& name) {
    const auto a = attributes(path);
    const auto it = a.find(name);
    if (it == a.end()) return nlohmann::json::object();
    return nlohmann::json::parse(it->second, nullptr, false);
  }
  // wall_seconds of the provenance sidecar, s (NaN without one).
  double wall_seconds(const std::string& stage, const std::string& key) const {
    std::ifstream in(root_ / stage / (key + ".run.json"));
    if (!in) return std::nan("");
    const auto j = nlohmann::json::parse(in, nullptr, false);
    return j.is_object() && j.contains("wall_seconds") ? j["wall_seconds"].get<double>()
                                                       : std::nan("");
  }
  // The stage folder that holds an artifact with this key ("" if none).
  std::string stage_of(const std::string& key) const {
    for (const char* s :
         {"size", "pack", "equilibrate", "drag", "steady", "yield", "stress", "fit"})
      if (std::filesystem::exists(artifact(s, key))) return s;
    return "";
  }
  // Sum of wall_seconds over a task and everything upstream of it (from the
  // manifests stored in the artifacts), each task once across calls that
  // share `seen`.
  double chain_wall_seconds(const std::string& stage, const std::string& key,
                            std::set<std::string>& seen) const {
    if (!seen.insert(stage + "/" + key).second) return 0.0;
    double total = 0.0;
    const double own = wall_seconds(stage, key);
    if (std::isfinite(own)) total += own;
    const auto m = json_attribute(artifact(stage, key), "granudrag_manifest");
    if (m.is_object() && m.contains("upstream"))
      for (const auto& [name, up] : m["upstream"].items()) {
        const std::string k = up.get<std::string>();
        const std::string s = stage_of(k);
        if (!s.empty()) total += chain_wall_seconds(s, k, seen);
      }
    return total;
  }

 private:
  std::filesystem::path root_;
};

}  // namespace granudrag::bench
