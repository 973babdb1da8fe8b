#include "image/label.h"

#include <stb_truetype.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>
#include <numeric>

namespace lightlab::image {

struct Font::Impl {
  std::vector<unsigned char> data;
  stbtt_fontinfo info{};
  int ascent = 0, descent = 0, lineGap = 0;  // font units
};

namespace {

// UTF-8 to codepoints; a malformed sequence becomes U+FFFD and decoding goes on.
std::vector<int> decodeUtf8(std::string_view s) {
  std::vector<int> out;
  std::size_t i = 0;
  while (i < s.size()) {
    const auto b = static_cast<unsigned char>(s[i]);
    int len = b < 0x80 ? 1 : (b >> 5) == 0x6 ? 2 : (b >> 4) == 0xE ? 3 : (b >> 3) == 0x1E ? 4 : 0;
    if (len == 0 || i + std::size_t(len) > s.size()) {
      out.push_back(0xFFFD);
      ++i;
      continue;
    }
    int cp = len == 1 ? b : b & (0x7F >> len);
    bool ok = true;
    for (int k = 1; k < len; ++k) {
      const auto c = static_cast<unsigned char>(s[i + std::size_t(k)]);
      if ((c >> 6) != 0x2) ok = false;
      cp = (cp << 6) | (c & 0x3F);
    }
    out.push_back(ok ? cp : 0xFFFD);
    i += ok ? std::size_t(len) : 1;
  }
  return out;
}

std::uint8_t blend(std::uint8_t dst, std::uint8_t src, int coverage) {
  return static_cast<std::uint8_t>((int(dst) * (255 - coverage) + int(src) * coverage + 127) / 255);
}

}  // namespace

std::string Font::load(const std::string& path) {
  impl_.reset();
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    std::string why = std::strerror(errno);
    std::string error = "font " + path + ": cannot open (" + why + ")";
    if (path == kDefaultLabelFont) error += "; it comes with Debian's package fonts-dejavu-core";
    return error;
  }
  auto impl = std::make_shared<Impl>();
  impl->data.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  if (in.bad()) return "font " + path + ": read error";
  const int offset = impl->data.empty() ? -1 : stbtt_GetFontOffsetForIndex(impl->data.data(), 0);
  if (offset < 0 || !stbtt_InitFont(&impl->info, impl->data.data(), offset))
    return "font " + path + ": not a TrueType font stb_truetype can read";
  stbtt_GetFontVMetrics(&impl->info, &impl->ascent, &impl->descent, &impl->lineGap);
  impl_ = std::move(impl);
  return "";
}

int Font::textWidth(std::string_view utf8, float pixelHeight) const {
  if (!impl_) return 0;
  const stbtt_fontinfo* f = &impl_->info;
  const float scale = stbtt_ScaleForPixelHeight(f, pixelHeight);
  const std::vector<int> cps = decodeUtf8(utf8);
  float pen = 0;
  for (std::size_t i = 0; i < cps.size(); ++i) {
    int advance = 0, lsb = 0;
    stbtt_GetCodepointHMetrics(f, cps[i], &advance, &lsb);
    pen += float(advance) * scale;
    if (i + 1 < cps.size())
      pen += scale * float(stbtt_GetCodepointKernAdvance(f, cps[i], cps[i + 1]));
  }
  return int(std::ceil(pen));
}

int Font::ascent(float pixelHeight) const {
  if (!impl_) return 0;
  return int(
      std::ceil(float(impl_->ascent) * stbtt_ScaleForPixelHeight(&impl_->info, pixelHeight)));
}

int Font::lineHeight(float pixelHeight) const {
  if (!impl_) return 0;
  const float scale = stbtt_ScaleForPixelHeight(&impl_->info, pixelHeight);
  return int(std::ceil(float(impl_->ascent - impl_->descent + impl_->lineGap) * scale));
}

Font::Clip Font::draw(Image8& image, std::string_view utf8, int x, int baseline, float pixelHeight,
                      std::array<std::uint8_t, 3> rgb, Clip clip) const {
  Clip touched{image.width, image.height, 0, 0};
  if (!impl_) return touched;
  clip.x0 = std::max(clip.x0, 0);
  clip.y0 = std::max(clip.y0, 0);
  clip.x1 = std::min(clip.x1, image.width);
  clip.y1 = std::min(clip.y1, image.height);
  const stbtt_fontinfo* f = &impl_->info;
  const float scale = stbtt_ScaleForPixelHeight(f, pixelHeight);
  const std::vector<int> cps = decodeUtf8(utf8);
  float pen = float(x);
  std::vector<unsigned char> coverage;
  for (std::size_t i = 0; i < cps.size(); ++i) {
    const float origin = std::floor(pen);
    const float shift = pen - origin;
    int gx0 = 0, gy0 = 0, gx1 = 0, gy1 = 0;
    stbtt_GetCodepointBitmapBoxSubpixel(f, cps[i], scale, scale, shift, 0, &gx0, &gy0, &gx1, &gy1);
    const int w = gx1 - gx0, h = gy1 - gy0;
    if (w > 0 && h > 0) {
      coverage.assign(std::size_t(w) * std::size_t(h), 0);
      stbtt_MakeCodepointBitmapSubpixel(f, coverage.data(), w, h, w, scale, scale, shift, 0,
                                        cps[i]);
      for (int v = 0; v < h; ++v) {
        const int py = baseline + gy0 + v;
        if (py < clip.y0 || py >= clip.y1) continue;
        for (int u = 0; u < w; ++u) {
          const int px = int(origin) + gx0 + u;
          const int c = coverage[std::size_t(v) * std::size_t(w) + std::size_t(u)];
          if (px < clip.x0 || px >= clip.x1 || c == 0) continue;
          std::uint8_t* d = image.at(px, py);
          for (int k = 0; k < 3; ++k) d[k] = blend(d[k], rgb[std::size_t(k)], c);
          d[3] = 255;
          touched.x0 = std::min(touched.x0, px);
          touched.y0 = std::min(touched.y0, py);
          touched.x1 = std::max(touched.x1, px + 1);
          touched.y1 = std::max(touched.y1, py + 1);
        }
      }
    }
    int advance = 0, lsb = 0;
    stbtt_GetCodepointHMetrics(f, cps[i], &advance, &lsb);
    pen += float(advance) * scale;
    if (i + 1 < cps.size())
      pen += scale * float(stbtt_GetCodepointKernAdvance(f, cps[i], cps[i + 1]));
  }
  return touched;
}

namespace {
void grow(Font::Clip& box, const Font::Clip& more) {
  if (more.x0 >= more.x1) return;
  box.x0 = std::min(box.x0, more.x0);
  box.y0 = std::min(box.y0, more.y0);
  box.x1 = std::max(box.x1, more.x1);
  box.y1 = std::max(box.y1, more.y1);
}
}  // namespace

std::vector<std::string> wrapText(const Font& font, std::string_view utf8, float pixelHeight,
                                  int maxWidth) {
  std::vector<std::string> words;
  std::size_t start = 0;
  while (start <= utf8.size()) {
    const std::size_t end = std::min(utf8.find(' ', start), utf8.size());
    if (end > start) words.emplace_back(utf8.substr(start, end - start));
    start = end + 1;
  }
  std::vector<std::string> lines;
  for (const std::string& w : words) {
    if (!lines.empty() && font.textWidth(lines.back() + " " + w, pixelHeight) <= maxWidth)
      lines.back() += " " + w;
    else
      lines.push_back(w);
  }
  return lines;
}

LabelledPicture labelPicture(const Image8& picture, const Font& font, const std::string& title,
                             const std::vector<PanelLabel>& panels, const LabelStyle& style) {
  LabelledPicture out;
  if (!font.loaded()) {
    out.error = "labelling a picture: no font loaded";
    return out;
  }
  const int W = picture.width, H = picture.height;
  const int pad = style.padding;
  std::vector<std::size_t> labelled;  // panels with text, in the order given
  for (std::size_t i = 0; i < panels.size(); ++i) {
    const PanelLabel& p = panels[i];
    if (p.x0 < 0 || p.y0 < 0 || p.x1 > W || p.y1 > H || p.x0 >= p.x1 || p.y0 >= p.y1) {
      out.error = "labelling a picture: panel " + std::to_string(i) + " box [" +
                  std::to_string(p.x0) + ", " + std::to_string(p.x1) + ") × [" +
                  std::to_string(p.y0) + ", " + std::to_string(p.y1) + ") is not inside the " +
                  std::to_string(W) + " × " + std::to_string(H) + " picture";
      return out;
    }
    if (!p.text.empty()) labelled.push_back(i);
  }

  // The title band.
  const std::vector<std::string> titleLines =
      title.empty() ? std::vector<std::string>{}
                    : wrapText(font, title, style.titlePixels, std::max(W - 2 * pad, 1));
  const int titleLine = font.lineHeight(style.titlePixels);
  const int titleBand = titleLines.empty() ? 0 : 2 * pad + int(titleLines.size()) * titleLine;

  // Rows of panels: vertical extents that overlap, chained.
  std::vector<std::size_t> byTop = labelled;
  std::stable_sort(byTop.begin(), byTop.end(),
                   [&](std::size_t a, std::size_t b) { return panels[a].y0 < panels[b].y0; });
  struct Row {
    std::vector<std::size_t> panels;
    int top = 0, bottom = 0;  // [top, bottom)
    int cut = 0;              // the band goes in before picture row `cut`
    int band = 0;             // its height
  };
  std::vector<Row> rows;
  for (std::size_t i : byTop) {
    if (rows.empty() || panels[i].y0 >= rows.back().bottom)
      rows.push_back({{}, panels[i].y0, panels[i].y1, 0, 0});
    rows.back().panels.push_back(i);
    rows.back().bottom = std::max(rows.back().bottom, panels[i].y1);
  }

  // Each label's size and lines, in its cell.
  struct Placed {
    float pixels = 0;
    std::vector<std::string> lines;
    int cellX0 = 0, cellX1 = 0, centre = 0;
    std::size_t row = 0;
  };
  std::vector<Placed> placed(panels.size());
  for (std::size_t r = 0; r < rows.size(); ++r) {
    Row& row = rows[r];
    std::vector<std::size_t> byX = row.panels;
    std::stable_sort(byX.begin(), byX.end(), [&](std::size_t a, std::size_t b) {
      return panels[a].x0 + panels[a].x1 < panels[b].x0 + panels[b].x1;
    });
    for (std::size_t k = 0; k < byX.size(); ++k) {
      const PanelLabel& p = panels[byX[k]];
      Placed& pl = placed[byX[k]];
      pl.row = r;
      pl.centre = (p.x0 + p.x1) / 2;
      pl.cellX0 = k == 0 ? 0 : (panels[byX[k - 1]].x0 + panels[byX[k - 1]].x1 + p.x0 + p.x1) / 4;
      pl.cellX1 = k + 1 == byX.size()
                      ? W
                      : (panels[byX[k + 1]].x0 + panels[byX[k + 1]].x1 + p.x0 + p.x1) / 4;
    }
    // The outer cells as wide as their inner half: the row's labels get alike cells.
    if (byX.size() > 1) {
      Placed& first = placed[byX.front()];
      Placed& last = placed[byX.back()];
      first.cellX0 = std::max(0, 2 * first.centre - first.cellX1);
      last.cellX1 = std::min(W, 2 * last.centre - last.cellX0);
    }
    // One size for the row: the largest (from labelPixels down to minLabelPixels) at which
    // every label fits its cell on one line; else the largest at which each label's widest word
    // does, the labels wrapped at spaces.
    auto room = [&](std::size_t i) {
      return std::max(placed[i].cellX1 - placed[i].cellX0 - pad, 1);
    };
    auto widestWord = [&](std::size_t i, float px) {
      int widest = 0;
      for (const std::string& l : wrapText(font, panels[i].text, px, 1))
        widest = std::max(widest, font.textWidth(l, px));
      return widest;
    };
    float px = style.labelPixels;
    bool oneLine = false;
    for (float t = style.labelPixels; t >= style.minLabelPixels && !oneLine; t -= 1.0f) {
      oneLine = std::all_of(byX.begin(), byX.end(), [&](std::size_t i) {
        return font.textWidth(panels[i].text, t) <= room(i);
      });
      if (oneLine) px = t;
    }
    if (!oneLine) {
      px = style.minLabelPixels;
      for (float t = style.labelPixels; t >= style.minLabelPixels; t -= 1.0f)
        if (std::all_of(byX.begin(), byX.end(),
                        [&](std::size_t i) { return widestWord(i, t) <= room(i); })) {
          px = t;
          break;
        }
    }
    for (std::size_t i : byX) {
      Placed& pl = placed[i];
      pl.pixels = px;
      pl.lines = oneLine ? std::vector<std::string>{panels[i].text}
                         : wrapText(font, panels[i].text, px, room(i));
      row.band = std::max(row.band, 2 * pad + int(pl.lines.size()) * font.lineHeight(px));
    }
    const int nextTop = r + 1 < rows.size() ? rows[r + 1].top : H;
    row.cut = std::min(row.bottom + pad, nextTop);
  }

  // Compose: the picture's rows in order, bands between them.
  int height = titleBand + H;
  for (const Row& row : rows) height += row.band;
  out.image = Image8(W, height);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < W; ++x) {
      std::uint8_t* d = out.image.at(x, y);
      d[0] = style.band[0], d[1] = style.band[1], d[2] = style.band[2], d[3] = 255;
    }
  out.rowOf.resize(std::size_t(H));
  std::vector<int> bandTop(rows.size(), 0);
  int dst = titleBand;
  std::size_t next = 0;
  for (int y = 0; y < H; ++y) {
    while (next < rows.size() && rows[next].cut == y) {
      bandTop[next] = dst;
      dst += rows[next].band;
      ++next;
    }
    out.rowOf[std::size_t(y)] = dst;
    std::memcpy(out.image.at(0, dst), picture.at(0, y), std::size_t(W) * 4);
    ++dst;
  }
  while (next < rows.size()) {
    bandTop[next] = dst;
    dst += rows[next].band;
    ++next;
  }

  // The title, left-aligned.
  out.titleBox = {W, height, 0, 0};
  for (std::size_t i = 0; i < titleLines.size(); ++i) {
    const int baseline = pad + int(i) * titleLine + font.ascent(style.titlePixels);
    grow(out.titleBox, font.draw(out.image, titleLines[i], pad, baseline, style.titlePixels,
                                 style.text, {0, 0, W, titleBand}));
  }

  // The labels, each line centred under its panel and kept inside its cell.
  for (std::size_t i : labelled) {
    const Placed& pl = placed[i];
    const int top = bandTop[pl.row] + pad;
    const int line = font.lineHeight(pl.pixels);
    const Font::Clip cell{pl.cellX0, bandTop[pl.row], pl.cellX1,
                          bandTop[pl.row] + rows[pl.row].band};
    Font::Clip box{W, height, 0, 0};
    for (std::size_t k = 0; k < pl.lines.size(); ++k) {
      const int w = font.textWidth(pl.lines[k], pl.pixels);
      int x = pl.centre - w / 2;
      x = std::min(x, pl.cellX1 - pad / 2 - w);
      x = std::max(x, pl.cellX0 + pad / 2);
      grow(box, font.draw(out.image, pl.lines[k], x, top + int(k) * line + font.ascent(pl.pixels),
                          pl.pixels, style.text, cell));
    }
    out.labelBoxes.push_back(box);
  }
  return out;
}

}  // namespace lightlab::image
