#include "figures/figure_stage.h"

#include <charconv>
#include <cmath>
#include <mutex>
#include <set>
#include <sstream>
#include <stdexcept>

#include "render/vector.h"

namespace granudrag::figures {

// ---------------------------------------------------------------- table

Column& Table::add(std::string name, std::string unit, std::string description) {
  for (const auto& c : columns_)
    if (c.name == name) throw std::logic_error("table: two columns named " + name);
  columns_.push_back({std::move(name), std::move(unit), std::move(description), {}, {}});
  return columns_.back();
}

Column& Table::add_coded(std::string name, std::string description,
                         std::vector<std::string> levels) {
  std::string legend;
  for (std::size_t i = 0; i < levels.size(); ++i)
    legend += (i ? ", " : "") + std::to_string(i) + " " + levels[i];
  Column& c = add(std::move(name), "1", std::move(description) + " (" + legend + ")");
  c.levels = std::move(levels);
  return c;
}

Column& Table::operator[](const std::string& name) {
  for (auto& c : columns_)
    if (c.name == name) return c;
  throw std::logic_error("table: no column " + name);
}

const Column& Table::operator[](const std::string& name) const {
  for (const auto& c : columns_)
    if (c.name == name) return c;
  throw std::logic_error("table: no column " + name);
}

void Table::row(std::initializer_list<double> values) {
  if (values.size() != columns_.size())
    throw std::logic_error("table: row of " + std::to_string(values.size()) + " values for " +
                           std::to_string(columns_.size()) + " columns");
  std::size_t i = 0;
  for (double v : values) columns_[i++].values.push_back(v);
}

std::string number_text(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[64];
  auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

std::string Table::csv() const {
  const std::size_t n = rows();
  for (const auto& c : columns_)
    if (c.values.size() != n) throw std::logic_error("table: column " + c.name + " is short");
  std::string out;
  for (std::size_t j = 0; j < columns_.size(); ++j) {
    out += j ? "," : "";
    out += columns_[j].name;
    if (!columns_[j].unit.empty() && columns_[j].unit != "1") out += " [" + columns_[j].unit + "]";
  }
  out += "\n";
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = 0; j < columns_.size(); ++j) {
      out += j ? "," : "";
      const Column& c = columns_[j];
      const double v = c.values[i];
      if (!c.levels.empty() && v >= 0.0 && v < static_cast<double>(c.levels.size()) &&
          v == std::floor(v))
        out += c.levels[static_cast<std::size_t>(v)];
      else
        out += number_text(v);
    }
    out += "\n";
  }
  return out;
}

void Table::store(io::ArtifactData& out, const std::string& prefix) const {
  std::string order;
  const std::size_t n = rows();
  for (const auto& c : columns_) {
    if (c.values.size() != n) throw std::logic_error("table: column " + c.name + " is short");
    out.put(prefix + "/" + c.name, c.values, c.unit, c.description);
    order += (order.empty() ? "" : ",") + c.name;
    if (!c.levels.empty()) {
      std::string words;
      for (const auto& w : c.levels) words += (words.empty() ? "" : ",") + w;
      out.set_attribute(prefix + "_levels_" + c.name, words);
    }
  }
  out.set_attribute(prefix + "_columns", order);
}

Table Table::load(const io::ArtifactData& in, const std::string& prefix) {
  Table t;
  std::stringstream ss(in.attribute(prefix + "_columns"));
  std::string name;
  while (std::getline(ss, name, ',')) {
    if (name.empty()) continue;
    const io::Dataset& d = in.dataset(prefix + "/" + name);
    Column& c = t.add(name, d.unit, d.description);
    c.values = d.f64;
    const std::string levels = prefix + "_levels_" + name;
    if (in.has_attribute(levels)) {
      std::stringstream words(in.attribute(levels));
      for (std::string w; std::getline(words, w, ',');) c.levels.push_back(w);
    }
  }
  return t;
}

// ---------------------------------------------------------------- points

std::string point_name(const std::string& experiment,
                       const std::map<std::string, io::Value>& overrides) {
  std::string s = experiment + "/";
  bool first = true;
  for (const auto& [k, v] : overrides) {  // std::map: sorted keys
    s += (first ? "" : ",") + k + "=" + io::canonical_text(v);
    first = false;
  }
  return s;
}

ParsedPoint point_of(const pipeline::StageContext& ctx, const std::string& input) {
  ParsedPoint p;
  const auto slash = input.find('/');
  if (slash == std::string::npos) throw std::invalid_argument("not a sweep point input: " + input);
  const auto colon = input.rfind(':', slash);
  p.experiment = input.substr(colon == std::string::npos ? 0 : colon + 1,
                              slash - (colon == std::string::npos ? 0 : colon + 1));
  for (const auto& [key, value] : ctx.input_point(input)) {
    if (const auto* d = std::get_if<double>(&value))
      p.values[key] = *d;
    else if (const auto* i = std::get_if<std::int64_t>(&value))
      p.values[key] = static_cast<double>(*i);
  }
  return p;
}

std::vector<SweepPoint> experiment_points(const io::Config& config,
                                          const std::vector<std::string>& experiments,
                                          const std::string& stage) {
  std::vector<SweepPoint> out;
  std::set<std::string> seen;
  for (const auto& name : experiments) {
    auto it = config.experiments().find(name);
    if (it == config.experiments().end() || it->second.target != stage) continue;
    for (const auto& overrides : it->second.points()) {
      SweepPoint p{point_name(name, overrides), name, overrides};
      if (seen.insert(p.name).second) out.push_back(std::move(p));
    }
  }
  return out;
}

// ---------------------------------------------------------------- stage

std::vector<std::string> FigureStage::keys() const {
  std::set<std::string> k(page_keys().begin(), page_keys().end());
  for (const auto& f : figure_keys()) k.insert(f);
  return {k.begin(), k.end()};
}

std::vector<pipeline::StageInput> FigureStage::inputs(const io::Config& config) const {
  return figure_inputs(config);
}

std::vector<std::string> FigureStage::input_names(const pipeline::StageContext& ctx) const {
  return ctx.input_names();
}

pipeline::StageResult FigureStage::run(const pipeline::StageContext& ctx) const {
  FigureOutput f = make(ctx);
  pipeline::StageResult r;
  r.data = std::move(f.extra);
  f.table.store(r.data);
  // What the figure was made from: its keys with their values and its
  // inputs (sweep points by their overrides), all of which enter its
  // artifact key, so the files' bytes still depend on the key alone (a key
  // kept out of the manifest at its default is left out here too).
  std::string keys_text;
  for (const auto& k : keys()) {
    if (!ctx.param_in_manifest(k)) continue;
    if (!keys_text.empty()) keys_text += "; ";
    keys_text += k + "=" + io::canonical_text(ctx.param(k));
  }
  std::string inputs_text;
  for (const auto& n : ctx.input_names()) inputs_text += (inputs_text.empty() ? "" : "; ") + n;
  const std::string title = name() + ": " + description();
  const std::string made_from = "\n# keys: " + keys_text + "\n# inputs (" +
                                std::to_string(ctx.input_names().size()) + "): " + inputs_text +
                                "\n";
  std::string csv = "# " + title + made_from + f.table.csv();
  r.data.put_bytes("csv", std::vector<std::uint8_t>(csv.begin(), csv.end()),
                   "the table behind the figure as CSV, after '#' lines saying what it was made "
                   "from");
  if (!f.curves.columns().empty()) {
    f.curves.store(r.data, "curves");
    const std::string ccsv = "# " + title + " -- the drawn curves" + made_from + f.curves.csv();
    r.data.put_bytes("curves_csv", std::vector<std::uint8_t>(ccsv.begin(), ccsv.end()),
                     "the curves the figure draws (formula, fit), sampled where drawn, as CSV");
  }
  render::Image& img = f.files.image;
  img.text = {{"Title", title},
              {"Software", "granudrag"},
              {"granudrag:keys", keys_text},
              {"granudrag:inputs", inputs_text}};
  r.data.put_scalar_int("width_px", img.width, "px", "figure width");
  r.data.put_scalar_int("height_px", img.height, "px", "figure height");
  const render::VectorMetadata meta{title, "inputs: " + inputs_text, keys_text};
  auto bytes = [&](render::VectorFormat format) {
    const std::string b = render::vector_bytes(f.files.page, format, meta);
    return std::vector<std::uint8_t>(b.begin(), b.end());
  };
  r.data.put_bytes("png", render::encode_png(img), "the figure (PNG)");
  r.data.put_bytes("pdf", bytes(render::VectorFormat::pdf), "the figure as a vector page (PDF)");
  r.data.put_bytes("svg", bytes(render::VectorFormat::svg), "the figure as a vector page (SVG)");
  r.summary = std::move(f.summary);
  r.summary["rows"] = f.table.rows();
  r.summary["width_px"] = img.width;
  r.summary["height_px"] = img.height;
  return r;
}

std::vector<pipeline::ExportFile> FigureStage::exports(const io::ArtifactData& data) const {
  std::vector<pipeline::ExportFile> files = {{name() + ".png", data.bytes("png")},
                                             {name() + ".pdf", data.bytes("pdf")},
                                             {name() + ".svg", data.bytes("svg")},
                                             {name() + ".csv", data.bytes("csv")}};
  if (data.has("curves_csv")) files.push_back({name() + "_curves.csv", data.bytes("curves_csv")});
  return files;
}

PageStyle page_style(const pipeline::StageContext& ctx) {
  PageStyle s;
  s.dpi = ctx.real("figures.dpi");
  s.width_in = ctx.real("figures.width");
  return s;
}

PlotFrame PlotFrame::of(const render::Panel& p, const render::Canvas& c, bool log_x, bool log_y) {
  PlotFrame f;
  const double k = c.px_per_pt();
  f.frame_px = {p.frame().x0 * k, p.frame().y0 * k, p.frame().x1 * k, p.frame().y1 * k};
  f.x_lo = p.x_lo();
  f.x_hi = p.x_hi();
  f.y_lo = p.y_lo();
  f.y_hi = p.y_hi();
  f.log_x = log_x;
  f.log_y = log_y;
  return f;
}

void PlotFrame::store(io::ArtifactData& out, const std::string& name) const {
  out.put("layout/" + name,
          {frame_px.x0, frame_px.y0, frame_px.x1, frame_px.y1, x_lo, x_hi, y_lo, y_hi,
           log_x ? 1.0 : 0.0, log_y ? 1.0 : 0.0},
          "px | data",
          "panel frame x0, y0, x1, y1 in pixels (y down), data ranges x_lo, x_hi, y_lo, y_hi, "
          "log flags");
}

PlotFrame PlotFrame::load(const io::ArtifactData& in, const std::string& name) {
  const auto& v = in.f64("layout/" + name);
  PlotFrame f;
  f.frame_px = {v.at(0), v.at(1), v.at(2), v.at(3)};
  f.x_lo = v.at(4);
  f.x_hi = v.at(5);
  f.y_lo = v.at(6);
  f.y_hi = v.at(7);
  f.log_x = v.at(8) != 0.0;
  f.log_y = v.at(9) != 0.0;
  return f;
}

render::Vec2 PlotFrame::pixel(double x, double y) const {
  auto t = [](double v, double lo, double hi, bool lg) {
    return lg ? (std::log10(v) - std::log10(lo)) / (std::log10(hi) - std::log10(lo))
              : (v - lo) / (hi - lo);
  };
  return {frame_px.x0 + t(x, x_lo, x_hi, log_x) * frame_px.width(),
          frame_px.y1 - t(y, y_lo, y_hi, log_y) * frame_px.height()};
}

FigureFiles figure_files(const render::Canvas& canvas) {
  FigureFiles f;
  f.image = canvas.render();
  f.image.dpi = canvas.dpi();
  f.page = canvas.vector_list();
  return f;
}

PackingMean packing_mean(const std::vector<double>& v, double single_error) {
  PackingMean out;
  double sum = 0.0;
  for (double x : v)
    if (std::isfinite(x)) {
      sum += x;
      ++out.n;
    }
  if (out.n == 0) return out;
  out.mean = sum / out.n;
  if (out.n == 1) {
    out.error = single_error;
    return out;
  }
  double q = 0.0;
  for (double x : v)
    if (std::isfinite(x)) q += (x - out.mean) * (x - out.mean);
  out.error = std::sqrt(q / (out.n - 1) / out.n);
  return out;
}

PairLift pair_lift(const io::ArtifactData& steady) {
  const auto& l = steady.f64("lift");
  const auto& e = steady.f64("lift_error");
  return {0.5 * (l.front() + l.back()), 0.5 * (e.front() + e.back())};
}

double wrap_periodic(double x, double lx) {
  return x - lx * std::floor(x / lx + 0.5);
}

double intruder_mean_x(const std::vector<double>& x, const std::vector<std::int64_t>& kind,
                       double lx) {
  double cs = 0.0, sn = 0.0;
  for (std::size_t i = 0; i < kind.size(); ++i)
    if (kind[i] == 2) {
      const double a = 2.0 * M_PI * x[i] / lx;
      cs += std::cos(a);
      sn += std::sin(a);
    }
  return (cs != 0.0 || sn != 0.0) ? std::atan2(sn, cs) * lx / (2.0 * M_PI) : 0.0;
}

std::pair<double, double> padded_range(const std::vector<double>& v, double pad) {
  double lo = INFINITY, hi = -INFINITY;
  for (double x : v)
    if (std::isfinite(x)) {
      lo = std::min(lo, x);
      hi = std::max(hi, x);
    }
  if (!(lo <= hi)) return {0.0, 1.0};
  double span = hi - lo;
  if (span <= 0.0) span = std::abs(hi) > 0 ? std::abs(hi) : 1.0;
  return {lo - pad * span, hi + pad * span};
}

int state_code(const io::ArtifactData& steady) {
  const std::string s = steady.has_attribute("state") ? steady.attribute("state") : "";
  if (s == "stuck") return 0;
  if (s == "creeping") return 1;
  return 2;
}

}  // namespace granudrag::figures
