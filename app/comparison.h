// GL against the reference for one scene, at each level the scene supports; shared by
// `compare` and `conform`.
#pragma once

#include "compare/compare.h"
#include "gl/backend.h"
#include "image/image.h"
#include "scene/scene.h"

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace lightlab::app {

struct LevelResult {
  std::string level;  // "raster-float", "raster-rgba8", "vertex", "probe-llvmpipe", …
  std::string what;   // one line: what is compared with what
  compare::Comparison comparison;
  double glSeconds = 0, referenceSeconds = 0;
  std::vector<std::string> images;  // written files, relative to the output directory
};

struct SceneComparison {
  std::string scene;
  std::string title;
  gl::ContextInfo context;
  std::vector<LevelResult> levels;
  std::size_t coverageMismatches = 0;  // raster: pixels exactly one renderer covers
  std::string error;                   // why the comparison could not run
  int exitCode = 0;                    // 0 pass, 1 fail, 2/3 as DESIGN.md
  bool pass() const;
};

struct CompareOptions {
  std::string outDir;               // images are written here (per scene: outDir/<scene>/…)
  std::vector<std::string> levels;  // empty: every level the scene supports
  std::string driver = "llvmpipe";
  int width = 0, height = 0;  // 0: the scene's size
  bool writeImages = true;
};

SceneComparison compareScene(const scene::Scene& scene, const CompareOptions& options);

nlohmann::json toJson(const SceneComparison& c);
nlohmann::json toJson(const compare::Comparison& c);
nlohmann::json provenanceJson(const gl::ContextInfo& context);

// The idiff-like summary: one line per level, PASS/FAIL and the worst pixel.
std::string summary(const SceneComparison& c);

}  // namespace lightlab::app
