// The study's measurements (lightlab study): per scene, every renderer and precision against
// the truth (the reference in long double) with its run time, and the Pareto front; the shading
// study of the lecture's 7.3 — flat, Gouraud and Phong on one sphere at several tessellations
// against the exact sphere (ray-cast per pixel, lit in long double), for the reference and for
// genuine GL. GL on a second driver runs in another process, which app/ starts (OtherDriver);
// this library draws on the process's own driver only.
#pragma once

#include "gl/backend.h"
#include "image/image.h"
#include "scene/prepared.h"
#include "scene/scene.h"
#include "verify/outcome.h"

#include <nlohmann/json.hpp>

#include <array>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace lightlab::verify::study {

// --- Timing and error ----------------------------------------------------------------------

struct Timing {
  double setup = -1;         // context creation (GL); −1: none
  double first = 0;          // the first frame
  std::vector<double> runs;  // the frames after it
  double median() const {
    if (runs.empty()) return first;
    std::vector<double> r = runs;
    std::sort(r.begin(), r.end());
    const std::size_t n = r.size();
    return n % 2 ? r[n / 2] : 0.5 * (r[n / 2 - 1] + r[n / 2]);
  }
};

nlohmann::json toJson(const Timing& t);

// Runs f() 1 + runs times: the first frame apart, then the others.
template <class F>
Timing timeRuns(int runs, F&& f) {
  Timing t;
  for (int r = 0; r <= runs; ++r) {
    const auto start = std::chrono::steady_clock::now();
    f();
    const double s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (r == 0)
      t.first = s;
    else
      t.runs.push_back(s);
  }
  return t;
}

struct ErrorStats {
  double maxAbs = 0, meanAbs = 0;   // over the channels of the pixels both cover
  std::size_t pixels = 0;           // covered by both
  std::size_t coverageDiffers = 0;  // covered by one only
  int worstX = -1, worstY = -1;
};

nlohmann::json toJson(const ErrorStats& e);

// --- GL: the scene drawn (flat, smooth) or probed per pixel (phong) ------------------------

struct GlOutcome {
  image::Image color;                 // RGBA (an RGBA8 buffer as bytes / 255), row 0 at the top
  std::vector<std::uint8_t> covered;  // per pixel
  Timing timing;
  double interpolation = 0;  // phong: of each frame, the reference's per-pixel surface (median)
  std::size_t misses = 0;    // phong: probes that did not land on their pixel
  std::string renderer, version, error;
  int exitCode = kExitOk;
};

// Genuine GL on OSMesa with `driver` (the process's: OSMesa reads GALLIUM_DRIVER once, at the first
// context). Flat and smooth scenes are drawn; a phong scene is GL's own equation at one probe point
// per pixel (the reference's interpolated eye position and normal, levels.h). Coverage: for a float
// buffer cleared to −1 (no lit colour is negative, §2.14.6) a pixel is covered when its alpha is
// not −1; for RGBA8 the caller clears to alpha 0 and its materials have alpha 1.
GlOutcome runGl(const scene::Scene& sceneIn, const scene::PreparedScene& prepared,
                const std::string& driver, int runs, gl::PixelFormat format, int threads);

// The other driver's child process, library side. The child prints childResult's line (GL's
// result; its image written raw to imageFile, RGBA float, alpha −1 where not covered) or
// childFailure's. readChildResult is the parent's side: the child's stdout and its image read
// back (the file removed then); `status` says how the child ended, for when it printed no line.
nlohmann::json childResult(GlOutcome& g, const std::string& imageFile, int width, int height);
nlohmann::json childFailure(const std::string& error, int exitCode);
GlOutcome readChildResult(const std::string& stdoutText, const std::string& status,
                          const std::string& imageFile, int width, int height);

// --- Part 1: the scenes --------------------------------------------------------------------

struct StudyOptions {
  int runs = 5;     // frames timed after the first
  int threads = 0;  // the reference's (0: every core)
  std::vector<int> slices{8, 16, 32, 64, 128, 256};
  int shadingSize = 256;
  bool noSoftpipe = false;
};
// Progress: called with what is measured next.
using Step = std::function<void(const std::string&)>;
// GL on another driver (softpipe), in another process: the scene (its file, else its built-in
// name) at width × height, with the StudyOptions' runs and threads.
using OtherDriver = std::function<GlOutcome(const std::string& sceneArg, const std::string& driver,
                                            int width, int height)>;

struct Variant {
  std::string name;    // "GL llvmpipe", "reference float (specialized)", …
  std::string detail;  // how it was made
  bool gl = false, truth = false, ran = false, pareto = false;
  std::string why;  // not run, or failed: why
  Timing timing;
  double interpolation = 0;  // GL phong: of each frame, the surface interpolation (median)
  ErrorStats error;
  std::string renderer;
  double time() const { return timing.median(); }
};

struct SceneStudy {
  std::string name, title, hash, arg, error;
  int width = 0, height = 0;
  std::size_t triangles = 0;
  bool models = false, phong = false;
  std::vector<std::string> refusals;
  std::vector<Variant> variants;
};

// Marks (flag(p) = true) the points no other point beats in both time and error.
template <class P, class Time, class Error, class Flag>
void markPareto(std::vector<P*>& points, Time&& time, Error&& error, Flag&& flag) {
  for (P* p : points) {
    flag(*p) = true;
    for (const P* q : points) {
      if (q == p) continue;
      const bool noWorse = time(*q) <= time(*p) && error(*q) <= error(*p);
      const bool better = time(*q) < time(*p) || error(*q) < error(*p);
      if (noWorse && better) {
        flag(*p) = false;
        break;
      }
    }
  }
}

// Every variant of one scene against the truth; `hash` identifies the scene's source.
SceneStudy studyScene(const scene::Scene& s, const std::string& arg, const std::string& hash,
                      const StudyOptions& a, int width, int height, const OtherDriver& otherDriver,
                      const Step& step);
// How many steps studyScene reports for the scene.
std::size_t sceneSteps(const scene::Scene& s);

// --- Part 2: the shading study (7.3) ---------------------------------------------------------

struct ShadingPoint {
  std::string renderer;  // "reference float" | "GL llvmpipe"
  std::string method;    // "flat" | "gouraud" | "phong"
  int slices = 0, stacks = 0;
  std::size_t triangles = 0;
  Timing timing;
  double interpolation = 0;  // GL phong: of each frame, the surface interpolation (median)
  // In 8-bit levels, over the RGB of the pixels both cover: kMax the largest, kInterior the
  // largest away from the silhouettes (the pixel and its 8 neighbours covered by both), kMean.
  std::array<double, 3> error{};
  std::array<bool, 3> pareto{};
  std::size_t pixels = 0, interiorPixels = 0, coverageDiffers = 0, misses = 0;
  bool ran = false;
  std::string why;
  double time() const { return timing.median(); }
};

enum Metric { kMax = 0, kInterior = 1, kMean = 2 };
inline constexpr const char* kMetricNames[] = {"max error", "max error away from the silhouette",
                                               "mean error"};

struct ShadingStudy {
  std::string error, glRenderer, scene;
  int size = 0;
  double glContext = -1;
  std::size_t exactPixels = 0;
  std::vector<ShadingPoint> points;
  std::string glMissing;  // why there is no GL part
};

// The exact sphere: for each pixel centre the eye-space ray (ortho or perspective, row 0 at
// the top), its first hit on the true sphere (centre and radius from the object's model matrix;
// a rigid view keeps the radius), the true normal (P − C)/r, lit by GL's equation in long
// double, quantized to 8 bits as llvmpipe writes RGBA8. Covered where the ray hits.
struct ExactImage {
  std::vector<std::array<std::uint8_t, 3>> levels;
  std::vector<std::uint8_t> covered;
};

ExactImage exactSphere(const scene::Scene& s, const scene::PreparedScene& prepared);

// The study's scene: `gouraud` (the built-in shading-gouraud): its light, light model and material
// on one sphere at the origin, poles up, filling an ortho view (the lecture's case where flat
// shading is valid: directional light, parallel projection).
std::optional<scene::Scene> shadingScene(const scene::Scene& gouraud, int size);

// Every tessellation × method × renderer against the exact sphere. `gouraud`: the built-in
// shading-gouraud, nullopt when it is missing (the study's error then says so).
ShadingStudy studyShading(const StudyOptions& a, const std::optional<scene::Scene>& gouraud,
                          const Step& step);
// How many steps studyShading reports.
std::size_t shadingSteps(const StudyOptions& a);

// For each threshold, the fastest point whose error is at most it.
struct Fastest {
  double threshold = 0;
  const ShadingPoint* best = nullptr;
  std::map<std::string, const ShadingPoint*> perSeries;  // "renderer method" → fastest
};

std::vector<Fastest> fastest(const ShadingStudy& st, Metric metric,
                             const std::vector<double>& thresholds);

// The thresholds asked about, per metric (8-bit levels).
inline const std::array<std::vector<double>, 3> kThresholds{
    {{64, 32, 16, 8, 4, 2, 1}, {32, 16, 8, 4, 2, 1}, {8, 4, 2, 1, 0.5, 0.25}}};

std::string methodName(const std::string& m);  // "flat", "Gouraud", "Phong"

// The answer in words, per threshold: the fastest point, then each method's cheapest (any
// renderer), or that it does not get there within the tessellations tried.
std::vector<std::string> conclusion(const ShadingStudy& st, Metric metric,
                                    const std::vector<Fastest>& rows);

nlohmann::json toJson(const SceneStudy& st);
nlohmann::json toJson(const ShadingStudy& st);

}  // namespace lightlab::verify::study
