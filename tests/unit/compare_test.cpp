#include "compare/compare.h"
#include "compare/heatmap.h"

#include <gtest/gtest.h>

#include <cmath>

namespace lightlab::compare {
namespace {

Coverage square(int w, int h, int x0, int y0, int x1, int y1) {
  Coverage c;
  c.width = w;
  c.height = h;
  c.gl.assign(std::size_t(w) * h, 0);
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) c.gl[std::size_t(y) * w + x] = 1;
  c.reference = c.gl;
  return c;
}

TEST(Classify, InteriorEdgeBackgroundMismatch) {
  Coverage c = square(8, 8, 2, 2, 6, 6);    // a 4×4 square
  c.reference[std::size_t(1) * 8 + 1] = 1;  // the reference covers one pixel more
  const auto classes = classify(c);
  EXPECT_EQ(classes[0], PixelClass::Background);
  EXPECT_EQ(classes[1 * 8 + 1], PixelClass::CoverageMismatch);
  EXPECT_EQ(classes[2 * 8 + 2], PixelClass::Edge);      // corner of the square
  EXPECT_EQ(classes[3 * 8 + 3], PixelClass::Interior);  // all 8 neighbours covered by both
  EXPECT_EQ(classes[4 * 8 + 4], PixelClass::Interior);
  EXPECT_EQ(classes[5 * 8 + 4], PixelClass::Edge);
  int interior = 0;
  for (auto k : classes) interior += k == PixelClass::Interior;
  EXPECT_EQ(interior, 4);  // the 2×2 centre of a 4×4 square
}

TEST(Classify, UnstableOnlyInside) {
  Coverage c = square(6, 6, 0, 0, 6, 6);
  c.unstable.assign(36, 0);
  c.unstable[2 * 6 + 2] = 1;
  const auto classes = classify(c);
  EXPECT_EQ(classes[2 * 6 + 2], PixelClass::Unstable);
  EXPECT_EQ(classes[0], PixelClass::Interior);  // the image border is not a silhouette
}

TEST(Ulp, Distances) {
  EXPECT_EQ(ulpDistance(1.0f, 1.0f), 0u);
  EXPECT_EQ(ulpDistance(1.0f, std::nextafter(1.0f, 2.0f)), 1u);
  EXPECT_EQ(ulpDistance(0.0f, -0.0f), 0u);
  EXPECT_EQ(ulpDistance(std::nextafter(0.0f, 1.0f), std::nextafter(0.0f, -1.0f)), 2u);
}

TEST(CompareImages, MetricsAndVerdict) {
  Coverage c = square(4, 4, 0, 0, 4, 4);
  const auto classes = classify(c);
  image::Image a(4, 4), b(4, 4);
  // Whole levels: 8-bit images are compared as integer levels (round half to even), so a value
  // like 0.5 = 127.5 levels would round to 128 and 0.5 + 3/255 to 130, two levels apart.
  for (auto& v : a.pixels) v = 100.0f / 255.0f;
  b = a;
  b.at(1, 2)[1] = 103.0f / 255.0f;  // 3 levels off in green at (1, 2)
  Tolerance t{"8-bit levels", {{"8-bit rounding", 1.0, "half a level on each side"}}, 0.0};
  const Comparison r = compareImages(a, b, classes, t, 255.0);
  EXPECT_EQ(r.interior.pixels, 16u);
  EXPECT_EQ(r.interior.maxAbs, 3.0);  // integer levels: exact
  EXPECT_EQ(r.interior.worstX, 1);
  EXPECT_EQ(r.interior.worstY, 2);
  EXPECT_EQ(r.interior.worstChannel, 1);
  EXPECT_EQ(r.interior.valuesOverThreshold, 1u);
  EXPECT_EQ(r.interior.exactPixels, 15u);
  EXPECT_FALSE(r.pass);
  t.failFraction = 1.0 / 48.0;  // one value of 48 may exceed
  EXPECT_TRUE(compareImages(a, b, classes, t, 255.0).pass);
}

TEST(Heatmap, ViridisEnds) {
  float lo[3], hi[3];
  viridis(0.0, lo);
  viridis(1.0, hi);
  EXPECT_NEAR(lo[0], 0.267004f, 1e-6);
  EXPECT_NEAR(hi[1], 0.906157f, 1e-6);
  const std::string svg = legendSvg(0.01, "float");
  EXPECT_NE(svg.find("0.01"), std::string::npos);
}

}  // namespace
}  // namespace lightlab::compare
