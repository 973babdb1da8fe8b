// What lib/verify makes of results for the pages: the stability reproduction's plan (which
// probe, on which driver, a triangle or a point) and its lines, and the report front page's
// reading of conform.json and stability.json.
#include "verify/front_page.h"
#include "verify/stability/cases.h"
#include "verify/stability/report.h"

#include <gtest/gtest.h>

namespace lightlab::verify::stability {
namespace {

const Case& firstCase() {
  static const std::vector<Case> cases = stabilityCases();
  return cases.at(0);
}

Finding finding(Renderer renderer, std::size_t probe, Verdict verdict = Verdict::Deviation) {
  Finding f;
  f.renderer = renderer;
  f.probe = probe;
  f.channel = 1;
  f.value = 0.5;
  f.truth = 0.25;
  f.error = 0.25;
  f.bound = 1e-5;
  f.verdict = verdict;
  return f;
}

TEST(StabilityReport, AReproductionPrefersATriangleToAPoint) {
  ASSERT_GE(firstCase().probes.size(), 3u);
  CaseResult r;
  r.c = &firstCase();
  r.findings = {finding(Renderer::LlvmpipeProbe, 1), finding(Renderer::SoftpipeRaster, 2),
                finding(Renderer::LlvmpipeRaster, 0, Verdict::Undefined)};
  const std::optional<ReproductionPlan> plan = planReproduction(r);
  ASSERT_TRUE(plan);
  EXPECT_EQ(plan->probe, 2u);
  EXPECT_EQ(plan->driver, "softpipe");
  EXPECT_TRUE(plan->raster);
  EXPECT_EQ(plan->deciding, &r.findings[1]);

  r.findings = {finding(Renderer::ReferenceFloat, 0), finding(Renderer::LlvmpipeFeedback, 1)};
  const std::optional<ReproductionPlan> point = planReproduction(r);
  ASSERT_TRUE(point);
  EXPECT_EQ(point->probe, 1u);  // the reference's own finding is not GL's
  EXPECT_EQ(point->driver, "llvmpipe");
  EXPECT_FALSE(point->raster);
}

TEST(StabilityReport, WithoutAFindingTheFirstProbeOnTheDriverThatShowedIt) {
  CaseResult r;
  r.c = &firstCase();
  r.softpipe = GlCaseRun{};  // softpipe ran, llvmpipe did not
  std::optional<ReproductionPlan> plan = planReproduction(r);
  ASSERT_TRUE(plan);
  EXPECT_EQ(plan->probe, 0u);
  EXPECT_EQ(plan->driver, "softpipe");
  EXPECT_EQ(plan->deciding, nullptr);
  r.llvmpipe = GlCaseRun{};
  r.why = "llvmpipe terminated";
  EXPECT_EQ(planReproduction(r)->driver, "llvmpipe");
  r.why = "softpipe terminated (signal 11)";
  EXPECT_EQ(planReproduction(r)->driver, "softpipe");

  Case none = firstCase();
  none.probes.clear();
  r.c = &none;
  EXPECT_FALSE(planReproduction(r));
}

TEST(StabilityReport, TheNamesAndNumbersOfTheReproductionsLines) {
  EXPECT_EQ(channelName(0), "red");
  EXPECT_EQ(channelName(3), "alpha");
  EXPECT_EQ(channelName(4), "colour");
  EXPECT_EQ(channelName(-1), "colour");
  EXPECT_EQ(formatNumber(1.0 / 3.0), "3.33e-01");
  EXPECT_EQ(formatNumber(-2.5e-12, 2), "-2.5e-12");
}

TEST(StabilityReport, TheSuiteAgainstTheKnownList) {
  static const std::vector<Case> cases = stabilityCases();
  ASSERT_GE(cases.size(), 3u);
  std::vector<CaseResult> results(3);
  for (std::size_t i = 0; i < 3; ++i) results[i].c = &cases[i];
  results[0].verdict = Verdict::Deviation;  // listed
  results[1].verdict = Verdict::Deviation;  // not listed
  results[1].boundViolations = {"float above its bound", "double above its bound"};
  results[2].verdict = Verdict::Ok;  // listed, no longer a deviation
  std::vector<ExpectedDeviation> expected = {
      {cases[0].name, "w", "y", "r"}, {cases[2].name, "w", "y", "r"}, {"not-run", "w", "y", "r"}};
  EXPECT_TRUE(isListed(expected, cases[2].name));
  EXPECT_FALSE(isListed(expected, cases[1].name));
  const SuiteTally t = tallySuite(results, expected);
  EXPECT_EQ(t.counts, (std::map<std::string, int>{{"deviation", 2}, {"ok", 1}}));
  EXPECT_EQ(t.unexpected, 1);
  EXPECT_EQ(t.violations, 2);
  EXPECT_EQ(t.noLongerHappen, (std::vector<std::string>{cases[2].name}));  // not "not-run"
}

TEST(StabilityReport, ThePageSaysWhatWasFoundFirstTheTableThenTheEnvironmentLast) {
  static const std::vector<Case> cases = stabilityCases();
  ASSERT_GE(cases.size(), 2u);
  ReportInput in;
  in.results.resize(2);
  in.results[0].c = &cases[0];
  in.results[0].verdict = Verdict::Deviation;
  in.results[0].why = "llvmpipe-probe: 1 value(s) outside the allowance";
  in.results[0].findings = {finding(Renderer::LlvmpipeProbe, 1)};
  in.results[0].llvmpipe = GlCaseRun{};
  in.results[1].c = &cases[1];
  in.results[1].verdict = Verdict::Ok;
  in.reproductions = {{cases[0].name, "repro/x", "scene.toml", "repro.c", "README.txt", "llvmpipe",
                       "compiled and run", "gl.png", "reference.png"}};
  in.provenance = {{"gl", "llvmpipe (LLVM 15)"}, {"cpu", "avx2"}};
  const std::string html = reportHtml(in);
  const std::size_t found = html.find("<h2>What was found</h2>");
  const std::size_t deviation = html.find("id=\"found-" + cases[0].name + "\"");
  const std::size_t table = html.find("<th>family</th>");
  const std::size_t environment = html.find("<h2>The environment</h2>");
  ASSERT_NE(found, std::string::npos);
  ASSERT_NE(deviation, std::string::npos);
  ASSERT_NE(table, std::string::npos);
  ASSERT_NE(environment, std::string::npos);
  EXPECT_LT(found, deviation);
  EXPECT_LT(deviation, table);
  EXPECT_LT(table, environment);
  // In plain words: the counts, the specification's value against GL's, the reproduction.
  EXPECT_NE(html.find("<b>1</b> within the allowance; <b>1</b> where GL is outside it (0 known, "),
            std::string::npos);
  const std::size_t words = html.find("the green channel at probe 1", deviation);
  ASSERT_NE(words, std::string::npos);
  EXPECT_NE(html.find("the specification&#39;s value 0.25 (allowance ± 1.00e-05), GL "
                      "llvmpipe-probe gave 0.5",
                      words),
            std::string::npos);
  EXPECT_LT(html.find("href=\"repro/x/repro.c\"", deviation), table);
  // Its picture: GL's and the reference's renders of the reproduction's scene, beside its words.
  const std::size_t glPicture = html.find("<img src=\"repro/x/gl.png\" alt=\"GL llvmpipe\">");
  const std::size_t referencePicture = html.find("<img src=\"repro/x/reference.png\"");
  EXPECT_GT(glPicture, deviation);
  EXPECT_LT(glPicture, table);
  EXPECT_GT(referencePicture, glPicture);
  EXPECT_LT(referencePicture, table);
  in.reproductions[0].glPicture = in.reproductions[0].referencePicture = "";
  EXPECT_EQ(reportHtml(in).find("<figure class=\"repro\">"), std::string::npos)
      << "no picture where the renders failed";
  // The environment as a table, not a JSON dump, and only at the end.
  EXPECT_EQ(html.find("<pre>{"), std::string::npos);
  EXPECT_GT(html.find("<th>gl</th><td>llvmpipe (LLVM 15)</td>"), environment);
}

}  // namespace
}  // namespace lightlab::verify::stability

namespace lightlab::verify::report {
namespace {

TEST(ReportFrontPage, ConformCountsAndVerdictsAsConformJsonHasThem) {
  const nlohmann::json j = nlohmann::json::parse(R"({
    "summary": {"scenes": 3, "pass": 1, "fail_expected": 1, "fail_unexplained": 1},
    "scenes": [
      {"scene": "a", "levels": [{"level": "raster-float", "pass": true},
                                {"level": "probe-softpipe", "pass": false,
                                 "expected_deviation": "a known softpipe bug"}]},
      {"scene": "b", "levels": [{"level": "raster-float", "pass": false}]},
      {"scene": "c", "error": "no GL context"}],
    "stale_expected": ["d probe-softpipe", 7]})");
  const ConformSummary s = conformSummary(j);
  EXPECT_EQ(s.scenes, 3);
  EXPECT_EQ(s.pass, 1);
  EXPECT_EQ(s.failExpected, 1);
  EXPECT_EQ(s.failUnexplained, 1);
  EXPECT_EQ(s.levelOrder, (std::vector<std::string>{"raster-float", "probe-softpipe"}));
  EXPECT_EQ(s.levels.at("raster-float").pass, 1);
  EXPECT_EQ(s.levels.at("raster-float").fail, 1);
  EXPECT_EQ(s.levels.at("probe-softpipe").expected, 1);
  ASSERT_EQ(s.unexplained.size(), 2u);
  EXPECT_EQ(s.unexplained[0], (std::pair<std::string, std::string>{"b", "raster-float"}));
  EXPECT_EQ(s.unexplained[1], (std::pair<std::string, std::string>{"c", "error: no GL context"}));
  ASSERT_EQ(s.accepted.size(), 1u);
  EXPECT_EQ(std::get<2>(s.accepted[0]), "a known softpipe bug");
  EXPECT_EQ(s.stale, (std::vector<std::string>{"d probe-softpipe"}));  // strings only
}

TEST(ReportFrontPage, StabilityDeviationsKnownAndNew) {
  const nlohmann::json j = nlohmann::json::parse(R"({
    "summary": {"ok": 2, "deviation": 2, "note": "x"},
    "expected_file": "tests/expected_stability.json",
    "cases": [
      {"name": "p", "verdict": "ok"},
      {"name": "q", "verdict": "ok", "expected": true},
      {"name": "r", "verdict": "deviation", "why": "r's why", "expected": true,
       "reproduction": {"dir": "repro/r"}},
      {"name": "s", "verdict": "deviation", "why": "s's why", "bound_violations": ["v1", "v2"]}]})");
  const StabilitySummary s = stabilitySummary(j);
  EXPECT_EQ(s.counts.size(), 2u);  // numbers only
  EXPECT_EQ(s.counts.at("deviation"), 2);
  EXPECT_EQ(s.cases, 4);
  EXPECT_EQ(s.violations, 2);
  EXPECT_EQ(s.unexpected, 1);
  EXPECT_EQ(s.stale, (std::vector<std::string>{"q"}));
  ASSERT_EQ(s.deviations.size(), 2u);
  EXPECT_EQ(s.deviations[0].reproDir, "repro/r");
  EXPECT_TRUE(s.deviations[0].expected);
  EXPECT_EQ(s.deviations[1].why, "s's why");
  EXPECT_EQ(s.expectedFile, "tests/expected_stability.json");
}

TEST(ReportFrontPage, AStagesOutcomeInWords) {
  Stage st;
  st.name = "conform";
  st.skipped = true;
  EXPECT_EQ(outcome(st), "skipped");
  st.skipped = false;
  st.startError = "cannot start lightlab: No such file or directory";
  EXPECT_EQ(outcome(st), "not run: cannot start lightlab: No such file or directory");
  st.started = true;
  st.exitCode = 0;
  EXPECT_EQ(outcome(st), "ok");
  EXPECT_TRUE(st.ok());
  st.exitCode = 2;
  EXPECT_EQ(outcome(st), "FAILED (exit 2: bad input)");
  st.exitCode = -1;
  st.signal = 15;
  EXPECT_EQ(outcome(st).rfind("killed by signal 15 (", 0), 0u);
  EXPECT_FALSE(st.ok());
}

}  // namespace
}  // namespace lightlab::verify::report
