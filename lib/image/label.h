// Text in pictures: a TrueType font rasterized with stb_truetype (libstb), and the labelled
// copy of a picture — a title band above it and a label band under each row of panels, so that
// a picture dropped on a slide says what it shows. The picture's own pixels are copied
// unchanged, row for row (only shifted down); text is drawn in the added bands only.
#pragma once

#include "image/image.h"

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace lightlab::image {

// Debian's fonts-dejavu-core: the font the labelled pictures use.
inline constexpr const char* kDefaultLabelFont = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";

class Font {
 public:
  // Reads and checks a TrueType file. Returns an empty string on success, else what failed and
  // where (a missing file names the package that provides the default font).
  std::string load(const std::string& path);
  bool loaded() const { return impl_ != nullptr; }

  // Horizontal extent in pixels of `utf8` at a font size of `pixelHeight` (ascent − descent),
  // kerning included, rounded up.
  int textWidth(std::string_view utf8, float pixelHeight) const;
  int ascent(float pixelHeight) const;      // pixels above the baseline, rounded up
  int lineHeight(float pixelHeight) const;  // baseline to baseline, rounded up

  // Draws `utf8` with its pen starting at x and its baseline at row `baseline`, blending `rgb`
  // over the pixels by glyph coverage; nothing outside [clipX0, clipX1) × [clipY0, clipY1) (and
  // the image) changes. Codepoints the font lacks draw as its missing-glyph box. Returns the
  // box of the pixels it changed (x0 >= x1 when none).
  struct Clip {
    int x0, y0, x1, y1;
  };
  Clip draw(Image8& image, std::string_view utf8, int x, int baseline, float pixelHeight,
            std::array<std::uint8_t, 3> rgb, Clip clip) const;

 private:
  struct Impl;
  std::shared_ptr<const Impl> impl_;
};

// Splits at spaces (U+0020; U+00A0 holds words together) into lines no wider than maxWidth
// pixels; a single word wider than that is a
// line by itself.
std::vector<std::string> wrapText(const Font& font, std::string_view utf8, float pixelHeight,
                                  int maxWidth);

// A panel of the picture: the box its pixels lie in ([x0, x1) × [y0, y1), picture pixels) and
// what its label says.
struct PanelLabel {
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  std::string text;
};

struct LabelStyle {
  float titlePixels = 16.0f;
  float labelPixels = 13.0f;
  float minLabelPixels = 10.0f;  // a label that does not fit its cell shrinks down to this
  int padding = 6;               // around the text in each band
  std::array<std::uint8_t, 3> band{32, 32, 36};  // the bands' background
  std::array<std::uint8_t, 3> text{236, 236, 236};
};

struct LabelledPicture {
  Image8 image;
  // Where row y of the picture lies in `image` (picture rows are copied whole, in order).
  std::vector<int> rowOf;
  // The box of the pixels each label's text changed (in `image`), one per panel with a label,
  // in the order given; and the title's.
  std::vector<Font::Clip> labelBoxes;
  Font::Clip titleBox{0, 0, 0, 0};
  std::string error;  // empty on success
};

// The title band on top (the title wrapped to the picture's width), then the picture; under
// each row of panels (panels whose vertical extents overlap) a band holding each panel's label,
// centred under the panel, on one line if it fits its cell (halfway to its neighbours in the
// row) at a size down to minLabelPixels, else wrapped at spaces (not at U+00A0). Bands
// are inserted between whole picture rows, just under the row's panels (at most padding rows
// down, never into the next row of panels). Panels without text get no band. Fails on a font
// not loaded or a panel box outside the picture.
LabelledPicture labelPicture(const Image8& picture, const Font& font, const std::string& title,
                             const std::vector<PanelLabel>& panels, const LabelStyle& style = {});

}  // namespace lightlab::image
