// Plot panels: data-to-page transforms, data primitives, axes, legends,
// colour bars and the colour wheel.
//
// A Panel is a frame rectangle on a Canvas (pt) with an x and a y axis
// (linear or log). map() sends data (y up) to the page (y down). Data
// primitives are clipped to the frame; decorations (draw_axes, legend, tag)
// are not, and return the page box they cover so layout code can check for
// overlaps. Everything is in points, so a panel looks the same at any dpi.
//
// Geometry panels (snapshots, stress maps) call equal_aspect() so a circle of
// the simulation is a circle on the page: either the frame shrinks about an
// anchor, or the data range grows to fill it.
//
// Draw order is painter's order: fields, contours, disks, lines, error bars,
// markers, then draw_axes() and legend() last.
#pragma once

#include <optional>
#include <span>
#include <string>
#include <vector>

#include "render/canvas.h"
#include "render/color.h"
#include "render/contour.h"
#include "render/ticks.h"

namespace granudrag::render {

enum class Scale { linear, log };

enum class MarkerShape { circle, square, triangle_up, triangle_down, diamond, pentagon };

struct Marker {
  MarkerShape shape = MarkerShape::circle;
  double size = 4.0;          // pt (circle diameter; other shapes of similar area)
  Color color = colors::black;
  bool filled = true;
  Color open_fill = colors::white;  // interior of open markers (hides bars behind)
  double line_width = 0.6;    // pt, outline (drawn inside the nominal size)
};

struct ErrorBarStyle {
  Color color = colors::black;
  double width = 0.5;   // pt
  double cap = 2.5;     // pt, full cap width (0: no caps)
};

enum class Corner { top_left, top_right, bottom_left, bottom_right };
enum class AspectFit { shrink_frame, expand_range };

struct AxesStyle {
  Font tick_font{FontFamily::sans, false, 7.0};
  Font label_font{FontFamily::sans, false, 8.0};
  double frame_width = 0.6;   // pt
  double tick_width = 0.5;    // pt
  double major_length = 3.5;  // pt
  double minor_length = 2.0;  // pt
  double tick_pad = 2.0;      // frame to tick labels, pt
  double label_pad = 2.5;     // tick labels to axis label, pt
  bool ticks_inward = true;
  bool mirror_ticks = true;   // ticks on the top and right edges too
  bool x_tick_labels = true;
  bool y_tick_labels = true;
  Color color = colors::black;
};

struct LegendEntry {
  std::string label;
  std::optional<Marker> marker;
  std::optional<Stroke> line;
};

struct LegendStyle {
  Font font{FontFamily::sans, false, 7.0};
  double sample_length = 14.0;  // pt
  double padding = 3.0;         // pt, inside the box and from the frame
  double row_gap = 1.5;         // pt
  bool box = false;
  Color box_fill = colors::white;
  Stroke box_stroke{colors::gray, 0.4};
};

// Draws one marker centred at a page point (pt).
void draw_marker(Canvas& canvas, Vec2 at, const Marker& m);

class Panel {
 public:
  Panel(Canvas& canvas, const Rect& frame);

  Panel& x_axis(double lo, double hi, Scale s = Scale::linear);
  Panel& y_axis(double lo, double hi, Scale s = Scale::linear);
  Panel& x_label(std::string markup);
  Panel& y_label(std::string markup);
  // Explicit ticks (otherwise linear_ticks / log_ticks of the range).
  Panel& x_ticks(std::vector<Tick> t);
  Panel& y_ticks(std::vector<Tick> t);
  Panel& x_tick_target(int n);
  Panel& y_tick_target(int n);
  // Sets the frame so that frame, ticks, tick labels and axis labels (as
  // draw_axes(st) would draw them with the current axes and labels) fit
  // exactly inside `area`. Call after setting axes and labels, before
  // equal_aspect().
  Panel& fit_into(const Rect& area, const AxesStyle& st = {});
  // One data unit as long in x as in y (linear axes only).
  Panel& equal_aspect(AspectFit fit = AspectFit::shrink_frame, Corner anchor = Corner::top_left);

  const Rect& frame() const { return frame_; }
  Canvas& canvas() { return canvas_; }
  double x_lo() const { return xlo_; }
  double x_hi() const { return xhi_; }
  double y_lo() const { return ylo_; }
  double y_hi() const { return yhi_; }
  // Data -> page (pt). Log axes of non-positive values give NaN.
  Vec2 map(double x, double y) const;
  Vec2 map(Vec2 p) const { return map(p.x, p.y); }
  // pt per data unit along x (linear axis).
  double x_scale() const;
  double y_scale() const;
  std::vector<Tick> x_tick_list() const;
  std::vector<Tick> y_tick_list() const;

  // Data primitives (clipped to the frame).
  void line(std::span<const double> x, std::span<const double> y, const Stroke& s);
  void polyline(std::span<const Vec2> pts, const Stroke& s, bool closed = false);
  void polygon(std::span<const Vec2> pts, Color fill);
  void markers(std::span<const double> x, std::span<const double> y, const Marker& m);
  // Vertical bars from y_lo[i] to y_hi[i] (absolute values) at x[i].
  void error_bars(std::span<const double> x, std::span<const double> y_lo,
                  std::span<const double> y_hi, const ErrorBarStyle& st);
  // Centres and radii in data units (radius along x), outline width in pt.
  void disks(std::span<const Disk> data_disks);
  // End points in data units, widths in pt.
  void segments(std::span<const Segment> data_segments, Cap cap = Cap::butt);
  void arrow(Vec2 tail, Vec2 head, const ArrowStyle& st);
  // Colour cells centred on the field's nodes (NaN nodes left empty).
  void field(const ScalarField& f, const ColorMap& map, double vmin, double vmax);
  void contours(const ScalarField& f, double level, const Stroke& s);
  Rect text(Vec2 data, std::string_view markup, const TextStyle& st);

  // Frame, ticks, tick labels and axis labels; returns their page box.
  Rect draw_axes(const AxesStyle& st = {});
  // The box draw_axes(st) would cover, without drawing.
  Rect axes_box(const AxesStyle& st = {}) const;
  // A panel tag such as "(a)" inside a corner of the frame.
  Rect tag(std::string_view markup, Corner c = Corner::top_left,
           const Font& font = Font{FontFamily::sans, false, 8.0}, double pad = 3.0,
           Color color = colors::black);
  Rect legend(const std::vector<LegendEntry>& entries, Corner c = Corner::top_left,
              const LegendStyle& st = {});

 private:
  Rect layout_axes(const AxesStyle& st, bool draw);
  double map_x(double x) const;
  double map_y(double y) const;

  Canvas& canvas_;
  Rect frame_;
  double xlo_ = 0.0, xhi_ = 1.0, ylo_ = 0.0, yhi_ = 1.0;
  Scale xs_ = Scale::linear, ys_ = Scale::linear;
  std::string xlabel_, ylabel_;
  std::optional<std::vector<Tick>> xticks_, yticks_;
  int xtarget_ = 5, ytarget_ = 5;
};

// Colour bar in `bar` (pt) with ticks and a label on the outer side (right of
// a vertical bar, below a horizontal one). Returns the page box it covers.
Rect colorbar(Canvas& canvas, const Rect& bar, const ColorMap& map, double vmin, double vmax,
              std::string_view label, const AxesStyle& st = {}, bool vertical = true,
              std::optional<std::vector<Tick>> ticks = std::nullopt);

// Annulus whose colour at data angle theta (from +x, counter-clockwise with y
// up) is angle_color(theta); radii in pt. Returns its box.
Rect color_wheel(Canvas& canvas, Vec2 center, double radius, double hole_fraction = 0.45,
                 bool axis_labels = true, const Font& font = Font{FontFamily::sans, false, 6.0});

// Splits `area` into rows x cols frames with gaps (pt), row-major from the top.
std::vector<Rect> grid_frames(const Rect& area, int rows, int cols, double hgap, double vgap);

}  // namespace granudrag::render
