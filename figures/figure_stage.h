// FigureStage: a paper figure as a pipeline stage.
//
// A figure stage names exactly the artifacts it draws (inputs(config): sweep
// points of the config's experiments, or points built from its own keys),
// builds the data table behind the figure from them, renders it with
// src/render and stores in its artifact
//   table/<column>   one float dataset per column, with unit and description
//                    (column order in the attribute `table_columns`)
//   png, pdf, svg    the figure (file bytes), drawn by the same canvas calls:
//                    the PDF and SVG are vector pages (render/vector.h)
//   csv              the table as CSV (header "name [unit]", shortest
//                    round-trip decimals; a coded column as its words)
//   curves/<column>, curves_csv   the drawn curves (a formula, a fit), when
//                    the figure has any
// plus whatever extra datasets the figure adds (curves drawn from a formula).
// exports() publishes <name>.png, .pdf, .svg and .csv (and <name>_curves.csv)
// into the run's output folder.
//
// Its keys are the shared style keys (figures.dpi, figures.width), the
// figure's own style keys, and every key that shapes its input list or its
// drawn formulas; the inputs' artifact keys enter the manifest as upstream
// keys, so an edited sweep reruns the figure and only the figure.
//
// Sweep inputs are named "<experiment>/<key>=<value>,<key>=<value>..." with
// every override of the point (fixed and grid) in canonical text, so that
// run() -- which sees only the declared keys -- can tell what each input is.
#pragma once

#include <cmath>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "io/config.h"
#include "pipeline/stage.h"
#include "render/render.h"

namespace granudrag::figures {

struct Column {
  std::string name;
  std::string unit;
  std::string description;
  std::vector<double> values;
  // A coded column (a state, a kind): the word of each code 0, 1, 2, ...
  // The CSV writes the word, the artifact the code (with the words beside).
  std::vector<std::string> levels;
};

// The data behind a figure: equal-length float columns.
class Table {
 public:
  // Adds an empty column (returns it for filling).
  Column& add(std::string name, std::string unit, std::string description);
  // Adds an empty coded column: values are codes 0..levels.size()-1, written
  // to the CSV as levels[code]; the description gets the legend appended.
  Column& add_coded(std::string name, std::string description, std::vector<std::string> levels);
  Column& operator[](const std::string& name);
  const Column& operator[](const std::string& name) const;
  const std::vector<Column>& columns() const { return columns_; }
  std::size_t rows() const { return columns_.empty() ? 0 : columns_.front().values.size(); }
  // Appends one row; values in column order.
  void row(std::initializer_list<double> values);
  // CSV text; throws std::logic_error when the columns differ in length.
  std::string csv() const;
  // Stores every column as <prefix>/<name> and the order as the attribute
  // <prefix>_columns.
  void store(io::ArtifactData& out, const std::string& prefix = "table") const;
  // Reads a table stored by store().
  static Table load(const io::ArtifactData& in, const std::string& prefix = "table");

 private:
  std::vector<Column> columns_;
};

// Shortest decimal that parses back to the same double; "nan", "inf", "-inf".
std::string number_text(double v);

// One drawn page: its pixels and its vector operations. FigureStage::run
// encodes them as PNG, PDF and SVG with what the figure was made from (its
// keys and inputs) in the PNG's text chunks, the PDF's document information,
// the SVG's <desc> and the CSV's comment lines.
struct FigureFiles {
  render::Image image;
  render::VectorList page;
};

// What a figure's make() returns.
struct FigureOutput {
  Table table;
  // The curves the figure draws from a formula or a fit (the Eq. (4) line,
  // a fitted slope, a Fourier series), sampled where they were drawn, on
  // one shared abscissa: exported as <name>_curves.csv beside the table.
  Table curves;
  FigureFiles files;
  io::ArtifactData extra;  // further datasets (curves), stored beside the table
  nlohmann::json summary = nlohmann::json::object();
};

// One sweep point used as an input.
struct SweepPoint {
  std::string name;        // the input name (see above)
  std::string experiment;  // the experiment it comes from
  std::map<std::string, io::Value> overrides;
};

// Input name of a point of `experiment`.
std::string point_name(const std::string& experiment,
                       const std::map<std::string, io::Value>& overrides);
// The experiment of a sweep-point input and its numeric overrides.
struct ParsedPoint {
  std::string experiment;
  std::map<std::string, double> values;
  bool has(const std::string& k) const { return values.count(k) != 0; }
  double get(const std::string& k, double fallback) const {
    auto it = values.find(k);
    return it == values.end() ? fallback : it->second;
  }
};
// Input `input` of ctx (named by point_name, optionally after a "stage:"
// prefix): its experiment from the name, its coordinates from the overrides
// the stage listed it with (StageContext::input_point), never parsed back
// from text.
ParsedPoint point_of(const pipeline::StageContext& ctx, const std::string& input);

// Every point of the named experiments that exist in `config` and target
// `stage` (experiments absent from the config are skipped: a config without
// them draws an emptier figure rather than failing), in the order given,
// each experiment's points in grid order.
std::vector<SweepPoint> experiment_points(const io::Config& config,
                                          const std::vector<std::string>& experiments,
                                          const std::string& stage);

class FigureStage : public pipeline::Stage {
 public:
  // A figure renders in about a second from cached artifacts: under SLURM
  // the submitter draws it.
  bool runs_on_submitter() const override { return true; }
  std::vector<std::string> keys() const final;
  // figure_inputs(config).
  std::vector<pipeline::StageInput> inputs(const io::Config& config) const final;
  pipeline::StageResult run(const pipeline::StageContext& ctx) const final;
  bool has_exports() const override { return true; }
  std::vector<pipeline::ExportFile> exports(const io::ArtifactData& data) const override;

  // The figure itself (table, PNG), also called by tests.
  virtual FigureOutput make(const pipeline::StageContext& ctx) const = 0;

 protected:
  // The figure's own keys (style keys and keys that shape the inputs).
  virtual std::vector<std::string> figure_keys() const = 0;
  virtual std::vector<pipeline::StageInput> figure_inputs(const io::Config& config) const = 0;

 public:
  // The names of the inputs the running task was given, in inputs() order.
  std::vector<std::string> input_names(const pipeline::StageContext& ctx) const;
};

// Shared style, read from the figures.* keys.
struct PageStyle {
  double dpi = render::Canvas::kDefaultDpi;
  double width_in = render::Canvas::kColumnWidthIn;
};
PageStyle page_style(const pipeline::StageContext& ctx);
inline const std::vector<std::string>& page_keys() {
  static const std::vector<std::string> k = {"figures.dpi", "figures.width"};
  return k;
}

// Where a panel landed: its frame in pixels (y down) and its data ranges, so
// that a test can find the pixel of a data point. Stored as layout/<name>
// = {x0, y0, x1, y1 (px), x_lo, x_hi, y_lo, y_hi, log_x, log_y}.
struct PlotFrame {
  render::Rect frame_px;
  double x_lo = 0, x_hi = 1, y_lo = 0, y_hi = 1;
  bool log_x = false, log_y = false;
  static PlotFrame of(const render::Panel& p, const render::Canvas& c, bool log_x, bool log_y);
  void store(io::ArtifactData& out, const std::string& name) const;
  static PlotFrame load(const io::ArtifactData& in, const std::string& name);
  // Pixel of a data point.
  render::Vec2 pixel(double x, double y) const;
};

// Canvas rendered to PNG bytes.
// The page rendered by OSMesa (with the canvas's dpi) and its vector operations.
FigureFiles figure_files(const render::Canvas& canvas);

// Data range [lo, hi] of finite values padded by `pad` of the span on both
// sides; {0, 1} when there are none.
std::pair<double, double> padded_range(const std::vector<double>& v, double pad);

// x wrapped into the periodic box of width lx, [-lx/2, lx/2) (d).
double wrap_periodic(double x, double lx);
// The intruders' (kind 2) mean x in a periodic box of width lx: the circular
// mean, so a pair split by the edge is not centred on the far side; 0
// without intruders. x may be longer than kind (a snapshot row first).
double intruder_mean_x(const std::vector<double>& x, const std::vector<std::int64_t>& kind,
                       double lx);

// Mean over packings of the finite values of v, with its standard error
// (sample sd / sqrt(n)); with one value, `single_error` (that run's own
// error, or half a yield bracket); NaN mean and error with none.
struct PackingMean {
  double mean = std::nan("");
  double error = std::nan("");
  int n = 0;
};
PackingMean packing_mean(const std::vector<double>& v, double single_error = std::nan(""));

// The lift of the outer two intruders of a `steady` artifact (its `lift` and
// `lift_error`, positive = attraction): their mean, and the mean of their
// errors, added linearly because the two lifts share the flow.
struct PairLift {
  double lift = 0.0, error = 0.0;  // k_n d
};
PairLift pair_lift(const io::ArtifactData& steady);

// Steady state code of a `steady` artifact: 0 stuck, 1 creeping, 2 moving.
int state_code(const io::ArtifactData& steady);

}  // namespace granudrag::figures
