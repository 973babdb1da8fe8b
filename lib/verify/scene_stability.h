// The stability cases that concern one scene, for compare and conform (issue: "per scene,
// compare and conform include only the stability checks that concern that scene's
// LightingKey"). A case concerns a scene when its own key needs no feature the scene's key
// lacks (stability::stabilityCasesFor). Each case is judged once per process — conform's
// scenes share most of theirs — on the comparison's driver in this process (1×1 float buffer:
// feedback and probe levels, as `lightlab stability` runs them in its children) and on the
// reference against __float128.
#pragma once

#include "compare/report.h"
#include "gl/backend.h"
#include "scene/scene.h"
#include "verify/stability/cases.h"
#include "verify/stability/report.h"

#include <map>
#include <memory>
#include <string>
#include <vector>

namespace lightlab::verify {

class SceneStabilityChecks {
 public:
  // `expectedName`, `expectedText`: the known stability deviations (the name the reports show,
  // e.g. built-in:tests/expected_stability.json, and the list's JSON), "" for none. A list that
  // cannot be parsed is reported by the first forScene.
  SceneStabilityChecks(std::string expectedName, std::string expectedText);
  ~SceneStabilityChecks();

  compare::SceneStability forScene(const scene::Scene& scene);

 private:
  std::string expectedName_, expectedText_, setupError_;
  bool started_ = false;
  std::vector<stability::Case> cases_;
  std::vector<stability::ExpectedDeviation> expected_;
  std::map<std::string, compare::StabilityCheck> judged_;
  std::unique_ptr<gl::Backend> backend_;
  bool feedback_ = true;

  void start();
};

}  // namespace lightlab::verify
