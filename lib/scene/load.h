// Scene files (TOML, toml++): loading and validation with file:line:col diagnostics.
#pragma once

#include "scene/scene.h"

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace lightlab::scene {

// Limits the loader enforces (docs/scene-format.md); GL's own ranges are cited where they apply.
inline constexpr int kMaxImageSide = 16384;              // width, height in [1, 16384]
inline constexpr long long kMaxImagePixels = 1LL << 26;  // 64 Mpixels (8192 × 8192)
inline constexpr int kMaxTessellation = 4096;            // slices, stacks, sides, rings, divisions
inline constexpr long long kMaxSceneTriangles = 16'000'000;  // drawn, over all objects
inline constexpr int kMaxObjects = 65536;                    // [[objects]] plus grid cells
inline constexpr int kMaxGridSide = 256;                     // rows, columns of one grid
inline constexpr float kGlMaxShininess = 128.0f;     // glMaterial GL_SHININESS: [0, 128] (§2.14.1)
inline constexpr float kGlMaxSpotExponent = 128.0f;  // glLight GL_SPOT_EXPONENT: [0, 128]
inline constexpr float kGlMaxSpotCutoff = 90.0f;     // glLight GL_SPOT_CUTOFF: [0, 90] or 180

struct Diagnostic {
  std::string file;        // as given to the loader
  int line = 0;            // 1-based
  int column = 0;          // 1-based
  std::string path;        // TOML path with 0-based indices: objects[2].material.shininess
  std::string message;     // e.g. "shininess 200 is outside GL's range [0, 128] (§2.14.1)"
  std::string sourceLine;  // the offending line of the file, for the caret display

  // "file:line:col: error: path: message\n  <line>\n  ^" (no trailing newline). Without a
  // path (TOML syntax errors) the "path: " part is left out; at line 0 (an unreadable file)
  // the source and caret lines are too.
  std::string format() const;
};

struct LoadResult {
  std::optional<Scene> scene;           // set when there is no error
  std::vector<Diagnostic> diagnostics;  // errors, in file order
  bool ok() const { return scene.has_value(); }
};

// Parses `text` as if read from `fileName` (the name appears in diagnostics).
LoadResult parseScene(std::string_view text, const std::string& fileName);
// Reads and parses a file; an unreadable file is a diagnostic at 0:0.
LoadResult loadScene(const std::string& path, std::string* source = nullptr);

// Why GL would refuse this scene (target = "reference" with values outside GL's ranges);
// empty when GL can render it. Each entry names the value and the rule.
std::vector<std::string> glRefusals(const Scene& scene);

}  // namespace lightlab::scene
