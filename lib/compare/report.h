// Comparison results and their reports: JSON, the idiff-like summary, and the self-contained
// HTML pages of `conform` (index with a verdict per scene and level, one page per scene).
#pragma once

#include "compare/compare.h"
#include "compare/format.h"
#include "compare/html.h"

#include <nlohmann/json.hpp>

#include <map>
#include <string>
#include <vector>

namespace lightlab::compare {

struct LevelResult {
  std::string level;  // "raster-float", "raster-rgba8", "vertex", "probe-llvmpipe", …
  std::string what;   // one line: what is compared with what
  Comparison comparison;
  double glSeconds = 0, referenceSeconds = 0;
  std::vector<std::string> images;  // written files, relative to the scene's directory
  double heatmapScale = 0;          // full scale of the heatmap, in the comparison's unit
  std::string expected;             // set when a known deviation explains a failure: its `why`
};

struct Provenance {
  std::map<std::string, std::string> fields;  // GL_RENDERER, GL_VERSION, commit, cpu, …
};

// A case of the stability suite (lightlab stability, docs/stability.md) that concerns the
// scene: its LightingKey has every feature the case's has (a scene without spot lights gets no
// spot case), judged on the comparison's GL driver and the reference against __float128.
struct StabilityCheck {
  std::string name, family, what;
  std::string verdict;    // ok | deviation | undefined | refused
  std::string why;        // one line: what decided the verdict
  double worstRatio = 0;  // the largest GL error over its allowance, over the GL levels run
  bool known = false;     // a deviation the known-deviations list explains
};

struct SceneStability {
  bool run = false;
  std::vector<std::string> features;  // the scene's key: "spot", "attenuated", "two-side", …
  std::vector<StabilityCheck> checks;
  std::string error;  // why the checks could not run
  std::size_t unexpectedDeviations() const;
};

struct SceneResult {
  std::string scene, title, notice, sceneHash;
  SceneStability stability;
  std::vector<LevelResult> levels;
  std::size_t coverageMismatches = 0;
  double probeSpread = -1;  // max |llvmpipe − softpipe| over the probes; < 0: not measured
  std::string error;        // why the comparison could not run
  int exitCode = 0;         // 0 pass, 1 fail, 2 bad input, 3 no GL (verify/outcome.h)
  Provenance provenance;
  bool pass() const;       // every level passed
  bool explained() const;  // every failing level, and every stability deviation, is known
};

nlohmann::json toJson(const Comparison& c);
nlohmann::json toJson(const SceneStability& s);  // null when the checks were not run
nlohmann::json toJson(const SceneResult& r);
std::string summary(const SceneResult& r);  // one line per level, PASS/FAIL, worst pixel

// Known GL deviations (conform --expected): each entry explains one (scene, level) failure.
struct ExpectedDeviation {
  std::string scene, level, what, why, reproduction;
};
// Parses the JSON list; on error returns false with a message naming the entry.
bool parseExpected(const std::string& jsonText, const std::string& fileName,
                   std::vector<ExpectedDeviation>& out, std::string& error);

struct ConformReport {
  std::vector<SceneResult> scenes;
  Provenance provenance;
  std::vector<ExpectedDeviation> expected;
  std::vector<std::string> staleExpected;  // entries whose failure no longer happens
  std::vector<std::string> changes;        // against --baseline: regressions first, then fixes
  double seconds = 0;
};

// Marks failing levels that an entry explains and lists entries that no longer apply.
void applyExpected(ConformReport& report);
// Regressions and fixes against an earlier report's JSON.
std::vector<std::string> diffBaseline(const ConformReport& report, const nlohmann::json& old);

nlohmann::json toJson(const ConformReport& r);
std::string indexHtml(const ConformReport& r);
std::string scenePageHtml(const SceneResult& r, const Provenance& p);
std::string junitXml(const ConformReport& r);

}  // namespace lightlab::compare
