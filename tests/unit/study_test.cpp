// The study's measurements in lib/verify: the Pareto front, the median frame, which point
// reaches a threshold fastest and the answer in words, the softpipe child's protocol.
#include "verify/study.h"

#include "scratch_dir.h"

#include <gtest/gtest.h>

#include <filesystem>

namespace lightlab::verify::study {
namespace {

struct Point {
  std::string name;
  double time = 0, error = 0;
  bool front = false;
};

std::vector<std::string> front(std::vector<Point> points) {
  std::vector<Point*> p;
  for (Point& x : points) p.push_back(&x);
  markPareto(
      p, [](const Point& x) { return x.time; }, [](const Point& x) { return x.error; },
      [](Point& x) -> bool& { return x.front; });
  std::vector<std::string> names;
  for (const Point& x : points)
    if (x.front) names.push_back(x.name);
  return names;
}

TEST(StudyPareto, ThePointsNoOtherBeatsInBothTimeAndError) {
  // D fastest; A and B each beaten by nothing; C loses to B (as exact, slower), E to A.
  EXPECT_EQ(front({{"A", 1, 10}, {"B", 2, 5}, {"C", 3, 5}, {"D", 0.5, 20}, {"E", 2, 20}}),
            (std::vector<std::string>{"A", "B", "D"}));
  // Equal points do not beat each other: both stay.
  EXPECT_EQ(front({{"A", 1, 1}, {"B", 1, 1}, {"C", 2, 2}}), (std::vector<std::string>{"A", "B"}));
  // Faster and as exact beats; as fast and more exact beats.
  EXPECT_EQ(front({{"A", 1, 1}, {"B", 2, 1}, {"C", 1, 0.5}}), (std::vector<std::string>{"C"}));
  EXPECT_TRUE(front({}).empty());
}

TEST(StudyTiming, TheMedianOfTheFramesAfterTheFirst) {
  Timing t;
  t.first = 9;
  EXPECT_EQ(t.median(), 9);  // no other frame: the first
  t.runs = {3, 1, 2};
  EXPECT_EQ(t.median(), 2);
  t.runs = {4, 1, 3, 2};
  EXPECT_EQ(t.median(), 2.5);
  int calls = 0;
  const Timing r = timeRuns(3, [&] { ++calls; });
  EXPECT_EQ(calls, 4);
  EXPECT_EQ(r.runs.size(), 3u);
  EXPECT_GE(r.first, 0.0);
  const nlohmann::json j = toJson(t);
  EXPECT_EQ(j.at("median_s"), 2.5);
  EXPECT_FALSE(j.contains("context_s"));  // no context: setup −1
}

ShadingPoint point(const std::string& renderer, const std::string& method, int slices, double time,
                   double maxError) {
  ShadingPoint p;
  p.renderer = renderer;
  p.method = method;
  p.slices = slices;
  p.timing.first = time;
  p.error[kMax] = maxError;
  p.ran = true;
  return p;
}

TEST(StudyFastest, ThePointThatReachesEachThresholdFirst) {
  ShadingStudy st;
  st.points = {
      point("reference float", "flat", 8, 1, 10), point("reference float", "gouraud", 8, 2, 3),
      point("GL llvmpipe", "phong", 16, 5, 1), point("reference float", "gouraud", 16, 4, 1.5)};
  st.points.push_back(point("GL llvmpipe", "flat", 16, 0.1, 0));
  st.points.back().ran = false;  // not run: never an answer
  const std::vector<Fastest> f = fastest(st, kMax, {8, 2, 0.5});
  ASSERT_EQ(f.size(), 3u);
  ASSERT_NE(f[0].best, nullptr);
  EXPECT_EQ(f[0].best->method, "gouraud");
  EXPECT_EQ(f[0].best->slices, 8);
  EXPECT_EQ(f[0].perSeries.size(), 2u);  // reference gouraud and GL phong; flat's 10 > 8
  EXPECT_EQ(f[0].perSeries.at("GL llvmpipe phong")->slices, 16);
  ASSERT_NE(f[1].best, nullptr);
  EXPECT_EQ(f[1].best->slices, 16);  // reference gouraud at 16 slices: 1.5 in 4 s before phong's 5
  EXPECT_EQ(f[1].best->method, "gouraud");
  EXPECT_EQ(f[2].best, nullptr);

  const std::vector<std::string> words = conclusion(st, kMax, f);
  ASSERT_EQ(words.size(), 3u);
  EXPECT_EQ(words[0],
            "max error ≤ 8 levels: reference float Gouraud at 8 slices is fastest (2000.0 ms); "
            "flat does not reach it by 16 slices; Phong needs 16 slices (GL llvmpipe, 5000.0 ms).");
  EXPECT_EQ(words[2], "max error ≤ 0.5 levels: no method reaches it by 16 slices.");
}

TEST(StudyChildProtocol, WhatTheChildWritesTheParentReadsBack) {
  const testutil::ScratchDir dir("study-child");
  const std::string file = dir.file("gl.f32");
  GlOutcome g;
  g.color = image::Image(2, 1);
  for (int c = 0; c < 4; ++c) {
    g.color.at(0, 0)[c] = 0.25f * float(c);
    g.color.at(1, 0)[c] = 0.5f;
  }
  g.covered = {1, 0};
  g.timing.setup = 0.05;
  g.timing.first = 0.1;
  g.timing.runs = {0.2, 0.3};
  g.interpolation = 0.01;
  g.misses = 3;
  g.renderer = "softpipe";
  g.version = "3.3";
  const nlohmann::json line = childResult(g, file, 2, 1);
  EXPECT_TRUE(line.at("ok").get<bool>());
  EXPECT_EQ(std::filesystem::file_size(file), 2u * 4u * sizeof(float));

  const GlOutcome back = readChildResult(line.dump() + "\n", "exit status 0", file, 2, 1);
  EXPECT_EQ(back.error, "");
  EXPECT_EQ(back.renderer, "softpipe");
  EXPECT_EQ(back.version, "3.3");
  EXPECT_EQ(back.covered, (std::vector<std::uint8_t>{1, 0}));  // alpha −1: not covered
  EXPECT_EQ(back.color.at(0, 0)[1], 0.25f);
  EXPECT_EQ(back.color.at(0, 0)[3], 0.75f);
  EXPECT_EQ(back.color.at(1, 0)[3], -1.0f);
  EXPECT_EQ(back.timing.setup, 0.05);
  EXPECT_EQ(back.timing.first, 0.1);
  EXPECT_EQ(back.timing.median(), 0.25);
  EXPECT_EQ(back.interpolation, 0.01);
  EXPECT_EQ(back.misses, 3u);
  EXPECT_FALSE(std::filesystem::exists(file));  // read once, then removed

  const GlOutcome failed = readChildResult(childFailure("no GL context", kExitEnvironment).dump(),
                                           "exit status 3", file, 2, 1);
  EXPECT_EQ(failed.error, "no GL context");
  EXPECT_EQ(failed.exitCode, kExitEnvironment);
  const GlOutcome died = readChildResult("", "signal 11", file, 2, 1);
  EXPECT_EQ(died.error, "the child process failed (signal 11)");
  const GlOutcome noImage = readChildResult(line.dump(), "exit status 0", file, 2, 1);
  EXPECT_EQ(noImage.error, "cannot read the child's image " + file);
}

}  // namespace
}  // namespace lightlab::verify::study
