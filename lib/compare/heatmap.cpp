#include "compare/heatmap.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

namespace lightlab::compare {

void viridis(double t, float rgb[3]) {
  // matplotlib's viridis at t = 0, 1/8, …, 1 (approximation by linear interpolation).
  static constexpr float kPoints[9][3] = {
      {0.267004f, 0.004874f, 0.329415f}, {0.282327f, 0.140926f, 0.457517f},
      {0.229739f, 0.322361f, 0.545706f}, {0.172719f, 0.448791f, 0.557885f},
      {0.127568f, 0.566949f, 0.550556f}, {0.157851f, 0.683765f, 0.501686f},
      {0.369214f, 0.788888f, 0.382914f}, {0.678489f, 0.863742f, 0.189503f},
      {0.993248f, 0.906157f, 0.143936f}};
  t = std::isnan(t) ? 1.0 : std::clamp(t, 0.0, 1.0);
  const double s = t * 8.0;
  const int i = std::min(int(s), 7);
  const float f = float(s - i);
  for (int c = 0; c < 3; ++c) rgb[c] = kPoints[i][c] + (kPoints[i + 1][c] - kPoints[i][c]) * f;
}

namespace {
void put(image::Image8& img, int x, int y, float r, float g, float b) {
  auto* p = img.at(x, y);
  p[0] = std::uint8_t(std::lround(std::clamp(r, 0.0f, 1.0f) * 255.0f));
  p[1] = std::uint8_t(std::lround(std::clamp(g, 0.0f, 1.0f) * 255.0f));
  p[2] = std::uint8_t(std::lround(std::clamp(b, 0.0f, 1.0f) * 255.0f));
  p[3] = 255;
}
}  // namespace

image::Image8 heatmap(const image::Image& gl, const image::Image& reference,
                      const std::vector<PixelClass>& classes, double scaleMax) {
  image::Image8 out(gl.width, gl.height);
  for (int y = 0; y < gl.height; ++y)
    for (int x = 0; x < gl.width; ++x) {
      const PixelClass c = classes[std::size_t(y) * std::size_t(gl.width) + std::size_t(x)];
      if (c == PixelClass::Background) {
        put(out, x, y, 0, 0, 0);
        continue;
      }
      if (c == PixelClass::CoverageMismatch) {
        put(out, x, y, 1, 1, 1);
        continue;
      }
      double d = 0;
      for (int ch = 0; ch < 3; ++ch)
        d = std::max(d, std::fabs(double(gl.at(x, y)[ch]) - double(reference.at(x, y)[ch])));
      float rgb[3];
      viridis(scaleMax > 0 ? d / scaleMax : (d > 0 ? 1.0 : 0.0), rgb);
      put(out, x, y, rgb[0], rgb[1], rgb[2]);
    }
  return out;
}

image::Image8 classMask(int width, int height, const std::vector<PixelClass>& classes) {
  // Okabe–Ito: distinguishable with every common colour-vision deficiency.
  static constexpr float kColours[kPixelClassCount][3] = {
      {0, 0, 0}, {0.6f, 0.6f, 0.6f}, {0.0f, 0.447f, 0.698f}, {0.902f, 0.624f, 0.0f}, {1, 1, 1}};
  image::Image8 out(width, height);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      const auto* c =
          kColours[std::size_t(classes[std::size_t(y) * std::size_t(width) + std::size_t(x)])];
      put(out, x, y, c[0], c[1], c[2]);
    }
  return out;
}

std::string legendSvg(double scaleMax, const std::string& unit) {
  std::ostringstream s;
  s << "<svg xmlns='http://www.w3.org/2000/svg' width='300' height='44' role='img' "
       "aria-label='heatmap scale'><defs><linearGradient id='vir'>";
  for (int i = 0; i <= 8; ++i) {
    float rgb[3];
    viridis(i / 8.0, rgb);
    char buf[96];
    std::snprintf(buf, sizeof buf, "<stop offset='%d%%' stop-color='rgb(%d,%d,%d)'/>", i * 100 / 8,
                  int(rgb[0] * 255 + 0.5f), int(rgb[1] * 255 + 0.5f), int(rgb[2] * 255 + 0.5f));
    s << buf;
  }
  s << "</linearGradient></defs><rect x='10' y='4' width='280' height='14' fill='url(#vir)'/>";
  for (int i = 0; i <= 4; ++i) {
    char buf[160];
    std::snprintf(buf, sizeof buf,
                  "<line x1='%d' y1='18' x2='%d' y2='22' stroke='#333'/><text x='%d' y='34' "
                  "font-size='10' text-anchor='middle'>%.3g</text>",
                  10 + i * 70, 10 + i * 70, 10 + i * 70, scaleMax * i / 4.0);
    s << buf;
  }
  s << "<text x='150' y='43' font-size='9' text-anchor='middle'>|GL − reference| (" << unit
    << "); white: coverage mismatch</text></svg>";
  return s.str();
}

}  // namespace lightlab::compare
