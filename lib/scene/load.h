// Scene files (TOML, toml++): loading and validation with file:line:col diagnostics.
#pragma once

#include "scene/scene.h"

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace lightlab::scene {

// Limits the loader enforces (docs/scene-format.md). GL's own ranges (shininess, spot exponent
// and cutoff, attenuation) are in scene/ranges.h.
inline constexpr int kMaxImageSide = 16384;              // width, height in [1, 16384]
inline constexpr long long kMaxImagePixels = 1LL << 26;  // 64 Mpixels (8192 × 8192)
inline constexpr int kMaxTessellation = 4096;            // slices, stacks, sides, rings, divisions
// The least tessellation of each key (the editor clamps to the same): a sphere needs two stacks
// (two fans), a tube is fine with one.
inline constexpr int kMinSlices = 3;                         // sphere, cylinder
inline constexpr int kMinSphereStacks = 2;                   // sphere
inline constexpr int kMinCylinderStacks = 1;                 // cylinder
inline constexpr int kMinSidesRings = 3;                     // torus: sides, rings
inline constexpr int kMinDivisions = 1;                      // plane, cube
inline constexpr long long kMaxSceneTriangles = 16'000'000;  // drawn, over all objects
inline constexpr int kMaxObjects = 65536;                    // [[objects]] plus grid cells
inline constexpr int kMaxGridSide = 256;                     // rows, columns of one grid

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

// The known name closest to `name`, for a "did you mean" (the one rule the loader's key
// suggestions use: case-insensitive edit distance within a third of the longer name, or one
// name starting the other); none when nothing is close.
std::optional<std::string_view> closestName(std::string_view name,
                                            const std::vector<std::string_view>& known);

// Why GL would refuse this scene (target = "reference" with values outside GL's ranges);
// empty when GL can render it. Each entry names the value and the rule.
std::vector<std::string> glRefusals(const Scene& scene);

}  // namespace lightlab::scene
