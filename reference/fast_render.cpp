#include "reference/fast_render.h"

#include "reference/clip.h"
#include "reference/fast_kernels.h"
#include "reference/fast_lighting.h"
#include "reference/transform.h"

#include <glm/gtc/type_ptr.hpp>

#include <algorithm>
#include <array>
#include <atomic>
#include <barrier>
#include <cstring>
#include <thread>
#include <type_traits>

namespace lightlab::reference {

namespace fast {

bool cpuHasVectorKernels() {
  __builtin_cpu_init();
  return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
}

template <class T>
Kernels<T> kernels(bool vectorize) {
  if (vectorize && cpuHasVectorKernels()) return avx2::kernels<T>();
  return generic::kernels<T>();
}

template Kernels<float> kernels<float>(bool);
template Kernels<double> kernels<double>(bool);
template Kernels<long double> kernels<long double>(bool);

}  // namespace fast

namespace {

using fast::kBlock;
using fast::kTileSize;
using fast::WindowPoint;

constexpr std::size_t kChunkTriangles = 8192;  // triangles binned by one work item
constexpr std::uint32_t kClippedBit = 0x80000000u;

// A vertex the clipper made (or an original one of a clipped triangle): what the tile needs.
template <class T>
struct ClipAttributes {
  T colour[16];  // side 0 then side 1, as the vertex arrays hold them
  T surface[6];
};

// draw_pipe_clip.c interp_attr: out + t·(in − out) per component, t rounded to T (as
// lerpAttributes in renderer.cpp).
template <class T>
ClipAttributes<T> lerp(const ClipAttributes<T>& out, const ClipAttributes<T>& in, float t) {
  const T s(t);
  ClipAttributes<T> r;
  for (int k = 0; k < 16; ++k) r.colour[k] = out.colour[k] + s * (in.colour[k] - out.colour[k]);
  for (int k = 0; k < 6; ++k) r.surface[k] = out.surface[k] + s * (in.surface[k] - out.surface[k]);
  return r;
}

template <class T>
struct ClippedTriangle {
  WindowPoint window[3];
  ClipAttributes<T> attributes[3];
  std::size_t provoking;  // global index of the mesh triangle's last vertex (flat colour)
  std::int32_t object, meshTriangle;
};

struct BinEntry {
  std::uint32_t index;  // mesh triangle of `object`, or (kClippedBit |) the chunk's clipped one
  std::uint32_t object;
  // A mesh triangle's vertices (global indices into the vertex arrays), so that the tile reads
  // them without going through the object and its index buffer: that chain of dependent loads
  // stood before every triangle's set-up.
  std::uint32_t vertex[3];
};

// One chunk of consecutive triangles, binned: the entries of tile t are
// entries[offsets[t] … offsets[t + 1]), in submission order.
template <class T>
struct Chunk {
  std::size_t firstObject = 0, firstTriangle = 0;  // where it starts
  std::size_t triangles = 0;                       // how many it has
  std::vector<std::uint32_t> offsets;
  std::vector<BinEntry> entries;
  std::vector<ClippedTriangle<T>> clipped;
};

template <class T>
struct ObjectData {
  const scene::Mesh* mesh = nullptr;
  std::size_t vertexBase = 0;
  glm::mat4 clipFromObject{1.0f}, eyeFromObject{1.0f};
  NormalTransform<T> normals;
  fast::VertexStage<float> stage{};  // T = float
  fast::BatchEquation equation;      // GL's equation, T = float
  const Lighting<T>* lighting = nullptr;
  PointShader<T> shader;
};

// What one thread keeps between tiles and frames.
template <class T>
struct ThreadSpace {
  fast::Tile<T> tile;
  std::vector<T> surface;  // the tile's, kTilePixels · 6 (keepSurface)
  fast::EyeBlock<T> eye;
  struct Binned {
    BinEntry entry;
    int tx0, ty0, tx1, ty1;
  };
  std::vector<Binned> binned;
  std::vector<std::uint32_t> fill;
};

}  // namespace

template <class T>
struct FastScratch {
  std::vector<ObjectData<T>> objects;
  std::vector<std::array<std::size_t, 3>> vertexWork;  // object, begin, end
  std::vector<Chunk<T>> chunks;
  std::size_t chunkCount = 0;
  std::vector<WindowPoint> window;
  std::vector<T> colour;   // per vertex: colourStride values (side 0, then side 1)
  std::vector<T> surface;  // per vertex: eye position, eye normal (keepSurface)
  std::vector<std::unique_ptr<ThreadSpace<T>>> threads;
  int surfaceThreads = 0;  // how many of them have their surface buffer
};

namespace {

// Runs f(thread) on `threads` threads (the calling one is thread 0).
template <class F>
void onThreads(int threads, F&& f) {
  std::vector<std::thread> pool;
  pool.reserve(std::size_t(threads > 1 ? threads - 1 : 0));
  for (int k = 1; k < threads; ++k) pool.emplace_back([&f, k] { f(k); });
  f(0);
  for (std::thread& t : pool) t.join();
}

// The items [0, n) of one stage, shared by `threads` threads. Each thread starts on its own
// contiguous share (the vertices a thread transforms are then mostly the ones it bins, in its
// own cache), and a thread whose share is done takes the others' remaining items one at a time,
// so a thread the system delays does not hold the frame back. Which thread draws an item never
// changes the result (every item writes its own outputs).
class ItemQueue {
 public:
  ItemQueue(int threads, std::size_t n) : shares_(std::size_t(std::max(threads, 1))) {
    const std::size_t t = shares_.size();
    for (std::size_t k = 0; k < t; ++k) {
      shares_[k].next = n * k / t;
      shares_[k].end = n * (k + 1) / t;
    }
  }
  // f(item) for every item this thread gets.
  template <class F>
  void run(int thread, F&& f) {
    const std::size_t t = shares_.size();
    for (std::size_t j = 0; j < t; ++j) {
      Share& share = shares_[(std::size_t(thread) + j) % t];
      for (std::size_t i; (i = share.next.fetch_add(1, std::memory_order_relaxed)) < share.end;)
        f(i);
    }
  }

 private:
  struct alignas(64) Share {
    std::atomic<std::size_t> next{0};
    std::size_t end = 0;
  };
  std::vector<Share> shares_;
};

// Resizes a buffer that every pixel will be written into (no clearing needed), or frees it.
template <class V>
void keep(V& v, bool wanted, std::size_t n) {
  if (wanted) {
    v.resize(n);
  } else {
    V().swap(v);
  }
}

template <class T>
class FastRenderer {
 public:
  FastRenderer(const scene::Scene& scene, const scene::PreparedScene& prepared,
               const RenderOptions& options, const FastLighting<T>& lighting, RenderOutput<T>& out)
      : scene_(scene),
        prepared_(prepared),
        options_(options),
        lighting_(lighting),
        out_(out),
        kernels_(fast::kernels<T>(options.vectorKernels)) {
    if (!out.scratch.state) out.scratch.state = std::make_shared<FastScratch<T>>();
    s_ = out.scratch.state.get();
  }

  void run() {
    setUp();
    FastScratch<T>& s = *s_;
    const std::size_t vertexItems = s.vertexWork.size();
    const std::size_t chunks = s.chunkCount;
    const std::size_t tiles = std::size_t(tilesX_) * std::size_t(tilesY_);
    // The three stages on the same threads, a barrier between them: starting and joining a
    // thread costs ~66 µs here (2-vCPU VM, measured), paid once a frame instead of once a stage.
    // No more threads than the largest stage has items (a tiny frame stays on one thread).
    const int workers = int(std::min<std::size_t>(
        std::size_t(threads_), std::max({vertexItems, chunks, tiles, std::size_t(1)})));
    ItemQueue vertexQueue(workers, vertexItems), chunkQueue(workers, chunks),
        tileQueue(workers, tiles);
    std::vector<std::size_t> fragments(std::size_t(workers), 0);
    std::barrier stageDone(workers);
    onThreads(workers, [&](int thread) {
      ThreadSpace<T>& space = *s.threads[std::size_t(thread)];
      // 1. Vertices.
      vertexQueue.run(thread, [&](std::size_t i) { vertices(s.vertexWork[i], space.eye); });
      stageDone.arrive_and_wait();
      // 2. Triangles into tiles.
      chunkQueue.run(thread, [&](std::size_t i) { bin(s.chunks[i], space); });
      stageDone.arrive_and_wait();
      // 3. Tiles.
      tileQueue.run(thread,
                    [&](std::size_t i) { fragments[std::size_t(thread)] += drawTile(i, space); });
    });
    out_.fragments = 0;
    for (std::size_t f : fragments) out_.fragments += f;
  }

 private:
  void setUp() {
    FastScratch<T>& s = *s_;
    const int width = prepared_.width, height = prepared_.height;
    out_.width = width;
    out_.height = height;
    out_.error.clear();
    shade_ = options_.shade.value_or(scene_.render.shade);
    phong_ = shade_ == scene::Shade::Phong;
    twoSide_ = scene_.model.twoSide;
    separate_ = scene_.model.colorControl == scene::ColorControl::SeparateSpecular;
    keepSurface_ = phong_ || options_.keepSurface;
    viewport_ = makeViewport(width, height, options_.yDown);
    threads_ = options_.threads > 0 ? options_.threads
                                    : std::max(1, int(std::thread::hardware_concurrency()));
    colourPlanes_ = separate_ ? 8 : 4;
    sideStride_ = colourPlanes_;
    colourStride_ = phong_ ? 0 : colourPlanes_ * (twoSide_ ? 2 : 1);

    config_.yDown = options_.yDown;
    config_.depthTest = options_.depthTest;
    config_.twoSide = twoSide_;
    config_.separate = separate_;
    config_.keepSurface = keepSurface_;
    config_.flat = shade_ == scene::Shade::Flat;
    config_.smooth = shade_ == scene::Shade::Smooth;
    config_.cull = options_.cull;
    config_.colourSideStride = sideStride_;
    raster_ = kernels_.rasterFor(config_);

    // Outputs: every pixel is written by its tile.
    const std::size_t pixels = std::size_t(width) * std::size_t(height);
    out_.color.width = width;
    out_.color.height = height;
    out_.color.pixels.resize(pixels * 4);
    if (options_.rgba8) {
      out_.color8.width = width;
      out_.color8.height = height;
      out_.color8.pixels.resize(pixels * 4);
    } else {
      out_.color8 = image::Image8();
    }
    const RenderBuffers& b = options_.buffers;
    keep(out_.colorT, b.colorT, pixels);
    keep(out_.object, b.object, pixels);
    keep(out_.triangle, b.triangle, pixels);
    keep(out_.frontFacing, b.frontFacing, pixels);
    keep(out_.depth, b.depth, pixels);
    keep(out_.eyePosition, b.surface && keepSurface_, pixels);
    keep(out_.eyeNormal, b.surface && keepSurface_, pixels);
    const glm::vec4& bg = scene_.image.background;
    background_ = {T(bg.x), T(bg.y), T(bg.z), T(bg.w)};
    // What the tiles must clear: what the raster reads, and what goes out.
    clearObject_ = phong_ || !out_.object.empty();
    clearTriangle_ = !out_.triangle.empty();
    clearFacing_ = (phong_ && twoSide_) || !out_.frontFacing.empty();
    clearDepth_ = options_.depthTest || !out_.depth.empty();
    config_.writeTriangle = clearTriangle_;
    config_.writeFacing = clearFacing_;

    // Objects and the work of stages 1 and 2.
    const std::size_t objects = std::min(prepared_.objects.size(), scene_.objects.size());
    s.objects.assign(objects, ObjectData<T>{});
    s.vertexWork.clear();
    s.chunkCount = 0;
    std::size_t vertexCount = 0;
    std::size_t chunkFill = kChunkTriangles;
    for (std::size_t o = 0; o < objects; ++o) {
      ObjectData<T>& d = s.objects[o];
      const scene::PreparedObject& object = prepared_.objects[o];
      if (!object.mesh) continue;
      d.mesh = object.mesh.get();
      d.vertexBase = vertexCount;
      d.eyeFromObject = object.eyeFromObject;
      d.clipFromObject = mesaMultiply(prepared_.clipFromEye, object.eyeFromObject);
      d.normals = makeNormalTransform<T>(object.eyeFromObject, scene_.render.normalize);
      if constexpr (std::is_same_v<T, float>) {
        std::memcpy(d.stage.clipFromObject, glm::value_ptr(d.clipFromObject), 16 * sizeof(float));
        std::memcpy(d.stage.eyeFromObject, glm::value_ptr(d.eyeFromObject), 16 * sizeof(float));
        for (int c = 0; c < 3; ++c)
          for (int r = 0; r < 3; ++r) d.stage.normalInverse[c * 3 + r] = d.normals.inverse[c][r];
        d.stage.rescale = d.normals.rescale;
        d.stage.normalMode = static_cast<int>(d.normals.mode);
        for (int k = 0; k < 3; ++k) {
          d.stage.viewportScale[k] = viewport_.scale[k];
          d.stage.viewportTranslate[k] = viewport_.translate[k];
        }
      }
      if (lighting_.equations) {
        d.lighting = (*lighting_.equations)[o].get();
        if constexpr (std::is_same_v<T, float>) d.equation = batchEquation(*d.lighting);
      } else {
        d.shader = (*lighting_.shaders)(o);
      }
      const std::size_t n = d.mesh->positions.size();
      for (std::size_t v = 0; v < n; v += kBlock)
        s.vertexWork.push_back({o, v, std::min(n, v + kBlock)});
      vertexCount += n;
      // Triangles, cut into chunks (a chunk may span objects).
      const std::size_t triangles = d.mesh->indices.size() / 3;
      for (std::size_t t = 0; t < triangles;) {
        if (chunkFill == kChunkTriangles) {
          if (s.chunks.size() == s.chunkCount) s.chunks.emplace_back();
          Chunk<T>& c = s.chunks[s.chunkCount++];
          c.firstObject = o;
          c.firstTriangle = t;
          c.triangles = 0;
          chunkFill = 0;
        }
        const std::size_t take = std::min(kChunkTriangles - chunkFill, triangles - t);
        s.chunks[s.chunkCount - 1].triangles += take;
        chunkFill += take;
        t += take;
      }
    }
    s.window.resize(vertexCount);
    s.colour.resize(vertexCount * std::size_t(colourStride_));
    s.surface.resize(keepSurface_ ? vertexCount * 6 : 0);
    tilesX_ = (width + kTileSize - 1) / kTileSize;
    tilesY_ = (height + kTileSize - 1) / kTileSize;
    while (s.threads.size() < std::size_t(threads_))
      s.threads.push_back(std::make_unique<ThreadSpace<T>>());
    for (auto& space : s.threads) {
      if (keepSurface_ && space->surface.empty())
        space->surface.resize(std::size_t(fast::kTilePixels) * 6);
      space->tile.surface = keepSurface_ ? space->surface.data() : nullptr;
      space->tile.dirtyBegin = 0;  // the options may differ from the last frame's: clear all
      space->tile.dirtyEnd = kTileSize;
    }
  }

  // Stage 1 for one block of one object's vertices (renderWith's vertex loop).
  void vertices(const std::array<std::size_t, 3>& w, fast::EyeBlock<T>& eye) {
    FastScratch<T>& s = *s_;
    const ObjectData<T>& d = s.objects[w[0]];
    const scene::Mesh& mesh = *d.mesh;
    const std::size_t first = w[1];
    const int count = int(w[2] - w[1]);
    const std::size_t g = d.vertexBase + first;
    if constexpr (std::is_same_v<T, float>) {
      kernels_.transform(d.stage, glm::value_ptr(mesh.positions[first]),
                         glm::value_ptr(mesh.normals[first]), count, s.window.data() + g, eye);
    } else {
      for (int i = 0; i < count; ++i) {
        const std::size_t m = first + std::size_t(i);
        const glm::vec4 clip = clipPosition(d.clipFromObject, mesh.positions[m]);
        const WindowVertex wv = toWindow(clip, viewport_);
        s.window[g + std::size_t(i)] = {wv.x,       wv.y,       wv.z,           wv.invW,
                                        snap(wv.x), snap(wv.y), clipMask(clip), 0};
        const glm::vec<4, T> e = eyePosition<T>(d.eyeFromObject, mesh.positions[m]);
        const glm::vec<3, T> n = eyeNormal(d.normals, mesh.normals[m]);
        eye.px[i] = e.x;
        eye.py[i] = e.y;
        eye.pz[i] = e.z;
        eye.pw[i] = e.w;
        eye.nx[i] = n.x;
        eye.ny[i] = n.y;
        eye.nz[i] = n.z;
      }
      eye.count = count;
    }
    if (keepSurface_) {
      for (int i = 0; i < count; ++i) {
        T* p = s.surface.data() + (g + std::size_t(i)) * 6;
        p[0] = eye.px[i];
        p[1] = eye.py[i];
        p[2] = eye.pz[i];
        p[3] = eye.nx[i];
        p[4] = eye.ny[i];
        p[5] = eye.nz[i];
      }
    }
    if (phong_) return;  // lit per pixel, in stage 3
    T* colour = s.colour.data() + g * std::size_t(colourStride_);
    for (int side = 0; side < (twoSide_ ? 2 : 1); ++side) {
      const bool back = side == 1;
      T* c = colour + side * sideStride_;
      if constexpr (std::is_same_v<T, float>) {
        if (d.lighting) {
          kernels_.light(d.equation, eye, back, c, colourStride_);
          continue;
        }
      }
      for (int i = 0; i < count; ++i) {
        const ShadedColor<T> lit = shadePoint(d, eye, i, back);
        T* o = c + std::ptrdiff_t(i) * colourStride_;
        for (int k = 0; k < 4; ++k) o[k] = lit.primary[k];
        if (separate_)
          for (int k = 0; k < 4; ++k) o[4 + k] = lit.secondary[k];
      }
    }
  }

  ShadedColor<T> shadePoint(const ObjectData<T>& d, const fast::EyeBlock<T>& eye, int i,
                            bool back) const {
    const glm::vec<4, T> p(eye.px[i], eye.py[i], eye.pz[i], eye.pw[i]);
    const glm::vec<3, T> n(eye.nx[i], eye.ny[i], eye.nz[i]);
    if (d.lighting) {
      const LitColor<T> c = d.lighting->shade(p, n, back);
      return ShadedColor<T>{c.primary, c.secondary};
    }
    return d.shader(p, n, back);
  }

  // The tiles [tx0, tx1] × [ty0, ty1] a triangle's box touches, or false when it draws nothing
  // (zero fixed-point area, culled, or a box outside the framebuffer): setupTriangle's
  // decisions, which the tile's raster makes again exactly.
  bool tilesOf(const WindowPoint& a, const WindowPoint& b, const WindowPoint& c,
               typename ThreadSpace<T>::Binned& x) const {
    const std::int64_t area = (std::int64_t(a.sx) - b.sx) * (std::int64_t(c.sy) - a.sy) -
                              (std::int64_t(c.sx) - a.sx) * (std::int64_t(a.sy) - b.sy);
    if (area == 0) return false;
    const bool front = (area > 0) == options_.yDown;
    if ((options_.cull == CullMode::Back && !front) || (options_.cull == CullMode::Front && front))
      return false;
    const std::int64_t adj = options_.yDown ? 1 : 0;
    const std::int64_t minX = std::min({a.sx, b.sx, c.sx}), maxX = std::max({a.sx, b.sx, c.sx});
    const std::int64_t minY = std::min({a.sy, b.sy, c.sy}), maxY = std::max({a.sy, b.sy, c.sy});
    std::int64_t x0 = minX >> kSubpixelBits, x1 = (maxX - 1) >> kSubpixelBits;
    std::int64_t y0 = (minY + adj) >> kSubpixelBits, y1 = (maxY - 1 + adj) >> kSubpixelBits;
    x0 = std::max<std::int64_t>(x0, 0);
    y0 = std::max<std::int64_t>(y0, 0);
    x1 = std::min<std::int64_t>(x1, out_.width - 1);
    y1 = std::min<std::int64_t>(y1, out_.height - 1);
    if (x1 < x0 || y1 < y0) return false;
    x.tx0 = int(x0 / kTileSize);
    x.tx1 = int(x1 / kTileSize);
    x.ty0 = int(y0 / kTileSize);
    x.ty1 = int(y1 / kTileSize);
    return true;
  }

  ClipAttributes<T> clipAttributes(std::size_t g) const {
    ClipAttributes<T> a{};
    const T* c = s_->colour.data() + g * std::size_t(colourStride_);
    for (int k = 0; k < colourStride_; ++k) a.colour[k] = c[k];
    if (keepSurface_)
      for (int k = 0; k < 6; ++k) a.surface[k] = s_->surface[g * 6 + std::size_t(k)];
    return a;
  }

  // Stage 2 for one chunk: bins its triangles (renderWith's triangle loop, clipping included).
  void bin(Chunk<T>& chunk, ThreadSpace<T>& space) {
    const FastScratch<T>& s = *s_;
    auto& binned = space.binned;
    binned.clear();
    chunk.clipped.clear();
    auto trianglesOf = [&](std::size_t object) {
      return s.objects[object].mesh ? s.objects[object].mesh->indices.size() / 3 : 0;
    };
    // Each tile's count (at offsets[tile + 1]) as the triangles are binned: the counting sort's
    // first pass, without a second walk over `binned`. Most triangles of a fine mesh touch one
    // tile (watt-kd-ks 1024²: ~7 pixels each), so that case skips the loops over the box.
    const std::size_t tiles = std::size_t(tilesX_) * std::size_t(tilesY_);
    chunk.offsets.assign(tiles + 1, 0);
    std::uint32_t* count = chunk.offsets.data() + 1;
    auto add = [&](const typename ThreadSpace<T>::Binned& b) {
      binned.push_back(b);
      if (b.tx0 == b.tx1 && b.ty0 == b.ty1) {
        ++count[std::size_t(b.ty0 * tilesX_ + b.tx0)];
        return;
      }
      for (int ty = b.ty0; ty <= b.ty1; ++ty)
        for (int tx = b.tx0; tx <= b.tx1; ++tx) ++count[std::size_t(ty * tilesX_ + tx)];
    };
    // One triangle the scalar way: tilesOf, or clipping.
    auto triangle = [&](std::size_t o, std::size_t t) {
      const ObjectData<T>& d = s.objects[o];
      const std::uint32_t* index = d.mesh->indices.data() + 3 * t;
      const std::size_t g0 = d.vertexBase + index[0], g1 = d.vertexBase + index[1],
                        g2 = d.vertexBase + index[2];
      const WindowPoint &a = s.window[g0], &b = s.window[g1], &c = s.window[g2];
      const unsigned any = a.mask | b.mask | c.mask;
      typename ThreadSpace<T>::Binned x;
      if (any == 0) {
        if (tilesOf(a, b, c, x)) {
          x.entry = {std::uint32_t(t),
                     std::uint32_t(o),
                     {std::uint32_t(g0), std::uint32_t(g1), std::uint32_t(g2)}};
          add(x);
        }
        return;
      }
      if ((a.mask & b.mask & c.mask) != 0) return;  // outside one plane entirely
      using Vertex = PolygonVertex<ClipAttributes<T>>;
      auto vertex = [&](std::size_t gi, std::uint32_t mi, const WindowPoint& w) {
        Vertex v;
        v.clip = clipPosition(d.clipFromObject, d.mesh->positions[mi]);
        v.window = WindowVertex{w.x, w.y, w.z, w.invW};
        v.attributes = clipAttributes(gi);
        return v;
      };
      const std::vector<Vertex> polygon = clipTriangle(
          vertex(g0, index[0], a), vertex(g1, index[1], b), vertex(g2, index[2], c), any, viewport_,
          [](const ClipAttributes<T>& p, const ClipAttributes<T>& q, float u) {
            return lerp(p, q, u);
          });
      auto point = [](const Vertex& v) {
        return WindowPoint{v.window.x,       v.window.y,       v.window.z, v.window.invW,
                           snap(v.window.x), snap(v.window.y), 0,          0};
      };
      // emit_poly: (p[i−1], p[i], p[0]); the flat colour is the mesh triangle's last vertex's.
      for (std::size_t k = 2; k < polygon.size(); ++k) {
        ClippedTriangle<T> ct;
        const Vertex* p[3] = {&polygon[k - 1], &polygon[k], &polygon[0]};
        for (int i = 0; i < 3; ++i) {
          ct.window[i] = point(*p[i]);
          ct.attributes[i] = p[i]->attributes;
        }
        ct.provoking = g2;
        ct.object = std::int32_t(o);
        ct.meshTriangle = std::int32_t(t);
        if (!tilesOf(ct.window[0], ct.window[1], ct.window[2], x)) continue;
        x.entry = {kClippedBit | std::uint32_t(chunk.clipped.size()), std::uint32_t(o), {0, 0, 0}};
        chunk.clipped.push_back(ct);
        add(x);
      }
    };
    // The triangles 8 at a time within an object (kernels_.bin: the tests side by side), the
    // lanes it leaves (clipping, huge triangles) the scalar way, all in submission order.
    fast::BinParams params;
    params.yDown = options_.yDown;
    params.cull = options_.cull;
    params.width = out_.width;
    params.height = out_.height;
    fast::BinLanes lanes;
    std::size_t o = chunk.firstObject, t = chunk.firstTriangle;
    std::size_t objectTriangles = trianglesOf(o);
    for (std::size_t done = 0; done < chunk.triangles;) {
      while (t >= objectTriangles) {  // the chunk goes on in the next object with triangles
        ++o;
        t = 0;
        objectTriangles = trianglesOf(o);
      }
      const int n = int(std::min<std::size_t>({8, chunk.triangles - done, objectTriangles - t}));
      const ObjectData<T>& d = s.objects[o];
      kernels_.bin(params, s.window.data(), d.mesh->indices.data() + 3 * t,
                   std::uint32_t(d.vertexBase), n, lanes);
      for (int l = 0; l < n; ++l) {
        if (!(lanes.simple >> l & 1)) {
          triangle(o, t + std::size_t(l));
          continue;
        }
        if (!(lanes.keep >> l & 1)) continue;
        typename ThreadSpace<T>::Binned x;
        x.entry = {std::uint32_t(t) + std::uint32_t(l),
                   std::uint32_t(o),
                   {lanes.vertex[0][l], lanes.vertex[1][l], lanes.vertex[2][l]}};
        x.tx0 = lanes.tx0[l];
        x.ty0 = lanes.ty0[l];
        x.tx1 = lanes.tx1[l];
        x.ty1 = lanes.ty1[l];
        add(x);
      }
      done += std::size_t(n);
      t += std::size_t(n);
    }
    // Counting sort by tile, stable: each tile's entries stay in submission order.
    for (std::size_t i = 0; i < tiles; ++i) chunk.offsets[i + 1] += chunk.offsets[i];
    chunk.entries.resize(chunk.offsets[tiles]);
    space.fill.assign(chunk.offsets.begin(), chunk.offsets.end() - 1);
    std::uint32_t* fill = space.fill.data();
    BinEntry* entries = chunk.entries.data();
    for (const auto& b : binned) {
      if (b.tx0 == b.tx1 && b.ty0 == b.ty1) {
        entries[fill[std::size_t(b.ty0 * tilesX_ + b.tx0)]++] = b.entry;
        continue;
      }
      for (int ty = b.ty0; ty <= b.ty1; ++ty)
        for (int tx = b.tx0; tx <= b.tx1; ++tx)
          entries[fill[std::size_t(ty * tilesX_ + tx)]++] = b.entry;
    }
  }

  fast::VertexRef<T> meshVertex(std::size_t g) const {
    return {&s_->window[g], s_->colour.data() + g * std::size_t(colourStride_),
            keepSurface_ ? s_->surface.data() + g * 6 : nullptr};
  }

  // Clears the rows that may hold fragments (all of them after setUp).
  void clearTile(fast::Tile<T>& tile) const {
    if (tile.dirtyEnd <= tile.dirtyBegin) return;
    const int first = tile.dirtyBegin * kTileSize;
    const int n = (tile.dirtyEnd - tile.dirtyBegin) * kTileSize;
    if (clearDepth_) std::fill_n(tile.depth + first, n, kDepthClear);
    if (clearObject_) std::fill_n(tile.object + first, n, kNoObject);
    if (clearTriangle_) std::fill_n(tile.triangle + first, n, -1);
    if (clearFacing_) std::fill_n(tile.frontFacing + first, n, std::uint8_t(0));
    T* colour = tile.colour + std::ptrdiff_t(first) * 4;
    for (int i = 0; i < n; ++i)
      for (int k = 0; k < 4; ++k) colour[i * 4 + k] = background_[std::size_t(k)];
    if (tile.surface)
      std::fill_n(tile.surface + std::ptrdiff_t(first) * 6, std::size_t(n) * 6, T(0));
    tile.dirtyBegin = kTileSize;
    tile.dirtyEnd = 0;
  }

  // Stage 3 for one tile.
  std::size_t drawTile(std::size_t tileIndex, ThreadSpace<T>& space) {
    const FastScratch<T>& s = *s_;
    fast::Tile<T>& tile = space.tile;
    const int tx = int(tileIndex % std::size_t(tilesX_)),
              ty = int(tileIndex / std::size_t(tilesX_));
    tile.x0 = tx * kTileSize;
    tile.y0 = ty * kTileSize;
    tile.x1 = std::min(tile.x0 + kTileSize, out_.width);
    tile.y1 = std::min(tile.y0 + kTileSize, out_.height);
    clearTile(tile);

    std::size_t fragments = 0;
    // Triangles go to the rasterizer kRasterBatch at a time, in submission order (their set-up
    // is done side by side).
    fast::TriangleRef<T> batch[fast::kRasterBatch];
    int batched = 0;
    for (std::size_t c = 0; c < s.chunkCount; ++c) {
      const Chunk<T>& chunk = s.chunks[c];
      const std::uint32_t begin = chunk.offsets[tileIndex], end = chunk.offsets[tileIndex + 1];
      for (std::uint32_t e = begin; e < end; ++e) {
        const BinEntry& entry = chunk.entries[e];
        // The vertices of the triangle a batch later, while this batch is drawn: prefetched
        // only one entry ahead, they were still in flight when the batch's set-up read them.
        if (e + fast::kRasterBatch < end) {
          const BinEntry& next = chunk.entries[e + fast::kRasterBatch];
          for (int i = 0; i < 3; ++i) {
            __builtin_prefetch(&s.window[next.vertex[i]]);
            if (colourStride_ > 0)
              __builtin_prefetch(s.colour.data() +
                                 std::size_t(next.vertex[i]) * std::size_t(colourStride_));
          }
        }
        fast::TriangleRef<T>& tri = batch[batched];
        if (entry.index & kClippedBit) {
          const ClippedTriangle<T>& ct = chunk.clipped[entry.index & ~kClippedBit];
          for (int i = 0; i < 3; ++i)
            tri.v[i] = {&ct.window[i], ct.attributes[i].colour, ct.attributes[i].surface};
          tri.provoking = s.colour.data() + ct.provoking * std::size_t(colourStride_);
          tri.meshTriangle = ct.meshTriangle;
        } else {
          for (int i = 0; i < 3; ++i) tri.v[i] = meshVertex(entry.vertex[i]);
          tri.provoking = tri.v[2].colour;
          tri.meshTriangle = std::int32_t(entry.index);
        }
        tri.object = std::int32_t(entry.object);
        if (++batched == fast::kRasterBatch) {
          fragments += raster_(config_, batch, batched, tile);
          batched = 0;
        }
      }
    }
    if (batched > 0) fragments += raster_(config_, batch, batched, tile);
    if (phong_ && fragments > 0) lightPixels(tile, space.eye);

    fast::TileOutput<T> o;
    o.width = out_.width;
    o.height = out_.height;
    o.yDown = options_.yDown;
    o.rgba8 = options_.rgba8;
    o.color = out_.color.pixels.data();
    o.color8 = options_.rgba8 ? out_.color8.pixels.data() : nullptr;
    o.colorT = out_.colorT.empty() ? nullptr : glm::value_ptr(out_.colorT.front());
    o.object = out_.object.empty() ? nullptr : out_.object.data();
    o.triangle = out_.triangle.empty() ? nullptr : out_.triangle.data();
    o.frontFacing = out_.frontFacing.empty() ? nullptr : out_.frontFacing.data();
    o.depth = out_.depth.empty() ? nullptr : out_.depth.data();
    o.eyePosition = out_.eyePosition.empty() ? nullptr : glm::value_ptr(out_.eyePosition.front());
    o.eyeNormal = out_.eyeNormal.empty() ? nullptr : glm::value_ptr(out_.eyeNormal.front());
    kernels_.writeTile(tile, o);
    return fragments;
  }

  // Phong (renderWith's deferred pass): each visible pixel of the tile lit once at its
  // interpolated position (w = 1) and unit normal; GL's float equation in batches of pixels of
  // one object and one face.
  void lightPixels(fast::Tile<T>& tile, fast::EyeBlock<T>& eye) {
    int pending[kBlock];
    int count = 0;
    std::int32_t object = kNoObject;
    bool back = false;
    auto flush = [&] {
      if (count == 0) return;
      const ObjectData<T>& d = s_->objects[std::size_t(object)];
      for (int i = 0; i < count; ++i) {
        const T* p = tile.surface + std::ptrdiff_t(pending[i]) * 6;
        eye.px[i] = p[0];
        eye.py[i] = p[1];
        eye.pz[i] = p[2];
        eye.pw[i] = T(1);
        eye.nx[i] = p[3];
        eye.ny[i] = p[4];
        eye.nz[i] = p[5];
      }
      eye.count = count;
      T lit[kBlock * 8];
      bool batched = false;
      if constexpr (std::is_same_v<T, float>) {
        if (d.lighting) {
          kernels_.light(d.equation, eye, back, lit, 8);
          batched = true;
        }
      }
      if (!batched) {
        for (int i = 0; i < count; ++i) {
          const ShadedColor<T> c = shadePoint(d, eye, i, back);
          for (int k = 0; k < 4; ++k) {
            lit[i * 8 + k] = c.primary[k];
            lit[i * 8 + 4 + k] = c.secondary[k];
          }
        }
      }
      for (int i = 0; i < count; ++i) {
        const T* c = lit + i * 8;
        T* to = tile.colour + std::ptrdiff_t(pending[i]) * 4;
        if (separate_) {  // fragmentColor
          to[0] = c[0] + c[4];
          to[1] = c[1] + c[5];
          to[2] = c[2] + c[6];
          to[3] = c[3];
        } else {
          for (int k = 0; k < 4; ++k) to[k] = c[k];
        }
      }
      count = 0;
    };
    for (int y = 0; y < tile.y1 - tile.y0; ++y) {
      for (int x = 0; x < tile.x1 - tile.x0; ++x) {
        const int i = y * kTileSize + x;
        if (tile.object[i] == kNoObject) continue;
        const bool b = twoSide_ && tile.frontFacing[i] == 0;
        if (tile.object[i] != object || b != back || count == kBlock) {
          flush();
          object = tile.object[i];
          back = b;
        }
        pending[count++] = i;
      }
    }
    flush();
  }

  const scene::Scene& scene_;
  const scene::PreparedScene& prepared_;
  const RenderOptions& options_;
  const FastLighting<T>& lighting_;
  RenderOutput<T>& out_;
  FastScratch<T>* s_ = nullptr;
  fast::Kernels<T> kernels_;
  fast::RasterConfig config_;
  fast::RasterFn<T> raster_ = nullptr;
  scene::Shade shade_ = scene::Shade::Smooth;
  bool phong_ = false, twoSide_ = false, separate_ = false, keepSurface_ = false;
  bool clearObject_ = true, clearTriangle_ = true, clearFacing_ = true, clearDepth_ = true;
  Viewport viewport_;
  int threads_ = 1;
  int colourPlanes_ = 4, sideStride_ = 4, colourStride_ = 4;
  std::array<T, 4> background_{};
  int tilesX_ = 0, tilesY_ = 0;
};

}  // namespace

template <class T>
void renderFastInto(const scene::Scene& scene, const scene::PreparedScene& prepared,
                    const RenderOptions& options, const FastLighting<T>& lighting,
                    RenderOutput<T>& out) {
  FastRenderer<T>(scene, prepared, options, lighting, out).run();
}

template void renderFastInto<float>(const scene::Scene&, const scene::PreparedScene&,
                                    const RenderOptions&, const FastLighting<float>&,
                                    RenderOutput<float>&);
template void renderFastInto<double>(const scene::Scene&, const scene::PreparedScene&,
                                     const RenderOptions&, const FastLighting<double>&,
                                     RenderOutput<double>&);
template void renderFastInto<long double>(const scene::Scene&, const scene::PreparedScene&,
                                          const RenderOptions&, const FastLighting<long double>&,
                                          RenderOutput<long double>&);

}  // namespace lightlab::reference
