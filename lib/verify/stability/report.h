// The stability report: one line per case on stdout, stability.json and index.html in the
// report folder, and per deviation its reproduction (a scene file and a C program).
#pragma once

#include "verify/stability/verdict.h"

#include <nlohmann/json.hpp>

#include <map>
#include <optional>
#include <string>
#include <vector>

namespace lightlab::verify::stability {

// A known deviation (tests/expected_stability.json: {"deviations": [{"case", "what", "why",
// "reproduction"}]}, the shape of conform's tests/expected_deviations.json with "case" in place
// of "scene" and "level").
struct ExpectedDeviation {
  std::string caseName, what, why, reproduction;
};
bool parseExpectedStability(const std::string& text, const std::string& fileName,
                            std::vector<ExpectedDeviation>& out, std::string& error);

// Whether the list names the case.
bool isListed(const std::vector<ExpectedDeviation>& expected, const std::string& caseName);

// The suite's verdicts against the known list: per verdict name the cases, the deviations the
// list does not name, the bound violations (the reference's own float error over its bound),
// and the listed cases that ran and are no longer deviations.
struct SuiteTally {
  std::map<std::string, int> counts;
  int unexpected = 0, violations = 0;
  std::vector<std::string> noLongerHappen;
};
SuiteTally tallySuite(const std::vector<CaseResult>& results,
                      const std::vector<ExpectedDeviation>& expected);

struct ReproductionFiles {
  std::string caseName;
  std::string dir;       // relative to the report folder
  std::string scene;     // scene.toml
  std::string program;   // repro.c
  std::string readme;    // README.txt
  std::string driver;    // the driver it reproduces on
  std::string verified;  // what the compiled program printed, or why it was not run
  // The reproduction's scene rendered (file names in `dir`; "" where the render failed): by GL
  // on `driver`, and by the reference, so that the page shows the deviation, not only says it.
  std::string glPicture, referencePicture;
};

struct ReportInput {
  std::vector<CaseResult> results;
  std::vector<ReproductionFiles> reproductions;
  std::vector<ExpectedDeviation> expected;
  std::string expectedFile;
  nlohmann::json provenance;
  std::uint64_t seed = 0;
  double seconds = 0;
};

// The line printed per case, and its header.
std::string tableHeader();
std::string tableLine(const CaseResult& r);

nlohmann::json reportJson(const ReportInput& in);
std::string reportHtml(const ReportInput& in);

// What reproduces a deviation: the deciding finding's probe on its driver — a flat-shaded
// triangle first (the plainest program: no id pass), then a probe point or feedback; for a
// refusal, a crash or a GL error, the first probe on the driver that showed it. nullopt for a
// case without probes.
struct ReproductionPlan {
  std::size_t probe = 0;
  std::string driver;                 // "llvmpipe" or "softpipe"
  bool raster = false;                // a flat-shaded triangle (else a probe point)
  const Finding* deciding = nullptr;  // into the CaseResult; null when no finding decided
};
std::optional<ReproductionPlan> planReproduction(const CaseResult& r);
// The value expected at the probe and its allowance, one line ("r g b a = … (allowance …)").
std::string reproductionExpected(const CaseResult& r, std::size_t probe);
// README.txt of the reproduction: the case, the probe, the specification's value and
// allowance, GL's value, the files, how to build and run them, what the child printed when it
// was recorded and what the compiled program printed here (`verified`).
std::string reproductionReadme(const CaseResult& r, const ReproductionPlan& plan,
                               const std::string& childOutput, const std::string& verified);

// The case's state as a scene file (eye-space lights, one sphere), the probe in a comment.
std::string sceneToml(const Case& c, std::size_t probe, const std::string& comment);

// "%.9g" with "nan" / "inf" spelled out; "-" for a renderer not run.
std::string formatNumber(double v, int digits = 3);

// "red", "green", "blue", "alpha" for channel 0 to 3, "colour" otherwise.
std::string channelName(int k);

// The probe's expected and observed values as one line ("r g b a").
std::string rgbaText(const RgbaL& v);

}  // namespace lightlab::verify::stability
