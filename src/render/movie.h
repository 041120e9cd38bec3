// MovieWriter: rendered frames (render::Image, RGBA) encoded as an H.264 MP4
// through FFmpeg's libraries (libavformat, libavcodec with libx264,
// libswscale), one frame at a time so that a long movie never sits in memory.
//
// The stream is yuv420p, which every player decodes (a 4:4:4 or RGB stream
// would be sharper but QuickTime, browsers and slide software refuse it), at
// a constant rate quality (crf) with one keyframe per second; odd frame sizes
// are padded by one white row or column. Bit-exactness: x264 runs on one
// thread and libavformat and libavcodec are asked for bit-exact output (no
// library version or date in the container), so the same frames give the
// same bytes with the same libraries.
//
// The file is written to a temporary next to `path` and renamed when
// finish() succeeds; a writer destroyed before finish() removes it.
#pragma once

#include <memory>
#include <string>

#include "render/image.h"

namespace granudrag::render {

struct MovieOptions {
  int fps = 12;         // frames per second of playback, 1/s
  int crf = 20;         // x264 constant rate factor (0 lossless .. 51), lower = better
  std::string title;    // container metadata "title" (empty: none)
  std::string comment;  // container metadata "comment" (what the movie was made from)
};

class MovieWriter {
 public:
  // Frames must all be width x height. Throws std::runtime_error when the
  // encoder cannot be set up (no libx264 in the installed libavcodec).
  MovieWriter(const std::string& path, int width, int height, const MovieOptions& options);
  ~MovieWriter();
  MovieWriter(const MovieWriter&) = delete;
  MovieWriter& operator=(const MovieWriter&) = delete;

  void add(const Image& frame);
  // Flushes the encoder, writes the trailer and renames the file into place.
  void finish();
  int frames() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace granudrag::render
