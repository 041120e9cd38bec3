// Figure regression: every figure of the ci profile against its committed
// reference under figures/reference/ (its table, the curves it draws where
// it has any, and its pixels).
//
// References live in figures/reference/mesa-<version>/ (the Mesa version the
// renderer reports, e.g. mesa-22.3.6), one figN.png and figN.csv per figure,
// plus renderer.txt (GL_RENDERER of the machine that made them). Each figure
// is checked in two steps:
//   1. the data behind it (figN.csv): same header and shape; numeric cells
//      within |a - b| <= kDataAbsTol + kDataRelTol |b| (the pipeline is
//      deterministic, so on the build that made the reference they are
//      equal; the tolerance only absorbs a libm that rounds differently);
//      text cells equal;
//   2. the pixels (figN.png): identical when the reference was made by the
//      pinned renderer (same Mesa version and the same GL_RENDERER string,
//      which names LLVM and the vector width llvmpipe uses), otherwise RMS over
//      all channels <= kPixelRmsTol on the 0-255 scale.
// The data is checked first so that a failure says whether the physics or
// only the drawing changed. On a pixel failure the actual, expected and diff
// images are written to <build>/figure-regression/ and named in the message.
// A missing reference fails.
//
// To regenerate the references on purpose (after a deliberate change):
//   make figure-references
// which runs this test with GRANUDRAG_UPDATE_REFERENCES=1: the actual files
// are copied into figures/reference/mesa-<version>/ instead of compared.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "../render/vector_raster.h"
#include "figures/figures.h"
#include "render/gl_context.h"
#include "render/image.h"

namespace fs = std::filesystem;

namespace {

constexpr double kDataRelTol = 1e-9;
constexpr double kDataAbsTol = 1e-12;
constexpr double kPixelRmsTol = 1.5;  // 0-255, when the renderer is not the pinned one

const fs::path kOut = fs::path(GRANUDRAG_CI_PROFILE_DIR) / "out";
const fs::path kReferenceRoot = fs::path(GRANUDRAG_SOURCE_DIR) / "figures" / "reference";
const fs::path kFailureDir = fs::path(GRANUDRAG_BINARY_DIR) / "figure-regression";

// Every figure stage of the registry (figures/figures.cpp), so a new figure
// is in the regression as soon as it is registered.
std::vector<std::string> figure_names() {
  std::vector<std::string> out;
  for (const auto* s : granudrag::figures::figure_stages()) out.push_back(s->name());
  return out;
}
const std::vector<std::string> kFigures = figure_names();

bool updating() {
  const char* v = std::getenv("GRANUDRAG_UPDATE_REFERENCES");
  return v && std::string(v) == "1";
}

// "4.5 (Core Profile) Mesa 22.3.6" -> "mesa-22.3.6".
std::string mesa_folder_name() {
  const std::string version = granudrag::render::gl_info().version;
  std::smatch m;
  if (std::regex_search(version, m, std::regex(R"(Mesa ([0-9][0-9A-Za-z.\-]*))")))
    return "mesa-" + m[1].str();
  return "unknown-renderer";
}

std::string read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string trim(const std::string& s) {
  std::size_t a = s.find_first_not_of(" \t\r\n");
  std::size_t b = s.find_last_not_of(" \t\r\n");
  return a == std::string::npos ? std::string() : s.substr(a, b - a + 1);
}

std::vector<std::vector<std::string>> read_csv(const fs::path& p) {
  std::vector<std::vector<std::string>> rows;
  std::ifstream in(p);
  std::string line;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) cells.push_back(cell);
    if (!line.empty() && line.back() == ',') cells.emplace_back();
    rows.push_back(std::move(cells));
  }
  return rows;
}

bool parse_number(const std::string& s, double& out) {
  if (s.empty()) return false;
  char* end = nullptr;
  out = std::strtod(s.c_str(), &end);
  return end == s.c_str() + s.size();
}

// Empty when equal within tolerance; otherwise the first differences.
std::string compare_csv(const fs::path& actual, const fs::path& expected) {
  const auto a = read_csv(actual), e = read_csv(expected);
  std::ostringstream why;
  if (a.size() != e.size()) why << "rows: actual " << a.size() << ", expected " << e.size() << "\n";
  int reported = 0;
  double worst = 0.0;
  std::size_t differing = 0;
  for (std::size_t r = 0; r < std::min(a.size(), e.size()); ++r) {
    if (a[r].size() != e[r].size()) {
      if (reported++ < 5)
        why << "row " << r + 1 << ": " << a[r].size() << " cells, expected " << e[r].size() << "\n";
      ++differing;
      continue;
    }
    for (std::size_t c = 0; c < a[r].size(); ++c) {
      double x, y;
      bool same;
      if (parse_number(a[r][c], x) && parse_number(e[r][c], y)) {
        if (std::isnan(x) || std::isnan(y)) {
          same = std::isnan(x) == std::isnan(y);
        } else {
          const double d = std::abs(x - y);
          same = d <= kDataAbsTol + kDataRelTol * std::abs(y);
          if (!same) worst = std::max(worst, d / std::max(std::abs(y), 1e-300));
        }
      } else {
        same = a[r][c] == e[r][c];
      }
      if (!same) {
        ++differing;
        if (reported++ < 5) {
          const std::string column = c < e[0].size() ? e[0][c] : std::to_string(c + 1);
          why << "row " << r + 1 << ", column '" << column << "': " << a[r][c] << " (expected "
              << e[r][c] << ")\n";
        }
      }
    }
  }
  if (differing > 0)
    why << differing << " cell(s) differ beyond |a-b| <= " << kDataAbsTol << " + " << kDataRelTol
        << "|b|; worst relative difference " << worst << "\n";
  return why.str();
}

class FigureRegression : public ::testing::TestWithParam<std::string> {};

TEST_P(FigureRegression, DataThenPixelsMatchTheReference) {
  const std::string name = GetParam();
  const fs::path actual_png = kOut / (name + ".png"), actual_csv = kOut / (name + ".csv");
  ASSERT_TRUE(fs::exists(actual_png) && fs::exists(actual_csv))
      << "the ci profile did not write " << actual_png << " and " << actual_csv
      << " (the paper.ci_profile test runs it)";

  const std::string folder = mesa_folder_name();
  const std::string renderer = granudrag::render::gl_info().renderer;
  const fs::path pinned = kReferenceRoot / folder;

  if (updating()) {
    fs::create_directories(pinned);
    fs::copy_file(actual_png, pinned / (name + ".png"), fs::copy_options::overwrite_existing);
    fs::copy_file(actual_csv, pinned / (name + ".csv"), fs::copy_options::overwrite_existing);
    const fs::path curves = kOut / (name + "_curves.csv");
    if (fs::exists(curves))
      fs::copy_file(curves, pinned / (name + "_curves.csv"), fs::copy_options::overwrite_existing);
    else
      fs::remove(pinned / (name + "_curves.csv"));
    std::ofstream(pinned / "renderer.txt") << renderer << "\n";
    std::cout << "reference updated: " << (pinned / name).string() << ".{png,csv}\n";
    return;
  }

  // The pinned reference, or else any other renderer's (compared with a tolerance).
  fs::path ref = pinned;
  if (!fs::exists(ref / (name + ".png")) && fs::exists(kReferenceRoot)) {
    for (const auto& entry : fs::directory_iterator(kReferenceRoot))
      if (entry.is_directory() && fs::exists(entry.path() / (name + ".png"))) {
        ref = entry.path();
        break;
      }
  }
  const fs::path ref_png = ref / (name + ".png"), ref_csv = ref / (name + ".csv");
  ASSERT_TRUE(fs::exists(ref_png) && fs::exists(ref_csv))
      << "no reference for " << name << " under " << kReferenceRoot << " (expected "
      << pinned.string() << "/" << name << ".{png,csv}); "
      << "make one on purpose with `make figure-references`";

  // 1. the data behind the figure
  const std::string data_diff = compare_csv(actual_csv, ref_csv);
  EXPECT_TRUE(data_diff.empty()) << name << ": the data behind the figure changed ("
                                 << actual_csv.string() << " against " << ref_csv.string() << "):\n"
                                 << data_diff;
  // ... and the curves it draws from a formula or a fit, where it has any.
  const fs::path actual_curves = kOut / (name + "_curves.csv");
  const fs::path ref_curves = ref / (name + "_curves.csv");
  EXPECT_EQ(fs::exists(actual_curves), fs::exists(ref_curves))
      << name << ": " << actual_curves << " and " << ref_curves << " must both exist or neither";
  if (fs::exists(actual_curves) && fs::exists(ref_curves)) {
    const std::string curves_diff = compare_csv(actual_curves, ref_curves);
    EXPECT_TRUE(curves_diff.empty()) << name << ": the drawn curves changed:\n" << curves_diff;
  }

  // 2. the pixels
  const bool exact = ref == pinned && fs::exists(ref / "renderer.txt") &&
                     trim(read_text(ref / "renderer.txt")) == trim(renderer);
  const granudrag::render::Image a = granudrag::render::read_png(actual_png.string());
  const granudrag::render::Image e = granudrag::render::read_png(ref_png.string());
  bool ok = a.width == e.width && a.height == e.height;
  std::ostringstream why;
  if (!ok) {
    why << "size " << a.width << "x" << a.height << ", expected " << e.width << "x" << e.height;
  } else {
    const auto d = granudrag::render::compare_images(a, e);
    ok = exact ? d.differing == 0 : d.rms <= kPixelRmsTol;
    why << "RMS " << d.rms << " (0-255), largest channel difference " << d.max_abs << ", "
        << d.differing << " pixel(s) differ; allowed: "
        << (exact ? std::string("none (pinned renderer ") + renderer + ")"
                  : "RMS <= " + std::to_string(kPixelRmsTol) + " (reference made by " +
                        ref.filename().string() + ", renderer here " + renderer + ")");
  }
  if (!ok) {
    fs::create_directories(kFailureDir);
    const fs::path out_actual = kFailureDir / (name + ".actual.png");
    const fs::path out_expected = kFailureDir / (name + ".expected.png");
    const fs::path out_diff = kFailureDir / (name + ".diff.png");
    fs::copy_file(actual_png, out_actual, fs::copy_options::overwrite_existing);
    fs::copy_file(ref_png, out_expected, fs::copy_options::overwrite_existing);
    if (a.width == e.width && a.height == e.height)
      granudrag::render::write_diff_png(a, e, out_diff.string());
    why << "\n  actual:   " << out_actual.string() << "\n  expected: " << out_expected.string()
        << (a.width == e.width && a.height == e.height ? "\n  diff:     " + out_diff.string()
                                                       : std::string());
  }
  EXPECT_TRUE(ok) << name << ": the pixels changed: " << why.str();
}

// 3. the vector pages: the PDF and SVG of each figure, rasterised by
// independent renderers (poppler, librsvg) at the PNG's size, show the page
// the PNG shows. They differ from OSMesa's pixels only where edges are
// anti-aliased differently and glyphs are hinted differently, which bounds
// the share of strongly differing pixels; a missing element, a shifted panel
// or a wrong colour exceeds it. The PNG itself is held to the reference above.
// Measured (pixels with no match within 1 px and 48 levels): librsvg 0.06-0.19%
// of the page; poppler's Splash 0.8-1.6%, because it snaps strokes to whole
// pixels (a 0.75 pt line at 300 dpi is 3.1 px in the PNG and 4 px there). The
// SVG, which replays the same operations as the PDF, carries the tight check.
constexpr double kSvgUnmatchedTol = 0.005;
constexpr double kPdfUnmatchedTol = 0.025;

class VectorPages : public ::testing::TestWithParam<std::string> {};

TEST_P(VectorPages, PdfAndSvgDrawThePngsPage) {
  const std::string name = GetParam();
  const fs::path png_path = kOut / (name + ".png");
  ASSERT_TRUE(fs::exists(png_path)) << png_path << " missing: did paper.ci_profile run?";
  const granudrag::render::Image png = granudrag::render::read_png(png_path.string());
  fs::create_directories(kFailureDir);
  for (const std::string ext : {"pdf", "svg"}) {
    const fs::path page = kOut / (name + "." + ext);
    ASSERT_TRUE(fs::exists(page)) << page << " missing";
    const fs::path copy = kFailureDir / (name + "." + ext);
    fs::copy_file(page, copy, fs::copy_options::overwrite_existing);
    const granudrag::render::Image im =
        ext == "pdf" ? granudrag::render::test::rasterize_pdf(copy, png.width, png.height)
                     : granudrag::render::test::rasterize_svg(copy, png.width, png.height);
    ASSERT_EQ(im.width, png.width);
    ASSERT_EQ(im.height, png.height);
    const auto d = granudrag::render::compare_images(png, im);
    const double unmatched = granudrag::render::test::fraction_unmatched(png, im, 48);
    std::printf("[vector] %s.%s against its PNG: RMS %.2f, %.3f%% of pixels unmatched\n",
                name.c_str(), ext.c_str(), d.rms, 100.0 * unmatched);
    const double allowed = ext == "pdf" ? kPdfUnmatchedTol : kSvgUnmatchedTol;
    const bool ok = unmatched <= allowed;
    if (!ok) {
      const fs::path diff = kFailureDir / (name + "." + ext + ".diff.png");
      granudrag::render::write_diff_png(png, im, diff.string());
      ADD_FAILURE() << name << "." << ext << " does not draw the PNG's page: " << 100.0 * unmatched
                    << "% of pixels have no match within 1 px and 48 levels "
                    << "(allowed " << 100.0 * allowed << "%; RMS " << d.rms
                    << ")\n  rasterised: " << copy.string()
                    << (ext == "pdf" ? ".poppler.png" : ".rsvg.png")
                    << "\n  png:        " << png_path.string()
                    << "\n  diff:       " << diff.string();
    }
  }
}

INSTANTIATE_TEST_SUITE_P(CiProfile, VectorPages, ::testing::ValuesIn(kFigures),
                         [](const ::testing::TestParamInfo<std::string>& info) {
                           return info.param;
                         });

INSTANTIATE_TEST_SUITE_P(CiProfile, FigureRegression, ::testing::ValuesIn(kFigures),
                         [](const ::testing::TestParamInfo<std::string>& info) {
                           return info.param;
                         });

}  // namespace
