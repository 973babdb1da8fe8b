#include "verify/stability/verdict.h"

#include "reference/bound.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace lightlab::verify::stability {

const char* verdictName(Verdict v) {
  switch (v) {
    case Verdict::Ok:
      return "ok";
    case Verdict::Deviation:
      return "deviation";
    case Verdict::Undefined:
      return "undefined";
    case Verdict::Refused:
      return "refused";
  }
  return "?";
}

const char* rendererName(Renderer r) {
  switch (r) {
    case Renderer::LlvmpipeFeedback:
      return "llvmpipe-feedback";
    case Renderer::LlvmpipeProbe:
      return "llvmpipe-probe";
    case Renderer::LlvmpipeRaster:
      return "llvmpipe-raster";
    case Renderer::SoftpipeProbe:
      return "softpipe-probe";
    case Renderer::SoftpipeRaster:
      return "softpipe-raster";
    case Renderer::ReferenceFloat:
      return "reference-float";
    case Renderer::ReferenceDouble:
      return "reference-double";
  }
  return "?";
}

bool isGl(Renderer r) { return r != Renderer::ReferenceFloat && r != Renderer::ReferenceDouble; }

namespace {

constexpr double kNotANumber = std::numeric_limits<double>::quiet_NaN();
using reference::GlSpecification;

struct Judge {
  const Case& c;
  CaseResult& r;
  double worstRatio = -1;

  void note(Renderer who, std::size_t probe, int channel, double value, const Expectation& e,
            long double bound, bool gl) {
    RendererSummary& s = r.renderers[std::size_t(who)];
    s.run = true;
    if (!e.defined[channel]) {
      if (gl)
        add(who, probe, channel, value, kNotANumber, kNotANumber, kNotANumber, Verdict::Undefined);
      return;
    }
    const long double truth = e.truth[channel];
    const long double error = std::fabs(static_cast<long double>(value) - truth);
    ++s.values;
    const double err = std::isnan(value) ? kNotANumber : double(error);
    if (std::isnan(err) || err > s.maxError || std::isnan(s.maxError)) s.maxError = err;
    // Where the allowance is unbounded (an intermediate may leave the range the specification
    // requires) its clamped value says nothing: GL is "ok" only if it got the value right to one
    // operation's accuracy, otherwise the specification does not decide (undefined).
    const bool unbounded = e.channelUnbounded[channel];
    if (gl && unbounded) bound = GlSpecification::unit * std::fabs(truth) + 0x1p-126L;
    const double ratio = bound > 0 ? double(error / bound) : (error > 0 ? INFINITY : 0.0);
    if (!std::isnan(ratio)) s.maxRatio = std::max(s.maxRatio, ratio);
    const bool within = error <= bound;  // false for NaN
    if (gl) {
      const double key = std::isnan(value) ? INFINITY : ratio;
      if (key > worstRatio) {
        worstRatio = key;
        r.glBound = double(bound);
        r.floatBound = double(e.floatBound[channel]);
        r.decidingProbe = probe;
      }
    }
    if (within) return;
    ++s.outside;
    if (!gl) return;
    const bool undefined = !c.undefinedWhy.empty() || unbounded;
    add(who, probe, channel, value, double(truth), err, double(bound),
        undefined ? Verdict::Undefined : Verdict::Deviation);
  }

  void add(Renderer who, std::size_t probe, int channel, double value, double truth, double error,
           double bound, Verdict v) {
    Finding f;
    f.renderer = who;
    f.probe = probe;
    f.channel = channel;
    f.value = value;
    f.truth = truth;
    f.error = error;
    f.bound = bound;
    f.verdict = v;
    r.findings.push_back(f);
  }

  void glLevel(Renderer who, const std::vector<GlProbe>& values, bool feedback) {
    RendererSummary& s = r.renderers[std::size_t(who)];
    s.run = true;
    for (std::size_t i = 0; i < values.size() && i < r.evaluation.probes.size(); ++i) {
      const ProbeEvaluation& pe = r.evaluation.probes[i];
      const Expectation& e = feedback ? pe.feedback : pe.probe;
      if (!values[i].present) {
        ++s.missing;
        add(who, i, -1, kNotANumber, kNotANumber, kNotANumber, kNotANumber,
            c.undefinedWhy.empty() ? Verdict::Deviation : Verdict::Undefined);
        continue;
      }
      for (int k = 0; k < 4; ++k) note(who, i, k, values[i].color[k], e, e.glBound[k], true);
    }
  }

  void reference(Renderer who, bool isFloat) {
    for (std::size_t i = 0; i < r.evaluation.probes.size(); ++i) {
      const ProbeEvaluation& pe = r.evaluation.probes[i];
      const Expectation& e = pe.probe;
      for (int k = 0; k < 4; ++k) {
        const double v = isFloat ? pe.referenceFloat[k] : pe.referenceDouble[k];
        const long double bound = isFloat ? e.floatBound[k] : e.doubleBound[k];
        const std::size_t before = r.renderers[std::size_t(who)].outside;
        note(who, i, k, v, e, bound, false);
        if (r.renderers[std::size_t(who)].outside > before && !e.floatUnbounded &&
            c.undefinedWhy.empty())
          r.boundViolations.push_back(std::string(rendererName(who)) + ": probe " +
                                      std::to_string(i) + " channel " + std::to_string(k) +
                                      ": error exceeds its own bound");
      }
    }
  }
};

}  // namespace

CaseResult judge(const Case& c, CaseEvaluation evaluation, std::optional<GlCaseRun> llvmpipe,
                 std::optional<GlCaseRun> softpipe) {
  CaseResult r;
  r.c = &c;
  r.evaluation = std::move(evaluation);
  r.llvmpipe = std::move(llvmpipe);
  r.softpipe = std::move(softpipe);
  Judge j{c, r};
  for (const ProbeEvaluation& pe : r.evaluation.probes) {
    r.condition = std::max(r.condition, pe.condition);
    r.unstableProbes += pe.probe.unstable ? 1 : 0;
  }
  if (!r.evaluation.error.empty()) {
    r.verdict = Verdict::Deviation;
    r.why = r.evaluation.error;
    r.boundViolations.push_back(r.evaluation.error);
    return r;
  }
  j.reference(Renderer::ReferenceFloat, true);
  j.reference(Renderer::ReferenceDouble, false);

  std::vector<std::string> deviations, undefined;
  // softpipe has no feedback level (it crashes in GL_FEEDBACK here: docs/stability.md).
  auto driver = [&](const std::optional<GlCaseRun>& run, const char* name,
                    std::optional<Renderer> feedback, Renderer probe, Renderer raster) {
    if (!run) return;
    if (run->crashed) {
      deviations.push_back(std::string(name) + " terminated (" + run->crash +
                           "): GL must not terminate on any input (§2.1.1)");
      return;
    }
    if (!run->error.empty()) {
      // A valid case's own calls must not fail; an unspecified input (NaN) may be refused.
      (c.undefinedWhy.empty() ? deviations : undefined)
          .push_back(std::string(name) + ": " + run->error);
    }
    if (feedback && !run->feedback.empty()) j.glLevel(*feedback, run->feedback, true);
    if (!run->probe.empty()) j.glLevel(probe, run->probe, false);
    if (!run->raster.empty()) j.glLevel(raster, run->raster, false);
    if (run->refusalRun && c.refusal) {
      const bool invalidValue = run->refusalError.find("GL_INVALID_VALUE") != std::string::npos;
      const bool thatCall = run->refusalError.find(c.refusal->call) != std::string::npos;
      if (run->refusalError.empty())
        deviations.push_back(std::string(name) + " accepted " + c.refusal->value +
                             " (GL_INVALID_VALUE required)");
      else if (!invalidValue || !thatCall)
        deviations.push_back(std::string(name) + " refused with " + run->refusalError +
                             " (expected GL_INVALID_VALUE from " + c.refusal->call + ")");
      else if (!run->stateKept)
        deviations.push_back(std::string(name) +
                             ": the refused call changed the state (the colour differs)");
    }
  };
  driver(r.llvmpipe, "llvmpipe", Renderer::LlvmpipeFeedback, Renderer::LlvmpipeProbe,
         Renderer::LlvmpipeRaster);
  driver(r.softpipe, "softpipe", std::nullopt, Renderer::SoftpipeProbe, Renderer::SoftpipeRaster);

  std::stable_sort(r.findings.begin(), r.findings.end(), [](const Finding& a, const Finding& b) {
    return (a.verdict == Verdict::Deviation) > (b.verdict == Verdict::Deviation);
  });
  std::size_t deviationValues = 0, undefinedValues = 0;
  for (const Finding& f : r.findings)
    (f.verdict == Verdict::Deviation ? deviationValues : undefinedValues)++;
  if (r.unstableProbes > 0)
    r.notes.push_back(std::to_string(r.unstableProbes) +
                      " probe(s) unstable: a discontinuity (n·L = 0, the cone, the clamp) lies "
                      "within the allowance, which then covers the jump");

  if (!deviations.empty() || deviationValues > 0) {
    r.verdict = Verdict::Deviation;
    if (!deviations.empty()) {
      r.why = deviations.front();
    } else {
      const Finding& f = r.findings.front();
      r.why = std::string(rendererName(f.renderer)) + ": " + std::to_string(deviationValues) +
              " value(s) outside the allowance";
    }
  } else if (c.refusal) {
    r.verdict = Verdict::Refused;
    r.why = "GL_INVALID_VALUE from " + c.refusal->call + "), state unchanged";
  } else if (!c.undefinedWhy.empty() || undefinedValues > 0 || !undefined.empty()) {
    r.verdict = Verdict::Undefined;
    r.why = !c.undefinedWhy.empty() ? c.undefinedWhy
            : !undefined.empty()    ? undefined.front()
                                    : std::to_string(undefinedValues) +
                                       " value(s) the specification's accuracy does not bound "
                                       "(an intermediate may leave the range it requires, or "
                                       "the conditioning exceeds 1/10^-5), and GL differs";
  } else {
    r.verdict = Verdict::Ok;
    r.why = "every GL value within its allowance";
  }
  return r;
}

}  // namespace lightlab::verify::stability
