// Each case's verdict from its evaluation (truth, bounds) and what GL returned on each driver.
//   ok         every GL value within the specification's allowance (10⁻⁵ per operation through
//              the condition numbers, with the exact values it names: 0⁰ = 1, cutoff 180)
//   deviation  a GL value outside its allowance where the specification names one: GL departs
//              from the specification (or GL terminated, or refused a valid value, or accepted
//              an invalid one)
//   undefined  the specification leaves the result undefined (no value, or an intermediate
//              outside the range it requires), and GL did not terminate
//   refused    GL_INVALID_VALUE as required, with the state left unchanged
#pragma once

#include "verify/stability/cases.h"
#include "verify/stability/evaluate.h"
#include "verify/stability/gl_run.h"

#include <array>
#include <cstddef>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace lightlab::verify::stability {

enum class Verdict { Ok, Deviation, Undefined, Refused };
const char* verdictName(Verdict v);

// The renderers a case is judged on, in the order of the table's columns.
enum class Renderer {
  LlvmpipeFeedback,
  LlvmpipeProbe,
  LlvmpipeRaster,
  SoftpipeProbe,
  SoftpipeRaster,
  ReferenceFloat,
  ReferenceDouble
};
inline constexpr std::size_t kRenderers = 7;
const char* rendererName(Renderer r);  // "llvmpipe-feedback", …
bool isGl(Renderer r);

// One channel of one probe outside its allowance.
struct Finding {
  Renderer renderer = Renderer::LlvmpipeProbe;
  std::size_t probe = 0;
  int channel = 0;
  double value = 0, truth = 0, error = 0, bound = 0;
  Verdict verdict = Verdict::Deviation;  // Deviation or Undefined
};

struct RendererSummary {
  bool run = false;
  double maxError = 0;  // over defined channels (NaN when a value was NaN)
  double maxRatio = 0;  // error / bound
  std::size_t values = 0, outside = 0, missing = 0;
};

struct CaseResult {
  const Case* c = nullptr;
  CaseEvaluation evaluation;
  std::optional<GlCaseRun> llvmpipe, softpipe;
  std::array<RendererSummary, kRenderers> renderers{};
  double condition = 0;   // κ, largest over the probes (float bound / 2^-24)
  double glBound = 0;     // the allowance at the deciding value (largest GL error / bound)
  double floatBound = 0;  // the float bound there
  std::size_t decidingProbe = 0;
  Verdict verdict = Verdict::Ok;
  std::string why;                 // one line: what decided the verdict
  std::vector<Finding> findings;   // deviations first, then undefined values
  std::vector<std::string> notes;  // e.g. "12 values unstable (a discontinuity in the allowance)"
  // The reference's float or double error exceeded its own bound: the analysis is wrong there.
  std::vector<std::string> boundViolations;
  std::size_t unstableProbes = 0;
};

CaseResult judge(const Case& c, CaseEvaluation evaluation, std::optional<GlCaseRun> llvmpipe,
                 std::optional<GlCaseRun> softpipe);

}  // namespace lightlab::verify::stability
