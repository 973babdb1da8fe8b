// The labelled pictures (lib/image/label.h): text rasterized from DejaVu Sans lands where the
// layout says, the picture's own pixels are copied unchanged, and nothing else is touched.
#include "image/label.h"

#include <gtest/gtest.h>

#include <array>
#include <cstring>
#include <set>

namespace lightlab::image {
namespace {

constexpr std::array<std::uint8_t, 3> kBand{32, 32, 36};  // LabelStyle's default

bool isBand(const Image8& im, int x, int y) {
  const std::uint8_t* p = im.at(x, y);
  return p[0] == kBand[0] && p[1] == kBand[1] && p[2] == kBand[2] && p[3] == 255;
}

Font dejaVu() {
  Font f;
  const std::string error = f.load(kDefaultLabelFont);
  EXPECT_EQ(error, "") << "the labelled pictures need fonts-dejavu-core (setup.sh installs it)";
  return f;
}

// A picture whose every pixel differs from its neighbours (so a shifted or altered row shows):
// a dark background and two panels of distinct colours.
Image8 testPicture() {
  Image8 im(200, 100);
  for (int y = 0; y < im.height; ++y)
    for (int x = 0; x < im.width; ++x) {
      std::uint8_t* p = im.at(x, y);
      const bool left = x >= 20 && x < 80 && y >= 20 && y < 80;
      const bool right = x >= 120 && x < 180 && y >= 20 && y < 80;
      p[0] = std::uint8_t(left ? 200 : right ? 60 : 5);
      p[1] = std::uint8_t((x * 7 + y * 13) % 256);
      p[2] = std::uint8_t(right ? 220 : (x + y) % 50);
      p[3] = 255;
    }
  return im;
}

TEST(Font, MissingFileIsAClearError) {
  Font f;
  const std::string error = f.load("/nonexistent/font.ttf");
  EXPECT_NE(error.find("/nonexistent/font.ttf"), std::string::npos) << error;
  EXPECT_NE(error.find("cannot open"), std::string::npos) << error;
  EXPECT_FALSE(f.loaded());
}

TEST(Font, NotAFontIsAClearError) {
  Font f;
  const std::string error = f.load(LIGHTLAB_SOURCE_DIR "/tests/unit/label_test.cpp");
  EXPECT_NE(error.find("not a TrueType font"), std::string::npos) << error;
  EXPECT_FALSE(f.loaded());
}

TEST(Font, DrawsTheStringInItsBoxOnly) {
  const Font f = dejaVu();
  ASSERT_TRUE(f.loaded());
  Image8 im(120, 40);
  for (std::size_t i = 0; i < im.pixels.size(); ++i) im.pixels[i] = 0;
  const int x = 10, baseline = 25;
  const float px = 16.0f;
  const Font::Clip touched =
      f.draw(im, "Kd 0.8", x, baseline, px, {255, 255, 255}, {0, 0, 120, 40});
  const int width = f.textWidth("Kd 0.8", px);
  // At 16 px the string is about 50 px wide (6 glyphs of 0.3 to 0.7 em).
  EXPECT_GT(width, 35);
  EXPECT_LT(width, 70);
  int ink = 0;
  for (int y = 0; y < im.height; ++y)
    for (int u = 0; u < im.width; ++u) {
      const bool lit = im.at(u, y)[0] != 0;
      ink += lit;
      const bool inside = u >= touched.x0 && u < touched.x1 && y >= touched.y0 && y < touched.y1;
      EXPECT_TRUE(!lit || inside) << u << "," << y;
    }
  // The ink lies between the pen's start and its end, above the baseline by at most the
  // ascent: DejaVu's digits and capitals sit on the baseline, none of these glyphs descends.
  EXPECT_GE(touched.x0, x);
  EXPECT_LE(touched.x1, x + width);
  EXPECT_GE(touched.y0, baseline - f.ascent(px));
  EXPECT_LE(touched.y1, baseline + 1);
  // Capitals are ~0.73 em tall: the ink spans at least 10 rows of the 16 px size.
  EXPECT_GE(touched.y1 - touched.y0, 10);
  EXPECT_GT(ink, 60);
}

TEST(Font, ClipIsRespected) {
  const Font f = dejaVu();
  ASSERT_TRUE(f.loaded());
  Image8 im(60, 30);
  f.draw(im, "WWWW", 0, 20, 16.0f, {255, 255, 255}, {10, 0, 20, 30});
  for (int y = 0; y < im.height; ++y)
    for (int x = 0; x < im.width; ++x)
      if (x < 10 || x >= 20) {
        EXPECT_EQ(im.at(x, y)[0], 0) << x << "," << y;
      }
}

TEST(WrapText, BreaksAtSpacesNotAtNoBreakSpaces) {
  const Font f = dejaVu();
  ASSERT_TRUE(f.loaded());
  const std::string kd = "Kd\u00a00.2,", ks = "Ks\u00a00.4";
  const int narrow = std::max(f.textWidth(kd, 13), f.textWidth(ks, 13)) + 1;
  const auto lines = wrapText(f, kd + " " + ks, 13, narrow);
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_EQ(lines[0], kd);
  EXPECT_EQ(lines[1], ks);
  EXPECT_EQ(wrapText(f, kd + " " + ks, 13, 1000).size(), 1u);
}

TEST(LabelPicture, PictureRowsCopiedTextOnlyInTheBands) {
  const Font f = dejaVu();
  ASSERT_TRUE(f.loaded());
  const Image8 picture = testPicture();
  std::vector<PanelLabel> panels{{20, 20, 80, 80, "Kd\u00a00.2"},
                                 {120, 20, 180, 80, "Kd\u00a00.8"}};
  const LabelledPicture l = labelPicture(picture, f, "Two panels", panels);
  ASSERT_EQ(l.error, "");
  ASSERT_EQ(l.image.width, picture.width);
  ASSERT_EQ(l.rowOf.size(), std::size_t(picture.height));

  // Every picture row, whole and unchanged, in order.
  std::set<int> copied;
  for (int y = 0; y < picture.height; ++y) {
    const int d = l.rowOf[std::size_t(y)];
    if (y > 0) {
      EXPECT_GT(d, l.rowOf[std::size_t(y) - 1]);
    }
    ASSERT_LT(d, l.image.height);
    EXPECT_EQ(std::memcmp(l.image.at(0, d), picture.at(0, y), std::size_t(picture.width) * 4), 0)
        << "picture row " << y << " at " << d;
    copied.insert(d);
  }
  // The title band first; the label band just under the panels (their last row is 79): the
  // picture rows 80 … 85 (padding 6) stay with the panels, the band comes before row 86.
  EXPECT_GT(l.rowOf[0], 0);
  EXPECT_EQ(l.rowOf[85] + 1, l.rowOf[80] + 6);
  EXPECT_GT(l.rowOf[86], l.rowOf[85] + 1);
  const int bandTop = l.rowOf[85] + 1, bandBottom = l.rowOf[86];

  ASSERT_EQ(l.labelBoxes.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    const Font::Clip& b = l.labelBoxes[i];
    SCOPED_TRACE(i);
    // Text present, under its own panel, inside the band.
    EXPECT_LT(b.x0, b.x1);
    EXPECT_GE(b.x0, panels[i].x0);
    EXPECT_LE(b.x1, panels[i].x1);
    EXPECT_GE(b.y0, bandTop);
    EXPECT_LE(b.y1, bandBottom);
    int ink = 0;
    for (int y = b.y0; y < b.y1; ++y)
      for (int x = b.x0; x < b.x1; ++x) ink += !isBand(l.image, x, y);
    EXPECT_GT(ink, 30);
  }
  // The title's text inside the title band.
  EXPECT_LT(l.titleBox.x0, l.titleBox.x1);
  EXPECT_LE(l.titleBox.y1, l.rowOf[0]);
  // Every pixel that is not a picture row is the band colour, except inside the text boxes.
  auto inBox = [](const Font::Clip& b, int x, int y) {
    return x >= b.x0 && x < b.x1 && y >= b.y0 && y < b.y1;
  };
  for (int y = 0; y < l.image.height; ++y) {
    if (copied.count(y)) continue;
    for (int x = 0; x < l.image.width; ++x) {
      if (inBox(l.titleBox, x, y) || inBox(l.labelBoxes[0], x, y) || inBox(l.labelBoxes[1], x, y))
        continue;
      EXPECT_TRUE(isBand(l.image, x, y)) << x << "," << y;
    }
  }
  EXPECT_EQ(l.image.height, int(copied.size()) + l.rowOf[0] + (bandBottom - bandTop));
}

TEST(LabelPicture, RefusesAPanelOutsideThePicture) {
  const Font f = dejaVu();
  ASSERT_TRUE(f.loaded());
  const LabelledPicture l = labelPicture(testPicture(), f, "t", {{150, 20, 201, 80, "x"}});
  EXPECT_NE(l.error.find("not inside the 200 × 100 picture"), std::string::npos) << l.error;
}

TEST(LabelPicture, RefusesWithoutAFont) {
  const LabelledPicture l = labelPicture(testPicture(), Font{}, "t", {});
  EXPECT_NE(l.error.find("no font"), std::string::npos) << l.error;
}

}  // namespace
}  // namespace lightlab::image
