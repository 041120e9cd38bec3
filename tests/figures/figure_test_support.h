// Helpers shared by the figure tests.
#pragma once

#include <cmath>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "io/artifact_file.h"
#include "io/config.h"
#include "pipeline/stage.h"
#include "render/render.h"

namespace granudrag::testing {

// Progress sink for stages run directly in a test.
class NullProgress final : public pipeline::TaskProgress {
 public:
  void update(double, double, const std::string&) override {}
  void note(const std::string&) override {}
};

// A numeric coordinate of a sweep-point input, or `fallback`.
inline double coord(const pipeline::StageInput& in, const std::string& key, double fallback) {
  auto it = in.overrides.find(key);
  if (it == in.overrides.end()) return fallback;
  if (const auto* i = std::get_if<std::int64_t>(&it->second)) return static_cast<double>(*i);
  return std::get<double>(it->second);
}

// Runs `stage` on synthetic inputs made by `make(input)` for each input.
inline pipeline::StageResult run_stage(
    const pipeline::Stage& stage, const io::Config& cfg,
    const std::function<io::ArtifactData(const pipeline::StageInput&)>& make,
    std::vector<std::string>* names = nullptr) {
  static std::vector<std::unique_ptr<io::ArtifactData>> keep;
  std::map<std::string, const io::ArtifactData*> inputs;
  std::vector<std::string> order;
  for (const auto& in : stage.inputs(cfg)) {
    keep.push_back(std::make_unique<io::ArtifactData>(make(in)));
    inputs[in.name] = keep.back().get();
    order.push_back(in.name);
    if (names) names->push_back(in.name);
  }
  NullProgress progress;
  pipeline::StageContext ctx(stage, cfg, inputs, progress, 1);
  ctx.set_input_names(order);
  return stage.run(ctx);
}

inline double color_distance(const render::Image& im, int x, int y, render::Color c) {
  const std::uint8_t* px = im.pixel(x, y);
  return std::abs(px[0] - c.r * 255.0) + std::abs(px[1] - c.g * 255.0) +
         std::abs(px[2] - c.b * 255.0);
}

// Smallest colour distance to `c` within +-r px of `at`.
inline double nearest_color(const render::Image& im, render::Vec2 at, int r, render::Color c) {
  double best = 1e9;
  for (int y = int(at.y) - r; y <= int(at.y) + r; ++y)
    for (int x = int(at.x) - r; x <= int(at.x) + r; ++x)
      if (x >= 0 && y >= 0 && x < im.width && y < im.height)
        best = std::min(best, color_distance(im, x, y, c));
  return best;
}

}  // namespace granudrag::testing
