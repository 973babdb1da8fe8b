// GL against the reference for one scene, at each level the scene supports; shared by
// `compare` and `conform`.
#pragma once

#include "compare/report.h"
#include "gl/backend.h"
#include "image/image.h"
#include "scene/scene.h"

#include <string>
#include <vector>

namespace lightlab::app {

struct CompareOptions {
  std::string outDir;               // images are written here (per scene: outDir/<scene>/…)
  std::vector<std::string> levels;  // empty: every level the scene supports
  std::string driver = "llvmpipe";
  int width = 0, height = 0;  // 0: the scene's size
  bool writeImages = true;
  // This program's path, to run the probe level on softpipe in a child process (OSMesa picks
  // its driver once per process); empty: the probe level runs on `driver` only.
  std::string probeChildExe;
};

compare::SceneResult compareScene(const scene::Scene& scene, const CompareOptions& options);

// The child's side of the probe level: probes from inPath, GL's colours to outPath.
int runProbeChild(const scene::Scene& scene, int width, int height, const std::string& driver,
                  const std::string& inPath, const std::string& outPath);

// GL_RENDERER, GL_VERSION, commit, CPU features, LP_NUM_THREADS (DESIGN.md: provenance).
compare::Provenance provenanceOf(const gl::ContextInfo& context);

}  // namespace lightlab::app
