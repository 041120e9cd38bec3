// PDF and SVG output of a recorded page (Canvas::vector_list) through cairo.
//
// Why this way: a manuscript needs figures that scale, with text that stays
// text-sharp, and the PNG must not drift from them. Every Canvas call records
// its primitive twice, as pixels for OSMesa and as a resolution-independent
// operation (canvas.h, VectorList), and this writer replays the second list
// on a cairo PDF or SVG surface: one drawing code path, two outputs. Glyphs
// are the same DejaVu outlines the raster path rasterises, placed at the same
// pen positions (unhinted), so text metrics agree to the raster's pixel
// snapping. Flat cells (colour maps, colour bars) become one image with
// nearest-neighbour sampling, so viewers show no seams between cells.
//
// Reproducible bytes: the PDF's creation date is fixed (cairo would write the
// time of the run), and output goes to memory first, so a file is written
// whole, by the caller, or not at all.
#pragma once

#include <string>

#include "render/canvas.h"

namespace granudrag::render {

enum class VectorFormat { pdf, svg };

// What the page is, for the PDF's document information (title, subject,
// keywords) and an SVG <desc>; empty fields are left out.
struct VectorMetadata {
  std::string title, subject, keywords;
};

// The file's bytes. Thread-safe (fonts are shared under a lock).
std::string vector_bytes(const VectorList& page, VectorFormat format,
                         const VectorMetadata& metadata = {});

// Writes vector_bytes() to path (through a temporary file and a rename).
void write_vector(const VectorList& page, VectorFormat format, const std::string& path);

}  // namespace granudrag::render
