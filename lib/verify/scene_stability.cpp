#include "verify/scene_stability.h"

#include "verify/stability/evaluate.h"
#include "verify/stability/gl_run.h"
#include "verify/stability/verdict.h"

#include <algorithm>
#include <cstdlib>
#include <filesystem>

namespace lightlab::verify {

SceneStabilityChecks::SceneStabilityChecks(std::string expectedName, std::string expectedText)
    : expectedName_(std::move(expectedName)), expectedText_(std::move(expectedText)) {}

SceneStabilityChecks::~SceneStabilityChecks() = default;

void SceneStabilityChecks::start() {
  started_ = true;
  cases_ = stability::stabilityCases();
  if (!expectedName_.empty()) {
    std::string error;
    if (!stability::parseExpectedStability(expectedText_, expectedName_, expected_, error)) {
      setupError_ = "known stability deviations " + expectedName_ + ": " + error;
      return;
    }
  }
  gl::BackendOptions options;
  options.driver = std::getenv("GALLIUM_DRIVER") ? std::getenv("GALLIUM_DRIVER") : "llvmpipe";
  options.kind = gl::defaultBackend(options.driver);
  options.width = options.height = 1;
  options.format = gl::PixelFormat::RGBA32F;
  gl::BackendResult created = gl::createBackend(options);
  if (!created.backend) {
    setupError_ = "a 1x1 GL context for the stability cases: " + created.error;
    return;
  }
  // softpipe crashes in feedback mode (docs/stability.md), zink crashes or never returns
  // (docs/zink.md): the probe levels only.
  const std::string renderer = created.backend->info().renderer;
  feedback_ = renderer.rfind("softpipe", 0) != 0 && renderer.rfind("zink", 0) != 0;
  backend_ = std::move(created.backend);
}

compare::SceneStability SceneStabilityChecks::forScene(const scene::Scene& scene) {
  if (!started_) start();
  compare::SceneStability out;
  out.run = true;
  const scene::LightingKey key = scene.key();
  out.features = stability::keyFeatures(key);
  if (!setupError_.empty()) {
    out.error = setupError_;
    return out;
  }
  const bool onLlvmpipe = feedback_;
  for (const std::string& name : stability::stabilityCasesFor(key)) {
    auto done = judged_.find(name);
    if (done == judged_.end()) {
      auto c = std::find_if(cases_.begin(), cases_.end(),
                            [&](const stability::Case& x) { return x.name == name; });
      if (c == cases_.end()) continue;
      stability::GlCaseRun run = stability::runCaseOnGl(*backend_, *c, feedback_);
      const stability::CaseResult r =
          onLlvmpipe ? stability::judge(*c, stability::evaluateCase(*c), std::move(run), {})
                     : stability::judge(*c, stability::evaluateCase(*c), {}, std::move(run));
      compare::StabilityCheck check;
      check.name = c->name;
      check.family = stability::familyName(c->family);
      check.what = c->what;
      check.verdict = stability::verdictName(r.verdict);
      check.why = r.why;
      // A driver other than llvmpipe (softpipe, zink) is judged in softpipe's place: the why
      // names the driver it was ("zink (llvmpipe …)": its first word).
      if (!onLlvmpipe && check.why.rfind("softpipe-", 0) == 0) {
        const std::string renderer = backend_->info().renderer;
        check.why.replace(0, 8, renderer.substr(0, renderer.find(' ')));
      }
      for (std::size_t k = 0; k < stability::kRenderers; ++k)
        if (stability::isGl(stability::Renderer(k)) && r.renderers[k].run)
          check.worstRatio = std::max(check.worstRatio, r.renderers[k].maxRatio);
      check.known = stability::isListed(expected_, c->name);
      done = judged_.emplace(name, std::move(check)).first;
    }
    out.checks.push_back(done->second);
  }
  return out;
}

}  // namespace lightlab::verify
