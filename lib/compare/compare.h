// Pixel-by-pixel comparison of a GL image with the reference: pixel classes, metrics, the
// tolerance policy (docs/tolerance.md) and the pass/fail decision.
#pragma once

#include "image/image.h"

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace lightlab::compare {

// Only interior pixels decide; every class is counted (docs/tolerance.md).
enum class PixelClass : std::uint8_t {
  Background = 0,        // neither image covers it
  Interior = 1,          // both cover, more than a pixel away from any silhouette
  Edge = 2,              // within a pixel of a silhouette (coverage differs in the 3×3 block)
  Unstable = 3,          // the truth's error bound straddles a discontinuity (n·L=0, cone, clamp)
  CoverageMismatch = 4,  // exactly one of the two covers it
};
inline constexpr int kPixelClassCount = 5;
const char* name(PixelClass c);

// Per-pixel masks (row 0 at the top), each width·height entries, 0 or 1.
struct Coverage {
  int width = 0, height = 0;
  std::vector<std::uint8_t> gl, reference, unstable;  // unstable may be empty
};

std::vector<PixelClass> classify(const Coverage& coverage);

// One named part of a threshold, with where it comes from.
struct TolerancePart {
  std::string name;        // e.g. "float rounding of the reference"
  double value = 0;        // in the compared unit (float colour, or 8-bit levels)
  std::string derivation;  // one line: how the value is obtained
};

struct Tolerance {
  std::string unit;  // "float" or "8-bit levels"
  std::vector<TolerancePart> parts;
  double threshold() const;  // the sum of the parts
  // Fail when more than this fraction of interior values exceed the threshold (0: any fails).
  double failFraction = 0.0;
};

struct Metrics {
  std::size_t pixels = 0;                             // pixels of the class
  double maxAbs = 0, meanAbs = 0, rms = 0, psnr = 0;  // over RGB channels
  int worstX = -1, worstY = -1, worstChannel = -1;
  double worstGl = 0, worstReference = 0;
  std::size_t valuesOverThreshold = 0;
  std::size_t exactPixels = 0;    // all channels equal
  std::size_t within1Pixels = 0;  // all channels within 1 unit: 1 LSB (8-bit), 1 ulp (float)
  // float images: histogram of the ulp distance per value: 0, 1, 2-3, 4-7, … , ≥2^20
  std::array<std::size_t, 22> ulpHistogram{};
};

struct Comparison {
  int width = 0, height = 0;
  std::array<std::size_t, kPixelClassCount> classCounts{};
  Metrics interior, edge, unstable;
  Tolerance tolerance;
  bool pass = false;
  std::string verdict;  // "PASS" / "FAIL: …"
};

// gl and reference: same size. scale: 1 for float images, 255 for 8-bit images (values are
// compared as the integer levels they hold, so that 8-bit metrics read in levels).
Comparison compareImages(const image::Image& gl, const image::Image& reference,
                         const std::vector<PixelClass>& classes, const Tolerance& tolerance,
                         double scale);

// ulp distance between two floats (same sign ordering as integers); ∞ saturates.
std::uint32_t ulpDistance(float a, float b);

}  // namespace lightlab::compare
