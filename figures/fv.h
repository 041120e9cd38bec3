// Steady speed against drag force: the table and panel shared by Fig. 2
// and Fig. A.1, and the single-intruder drag law of Eq. (4).
#pragma once

#include <cmath>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "figures/figure_stage.h"

namespace granudrag::figures {

// One steady run as drawn.
struct FvPoint {
  int series = 0;
  int n_intruder = 2;
  double delta = 0.0;  // d (NaN for one intruder)
  double phi = 0.0;
  double force = 0.0;  // k_n d
  double v = 0.0;      // d/sqrt(m/k_n)
  double v_error = 0.0;
  int state = 2;                  // 0 stuck, 1 creeping, 2 moving
  bool steady = false;            // the steady stage's quality is "steady" (stationary, converged)
  bool reached_max_time = false;  // the drag run ended on drag.max_time, not by its stop rule
};

struct FvSeries {
  std::string label;
  render::Marker marker;
  int n_intruder = 2;
  double delta = 0.0;  // d (NaN for one intruder)
  double phi = 0.0;
};

// Reads every input (all `steady` sweep points) into points, grouped into
// series by (N_intruder, Delta, phi) and ordered: two intruders by phi then
// Delta, then three, then one; each series by force. A point that appears in
// two experiments is drawn once. `label` names a series.
struct FvData {
  std::vector<FvPoint> points;
  std::vector<FvSeries> series;
};
struct FvDefaults {
  double delta = 20.0;
  double phi = 0.80;
  int n_intruder = 2;
};
FvData collect_fv(const pipeline::StageContext& ctx, const std::vector<SweepPoint>& inputs,
                  const FvDefaults& defaults,
                  const std::function<render::Marker(int index, int n_intruder)>& style);

// The marker of a series, fixed by what the series is (not by its position),
// so that one series looks the same in Figs. 2 and A.1 and in every profile:
// one intruder black circle; two intruders at the base phi by Delta (12 d
// blue square, 15 d vermillion circle, 20 d green triangle, 30 d orange
// diamond, others purple down-triangle); at Delta = 20 d another phi (0.78
// purple down-triangle, 0.82 sky-blue pentagon, others black diamond); three
// intruders vermillion square.
render::Marker fv_series_marker(int n_intruder, double delta, double phi,
                                const FvDefaults& defaults);

// The points and series for which keep(series) holds, renumbered in order.
FvData fv_subset(const FvData& data, const std::function<bool(const FvSeries&)>& keep);

// The table of Fig. 2 / A.1 (columns series, N_intruder, Delta, phi, F_drag,
// V, V_error, state, stuck, V_plotted).
Table fv_table(const FvData& data);

// Eq. (4): F = F_Y + c V^2 with c = (2/pi) phi Mm/(M+m) (D+d)/d^2
// (14/9 + 4/3 e_n + 2/9 e_t); d = 1, m the small-disk mass or the mean disk
// mass (1 + s^2)/2 m, M = density (D/d)^2 m.
struct DragLaw {
  double phi = 0.8, D = 10.0, size_ratio = 1.4, intruder_density = 1.0;
  double e_n = 0.0, e_t = 0.0;
  bool mean_mass = false;
  double coefficient() const;
  double mass() const;  // the m used
};
// (e_n, e_t of a contact: dem::normal_restitution and
// dem::tangential_restitution, dem/params.h.)

struct FvCurve {
  std::vector<double> F, V;
  std::string label;
  std::vector<std::string> notes;  // text lines under its legend entry
};
// Eq. (4) from F_Y to f_max.
FvCurve drag_law_curve(const DragLaw& law, double F_Y, double f_max, int n = 200);

// Draws the panel into `area` of `canvas`: error bars, open markers for
// moving and creeping runs, filled markers at V = 0 for stuck runs (on log
// axes: filled down triangles on the bottom edge), the optional curve, axes
// and legend.
struct FvAxes {
  bool log = false;
  double f_lo = NAN, f_hi = NAN;   // force range; NaN: from the data, without an empty band
  double v_hi = NAN;               // linear: top of the V axis; NaN: from the data
  std::string tag;                 // panel tag, e.g. "(a)", drawn at the top left
  std::string subtitle;            // smaller text right of the tag
  bool state_keys = true;          // legend entries for the stuck and not-steady markings
  std::vector<std::string> notes;  // text lines at the end of the legend
};
PlotFrame draw_fv(render::Canvas& canvas, const render::Rect& area, const FvData& data,
                  const std::optional<FvCurve>& curve, const FvAxes& axes);
// A force axis over [f_min, f_max] with a tenth of the range as margin on
// each side, on the tick grid and not below 0: no empty band from F = 0.
std::pair<double, double> fv_force_range(double f_min, double f_max);
// A packing fraction as labels print it: two decimals (0.80, not 0.8).
std::string fv_phi_text(double phi);
// The force range and V range draw_fv would choose for `data` (linear axes).
FvAxes fv_axes_for(const std::vector<const FvData*>& panels, const std::optional<FvCurve>& curve);

}  // namespace granudrag::figures
