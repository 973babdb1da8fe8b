// The study's report: study.json and index.html (its tables, charts and the shading study's
// answer) from the measurements of verify/study.h.
#pragma once

#include "verify/study.h"

#include <nlohmann/json.hpp>

#include <array>
#include <optional>
#include <string>
#include <vector>

namespace lightlab::verify::study {

struct StudyReport {
  std::vector<SceneStudy> scenes;
  std::optional<ShadingStudy> shading;          // nullopt: left out (--no-shading)
  std::array<std::vector<Fastest>, 3> answers;  // per Metric, fastest(shading, m, kThresholds[m])
  int runs = 0, threads = 0;
  double seconds = 0;
  // Provenance: the GL renderer as the first study saw it, the CPU, the machine's load (the
  // timings are as loaded as it), LP_NUM_THREADS ("" unset).
  std::string renderer, cpu, commit, version, lpNumThreads;
  unsigned hardwareThreads = 0;
  double load = -1;  // the 1-minute load average at the end; < 0: unknown
};

// The report of the measurements, its provenance read from this process and machine.
StudyReport makeReport(std::vector<SceneStudy> scenes, std::optional<ShadingStudy> shading,
                       int runs, int threads, double seconds);

nlohmann::json reportJson(const StudyReport& r);
std::string reportHtml(const StudyReport& r);

}  // namespace lightlab::verify::study
