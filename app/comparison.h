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
};

compare::SceneResult compareScene(const scene::Scene& scene, const CompareOptions& options);

// GL_RENDERER, GL_VERSION, commit, CPU features, LP_NUM_THREADS (DESIGN.md: provenance).
compare::Provenance provenanceOf(const gl::ContextInfo& context);

}  // namespace lightlab::app
