// Error heatmaps in a colour-blind-safe palette (viridis), with the scale they were made at.
#pragma once

#include "compare/compare.h"
#include "image/image.h"

#include <string>

namespace lightlab::compare {

// viridis(t) for t in [0,1] (clamped): the matplotlib colour map, piecewise linear between
// its 9 published control points.
void viridis(double t, float rgb[3]);

// |gl − reference| (max over RGB) mapped to viridis over [0, scaleMax]; background pixels are
// black, coverage mismatches magenta-free white so they stand apart from the palette.
image::Image8 heatmap(const image::Image& gl, const image::Image& reference,
                      const std::vector<PixelClass>& classes, double scaleMax);

// The class mask as a picture: background black, interior grey, edge blue, unstable orange,
// coverage mismatch white (Okabe–Ito colours).
image::Image8 classMask(int width, int height, const std::vector<PixelClass>& classes);

// An SVG colour bar with tick labels from 0 to scaleMax, for the report beside a heatmap.
std::string legendSvg(double scaleMax, const std::string& unit);

}  // namespace lightlab::compare
