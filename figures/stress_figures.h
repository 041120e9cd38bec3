// Shared pieces of the stress figures (Figs. 5-9): their inputs, the stress
// unit F_drag/(pi d), fields on the stress grid, angle ticks and the layout
// of field maps with colour bars.
//
// Inputs: the first point of the experiment `stress_fields` (target `fit`),
// as its `fit` artifact (named "fit:<point>") and/or the `stress` artifact
// at the same point (named "stress:<point>"; the same task the fit reads,
// so it is never computed twice). A config without that experiment gives a
// figure stage without inputs, whose run() explains what is missing.
//
// Units: every stress is drawn as sigma* = sigma / (F_drag/(pi d)) with
// F_drag the drag force on each intruder from the stress artifact and d = 1
// (the small-disk diameter, the length unit); the Airy coefficients x_i
// likewise as x_i / (F_drag/(pi d)) (E = -1, B1 = 1 for the two-term
// function of paper Sec. 4).
#pragma once

#include <string>
#include <vector>

#include "figures/figure_stage.h"

namespace granudrag::figures {

inline constexpr const char* kStressExperiment = "stress_fields";

enum StressNeeds : int { kNeedFit = 1, kNeedStress = 2 };

// The inputs of a stress figure (see above).
std::vector<pipeline::StageInput> stress_figure_inputs(const io::Config& config, int needs);

struct StressArtifacts {
  const io::ArtifactData* fit = nullptr;
  const io::ArtifactData* stress = nullptr;
  std::string point;  // the sweep point name both come from
};
// The artifacts among the task's inputs; throws std::runtime_error naming
// the figure when one it needs is absent.
StressArtifacts stress_artifacts(const pipeline::StageContext& ctx, int needs,
                                 const std::string& figure);

// A figure of the stress_fields point: its upstream stages, its inputs and
// the artifacts it reads all follow from `needs` (kNeedFit | kNeedStress).
class StressFigureStage : public FigureStage {
 public:
  explicit StressFigureStage(int needs) : needs_(needs) {}
  std::vector<std::string> upstream() const override {
    if (needs_ & kNeedFit) return {"fit", "stress"};
    return {"stress"};
  }
  std::vector<pipeline::StageInput> figure_inputs(const io::Config& config) const override {
    return stress_figure_inputs(config, needs_);
  }

 protected:
  StressArtifacts artifacts(const pipeline::StageContext& ctx) const {
    return stress_artifacts(ctx, needs_, name());
  }

 private:
  int needs_;
};

// F_drag / (pi d) of a stress artifact, d = 1 (k_n).
double stress_unit(const io::ArtifactData& stress);

// Ticks at -pi, -pi/2, 0, pi/2, pi (labels in markup).
std::vector<render::Tick> pi_ticks();

// A [y, x] dataset of `a` on the x, y coordinates of its group, times `scale`.
render::ScalarField grid_field(const io::ArtifactData& a, const std::string& dataset,
                               double scale = 1.0);
// The symmetric part (xy + yx)/2 of the stress artifact's sigma_xy, scaled.
render::ScalarField symmetric_xy(const io::ArtifactData& stress, double scale);
// The nodes with |x| <= half_x and |y| <= half_y (both within 1e-9 d).
render::ScalarField crop(const render::ScalarField& f, double half_x, double half_y);

// Line style of a contour level among `levels`: the sign by the dash (solid
// positive, dashed negative), the magnitude by the weight and shade (the
// largest |level| 0.9 pt black, the smallest 0.45 pt dark grey, linearly in
// rank between), so that no two levels of a map look alike and a level near
// zero reads as such.
render::Stroke level_stroke(double level, const std::vector<double>& levels);
// "5\times10^{-2}" markup of v: the shortest mantissa of at most `digits`
// decimals that gives v back (else `digits` decimals).
std::string sci_markup(double v, int digits = 3);
// The field as drawn: missing nodes beside finite ones filled with their
// neighbours' mean (two passes; they lie under the intruder disks), then
// bilinear on a grid `factor` times finer covering the same cells.
render::ScalarField display_field(const render::ScalarField& f, int factor = 4);

// Largest |value| that is not an outlier: the 99th percentile of |f| over
// the finite nodes outside both intruders (centres (0, +-Delta/2), radius
// D/2), rounded up to two significant digits; 1 when there is none.
double robust_vmax(const render::ScalarField& f, double Delta, double D);

// One field map: a field, its contour levels and a tag such as "(a)".
struct FieldMap {
  render::ScalarField field;
  std::vector<double> levels;
  std::string tag;
  std::string layout_name;  // PlotFrame name stored in the artifact
  // An Airy field: marks the segment between the intruders where the
  // (E + G) vartheta terms jump (the cut vartheta = +-pi of the bipolar
  // angle), so the discontinuity is not read as a drawing fault.
  bool airy_cut = false;
};
// A row of maps sharing one colour bar on the right.
struct FieldRow {
  std::vector<FieldMap> maps;
  double vmax = 1.0;
  std::string bar_label;
  std::string key_prefix;  // text before the contour key of this row ("(a)")
};
struct FieldFigureSpec {
  std::vector<FieldRow> rows;
  std::vector<std::string> column_titles;  // above the top row (may be empty)
  double half_x = 25.0, half_y = 25.0;     // shown window, d
  double Delta = 20.0, D = 10.0;           // intruders at (0, +-Delta/2)
};
// Lays the maps out at true aspect ratio to the page width (rows share x,
// columns share y; tick labels on the outer panels only), each row with a
// diverging colour bar (-vmax, vmax; zero white; a triangle at an end
// where a map of the row goes beyond it), contours in the level_stroke()
// styles, grey intruders, and under the maps one line per row keying the
// contour styles. Stores each panel's frame as
// layout/<layout_name> in `extra`; returns the PNG.
FigureFiles draw_field_figure(const PageStyle& page, const FieldFigureSpec& spec,
                              io::ArtifactData& extra);

}  // namespace granudrag::figures
