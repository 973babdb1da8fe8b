// The stability report: one line per case on stdout, stability.json and index.html in the
// report folder, and per deviation its reproduction (a scene file and a C program).
#pragma once

#include "verdict.h"

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace lightlab::app::stability {

// A known deviation (tests/expected_stability.json: {"deviations": [{"case", "what", "why",
// "reproduction"}]}, the shape of conform's tests/expected_deviations.json with "case" in place
// of "scene" and "level").
struct ExpectedDeviation {
  std::string caseName, what, why, reproduction;
};
bool parseExpectedStability(const std::string& text, const std::string& fileName,
                            std::vector<ExpectedDeviation>& out, std::string& error);

struct ReproductionFiles {
  std::string caseName;
  std::string dir;       // relative to the report folder
  std::string scene;     // scene.toml
  std::string program;   // repro.c
  std::string readme;    // README.txt
  std::string driver;    // the driver it reproduces on
  std::string verified;  // what the compiled program printed, or why it was not run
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

// The case's state as a scene file (eye-space lights, one sphere), the probe in a comment.
std::string sceneToml(const Case& c, std::size_t probe, const std::string& comment);

// "%.9g" with "nan" / "inf" spelled out; "-" for a renderer not run.
std::string formatNumber(double v, int digits = 3);

// The probe's expected and observed values as one line ("r g b a").
std::string rgbaText(const RgbaL& v);

}  // namespace lightlab::app::stability
