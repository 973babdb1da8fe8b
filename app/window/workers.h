// Rendering behind the UI: one thread for genuine GL (its own GL context, a hidden GLFW
// window's) and one for the reference, each working on the newest request only, so a slider
// being dragged never waits for a heavy scene.
#pragma once

#include "gl/scene_context.h"
#include "image/image.h"
#include "reference/renderer.h"
#include "scene/prepared.h"
#include "scene/scene.h"
#include "window/listing_model.h"

#include <condition_variable>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

namespace lightlab::window {

// A thread that runs `work` on the newest job submitted; a job submitted while another waits
// replaces it. `notify` runs on the worker after each result (glfwPostEmptyEvent wakes the UI).
template <class Job, class Result>
class LatestWorker {
 public:
  LatestWorker(std::function<Result(const Job&)> work, std::function<void()> notify,
               std::function<void()> begin = {}, std::function<void()> end = {})
      : work_(std::move(work)), notify_(std::move(notify)) {
    thread_ = std::thread([this, begin = std::move(begin), end = std::move(end)] {
      if (begin) begin();
      loop();
      if (end) end();
    });
  }
  ~LatestWorker() {
    {
      std::lock_guard lock(mutex_);
      stop_ = true;
    }
    wake_.notify_all();
    thread_.join();
  }
  LatestWorker(const LatestWorker&) = delete;
  LatestWorker& operator=(const LatestWorker&) = delete;

  void submit(Job job) {
    {
      std::lock_guard lock(mutex_);
      pending_ = std::move(job);
    }
    wake_.notify_all();
  }
  // The newest result not taken yet.
  std::optional<Result> take() {
    std::lock_guard lock(mutex_);
    std::optional<Result> r = std::move(done_);
    done_.reset();
    return r;
  }
  // Whether a job waits or runs.
  bool busy() const {
    std::lock_guard lock(mutex_);
    return pending_.has_value() || running_;
  }
  // Blocks until no job waits or runs (scripted runs: the last frame shows the current state).
  void waitIdle() const {
    std::unique_lock lock(mutex_);
    idle_.wait(lock, [this] { return !pending_ && !running_; });
  }

 private:
  void loop() {
    std::unique_lock lock(mutex_);
    for (;;) {
      wake_.wait(lock, [this] { return stop_ || pending_.has_value(); });
      if (stop_) return;
      Job job = std::move(*pending_);
      pending_.reset();
      running_ = true;
      lock.unlock();
      Result result = work_(job);
      lock.lock();
      done_ = std::move(result);
      running_ = false;
      idle_.notify_all();
      if (notify_) {
        lock.unlock();
        notify_();
        lock.lock();
      }
    }
  }

  std::function<Result(const Job&)> work_;
  std::function<void()> notify_;
  mutable std::mutex mutex_;
  std::condition_variable wake_;
  mutable std::condition_variable idle_;
  std::optional<Job> pending_;
  std::optional<Result> done_;
  bool running_ = false, stop_ = false;
  std::thread thread_;
};

struct GlJob {
  std::uint64_t revision = 0;
  scene::Scene scene;
  gl::FrameRequest request;
};

struct GlResult {
  std::uint64_t revision = 0;
  gl::Frame frame;
  std::shared_ptr<const image::Image> color;   // frame.color, shared with the diff worker
  std::shared_ptr<const gl::CallTrace> trace;  // frame.drawn.trace (its data blocks are big)
  image::Image8 display;                       // the picture as the UI shows it (quantized)
  std::vector<std::string> listing;            // trace.listing(), one call a line
  std::vector<bool> changed;                   // per line: new since the worker's last render
  std::vector<ListingLine> model;              // the listing's literals and notes
  std::vector<std::string> refusals;  // why GL cannot draw the scene (target = "reference")
  double prepareMs = 0;               // scene::prepare: meshes and matrices
  double totalMs = 0;                 // prepare + draw + read back
};

// `previous`: the listing of the worker's last render, updated (the changed lines are
// flagged against it).
GlResult renderGlJob(gl::SceneContext& context, const GlJob& job,
                     std::vector<std::string>& previous);

struct ReferenceJob {
  std::uint64_t revision = 0;
  scene::Scene scene;
  reference::RenderOptions options;
};

struct ReferenceResult {
  std::uint64_t revision = 0;
  scene::Scene scene;
  std::shared_ptr<const scene::PreparedScene> prepared;
  std::shared_ptr<const reference::RenderOutput<float>> output;
  image::Image8 display;  // output->color quantized, as the UI shows it
  double totalMs = 0;     // prepare + render
};

ReferenceResult renderReferenceJob(const ReferenceJob& job);

// |GL − reference| for the heatmap view: both images of one revision.
struct DiffJob {
  std::uint64_t revision = 0;
  std::shared_ptr<const image::Image> gl;
  std::shared_ptr<const reference::RenderOutput<float>> reference;
  double scale = 0;  // the heatmap's top; 0: the interior maximum
};

struct DiffResult {
  std::uint64_t revision = 0;
  double scaleAsked = 0, scale = 0;
  double maxInterior = 0, maxAll = 0;  // max over RGB of |GL − reference|
  int worstX = -1, worstY = -1;        // the worst interior pixel, row 0 at the top
  image::Image8 heatmap;               // empty when the sizes differ
};

DiffResult diffJob(const DiffJob& job);

}  // namespace lightlab::window
