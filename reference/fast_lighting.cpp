#include "reference/fast_lighting.h"

#include <algorithm>
#include <memory>

namespace lightlab::reference {

fast::BatchEquation batchEquation(const Lighting<float>& lighting) {
  const scene::LightingKey& key = lighting.key();
  fast::BatchEquation e;
  e.count = static_cast<int>(lighting.lightCount());
  e.specular = key.specular;
  e.localViewer = key.localViewer && key.specular;  // as Lighting picks its kernels
  e.separateSpecular = key.separateSpecular;
  e.twoSide = key.twoSide;
  auto copy3 = [](float* to, const glm::vec3& v) {
    to[0] = v.x;
    to[1] = v.y;
    to[2] = v.z;
  };
  for (int s = 0; s < 2; ++s) {
    const CompiledSide<float>& side = lighting.compiledSide(s);
    copy3(e.sides[s].sceneColor, side.sceneColor);
    e.sides[s].alpha = side.alpha;
    e.sides[s].shininess = side.shininess;
  }
  for (int i = 0; i < e.count; ++i) {
    const CompiledLight<float>& c = lighting.compiledLight(std::size_t(i));
    fast::BatchLight& l = e.lights[i];
    l.kind = static_cast<int>(c.kind);
    copy3(l.position, c.position);
    copy3(l.direction, c.direction);
    copy3(l.halfInfinite, c.halfInfinite);
    copy3(l.spotDirection, c.spotDirection);
    copy3(l.k, c.k);
    l.cosCutoff = c.cosCutoff;
    l.spotExponent = c.spotExponent;
    l.directionalSpot = c.directionalSpot;
    for (int s = 0; s < 2; ++s) {
      copy3(l.side[s].ambient, c.side[std::size_t(s)].ambient);
      copy3(l.side[s].diffuse, c.side[std::size_t(s)].diffuse);
      copy3(l.side[s].specular, c.side[std::size_t(s)].specular);
    }
  }
  return e;
}

BatchLighting::BatchLighting(const Lighting<float>& lighting, bool vectorize)
    : equation_(batchEquation(lighting)) {
  const fast::Kernels<float> k = fast::kernels<float>(vectorize);
  light_ = k.light;
  vectorized_ = k.vectorized;
}

void BatchLighting::shade(const float* px, const float* py, const float* pz, const float* pw,
                          const float* nx, const float* ny, const float* nz, std::size_t n,
                          bool backFace, float* out, int stride) const {
  auto block = std::make_unique<fast::EyeBlock<float>>();
  for (std::size_t b = 0; b < n; b += fast::kBlock) {
    const int count = static_cast<int>(std::min<std::size_t>(fast::kBlock, n - b));
    fast::EyeBlock<float>& e = *block;
    std::fill_n(e.px, fast::kBlock, 0.0f);
    std::copy_n(px + b, count, e.px);
    std::copy_n(py + b, count, e.py);
    std::copy_n(pz + b, count, e.pz);
    std::copy_n(pw + b, count, e.pw);
    std::copy_n(nx + b, count, e.nx);
    std::copy_n(ny + b, count, e.ny);
    std::copy_n(nz + b, count, e.nz);
    e.count = count;
    light_(equation_, e, backFace, out + b * std::size_t(stride), stride);
  }
}

}  // namespace lightlab::reference
