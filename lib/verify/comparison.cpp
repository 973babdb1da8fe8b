#include "verify/comparison.h"

#include "compare/heatmap.h"
#include "compare/policy.h"
#include "gl/levels.h"
#include "reference/lighting.h"
#include "reference/lighting_setup.h"
#include "reference/renderer.h"
#include "reference/transform.h"
#include "scene/load.h"
#include "scene/prepared.h"
#include "verify/gl_render.h"
#include "verify/memory.h"
#include "verify/outcome.h"
#include "verify/provenance.h"

#include <unistd.h>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <optional>

namespace lightlab::verify {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

double since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

bool wants(const CompareOptions& o, const std::string& level) {
  if (o.levels.empty()) return true;
  for (const auto& l : o.levels)
    if (level.rfind(l, 0) == 0) return true;  // "raster" selects raster-float and raster-rgba8
  return false;
}

// GL's coverage: the float buffer is cleared to −1, a value the clamped vertex colours can
// never produce (§2.14.6), so a pixel is covered exactly when its alpha is not −1.
constexpr float kUncovered = -1.0f;

std::string writeLevelImages(const fs::path& dir, const std::string& level, const image::Image& gl,
                             const image::Image& ref,
                             const std::vector<compare::PixelClass>& classes, double scaleMax,
                             bool rgba8, std::vector<std::string>& written) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) return dir.string() + ": cannot create (" + ec.message() + ")";
  auto put = [&](const std::string& name, const image::Image8& img) -> std::string {
    written.push_back(level + "-" + name);
    return image::writePng((dir / (level + "-" + name)).string(), img);
  };
  std::string e;
  if (rgba8) {
    if (e = put("gl.png", image::quantize(gl)); !e.empty()) return e;
    if (e = put("reference.png", image::quantize(ref)); !e.empty()) return e;
  } else {
    written.push_back(level + "-gl.exr");
    if (e = image::writeExr((dir / (level + "-gl.exr")).string(), gl); !e.empty()) return e;
    written.push_back(level + "-reference.exr");
    if (e = image::writeExr((dir / (level + "-reference.exr")).string(), ref); !e.empty()) return e;
    if (e = put("gl.png", image::quantize(gl)); !e.empty()) return e;
    if (e = put("reference.png", image::quantize(ref)); !e.empty()) return e;
  }
  if (e = put("heatmap.png", compare::heatmap(gl, ref, classes, scaleMax)); !e.empty()) return e;
  return put("mask.png", compare::classMask(gl.width, gl.height, classes));
}

// The heatmap's full scale, in the comparison's unit: the largest error among the judged and
// edge pixels, so that the palette shows where the errors are (the legend gives the scale);
// the threshold when there is no error at all.
double heatScale(const compare::Comparison& c) {
  const double worst = std::max(c.interior.maxAbs, c.edge.maxAbs);
  return worst > 0 ? worst : c.tolerance.threshold();
}

// The probe file: every interior pixel's probe (the reference's interpolated eye-space position
// and normal at the pixel centre, its object and facing), in chunks of at most `chunk` probes,
// so that neither the parent nor a child holds them all. The probes are in GL's draw order of
// probePoints — by (object, facing), then by pixel, rows first — so that probePointsInChunks
// draws them as one probePoints call would.
struct ProbeFileHeader {
  std::uint64_t magic = 0x31424f52504c4c;  // "LLPROB1"
  std::uint64_t probes = 0, chunk = 0;
};

template <class V>
void writeVector(std::ostream& f, const std::vector<V>& v) {
  const std::uint64_t n = v.size();
  f.write(reinterpret_cast<const char*>(&n), sizeof n);
  f.write(reinterpret_cast<const char*>(v.data()), std::streamsize(n * sizeof(V)));
}
template <class V>
bool readVector(std::istream& f, std::vector<V>& v) {
  std::uint64_t n = 0;
  if (!f.read(reinterpret_cast<char*>(&n), sizeof n) || n > (std::uint64_t(1) << 28)) return false;
  v.resize(n);
  return bool(f.read(reinterpret_cast<char*>(v.data()), std::streamsize(n * sizeof(V))));
}

// Bytes of a full chunk in the probe file: five length fields, then per probe object (4),
// position and normal (12 each), pixel (8) and facing (1).
std::uint64_t chunkBytes(std::uint64_t probes) { return 5 * 8 + probes * (4 + 12 + 12 + 8 + 1); }

std::string writeProbeFile(const fs::path& path, const scene::Scene& scene,
                           const reference::RenderOutput<float>& surface,
                           const std::vector<compare::PixelClass>& classes, std::size_t chunk) {
  auto groupOf = [&](std::size_t i) {
    return std::size_t(surface.object[i]) * 2 +
           (scene.model.twoSide && !surface.frontFacing[i] ? 1 : 0);
  };
  std::vector<std::uint64_t> perGroup(scene.objects.size() * 2, 0);
  ProbeFileHeader header;
  header.chunk = chunk;
  for (std::size_t i = 0; i < classes.size(); ++i)
    if (classes[i] == compare::PixelClass::Interior) {
      ++perGroup[groupOf(i)];
      ++header.probes;
    }
  std::ofstream f(path, std::ios::binary);
  f.write(reinterpret_cast<const char*>(&header), sizeof header);
  gl::ProbeChunk c;
  auto flush = [&] {
    writeVector(f, c.objects);
    writeVector(f, c.positions);
    writeVector(f, c.normals);
    writeVector(f, c.pixels);
    writeVector(f, c.back);
    c = {};
  };
  for (std::size_t g = 0; g < perGroup.size(); ++g) {
    if (perGroup[g] == 0) continue;
    for (int y = 0; y < surface.height; ++y)
      for (int x = 0; x < surface.width; ++x) {
        const std::size_t i = surface.index(x, y);
        if (classes[i] != compare::PixelClass::Interior || groupOf(i) != g) continue;
        c.objects.push_back(std::uint32_t(surface.object[i]));
        c.positions.push_back(surface.eyePosition[i]);
        c.normals.push_back(surface.eyeNormal[i]);
        c.pixels.emplace_back(x, y);
        c.back.push_back(std::uint8_t(g % 2));
        if (c.size() == chunk) flush();
      }
  }
  if (c.size() > 0) flush();
  return f ? std::string() : "cannot write " + path.string();
}

// Reads a probe file chunk by chunk (any chunk, any number of times).
class ProbeFileReader {
 public:
  std::string open(const fs::path& path) {
    path_ = path;
    f_.open(path, std::ios::binary);
    if (!f_.read(reinterpret_cast<char*>(&header_), sizeof header_) ||
        header_.magic != ProbeFileHeader{}.magic || header_.chunk == 0)
      return path.string() + ": not a probe file";
    return {};
  }
  std::size_t probes() const { return std::size_t(header_.probes); }
  std::size_t chunks() const {
    return std::size_t((header_.probes + header_.chunk - 1) / header_.chunk);
  }
  std::string read(std::size_t k, gl::ProbeChunk& c) {
    f_.clear();
    f_.seekg(std::streamoff(sizeof header_ + k * chunkBytes(header_.chunk)));
    const std::uint64_t expected =
        std::min<std::uint64_t>(header_.chunk, header_.probes - k * header_.chunk);
    if (!readVector(f_, c.objects) || !readVector(f_, c.positions) || !readVector(f_, c.normals) ||
        !readVector(f_, c.pixels) || !readVector(f_, c.back) || c.size() != expected)
      return path_.string() + ": chunk " + std::to_string(k) + " is not readable";
    return {};
  }

 private:
  fs::path path_;
  std::ifstream f_;
  ProbeFileHeader header_;
};

// GL's colours at the probes of inPath, on the process's `driver`, chunk by chunk to outPath
// (per chunk: the colours, then the landings).
std::string runProbesToFile(const scene::Scene& scene, const scene::PreparedScene& prepared,
                            const std::string& driver, const fs::path& inPath,
                            const fs::path& outPath) {
  ProbeFileReader in;
  if (std::string e = in.open(inPath); !e.empty()) return e;
  auto created = gl::createBackend({gl::defaultBackend(driver), driver, prepared.width,
                                    prepared.height, gl::PixelFormat::RGBA32F});
  if (!created.backend) return created.error;
  std::ofstream out(outPath, std::ios::binary);
  const gl::ChunkedProbeResult r = gl::probePointsInChunks(
      *created.backend, scene, prepared, in.chunks(),
      [&](std::size_t k, gl::ProbeChunk& c) { return in.read(k, c); },
      [&](std::size_t, const gl::ProbeChunk&, const std::vector<glm::vec4>& colors,
          const std::vector<std::uint8_t>& landed) {
        writeVector(out, colors);
        writeVector(out, landed);
        return out ? std::string() : "cannot write " + outPath.string();
      });
  if (!r.ok()) return r.error;
  out.close();
  return out ? std::string() : "cannot write " + outPath.string();
}

// A GL result file read in step with its probe file.
class ProbeResultReader {
 public:
  explicit ProbeResultReader(const fs::path& path) : f_(path, std::ios::binary) {}
  bool next(std::size_t probes, std::vector<glm::vec4>& colors, std::vector<std::uint8_t>& landed) {
    return readVector(f_, colors) && readVector(f_, landed) && colors.size() == probes &&
           landed.size() == probes;
  }

 private:
  std::ifstream f_;
};

// The reference's equation at the probes (primary + secondary, as the fragment adds them), laid
// out as an image at the probes' pixels.
std::string referenceAtProbes(const scene::Scene& scene, const scene::PreparedScene& prepared,
                              ProbeFileReader& in, image::Image& ref) {
  ref = image::Image(prepared.width, prepared.height);
  std::vector<std::optional<reference::Lighting<float>>> lighting(scene.objects.size());
  gl::ProbeChunk p;
  for (std::size_t k = 0; k < in.chunks(); ++k) {
    if (std::string e = in.read(k, p); !e.empty()) return e;
    for (std::size_t i = 0; i < p.size(); ++i) {
      auto& l = lighting[p.objects[i]];
      if (!l) l.emplace(reference::makeSetup<float>(scene, prepared, p.objects[i]));
      // GL_NORMALIZE normalizes the given normal on GL's side; the reference does the same.
      glm::vec3 n = p.normals[i];
      if (scene.render.normalize == scene::NormalMode::Normalize) n = reference::normalizeVector(n);
      const auto c = l->shade(glm::vec4(p.positions[i], 1.0f), n, p.back[i] != 0);
      const glm::vec4 v(glm::vec3(c.primary) + glm::vec3(c.secondary), c.primary.a);
      float* px = ref.at(p.pixels[i].x, p.pixels[i].y);
      for (int ch = 0; ch < 4; ++ch) px[ch] = v[ch];
    }
  }
  return {};
}

// GL's probe colours laid out as an image (the probe's pixel), and their classes: interior where
// the probe landed on its own pixel, coverage mismatch where it did not (counted, not judged).
// False when the result file does not match the probes.
bool probeImage(ProbeFileReader& in, const fs::path& results, int w, int h, image::Image& glImage,
                std::vector<compare::PixelClass>& classes) {
  glImage = image::Image(w, h);
  classes.assign(std::size_t(w) * std::size_t(h), compare::PixelClass::Background);
  ProbeResultReader r(results);
  gl::ProbeChunk p;
  std::vector<glm::vec4> colors;
  std::vector<std::uint8_t> landed;
  for (std::size_t k = 0; k < in.chunks(); ++k) {
    if (!in.read(k, p).empty() || !r.next(p.size(), colors, landed)) return false;
    for (std::size_t i = 0; i < p.size(); ++i) {
      const int x = p.pixels[i].x, y = p.pixels[i].y;
      classes[std::size_t(y) * std::size_t(w) + std::size_t(x)] =
          landed[i] ? compare::PixelClass::Interior : compare::PixelClass::CoverageMismatch;
      for (int c = 0; c < 4; ++c) glImage.at(x, y)[c] = colors[i][c];
    }
  }
  return true;
}

// The yardstick: how far two genuine GLs are apart on the same samples (both landed).
double probeSpread(std::size_t chunks, const fs::path& a, const fs::path& b, ProbeFileReader& in) {
  ProbeResultReader ra(a), rb(b);
  gl::ProbeChunk p;
  std::vector<glm::vec4> ca, cb;
  std::vector<std::uint8_t> la, lb;
  double spread = 0;
  for (std::size_t k = 0; k < chunks; ++k) {
    if (!in.read(k, p).empty() || !ra.next(p.size(), ca, la) || !rb.next(p.size(), cb, lb)) break;
    for (std::size_t i = 0; i < p.size(); ++i)
      if (la[i] && lb[i])
        for (int c = 0; c < 3; ++c)
          spread = std::max(spread, double(std::fabs(ca[i][c] - cb[i][c])));
  }
  return spread;
}

// Files of the probe level in TMPDIR, named "lightlab-probes-<pid>-…" (the lightlab command
// removes them on a terminating signal: app/process.cpp), removed when the level ends however it
// ends.
struct ProbeFiles {
  fs::path in;
  std::vector<fs::path> results;
  ProbeFiles(const scene::Scene& scene, const std::vector<std::string>& drivers) {
    const fs::path dir = fs::temp_directory_path();
    const std::string tag = "lightlab-probes-" + std::to_string(::getpid()) + "-" + scene.name;
    in = dir / (tag + ".in");
    for (const auto& d : drivers) results.push_back(dir / (tag + "." + d + ".out"));
  }
  ~ProbeFiles() {
    std::error_code ec;
    fs::remove(in, ec);
    for (const auto& r : results) fs::remove(r, ec);
  }
  ProbeFiles(const ProbeFiles&) = delete;
  ProbeFiles& operator=(const ProbeFiles&) = delete;
};

std::string runProbesInChild(const ProbeChildRunner& child, const scene::Scene& scene,
                             const scene::PreparedScene& prepared, const std::string& driver,
                             const fs::path& in, const fs::path& outFile) {
  ProbeChildRequest request;
  // A file the child can read again, else a built-in scene's name.
  request.scene =
      !scene.sourcePath.empty() && fs::exists(scene.sourcePath) ? scene.sourcePath : scene.name;
  request.width = prepared.width;
  request.height = prepared.height;
  request.driver = driver;
  request.inPath = in.string();
  request.outPath = outFile.string();
  return child(request);
}

// What every level of one scene's comparison shares.
struct SceneRun {
  const scene::Scene& scene;
  const scene::PreparedScene& prepared;
  const CompareOptions& options;
  fs::path dir;                      // the scene's images
  compare::EquationProfile profile;  // which tolerances apply
  bool phong = false;                // GL draws it Gouraud: the probe level judges Phong
  reference::RenderOptions ro;       // the raster levels' reference render
  const std::vector<compare::PixelClass>& classes;  // of the float render's coverage
};

// Each level adds its LevelResult to `out`; false when it could not run (out.error and
// out.exitCode say why).

// GL RGBA8 against the reference's RGBA8 conversion.
bool rasterRgba8Level(const SceneRun& run, compare::SceneResult& out) {
  const reference::RenderOptions& ro = run.ro;
  const std::vector<compare::PixelClass>& classes = run.classes;
  const fs::path& dir = run.dir;
  auto t0 = Clock::now();
  GlRender gl8 =
      renderGl(run.scene, gl::PixelFormat::RGBA8, run.prepared.width, run.prepared.height,
               run.options.driver, gl::defaultBackend(run.options.driver));
  const double gl8Seconds = since(t0);
  if (!gl8.error.empty()) {
    out.error = gl8.error;
    out.exitCode = gl8.exitCode;
    return false;
  }
  reference::RenderOptions ro8 = ro;
  ro8.rgba8 = true;
  ro8.keepSurface = false;  // the image alone: the probes use the float render's surface
  ro8.buffers = reference::RenderBuffers::imageAndCoverage();
  t0 = Clock::now();
  reference::RenderOutput<float> ref8 = reference::render<float>(run.scene, run.prepared, ro8);
  const double ref8Seconds = since(t0);
  compare::LevelResult l;
  l.level = "raster-rgba8";
  l.what = "GL RGBA8 render against the reference's RGBA8 conversion, in 8-bit levels";
  if (run.phong) l.what += " (Gouraud on both sides)";
  l.comparison = compare::compareImages(gl8.color, ref8.color, classes,
                                        compare::raster8Tolerance(run.profile), 255.0);
  l.glSeconds = gl8Seconds;
  l.referenceSeconds = ref8Seconds;
  l.heatmapScale = heatScale(l.comparison);  // in levels; the images hold level/255
  if (run.options.writeImages)
    if (auto e = writeLevelImages(dir, l.level, gl8.color, ref8.color, classes,
                                  l.heatmapScale / 255.0, true, l.images);
        !e.empty()) {
      out.error = e;
      out.exitCode = imageWriteExit(e);
      return false;
    }
  out.levels.push_back(std::move(l));
  return true;
}

// GL's lit vertex colours (feedback) against the reference's.
bool vertexLevel(const SceneRun& run, compare::SceneResult& out) {
  Clock::time_point t0;
  // GL's lit vertex colours (feedback, llvmpipe: softpipe crashes in feedback mode) against
  // the reference's, vertex by vertex; x of the "pixel" is the vertex's index, objects
  // concatenated. Front colours: points have no facing.
  auto created = gl::createBackend({gl::BackendKind::OSMesa, run.options.driver, run.prepared.width,
                                    run.prepared.height, gl::PixelFormat::RGBA32F});
  if (!created.backend) {
    out.error = created.error;
    out.exitCode = kExitEnvironment;
    return false;
  }
  t0 = Clock::now();
  gl::FeedbackResult fb = gl::feedbackVertexColors(*created.backend, run.scene, run.prepared);
  const double glSeconds = since(t0);
  if (!fb.ok()) {
    out.error = "feedback: " + fb.error;
    out.exitCode = kExitFailed;
    return false;
  }
  t0 = Clock::now();
  std::vector<glm::vec4> glColors, refColors;
  for (std::size_t o = 0; o < run.scene.objects.size(); ++o) {
    const scene::Mesh& mesh = *run.prepared.objects[o].mesh;
    const glm::mat4& m = run.prepared.objects[o].eyeFromObject;
    const reference::Lighting<float> lighting(
        reference::makeSetup<float>(run.scene, run.prepared, o));
    const auto normals = reference::makeNormalTransform<float>(m, run.scene.render.normalize);
    for (std::size_t v = 0; v < mesh.positions.size(); ++v) {
      const gl::FeedbackVertex& f = fb.objects[o].vertices[v];
      if (!f.present) continue;  // clipped
      const auto c = lighting.shade(reference::eyePosition<float>(m, mesh.positions[v]),
                                    reference::eyeNormal(normals, mesh.normals[v]), false);
      glColors.push_back(f.color);
      refColors.push_back(c.primary);
    }
  }
  const double refSeconds = since(t0);
  const int n = int(glColors.size());
  image::Image gi(std::max(n, 1), 1), ri(std::max(n, 1), 1);
  std::vector<compare::PixelClass> vc(std::size_t(std::max(n, 1)), compare::PixelClass::Background);
  for (int i = 0; i < n; ++i) {
    vc[std::size_t(i)] = compare::PixelClass::Interior;
    for (int c = 0; c < 4; ++c) {
      gi.at(i, 0)[c] = glColors[std::size_t(i)][c];
      ri.at(i, 0)[c] = refColors[std::size_t(i)][c];
    }
  }
  compare::LevelResult l;
  l.level = "vertex";
  l.what = "GL's lit vertex colours (feedback, GL_3D_COLOR) against the reference's, " +
           std::to_string(n) + " vertices (worst x = vertex index, objects concatenated)";
  l.comparison = compare::compareImages(gi, ri, vc, compare::vertexTolerance(run.profile), 1.0);
  l.glSeconds = glSeconds;
  l.referenceSeconds = refSeconds;
  out.levels.push_back(std::move(l));
  return true;
}

// GL's equation at one probe point per interior pixel, on the process's driver and, through
// CompareOptions::probeChild, on softpipe.
bool probeLevel(const SceneRun& run, compare::SceneResult& out) {
  const reference::RenderOptions& ro = run.ro;
  const std::vector<compare::PixelClass>& classes = run.classes;
  const fs::path& dir = run.dir;
  Clock::time_point t0;
  std::vector<std::string> drivers = {run.options.driver};
  if (run.options.driver == "llvmpipe" && run.options.probeChild) drivers.push_back("softpipe");
  const ProbeFiles files(run.scene, drivers);
  {
    // The surface the probes sit on: the raster render's, or for a phong scene the Phong one.
    reference::RenderOptions rp = ro;
    if (run.phong) rp.shade = scene::Shade::Phong;
    rp.keepSurface = true;
    rp.buffers.frontFacing = rp.buffers.surface = true;
    const reference::RenderOutput<float> surface =
        reference::render<float>(run.scene, run.prepared, rp);
    if (!surface.error.empty()) {
      out.error = "reference: " + surface.error;
      out.exitCode = kExitFailed;
      return false;
    }
    const std::size_t chunk = run.options.probeChunk > 0 ? run.options.probeChunk : kProbeChunk;
    if (auto e = writeProbeFile(files.in, run.scene, surface, classes, chunk); !e.empty()) {
      out.error = "probe (" + run.options.driver + "): " + e;
      out.exitCode = kExitFailed;
      return false;
    }
  }
  ProbeFileReader in;
  if (auto e = in.open(files.in); !e.empty()) {
    out.error = "probe (" + run.options.driver + "): " + e;
    out.exitCode = kExitFailed;
    return false;
  }
  // GL at the probes, every driver, before any probe image exists: the child first, while
  // this process holds no image; its error, if any, is reported where its level stands.
  std::vector<std::string> errors(drivers.size());
  std::vector<double> glSeconds(drivers.size(), 0.0);
  for (std::size_t d = drivers.size(); d-- > 0;) {
    t0 = Clock::now();
    errors[d] =
        drivers[d] == run.options.driver
            ? runProbesToFile(run.scene, run.prepared, drivers[d], files.in, files.results[d])
            : runProbesInChild(run.options.probeChild, run.scene, run.prepared, drivers[d],
                               files.in, files.results[d]);
    glSeconds[d] = since(t0);
  }
  t0 = Clock::now();
  image::Image ri;
  if (auto e = referenceAtProbes(run.scene, run.prepared, in, ri); !e.empty()) {
    out.error = "probe (" + run.options.driver + "): " + e;
    out.exitCode = kExitFailed;
    return false;
  }
  const double refSeconds = since(t0);
  for (std::size_t d = 0; d < drivers.size(); ++d) {
    const std::string& driver = drivers[d];
    if (!errors[d].empty()) {
      out.error = "probe (" + driver + "): " + errors[d];
      out.exitCode = kExitFailed;
      return false;
    }
    image::Image gi;
    std::vector<compare::PixelClass> pc;
    if (!probeImage(in, files.results[d], run.prepared.width, run.prepared.height, gi, pc)) {
      out.error = "probe (" + driver + "): " +
                  (driver == run.options.driver
                       ? "cannot read " + files.results[d].string()
                       : "the " + driver + " child process wrote no usable result");
      out.exitCode = kExitFailed;
      return false;
    }
    compare::LevelResult l;
    l.level = "probe-" + driver;
    l.what = "GL " + driver + "'s equation at one GL_POINT per interior pixel (the reference's " +
             (run.phong ? "Phong-interpolated" : "interpolated") +
             " eye position and normal) against the reference's equation at the same inputs";
    l.comparison = compare::compareImages(gi, ri, pc, compare::probeTolerance(run.profile), 1.0);
    l.glSeconds = glSeconds[d];
    l.referenceSeconds = refSeconds;
    l.heatmapScale = heatScale(l.comparison);
    if (run.options.writeImages)
      if (auto e = writeLevelImages(dir, l.level, gi, ri, pc, l.heatmapScale, false, l.images);
          !e.empty()) {
        out.error = e;
        out.exitCode = imageWriteExit(e);
        return false;
      }
    out.levels.push_back(std::move(l));
  }
  if (drivers.size() == 2)
    out.probeSpread = probeSpread(in.chunks(), files.results[0], files.results[1], in);
  return true;
}

}  // namespace

compare::SceneResult compareScene(const scene::Scene& sceneIn, const CompareOptions& options) {
  compare::SceneResult out;
  out.scene = sceneIn.name;
  out.title = sceneIn.info.title;
  out.notice = sceneIn.info.notice;
  if (auto refusals = scene::glRefusals(sceneIn); !refusals.empty()) {
    out.error = "GL cannot render this scene (target = \"reference\"): " + refusals.front();
    out.exitCode = kExitBadInput;
    return out;
  }
  const compare::EquationProfile profile = compare::profileOf(sceneIn);
  const scene::PreparedScene prepared = scene::prepare(sceneIn, options.width, options.height);
  // Measured (docs/performance.md, target 5): `lightlab compare watt-kd-ks --size 4096x4096`
  // peaks at 1,151,528 KiB summed over the process tree (the softpipe child 922,748 KiB while
  // this process holds 225,692), 70.3 bytes a pixel with every fixed cost in it; this process
  // alone 1,082,392 KiB, in the GL float render. 80 leaves 14 % headroom and stays above
  // glBytesPerPixel(true) (68, the GL float render's own check, memory.cpp).
  if (std::string memory =
          checkMemory("compare (every level)", prepared.width, prepared.height, 80.0);
      !memory.empty()) {
    out.error = memory;
    out.exitCode = kExitBadInput;
    return out;
  }
  const fs::path dir = fs::path(options.outDir) / sceneIn.name;

  // GL, float buffer cleared to −1 (coverage), and RGBA8.
  scene::Scene coverageScene = sceneIn;
  coverageScene.image.background = glm::vec4(kUncovered);
  auto t0 = Clock::now();
  GlRender glFloat = renderGl(coverageScene, gl::PixelFormat::RGBA32F, prepared.width,
                              prepared.height, options.driver, gl::defaultBackend(options.driver));
  const double glFloatSeconds = since(t0);
  if (!glFloat.error.empty()) {
    out.error = glFloat.error;
    out.exitCode = glFloat.exitCode;
    return out;
  }
  out.provenance = provenanceOf(glFloat.context);
  // The reference rasterizes the way GL's buffer was drawn (OSMesa's y-down buffer, or an FBO).
  const bool yDown = glFloat.yDown;

  compare::Coverage coverage;
  coverage.width = prepared.width;
  coverage.height = prepared.height;
  coverage.gl.resize(std::size_t(prepared.width) * std::size_t(prepared.height));
  for (std::size_t i = 0; i < coverage.gl.size(); ++i)
    coverage.gl[i] = glFloat.color.pixels[i * 4 + 3] != kUncovered;
  // The images shown carry the scene's background where nothing was drawn.
  for (std::size_t i = 0; i < coverage.gl.size(); ++i)
    if (!coverage.gl[i])
      for (int c = 0; c < 4; ++c) glFloat.color.pixels[i * 4 + c] = sceneIn.image.background[c];

  reference::RenderOptions ro;
  ro.yDown = yDown;
  // GL rasterizes a "phong" scene with GL_SMOOTH (fixed-function GL has no per-pixel
  // lighting): the raster levels compare like with like; the probe level judges Phong.
  const bool phong = sceneIn.render.shade == scene::Shade::Phong;
  if (phong) ro.shade = scene::Shade::Smooth;
  const bool probes = wants(options, "probe");
  // Only the buffers read below (docs/performance.md, target 5: at 4096² each float RGBA
  // buffer is 256 MiB): the image and the coverage (object); not the colour in T, the triangle
  // ids or the depth. The probes' surface is rendered at the probe level, once the raster
  // levels' buffers are gone.
  ro.buffers = reference::RenderBuffers::imageAndCoverage();
  t0 = Clock::now();
  reference::RenderOutput<float> ref = reference::render<float>(sceneIn, prepared, ro);
  const double refFloatSeconds = since(t0);
  if (!ref.error.empty()) {
    out.error = "reference: " + ref.error;
    out.exitCode = kExitFailed;
    return out;
  }
  coverage.reference.resize(coverage.gl.size());
  for (std::size_t i = 0; i < coverage.reference.size(); ++i)
    coverage.reference[i] = ref.object[i] != reference::kNoObject;
  const std::vector<compare::PixelClass> classes = compare::classify(coverage);
  coverage = {};
  ref.object = {};
  out.coverageMismatches = std::size_t(
      std::count(classes.begin(), classes.end(), compare::PixelClass::CoverageMismatch));

  if (wants(options, "raster-float")) {
    compare::LevelResult l;
    l.level = "raster-float";
    l.what = "GL RGBA32F render against the reference in float, pixel by pixel";
    if (phong) l.what += " (Gouraud on both sides: GL has no per-pixel lighting)";
    l.comparison = compare::compareImages(glFloat.color, ref.color, classes,
                                          compare::rasterFloatTolerance(profile), 1.0);
    l.glSeconds = glFloatSeconds;
    l.referenceSeconds = refFloatSeconds;
    l.heatmapScale = heatScale(l.comparison);
    if (options.writeImages)
      if (auto e = writeLevelImages(dir, l.level, glFloat.color, ref.color, classes, l.heatmapScale,
                                    false, l.images);
          !e.empty()) {
        out.error = e;
        out.exitCode = imageWriteExit(e);
        return out;
      }
    out.levels.push_back(std::move(l));
  }
  // Every level below draws its own: the float images go before they do.
  glFloat.color = {};
  ref = {};

  SceneRun run{sceneIn, prepared, options, dir, profile, phong, ro, classes};
  if (wants(options, "raster-rgba8") && !rasterRgba8Level(run, out)) return out;
  if (wants(options, "vertex") && options.driver == "llvmpipe" && !vertexLevel(run, out))
    return out;
  if (probes && !probeLevel(run, out)) return out;
  out.exitCode = out.pass() ? kExitOk : kExitFailed;
  return out;
}

ProbeChildOutcome runProbeChild(const scene::Scene& scene, int width, int height,
                                const std::string& driver, const std::string& inPath,
                                const std::string& outPath) {
  const scene::PreparedScene prepared = scene::prepare(scene, width, height);
  ProbeChildOutcome out;
  if (auto e = runProbesToFile(scene, prepared, driver, inPath, outPath); !e.empty()) {
    out.error = "probe (" + driver + "): " + e;
    out.exitCode =
        e.find("not a probe file") != std::string::npos ? kExitBadInput : kExitEnvironment;
  }
  return out;
}

}  // namespace lightlab::verify
