#include "reference/renderer.h"

#include "reference/clip.h"
#include "reference/fast_render.h"
#include "reference/lighting.h"
#include "reference/transform.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <thread>
#include <utility>

namespace lightlab::reference {

namespace {

// What a vertex carries through clipping and interpolation, in T.
template <class T>
struct Attributes {
  std::array<ShadedColor<T>, 2> color{};  // front, back (two-sided lighting)
  glm::vec<3, T> eyePosition{T(0)};       // Phong and keepSurface
  glm::vec<3, T> eyeNormal{T(0)};
};

// draw_pipe_clip.c interp_attr: out + t·(in − out) per component (in T).
template <class T>
Attributes<T> lerpAttributes(const Attributes<T>& out, const Attributes<T>& in, float t) {
  const T s(t);
  auto mix = [s](const auto& a, const auto& b) { return a + s * (b - a); };
  Attributes<T> r;
  for (int side = 0; side < 2; ++side) {
    r.color[side].primary = mix(out.color[side].primary, in.color[side].primary);
    r.color[side].secondary = mix(out.color[side].secondary, in.color[side].secondary);
  }
  r.eyePosition = mix(out.eyePosition, in.eyePosition);
  r.eyeNormal = mix(out.eyeNormal, in.eyeNormal);
  return r;
}

// A perspective-correct interpolant (lp_state_setup.c apply_perspective_corr, lp_bld_interp.c):
// the plane of a·(1/w), divided at the pixel by the plane of 1/w.
template <class T, int N>
struct PerspectivePlanes {
  std::array<Plane<T>, N> planes;

  template <class Get>
  void build(const PlaneSetup<T>& s, const std::array<const Attributes<T>*, 3>& a,
             const std::array<T, 3>& invW, Get&& get, int count) {
    for (int k = 0; k < count && k < N; ++k) {
      planes[k] =
          makePlane(s, get(*a[0], k) * invW[0], get(*a[1], k) * invW[1], get(*a[2], k) * invW[2]);
    }
  }
  T at(int k, int px, int py, T oneOverW) const { return planes[k].at(px, py) * oneOverW; }
};

template <class T>
glm::vec<4, T> fragmentColor(const ShadedColor<T>& c, bool separateSpecular) {
  // The fixed-function fragment program: primary, plus the secondary colour's rgb with
  // GL_SEPARATE_SPECULAR_COLOR (§3.9); no clamp for a float buffer.
  if (!separateSpecular) return c.primary;
  return glm::vec<4, T>(c.primary.x + c.secondary.x, c.primary.y + c.secondary.y,
                        c.primary.z + c.secondary.z, c.primary.w);
}

// Rows [begin, end) of llvmpipe's buffer: each thread owns a band, and draws every triangle
// in order into it, so the result does not depend on the number of threads.
struct Band {
  int begin = 0, end = 0;
};

template <class T>
class Rasterizer {
 public:
  Rasterizer(const scene::Scene& scene, const scene::PreparedScene& prepared,
             const RenderOptions& options, RenderOutput<T>& out)
      : options_(options), out_(out) {
    shade_ = options.shade.value_or(scene.render.shade);
    twoSide_ = scene.model.twoSide;
    separate_ = scene.model.colorControl == scene::ColorControl::SeparateSpecular;
    keepSurface_ = shade_ == scene::Shade::Phong || options.keepSurface;
    viewport_ = makeViewport(prepared.width, prepared.height, options.yDown);
  }

  bool phong() const { return shade_ == scene::Shade::Phong; }
  bool twoSide() const { return twoSide_; }
  bool separateSpecular() const { return separate_; }
  const Viewport& viewport() const { return viewport_; }

  // One triangle as llvmpipe's setup receives it (after clipping), `provoking` the original
  // triangle's last vertex (flat shading); only the pixels of `band` are written. Returns the
  // number of fragments that passed the depth test.
  std::size_t triangle(const PolygonVertex<Attributes<T>>& p0,
                       const PolygonVertex<Attributes<T>>& p1,
                       const PolygonVertex<Attributes<T>>& p2, const Attributes<T>& provoking,
                       std::int32_t object, std::int32_t meshTriangle, Band band) {
    const std::optional<SetupTriangle> setup = setupTriangle(
        p0.window, p1.window, p2.window, options_.yDown, options_.yDown, options_.cull);
    if (!setup) return 0;
    EdgeFunctions edges = setup->edges;
    edges.box.y0 = std::max(edges.box.y0, band.begin);
    edges.box.y1 = std::min(edges.box.y1, band.end - 1);
    if (edges.box.empty()) return 0;
    const std::array<const PolygonVertex<Attributes<T>>*, 3> input{&p0, &p1, &p2};
    std::array<const PolygonVertex<Attributes<T>>*, 3> v;
    for (int i = 0; i < 3; ++i) v[i] = input[setup->order[i]];
    const bool front = setup->frontFacing;
    const int side = twoSide_ && !front ? 1 : 0;  // lp_twoside: the back colour when facing back

    // Depth: float, as llvmpipe (position slot of the setup, linear in window space).
    const PlaneSetup<float> geometry =
        makePlaneSetup<float>(v[0]->window, v[1]->window, v[2]->window);
    const Plane<float> zPlane = makePlane(geometry, v[0]->window.z, v[1]->window.z, v[2]->window.z);

    // Attributes: in T, from the same float positions.
    const PlaneSetup<T> s = makePlaneSetup<T>(v[0]->window, v[1]->window, v[2]->window);
    const std::array<T, 3> invW{T(v[0]->window.invW), T(v[1]->window.invW), T(v[2]->window.invW)};
    const Plane<T> wPlane = makePlane(s, invW[0], invW[1], invW[2]);
    const std::array<const Attributes<T>*, 3> a{&v[0]->attributes, &v[1]->attributes,
                                                &v[2]->attributes};
    const bool flat = shade_ == scene::Shade::Flat;
    const bool interpolateColor = shade_ == scene::Shade::Smooth;
    const int colorPlanes = separate_ ? 8 : 4;  // the secondary colour only where it is added
    PerspectivePlanes<T, 8> color;
    if (interpolateColor) {
      color.build(
          s, a, invW,
          [side](const Attributes<T>& x, int k) {
            return k < 4 ? x.color[side].primary[k] : x.color[side].secondary[k - 4];
          },
          colorPlanes);
    }
    PerspectivePlanes<T, 6> surface;
    if (keepSurface_) {
      surface.build(
          s, a, invW,
          [](const Attributes<T>& x, int k) {
            return k < 3 ? x.eyePosition[k] : x.eyeNormal[k - 3];
          },
          6);
    }
    const glm::vec<4, T> flatColor = fragmentColor(provoking.color[side], separate_);

    const int width = out_.width, height = out_.height;
    std::size_t fragments = 0;
    forEachCoveredPixel(edges, width, height, [&](int px, int py) {
      const std::uint32_t z = depthToUnorm24(zPlane.at(px, py));
      const std::size_t i = out_.index(px, options_.yDown ? py : height - 1 - py);
      if (options_.depthTest) {
        if (!(z < out_.depth[i])) return;  // GL_LESS
        out_.depth[i] = z;
      }
      ++fragments;
      out_.object[i] = object;
      out_.triangle[i] = meshTriangle;
      out_.frontFacing[i] = front ? 1 : 0;
      T oneOverW = T(1);
      if (interpolateColor || keepSurface_) oneOverW = T(1) / wPlane.at(px, py);
      if (flat) {
        out_.colorT[i] = flatColor;
      } else if (interpolateColor) {
        ShadedColor<T> c;
        for (int k = 0; k < 4; ++k) c.primary[k] = color.at(k, px, py, oneOverW);
        if (separate_) {
          for (int k = 0; k < 4; ++k) c.secondary[k] = color.at(k + 4, px, py, oneOverW);
        }
        out_.colorT[i] = fragmentColor(c, separate_);
      }
      if (keepSurface_) {
        glm::vec<3, T> position, normal;
        for (int k = 0; k < 3; ++k) {
          position[k] = surface.at(k, px, py, oneOverW);
          normal[k] = surface.at(k + 3, px, py, oneOverW);
        }
        out_.eyePosition[i] = position;
        out_.eyeNormal[i] = normalizeVector(normal);  // Phong: the interpolated normal, unit
      }
    });
    return fragments;
  }

 private:
  const RenderOptions& options_;
  RenderOutput<T>& out_;
  scene::Shade shade_ = scene::Shade::Smooth;
  bool twoSide_ = false, separate_ = false, keepSurface_ = false;
  Viewport viewport_;
};

// Runs f(part, begin, end) over [0, count) split into `parts` contiguous ranges, one thread
// each (the calling thread takes the first).
template <class F>
void parallelFor(int parts, std::size_t count, F&& f) {
  parts = std::max(1, std::min<int>(parts, int(std::max<std::size_t>(count, 1))));
  auto range = [&](int k) {
    return std::pair<std::size_t, std::size_t>(count * std::size_t(k) / std::size_t(parts),
                                               count * std::size_t(k + 1) / std::size_t(parts));
  };
  std::vector<std::thread> threads;
  for (int k = 1; k < parts; ++k) {
    threads.emplace_back([&, k] {
      const auto [b, e] = range(k);
      f(k, b, e);
    });
  }
  const auto [b, e] = range(0);
  f(0, b, e);
  for (std::thread& t : threads) t.join();
}

}  // namespace

template <class T>
std::uint8_t toUnorm8(T x) {
  // llvmpipe's float → unorm8 store: clamp, multiply by 255 (rounded), cvtps2dq (ties to
  // even), saturating pack. NaN and −0 become 0.
  const T clamped = x > T(0) ? (x < T(1) ? x : T(1)) : T(0);
  const T scaled = clamped * T(255);
  return static_cast<std::uint8_t>(std::nearbyint(scaled));
}

namespace {

// Frees the buffers the caller did not ask for (the scalar path needs them all while it draws).
template <class T>
void dropUnwanted(const RenderBuffers& b, RenderOutput<T>& out) {
  auto drop = [](auto& v, bool wanted) {
    if (!wanted) std::decay_t<decltype(v)>().swap(v);
  };
  drop(out.colorT, b.colorT);
  drop(out.object, b.object);
  drop(out.triangle, b.triangle);
  drop(out.frontFacing, b.frontFacing);
  drop(out.depth, b.depth);
  drop(out.eyePosition, b.surface);
  drop(out.eyeNormal, b.surface);
}

// The scalar path (RenderPath::Scalar).
template <class T>
RenderOutput<T> renderScalar(const scene::Scene& scene, const scene::PreparedScene& prepared,
                             const RenderOptions& options, const ShaderFactory<T>& shaders) {
  RenderOutput<T> out;
  out.width = prepared.width;
  out.height = prepared.height;
  const std::size_t pixels = std::size_t(out.width) * std::size_t(out.height);
  const glm::vec4& bg = scene.image.background;
  out.colorT.assign(pixels, glm::vec<4, T>(T(bg.x), T(bg.y), T(bg.z), T(bg.w)));
  out.object.assign(pixels, kNoObject);
  out.triangle.assign(pixels, -1);
  out.frontFacing.assign(pixels, 0);
  out.depth.assign(pixels, kDepthClear);

  Rasterizer<T> raster(scene, prepared, options, out);
  const bool keepSurface = raster.phong() || options.keepSurface;
  if (keepSurface) {
    out.eyePosition.assign(pixels, glm::vec<3, T>(T(0)));
    out.eyeNormal.assign(pixels, glm::vec<3, T>(T(0)));
  }
  const int threads =
      options.threads > 0 ? options.threads : std::max(1, int(std::thread::hardware_concurrency()));

  std::vector<PointShader<T>> objectShaders;
  objectShaders.reserve(prepared.objects.size());
  for (std::size_t o = 0; o < prepared.objects.size(); ++o) objectShaders.push_back(shaders(o));

  using Vertex = PolygonVertex<Attributes<T>>;
  std::vector<Vertex> vertices;
  std::vector<unsigned> masks;
  std::vector<std::size_t> bandFragments(std::size_t(threads), 0);
  for (std::size_t o = 0; o < prepared.objects.size() && o < scene.objects.size(); ++o) {
    const scene::PreparedObject& object = prepared.objects[o];
    if (!object.mesh) continue;
    const scene::Mesh& mesh = *object.mesh;
    const glm::mat4& eyeFromObject = object.eyeFromObject;
    const glm::mat4 clipFromObject = mesaMultiply(prepared.clipFromEye, eyeFromObject);
    const NormalTransform<T> normals =
        makeNormalTransform<T>(eyeFromObject, scene.render.normalize);
    const PointShader<T>& shader = objectShaders[o];

    // Vertices: each transformed and lit once (GL lights each index of glDrawElements alike).
    vertices.assign(mesh.positions.size(), Vertex{});
    masks.assign(mesh.positions.size(), 0u);
    parallelFor(threads, mesh.positions.size(), [&](int, std::size_t begin, std::size_t end) {
      for (std::size_t i = begin; i < end; ++i) {
        Vertex& v = vertices[i];
        v.clip = clipPosition(clipFromObject, mesh.positions[i]);
        v.window = toWindow(v.clip, raster.viewport());
        masks[i] = clipMask(v.clip);
        const glm::vec<4, T> eye = eyePosition<T>(eyeFromObject, mesh.positions[i]);
        const glm::vec<3, T> normal = eyeNormal(normals, mesh.normals[i]);
        v.attributes.eyePosition = glm::vec<3, T>(eye);
        v.attributes.eyeNormal = normal;
        if (!raster.phong()) {
          v.attributes.color[0] = shader(eye, normal, false);
          if (raster.twoSide()) v.attributes.color[1] = shader(eye, normal, true);
        }
      }
    });

    // Triangles, in order, each thread on its band of rows.
    const auto lerp = [](const Attributes<T>& a, const Attributes<T>& b, float t) {
      return lerpAttributes(a, b, t);
    };
    parallelFor(
        threads, std::size_t(out.height), [&](int part, std::size_t begin, std::size_t end) {
          const Band band{int(begin), int(end)};
          std::size_t fragments = 0;
          for (std::size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
            const std::uint32_t i0 = mesh.indices[t], i1 = mesh.indices[t + 1],
                                i2 = mesh.indices[t + 2];
            const auto triangleIndex = static_cast<std::int32_t>(t / 3);
            const auto objectIndex = static_cast<std::int32_t>(o);
            const unsigned any = masks[i0] | masks[i1] | masks[i2];
            if (any == 0) {
              fragments +=
                  raster.triangle(vertices[i0], vertices[i1], vertices[i2], vertices[i2].attributes,
                                  objectIndex, triangleIndex, band);
              continue;
            }
            if ((masks[i0] & masks[i1] & masks[i2]) != 0) continue;  // outside one plane entirely
            const std::vector<Vertex> polygon = clipTriangle(
                vertices[i0], vertices[i1], vertices[i2], any, raster.viewport(), lerp);
            // emit_poly: (p[i−1], p[i], p[0]); copy_flat gives p[0] the provoking vertex's colours.
            for (std::size_t k = 2; k < polygon.size(); ++k) {
              fragments +=
                  raster.triangle(polygon[k - 1], polygon[k], polygon[0], vertices[i2].attributes,
                                  objectIndex, triangleIndex, band);
            }
          }
          bandFragments[std::size_t(part)] += fragments;
        });
  }
  for (std::size_t f : bandFragments) out.fragments += f;

  if (raster.phong()) {
    // Deferred: each visible pixel is lit once at its interpolated position and unit normal
    // (the depth test does not depend on colour, so this equals lighting every fragment).
    parallelFor(threads, pixels, [&](int, std::size_t begin, std::size_t end) {
      for (std::size_t i = begin; i < end; ++i) {
        if (out.object[i] == kNoObject) continue;
        const bool back = raster.twoSide() && out.frontFacing[i] == 0;
        const glm::vec<4, T> eye(out.eyePosition[i], T(1));  // affine modelview: w = 1
        const ShadedColor<T> c =
            objectShaders[std::size_t(out.object[i])](eye, out.eyeNormal[i], back);
        out.colorT[i] = fragmentColor(c, raster.separateSpecular());
      }
    });
  }

  out.color = image::Image(out.width, out.height);
  if (options.rgba8) out.color8 = image::Image8(out.width, out.height);
  for (std::size_t i = 0; i < pixels; ++i) {
    for (int k = 0; k < 4; ++k) {
      if (options.rgba8) {
        const std::uint8_t q = toUnorm8(out.colorT[i][k]);
        out.color8.pixels[i * 4 + std::size_t(k)] = q;
        out.color.pixels[i * 4 + std::size_t(k)] = static_cast<float>(q) / 255.0f;
      } else {
        out.color.pixels[i * 4 + std::size_t(k)] = static_cast<float>(out.colorT[i][k]);
      }
    }
  }
  dropUnwanted(options.buffers, out);
  return out;
}

// GL's equation, built once per object (the light × material products, the CPU constants).
template <class T>
std::string buildLighting(const scene::Scene& scene, const scene::PreparedScene& prepared,
                          std::vector<std::shared_ptr<const Lighting<T>>>& lighting) {
  lighting.clear();
  lighting.reserve(prepared.objects.size());
  try {
    for (std::size_t o = 0; o < prepared.objects.size() && o < scene.objects.size(); ++o)
      lighting.push_back(std::make_shared<const Lighting<T>>(makeSetup<T>(scene, prepared, o)));
  } catch (const std::exception& e) {
    return std::string("the lighting refused the scene: ") + e.what();
  }
  return {};
}

template <class T>
ShaderFactory<T> shadersOf(const std::vector<std::shared_ptr<const Lighting<T>>>& lighting) {
  return [&lighting](std::size_t o) -> PointShader<T> {
    std::shared_ptr<const Lighting<T>> l = lighting.at(o);
    return [l](const glm::vec<4, T>& p, const glm::vec<3, T>& n, bool back) {
      const LitColor<T> c = l->shade(p, n, back);
      return ShadedColor<T>{c.primary, c.secondary};
    };
  };
}

}  // namespace

template <class T>
void renderWithInto(const scene::Scene& scene, const scene::PreparedScene& prepared,
                    const RenderOptions& options, const ShaderFactory<T>& shaders,
                    RenderOutput<T>& out) {
  if (options.path == RenderPath::Scalar) {
    out = renderScalar<T>(scene, prepared, options, shaders);
    return;
  }
  FastLighting<T> lighting;
  lighting.shaders = &shaders;
  renderFastInto<T>(scene, prepared, options, lighting, out);
}

template <class T>
RenderOutput<T> renderWith(const scene::Scene& scene, const scene::PreparedScene& prepared,
                           const RenderOptions& options, const ShaderFactory<T>& shaders) {
  RenderOutput<T> out;
  renderWithInto<T>(scene, prepared, options, shaders, out);
  return out;
}

template <class T>
void renderInto(const scene::Scene& scene, const scene::PreparedScene& prepared,
                const RenderOptions& options, RenderOutput<T>& out) {
  std::vector<std::shared_ptr<const Lighting<T>>> lighting;
  if (std::string error = buildLighting<T>(scene, prepared, lighting); !error.empty()) {
    out = RenderOutput<T>();
    out.error = std::move(error);
    return;
  }
  if (options.path == RenderPath::Scalar) {
    out = renderScalar<T>(scene, prepared, options, shadersOf<T>(lighting));
    return;
  }
  FastLighting<T> fast;
  fast.equations = &lighting;
  renderFastInto<T>(scene, prepared, options, fast, out);
}

template <class T>
RenderOutput<T> render(const scene::Scene& scene, const scene::PreparedScene& prepared,
                       const RenderOptions& options) {
  RenderOutput<T> out;
  renderInto<T>(scene, prepared, options, out);
  return out;
}

template RenderOutput<float> render<float>(const scene::Scene&, const scene::PreparedScene&,
                                           const RenderOptions&);
template RenderOutput<double> render<double>(const scene::Scene&, const scene::PreparedScene&,
                                             const RenderOptions&);
template RenderOutput<long double> render<long double>(const scene::Scene&,
                                                       const scene::PreparedScene&,
                                                       const RenderOptions&);

#define LIGHTLAB_INSTANTIATE(T)                                                              \
  template std::uint8_t toUnorm8<T>(T);                                                      \
  template RenderOutput<T> renderWith<T>(const scene::Scene&, const scene::PreparedScene&,   \
                                         const RenderOptions&, const ShaderFactory<T>&);     \
  template void renderInto<T>(const scene::Scene&, const scene::PreparedScene&,              \
                              const RenderOptions&, RenderOutput<T>&);                       \
  template void renderWithInto<T>(const scene::Scene&, const scene::PreparedScene&,          \
                                  const RenderOptions&, const ShaderFactory<T>&, RenderOutput<T>&);
LIGHTLAB_INSTANTIATE(float)
LIGHTLAB_INSTANTIATE(double)
LIGHTLAB_INSTANTIATE(long double)
#undef LIGHTLAB_INSTANTIATE

}  // namespace lightlab::reference
