// The stability suite's cases (lib/verify/stability): the list, each case's truth, the
// reference's own float error against its bound, the verdict rules on synthetic GL results,
// stabilityCasesFor, and a few verdicts of the real suite on GL (the lightlab binary, when it is
// built and GL runs).
#include "verify/stability/cases.h"
#include "verify/stability/evaluate.h"
#include "verify/stability/verdict.h"

#include <nlohmann/json.hpp>

#include <gtest/gtest.h>

#include <sys/wait.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

namespace lightlab::verify::stability {
namespace {

const std::vector<Case>& cases() {
  static const std::vector<Case> c = stabilityCases();
  return c;
}

const Case& byName(const std::string& name) {
  for (const Case& c : cases())
    if (c.name == name) return c;
  throw std::runtime_error("no case " + name);
}

TEST(StabilityCases, AtLeastFortyNamedCasesInTwoFamilies) {
  std::set<std::string> names;
  int stiff = 0, extreme = 0, refusals = 0, undefined = 0;
  for (const Case& c : cases()) {
    EXPECT_TRUE(names.insert(c.name).second) << c.name;
    EXPECT_FALSE(c.probes.empty()) << c.name;
    EXPECT_FALSE(c.what.empty()) << c.name;
    EXPECT_FALSE(c.spec.empty()) << c.name;
    ASSERT_EQ(c.scene.objects.size(), 1u) << c.name;
    (c.family == Family::Stiff ? stiff : extreme)++;
    refusals += c.refusal ? 1 : 0;
    undefined += c.undefinedWhy.empty() ? 0 : 1;
  }
  std::cout << "[ stability ] " << cases().size() << " cases: " << stiff << " stiff, " << extreme
            << " extreme (" << refusals << " refusals, " << undefined << " undefined)\n";
  EXPECT_GE(cases().size(), 40u);
  EXPECT_GE(stiff, 20);
  EXPECT_GE(extreme, 20);
  EXPECT_GE(refusals, 8);
}

TEST(StabilityCases, TheSameSeedGivesTheSameProbesAndAnotherSeedOthers) {
  const std::vector<Case> a = stabilityCases(7), b = stabilityCases(7), c = stabilityCases(8);
  ASSERT_EQ(a.size(), b.size());
  bool differs = false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(a[i].probes.size(), b[i].probes.size());
    for (std::size_t k = 0; k < a[i].probes.size(); ++k) {
      // Bit for bit (a NaN normal is a case's input, and NaN != NaN).
      EXPECT_EQ(std::memcmp(&a[i].probes[k], &b[i].probes[k], 2 * sizeof(glm::vec3)), 0)
          << a[i].name << " probe " << k;
      EXPECT_EQ(a[i].probes[k].label, b[i].probes[k].label);
    }
    for (std::size_t k = 0; k < a[i].probes.size() && k < c[i].probes.size(); ++k)
      differs = differs || a[i].probes[k].normal != c[i].probes[k].normal;
  }
  EXPECT_TRUE(differs);
}

// Each case's truth is finite wherever the specification names a value (every probe of a case
// it does not leave undefined), at both levels; and the reference's own float and double errors
// stay within their predicted bounds (no GL involved).
TEST(StabilityCases, EveryTruthIsFiniteAndTheReferenceIsWithinItsBounds) {
  std::size_t values = 0;
  for (const Case& c : cases()) {
    const CaseEvaluation e = evaluateCase(c);
    ASSERT_TRUE(e.error.empty()) << c.name << ": " << e.error;
    ASSERT_EQ(e.probes.size(), c.probes.size());
    if (c.undefinedWhy.empty()) {
      for (std::size_t i = 0; i < e.probes.size(); ++i)
        for (int k = 0; k < 4; ++k) {
          EXPECT_TRUE(e.probes[i].probe.defined[k]) << c.name << " probe " << i << " channel " << k;
          EXPECT_TRUE(e.probes[i].feedback.defined[k]) << c.name << " probe " << i;
          EXPECT_TRUE(std::isfinite(double(e.probes[i].probe.truth[k]))) << c.name;
          ++values;
        }
    }
    const CaseResult r = judge(c, e, std::nullopt, std::nullopt);
    EXPECT_TRUE(r.boundViolations.empty())
        << c.name << ": " << (r.boundViolations.empty() ? "" : r.boundViolations.front());
  }
  EXPECT_GT(values, 1000u);
}

// A GL run that returns `value(probe, channel)` at every probe, both levels.
template <class F>
GlCaseRun syntheticRun(const Case& c, F value) {
  GlCaseRun run;
  for (std::size_t i = 0; i < c.probes.size(); ++i) {
    GlProbe p;
    p.present = true;
    for (int k = 0; k < 4; ++k) p.color[k] = value(i, k);
    run.probe.push_back(p);
    if (c.feedbackLevel) run.feedback.push_back(p);
  }
  return run;
}

TEST(StabilityVerdicts, TheTruthRoundedToFloatIsOk) {
  for (const char* name : {"specular-128-peak-directional", "spot-128-peak", "clamp-edge-one",
                           "colour-cancellation-1024", "positions-2^32"}) {
    const Case& c = byName(name);
    const CaseEvaluation e = evaluateCase(c);
    auto truth = [&](std::size_t i, int k) { return float(e.probes[i].probe.truth[k]); };
    // Feedback's truth differs from the probe's only with separate specular or a back face.
    const CaseResult r = judge(c, e, syntheticRun(c, truth), syntheticRun(c, truth));
    EXPECT_EQ(r.verdict, Verdict::Ok) << name << ": " << r.why;
    EXPECT_GT(r.condition, 1.0) << name;
  }
}

TEST(StabilityVerdicts, AValueOutsideTheAllowanceIsADeviation) {
  // shininess-0-attenuated with llvmpipe's documented bug: the specular factor (n⊙VP)^(n·VP)
  // instead of 0⁰ = 1 (docs/lighting.md); simulated as the truth with the specular part scaled.
  const Case& c = byName("shininess-0-attenuated");
  const CaseEvaluation e = evaluateCase(c);
  auto wrong = [&](std::size_t i, int k) {
    const double t = double(e.probes[i].probe.truth[k]);
    return float(k < 3 && i == 1 ? t * 0.8 : t);
  };
  const CaseResult r = judge(c, e, syntheticRun(c, wrong), std::nullopt);
  EXPECT_EQ(r.verdict, Verdict::Deviation) << r.why;
  ASSERT_FALSE(r.findings.empty());
  EXPECT_EQ(r.findings.front().probe, 1u);
  EXPECT_LT(r.findings.front().bound, 1e-3);
}

TEST(StabilityVerdicts, RefusedOnlyWithGlInvalidValueAndTheStateKept) {
  const Case& c = byName("refused-shininess-above-128");
  ASSERT_TRUE(c.refusal.has_value());
  const CaseEvaluation e = evaluateCase(c);
  auto truth = [&](std::size_t i, int k) { return float(e.probes[i].probe.truth[k]); };
  GlCaseRun run = syntheticRun(c, truth);
  run.refusalRun = true;
  run.refusalError = "glMaterialf(GL_FRONT_AND_BACK, GL_SHININESS, 128.00002): GL_INVALID_VALUE";
  run.stateKept = true;
  EXPECT_EQ(judge(c, e, run, std::nullopt).verdict, Verdict::Refused);
  GlCaseRun accepted = run;
  accepted.refusalError.clear();
  EXPECT_EQ(judge(c, e, accepted, std::nullopt).verdict, Verdict::Deviation);
  GlCaseRun changed = run;
  changed.stateKept = false;
  EXPECT_EQ(judge(c, e, changed, std::nullopt).verdict, Verdict::Deviation);
  GlCaseRun wrongError = run;
  wrongError.refusalError =
      "glMaterialf(GL_FRONT_AND_BACK, GL_SHININESS, 128.00002): GL_INVALID_ENUM";
  EXPECT_EQ(judge(c, e, wrongError, std::nullopt).verdict, Verdict::Deviation);
}

TEST(StabilityVerdicts, NoValueIsUndefinedButTerminatingIsADeviation) {
  const Case& c = byName("zero-normal-normalize");
  const CaseEvaluation e = evaluateCase(c);
  auto nan = [](std::size_t, int) { return std::numeric_limits<float>::quiet_NaN(); };
  EXPECT_EQ(judge(c, e, syntheticRun(c, nan), std::nullopt).verdict, Verdict::Undefined);
  GlCaseRun crashed;
  crashed.crashed = true;
  crashed.crash = "signal 11";
  EXPECT_EQ(judge(c, e, crashed, std::nullopt).verdict, Verdict::Deviation);
}

TEST(StabilityVerdicts, UnderflowBeyondTheRequiredRangeIsUndefined) {
  // |V|² below 2^-126: the truth exists, but a GL may flush it (the allowance is unbounded).
  const Case& c = byName("eye-vertex-underflow");
  ASSERT_TRUE(c.undefinedWhy.empty());
  const CaseEvaluation e = evaluateCase(c);
  for (const ProbeEvaluation& p : e.probes) EXPECT_TRUE(p.probe.unbounded);
  // A flushing GL: NaN (or anything) where the allowance is unbounded, right elsewhere.
  auto flushed = [&](std::size_t i, int k) {
    const Expectation& x = e.probes[i].probe;
    return x.channelUnbounded[k] ? std::numeric_limits<float>::quiet_NaN() : float(x.truth[k]);
  };
  EXPECT_EQ(judge(c, e, syntheticRun(c, flushed), std::nullopt).verdict, Verdict::Undefined);
  // Wrong where the allowance is finite: a deviation still.
  auto wrong = [&](std::size_t i, int k) { return flushed(i, k) + (k == 3 ? 0.5f : 0.0f); };
  EXPECT_EQ(judge(c, e, syntheticRun(c, wrong), std::nullopt).verdict, Verdict::Deviation);
}

TEST(StabilityCases, CasesForAKeyNeedNothingTheKeyLacks) {
  scene::LightingKey directional;
  directional.lights[0].enabled = true;
  directional.lightCount = 1;
  const std::vector<std::string> plain = stabilityCasesFor(directional);
  auto has = [](const std::vector<std::string>& v, const std::string& n) {
    return std::find(v.begin(), v.end(), n) != v.end();
  };
  EXPECT_TRUE(has(plain, "clamp-edge-one"));  // one directional light, diffuse only
  EXPECT_FALSE(has(plain, "zero-normal"));    // it has a positional, attenuated light
  EXPECT_FALSE(has(plain, "spot-128-peak"));
  EXPECT_FALSE(has(plain, "specular-128-peak-directional"));  // needs specular
  scene::LightingKey spot = directional;
  spot.lights[0].positional = spot.lights[0].spot = true;
  spot.specular = true;
  const std::vector<std::string> spots = stabilityCasesFor(spot);
  EXPECT_TRUE(has(spots, "spot-128-peak"));
  EXPECT_TRUE(has(spots, "specular-128-peak-directional"));
  EXPECT_FALSE(has(spots, "spot-128-peak-attenuated"));  // needs attenuation
  EXPECT_FALSE(has(spots, "two-sided-high-shininess"));  // needs two-sided lighting
  EXPECT_GT(spots.size(), plain.size());
}

// --- the real suite on GL --------------------------------------------------------------------

TEST(StabilityOnGl, KnownVerdicts) {
  namespace fs = std::filesystem;
  const fs::path binary = fs::path(LIGHTLAB_BINARY_DIR) / "app" / "lightlab";
  if (!fs::exists(binary)) GTEST_SKIP() << binary << " is not built";
  const fs::path out =
      fs::temp_directory_path() / ("lightlab-stability-test-" + std::to_string(::getpid()));
  const std::string cmd = "'" + binary.string() +
                          "' stability --no-expected --no-verify --report '" + out.string() +
                          "' --filter shininess-0-attenuated --filter refused-shininess-above-128 "
                          "--filter spot-cutoff-180 --filter zero-normal-normalize "
                          "--filter specular-128-peak-directional >/dev/null 2>&1";
  const int status = std::system(cmd.c_str());
  const int code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  if (code == 3) GTEST_SKIP() << "no GL context here";
  // The known Mesa bug is a deviation not on an (empty) list: exit 1.
  EXPECT_EQ(code, 1);
  std::ifstream in(out / "stability.json");
  ASSERT_TRUE(in) << "no report";
  nlohmann::json j;
  in >> j;
  std::map<std::string, std::string> verdict;
  for (const auto& c : j.at("cases")) verdict[c.at("name")] = c.at("verdict");
  EXPECT_EQ(verdict["shininess-0-attenuated"], "deviation");
  EXPECT_EQ(verdict["refused-shininess-above-128"], "refused");
  EXPECT_EQ(verdict["spot-cutoff-180-ignores-exponent"], "ok");
  EXPECT_EQ(verdict["zero-normal-normalize"], "undefined");
  EXPECT_EQ(verdict["specular-128-peak-directional"], "ok");
  std::error_code ec;
  fs::remove_all(out, ec);
}

}  // namespace
}  // namespace lightlab::verify::stability
