// The drag movie: the pair dragged through the bed (moving, F_drag =
// movie.force at the config's Delta and phi), one frame per `frames` frame,
// encoded as an H.264 MP4 (render/movie.h), with its middle frame as the
// figure (PNG, PDF, SVG) that stands for it in print.
//
// Each frame draws the whole box at true aspect ratio in the lab frame (the
// pair moves to +x and wraps through the periodic x edges), every disk at its
// size coloured by its speed over the interval before the frame,
// |r(t) - r(t - interval)| / interval (minimum image), on one scale for the
// whole movie: 0 to 1.25 times the pair's mean speed, so the band that
// moves with the pair -- the plug Fig. 3's second row shows at rest in the
// pair's frame -- is as bright as the intruders. Frame 0 has no interval
// before it and takes frame 1's speeds. The clock (t since the drag began)
// and the distance the pair has come are printed on every frame.
//
// Table: per frame its time, the pair's x and the disks' mean and 99th
// percentile speed.
#include "render/movie.h"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "figures/figure_stage.h"
#include "figures/figures.h"

namespace granudrag::figures {

namespace {

using namespace render;

const Color kWall = Color::hex(0x525252);
const Color kIntruder = Color::hex(0xe6550d);

class MovieStage final : public FigureStage {
 public:
  std::string name() const override { return "movie"; }
  int version() const override { return 1; }
  std::string description() const override {
    return "drag movie: the moving pair through the bed, disks coloured by speed (MP4)";
  }
  std::vector<std::string> upstream() const override { return {"frames"}; }

  static std::map<std::string, io::Value> overrides(double force) {
    return {{"drag.force", force}};
  }
  std::vector<pipeline::StageInput> figure_inputs(const io::Config& config) const override {
    auto o = overrides(config.real("movie.force"));
    return {{point_name("movie", o), "frames", o}};
  }

  struct Movie {
    const io::ArtifactData* d = nullptr;
    std::size_t frames = 0, n = 0, ni = 0;
    double lx = 0, ly = 0, interval = 0, t_start = 0, x_start = 0;
    double v_pair = 0;          // mean speed of the pair over the movie, d/t0
    std::vector<double> speed;  // [frame, particle]

    double x(std::size_t f, std::size_t i) const { return d->f64("x")[f * n + i]; }
    double y(std::size_t f, std::size_t i) const { return d->f64("y")[f * n + i]; }
    double pair_x(std::size_t f) const {
      double s = 0.0;
      for (std::size_t k = 0; k < ni; ++k) s += d->f64("intruder_x")[f * ni + k];
      return ni ? s / double(ni) : 0.0;
    }
  };

  static Movie load(const io::ArtifactData& d) {
    Movie m;
    m.d = &d;
    const auto& shape = d.dataset("x").shape;
    m.frames = shape.at(0);
    m.n = shape.at(1);
    m.ni = d.dataset("intruder_x").shape.at(1);
    m.lx = d.scalar("lx");
    m.ly = d.scalar("ly");
    m.interval = d.scalar("interval");
    m.t_start = d.f64("time").front();
    m.x_start = m.pair_x(0);
    if (m.frames > 1)
      m.v_pair = (m.pair_x(m.frames - 1) - m.x_start) / (d.f64("time").back() - m.t_start);
    m.speed.assign(m.frames * m.n, 0.0);
    for (std::size_t f = 1; f < m.frames; ++f)
      for (std::size_t i = 0; i < m.n; ++i) {
        const double dx = wrap_periodic(m.x(f, i) - m.x(f - 1, i), m.lx);
        const double dy = m.y(f, i) - m.y(f - 1, i);
        m.speed[f * m.n + i] = std::hypot(dx, dy) / m.interval;
      }
    if (m.frames > 1) std::copy_n(m.speed.begin() + std::ptrdiff_t(m.n), m.n, m.speed.begin());
    return m;
  }

  // One frame on `c`; returns the bottom-right corner of what it drew.
  static Vec2 draw(Canvas& c, const Movie& m, std::size_t f, double vmax, bool draw_it) {
    const auto& r = m.d->f64("radius");
    const auto& kind = m.d->i64("kind");
    const double bar_room = 58.0;
    Panel p(c, c.bounds());
    p.x_axis(-m.lx / 2, m.lx / 2)
        .y_axis(-m.ly / 2 - 0.5, m.ly / 2 + 0.5)
        .x_label("x/d")
        .y_label("y/d");
    p.fit_into(Rect{3.0, 14.0, c.width_pt() - bar_room, c.height_pt() - 3.0})
        .equal_aspect(AspectFit::shrink_frame, Corner::top_left);
    const Rect axes = p.axes_box();
    if (!draw_it) return {p.frame().x1 + bar_room, axes.y1};
    const ColorMap& map = ColorMap::sequential();
    std::vector<Disk> disks, intruders;
    for (std::size_t i = 0; i < m.n; ++i) {
      const double s = std::clamp(m.speed[f * m.n + i] / vmax, 0.0, 1.0);
      const Color fill = kind[i] == 1 ? kWall : kind[i] == 2 ? kIntruder : map(s);
      for (double shift : {0.0, -m.lx, m.lx}) {
        const double cx = m.x(f, i) + shift;
        if (shift != 0.0 && std::abs(cx) > m.lx / 2 + r[i]) continue;
        Disk d{{cx, m.y(f, i)},
               r[i],
               fill,
               kind[i] == 2 ? colors::black : colors::transparent,
               kind[i] == 2 ? 0.6 : 0.0};
        (kind[i] == 2 ? intruders : disks).push_back(d);
      }
    }
    p.disks(disks);
    p.disks(intruders);
    p.draw_axes();
    char clock[128];
    const double t = m.d->f64("time")[f];
    std::snprintf(clock, sizeof clock,
                  "t = %.0f t_0 after the drag began; the pair has come %.1f d", t,
                  m.pair_x(f) - m.x_start);
    c.text({p.frame().x0, p.frame().y0 - 3.0}, clock, TextStyle(7.0, HAlign::left, VAlign::bottom));
    const Rect bar{p.frame().x1 + 8.0, p.frame().y0 + 10.0, p.frame().x1 + 14.0,
                   p.frame().y0 + 0.6 * p.frame().height()};
    colorbar(c, bar, map, 0.0, vmax, "disk speed (d/t_0)");
    TextStyle ns(6.0, HAlign::left, VAlign::top);
    char v[48];
    std::snprintf(v, sizeof v, "%.3g d/t_0", m.v_pair);
    Rect nr = c.text({bar.x0, bar.y1 + 18.0}, "the pair's V:", ns);
    nr = c.text({bar.x0, nr.y1 + 1.0}, v, ns);
    c.text({bar.x0, nr.y1 + 4.0}, "x periodic", ns);
    return {p.frame().x1 + bar_room, axes.y1};
  }

  FigureOutput make(const pipeline::StageContext& ctx) const override {
    const PageStyle page = page_style(ctx);
    const io::ArtifactData& d = ctx.input(point_name("movie", overrides(ctx.real("movie.force"))));
    const Movie m = load(d);
    if (m.frames < 2) throw std::runtime_error("movie: needs at least two frames");
    const double vmax = m.v_pair > 0 ? 1.25 * m.v_pair : 1e-3;

    // Size: lay out once, then trim the height to what is drawn.
    const double w_in = ctx.real("movie.width");
    Canvas scratch(w_in, w_in * 3.0, page.dpi);
    const Vec2 corner = draw(scratch, m, 0, vmax, false);
    const double h_in = (corner.y + 3.0) / 72.0;

    FigureOutput out;
    // The poster: the middle frame at figures.dpi.
    {
      Canvas poster(w_in, h_in, page.dpi);
      draw(poster, m, m.frames / 2, vmax, true);
      out.files = figure_files(poster);
    }
    // The movie at movie.dpi.
    const double mdpi = ctx.real("movie.dpi");
    std::string keys_text;
    for (const auto& k : keys())
      keys_text += (keys_text.empty() ? "" : "; ") + k + "=" + io::canonical_text(ctx.param(k));
    MovieOptions mo;
    mo.fps = static_cast<int>(ctx.integer("movie.fps"));
    mo.crf = static_cast<int>(ctx.integer("movie.crf"));
    mo.title = "granudrag " + name() + ": " + description();
    mo.comment = "keys: " + keys_text;
    static std::atomic<unsigned long> counter{0};
    const auto tmp = std::filesystem::temp_directory_path() /
                     ("granudrag-movie-" + std::to_string(long(::getpid())) + "-" +
                      std::to_string(counter.fetch_add(1)) + ".mp4");
    int movie_w = 0, movie_h = 0;
    {
      std::unique_ptr<MovieWriter> writer;
      for (std::size_t f = 0; f < m.frames; ++f) {
        Canvas frame(w_in, h_in, mdpi);
        draw(frame, m, f, vmax, true);
        const Image img = frame.render();
        if (!writer) {
          movie_w = img.width;
          movie_h = img.height;
          writer = std::make_unique<MovieWriter>(tmp.string(), img.width, img.height, mo);
        }
        writer->add(img);
        ctx.progress().update(double(f + 1), double(m.frames), "frames");
      }
      writer->finish();
    }
    std::vector<std::uint8_t> mp4;
    {
      std::ifstream in(tmp, std::ios::binary);
      mp4.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    }
    std::filesystem::remove(tmp);
    if (mp4.empty()) throw std::runtime_error("movie: the encoder wrote nothing");
    out.extra.put_bytes("mp4", std::move(mp4), "the drag movie (H.264 in MP4, yuv420p)");
    out.extra.put_scalar_int("movie_width_px", movie_w, "px", "movie frame width");
    out.extra.put_scalar_int("movie_height_px", movie_h, "px", "movie frame height");
    out.extra.put_scalar_int("movie_frames", static_cast<std::int64_t>(m.frames), "1",
                             "frames in the movie");
    out.extra.put_scalar("speed_scale", vmax, "d/sqrt(m/k_n)", "top of the colour scale");

    Table& t = out.table;
    t.add("frame", "1", "frame index (the poster is frame frames/2)");
    t.add("time", "sqrt(m/k_n)", "time since the drag began");
    t.add("pair_x", "d", "the intruders' mean unwrapped x");
    t.add("advance", "d", "pair_x - pair_x of frame 0");
    t.add("disk_speed_mean", "d/sqrt(m/k_n)", "mean speed of the mobile disks over the interval");
    t.add("disk_speed_p99", "d/sqrt(m/k_n)", "99th percentile of the mobile disks' speed");
    const auto& kind = d.i64("kind");
    for (std::size_t f = 0; f < m.frames; ++f) {
      std::vector<double> s;
      for (std::size_t i = 0; i < m.n; ++i)
        if (kind[i] == 0) s.push_back(m.speed[f * m.n + i]);
      double mean = 0.0;
      for (double v : s) mean += v;
      mean /= double(std::max<std::size_t>(1, s.size()));
      const std::size_t k = std::min(s.size() - 1, std::size_t(0.99 * double(s.size())));
      std::nth_element(s.begin(), s.begin() + std::ptrdiff_t(k), s.end());
      t.row({double(f), d.f64("time")[f], m.pair_x(f), m.pair_x(f) - m.x_start, mean, s[k]});
    }
    out.summary = {{"frames", m.frames},
                   {"V_pair", m.v_pair},
                   {"movie_width_px", movie_w},
                   {"movie_height_px", movie_h}};
    return out;
  }

  std::vector<pipeline::ExportFile> exports(const io::ArtifactData& data) const override {
    auto files = FigureStage::exports(data);
    files.push_back({name() + ".mp4", data.bytes("mp4")});
    return files;
  }

 protected:
  std::vector<std::string> figure_keys() const override {
    return {"movie.force", "movie.width", "movie.dpi", "movie.fps", "movie.crf"};
  }
};

}  // namespace

const pipeline::Stage& movie_stage() {
  static const MovieStage stage;
  return stage;
}

}  // namespace granudrag::figures
