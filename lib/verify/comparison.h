// GL against the reference for one scene, at each level the scene supports; shared by
// `compare` and `conform`.
#pragma once

#include "compare/report.h"
#include "gl/backend.h"
#include "image/image.h"
#include "scene/scene.h"

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

namespace lightlab::verify {

// The probe level on another Gallium driver: OSMesa picks its driver once per process, so the
// GL part runs in another process, which app/ starts (this program again, `compare SCENE
// --probe-child-in IN --probe-child-out OUT` with GALLIUM_DRIVER set): it reads the probes
// from inPath and writes GL's colours to outPath (runProbeChild). Returns "" when it did,
// else why not.
struct ProbeChildRequest {
  std::string scene;  // a file the child can read again, else a built-in scene's name
  int width = 0, height = 0;
  std::string driver, inPath, outPath;
};
using ProbeChildRunner = std::function<std::string(const ProbeChildRequest&)>;

struct CompareOptions {
  std::string outDir;               // images are written here (per scene: outDir/<scene>/…)
  std::vector<std::string> levels;  // empty: every level the scene supports
  std::string driver = "llvmpipe";
  int width = 0, height = 0;  // 0: the scene's size
  bool writeImages = true;
  // Runs the probe level on softpipe in another process; empty: the probe level runs on
  // `driver` only.
  ProbeChildRunner probeChild;
  // Probes per chunk of the probe level (0: kProbeChunk); the results do not depend on it.
  std::size_t probeChunk = 0;
};

// Probes held at once by the probe level, in the parent and in the child: a chunk costs about
// 82 bytes a probe (the probe 37, GL's arrays of it 28, its colours and landings 17), so 2^20
// probes are 82 MiB, a third of one 4096² float RGBA image (256 MiB) — small beside GL's own
// buffers at that size (about 2.2 images for llvmpipe, measured); all the probes together
// cost one byte each beyond that (gl::probePointsInChunks' landings). docs/performance.md,
// target 5.
constexpr std::size_t kProbeChunk = std::size_t(1) << 20;

compare::SceneResult compareScene(const scene::Scene& scene, const CompareOptions& options);

// The child's side of the probe level: probes from inPath, GL's colours to outPath, on this
// process's driver. "" when done; else the error, with its outcome (kExitBadInput for a file
// that is not a probe file, kExitEnvironment otherwise).
struct ProbeChildOutcome {
  std::string error;
  int exitCode = 0;
};
ProbeChildOutcome runProbeChild(const scene::Scene& scene, int width, int height,
                                const std::string& driver, const std::string& inPath,
                                const std::string& outPath);

}  // namespace lightlab::verify
