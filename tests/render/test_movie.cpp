// The movie writer against an independent decoder: frames encoded by
// render::MovieWriter (libavcodec's libx264, MP4) are read back by the ffmpeg
// program (Debian package ffmpeg, installed by scripts/install-deps.sh) and
// must match what was given to within the loss of yuv420p at the chosen
// quality, in order, with the frame count, size and rate in the container;
// the same frames give the same bytes; bad input is refused.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "render/image.h"
#include "render/movie.h"

namespace fs = std::filesystem;
using namespace granudrag::render;

namespace {

struct Tmp {
  fs::path path;
  Tmp() {
    path = fs::temp_directory_path() / ("granudrag-movie-test-" + std::to_string(::getpid()) + "-" +
                                        std::to_string(std::rand()));
    fs::create_directories(path);
  }
  ~Tmp() { fs::remove_all(path); }
};

// Frame k: a white page with a block whose colour and place depend on k, so
// that a dropped, repeated or reordered frame shows.
Image test_frame(int w, int h, int k) {
  Image im(w, h, 255);
  const int bx = 10 + 12 * k, by = 8 + 5 * k;
  const std::uint8_t r = std::uint8_t(40 * k % 256), g = std::uint8_t(200 - 30 * k), b = 90;
  for (int y = by; y < by + 30 && y < h; ++y)
    for (int x = bx; x < bx + 40 && x < w; ++x) {
      std::uint8_t* p = im.pixel(x, y);
      p[0] = r;
      p[1] = g;
      p[2] = b;
    }
  return im;
}

double psnr(const Image& a, const Image& b) {
  double se = 0.0;
  std::size_t n = 0;
  for (int y = 0; y < a.height; ++y)
    for (int x = 0; x < a.width; ++x)
      for (int c = 0; c < 3; ++c) {
        const double d = double(a.pixel(x, y)[c]) - double(b.pixel(x, y)[c]);
        se += d * d;
        ++n;
      }
  const double mse = se / double(n);
  return mse == 0.0 ? 99.0 : 10.0 * std::log10(255.0 * 255.0 / mse);
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::string run(const std::string& cmd) {
  std::string out;
  FILE* f = popen((cmd + " 2>/dev/null").c_str(), "r");
  if (!f) return out;
  char buf[256];
  while (std::fgets(buf, sizeof buf, f)) out += buf;
  pclose(f);
  return out;
}

void encode(const fs::path& path, int w, int h, int frames) {
  MovieOptions o;
  o.fps = 10;
  o.crf = 18;
  MovieWriter mw(path.string(), w, h, o);
  for (int k = 0; k < frames; ++k) mw.add(test_frame(w, h, k));
  EXPECT_EQ(mw.frames(), frames);
  mw.finish();
}

}  // namespace

TEST(Movie, AnIndependentDecoderReadsBackEveryFrameInOrder) {
  Tmp t;
  const int w = 161, h = 97, frames = 7;  // odd sizes: padded by one row and column
  const fs::path mp4 = t.path / "m.mp4";
  encode(mp4, w, h, frames);
  ASSERT_TRUE(fs::exists(mp4));
  const std::string probe =
      run("ffprobe -v error -select_streams v:0 -count_frames -show_entries "
          "stream=codec_name,pix_fmt,width,height,nb_read_frames,r_frame_rate "
          "-of default=noprint_wrappers=1 '" +
          mp4.string() + "'");
  EXPECT_NE(probe.find("codec_name=h264"), std::string::npos) << probe;
  EXPECT_NE(probe.find("pix_fmt=yuv420p"), std::string::npos) << probe;
  EXPECT_NE(probe.find("width=162"), std::string::npos) << probe;
  EXPECT_NE(probe.find("height=98"), std::string::npos) << probe;
  EXPECT_NE(probe.find("nb_read_frames=7"), std::string::npos) << probe;
  EXPECT_NE(probe.find("r_frame_rate=10/1"), std::string::npos) << probe;

  ASSERT_EQ(std::system(("ffmpeg -v error -y -i '" + mp4.string() + "' '" +
                         (t.path / "f%02d.png").string() + "'")
                            .c_str()),
            0);
  for (int k = 0; k < frames; ++k) {
    char name[16];
    std::snprintf(name, sizeof name, "f%02d.png", k + 1);
    Image decoded = read_png((t.path / name).string());
    ASSERT_EQ(decoded.width, w + 1);
    ASSERT_EQ(decoded.height, h + 1);
    // Crop the padding and compare with the frame given and its neighbours.
    Image crop(w, h);
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x)
        for (int c = 0; c < 4; ++c) crop.pixel(x, y)[c] = decoded.pixel(x, y)[c];
    const double own = psnr(crop, test_frame(w, h, k));
    EXPECT_GT(own, 30.0) << "frame " << k;
    for (int other : {k - 1, k + 1}) {
      if (other >= 0 && other < frames) {
        EXPECT_GT(own, psnr(crop, test_frame(w, h, other)) + 6.0) << "frame " << k;
      }
    }
    // The padding is white.
    EXPECT_GT(decoded.pixel(w, h / 2)[0], 230) << "frame " << k;
  }
}

TEST(Movie, TheSameFramesGiveTheSameBytes) {
  Tmp t;
  encode(t.path / "a.mp4", 120, 80, 5);
  encode(t.path / "b.mp4", 120, 80, 5);
  const std::string a = slurp(t.path / "a.mp4"), b = slurp(t.path / "b.mp4");
  ASSERT_GT(a.size(), 200u);
  EXPECT_TRUE(a == b);
  // No library version string in the container (bit-exact muxing).
  EXPECT_EQ(a.find("Lavf"), std::string::npos);
}

TEST(Movie, AFrameOfTheWrongSizeIsRefusedAndAnUnfinishedMovieLeavesNoFile) {
  Tmp t;
  const fs::path mp4 = t.path / "m.mp4";
  {
    MovieWriter mw(mp4.string(), 64, 48, MovieOptions{});
    mw.add(test_frame(64, 48, 0));
    EXPECT_THROW(mw.add(test_frame(64, 50, 1)), std::invalid_argument);
  }
  EXPECT_FALSE(fs::exists(mp4));
  std::size_t left = 0;
  for (const auto& e : fs::directory_iterator(t.path)) left += e.is_regular_file();
  EXPECT_EQ(left, 0u);
  EXPECT_THROW(MovieWriter((t.path / "x.mp4").string(), 0, 10, MovieOptions{}),
               std::invalid_argument);
}
