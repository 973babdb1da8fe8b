// The front page of `lightlab report` (DIR/index.html): each stage's outcome, and what the JSON
// its child wrote says — the conformance counts, the stability deviations, the shading study's
// answer — each linked to the stage's own report. The stages run in child processes, which
// app/ starts; this builds the page from what they left.
#pragma once

#include "verify/outcome.h"

#include <nlohmann/json.hpp>

#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

namespace lightlab::verify::report {

struct Stage {
  std::string name;
  std::vector<std::string> args;  // after the program's path
  std::string command;            // the command line as shown (args after "lightlab")
  std::string jsonFile;           // what the child writes, relative to its folder
  bool skipped = false;
  bool started = false;
  int exitCode = -1;  // -1: did not exit normally
  int signal = 0;
  double seconds = 0;
  std::string startError;              // why it could not be started
  std::string stdoutLog, stderrLog;    // relative to DIR; stderrLog empty when it went to a tty
  std::string stderrTail;              // the last lines of its stderr, when captured
  std::optional<nlohmann::json> data;  // its JSON, only when this run wrote it
  std::string dataProblem;             // why data is absent although the stage ran
  bool fresh = false;                  // its index.html was written by this run
  bool ok() const { return started && exitCode == kExitOk; }
};

// The stage's outcome in a few words, for stderr and the page.
std::string outcome(const Stage& st);

// The file's modification time, nullopt when it is not there.
std::optional<std::filesystem::file_time_type> modified(const std::filesystem::path& p);

// After the stage ran in `dir`: whether its index.html is this run's (fresh), and its JSON when
// this run wrote it (else dataProblem says why there is none).
void readStageJson(Stage& st, const std::filesystem::path& dir,
                   const std::optional<std::filesystem::file_time_type>& jsonBefore,
                   const std::optional<std::filesystem::file_time_type>& indexBefore);

struct LevelCount {
  int pass = 0, expected = 0, fail = 0;
};

struct ConformSummary {
  int scenes = 0, pass = 0, failExpected = 0, failUnexplained = 0;
  std::map<std::string, LevelCount> levels;
  std::vector<std::string> levelOrder;
  std::vector<std::pair<std::string, std::string>> unexplained;  // scene, level (or the error)
  std::vector<std::tuple<std::string, std::string, std::string>> accepted;  // scene, level, why
  std::vector<std::string> stale;
};
ConformSummary conformSummary(const nlohmann::json& conformJson);

struct StabilityCase {
  std::string name, why, reproDir;
  bool expected = false;
};

struct StabilitySummary {
  std::map<std::string, int> counts;
  int cases = 0, violations = 0, unexpected = 0;
  std::vector<StabilityCase> deviations;
  std::vector<std::string> stale;  // listed as known, no longer a deviation
  std::string expectedFile;
};
StabilitySummary stabilitySummary(const nlohmann::json& stabilityJson);

// The page: the stages in the order gallery, conform, study, stability; `quick` as run; the
// gallery's thumbnails are those of `galleryScenes` found in outDir/gallery.
std::string frontPage(const std::vector<Stage>& stages, bool quick, double total,
                      const std::string& date, const std::string& outDir,
                      const std::vector<std::string>& galleryScenes);

}  // namespace lightlab::verify::report
