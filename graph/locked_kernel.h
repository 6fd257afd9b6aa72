// An NccKernel that forwards every call to another one under a mutex, so that the sessions of
// one graph can share a kernel: trackers add/remove textures while the batcher runs jobs.
#pragma once
#include <mutex>

#include "kernels/ncc.h"
#include "kernels/projections.h"

namespace gazeflow {

// Each call runs inside tbb::this_task_arena::isolate: a thread that holds the mutex and
// waits inside the kernel's own parallel_for must not steal a graph task that would block
// on the same mutex (a self-deadlock otherwise).
class LockedKernel final : public NccKernel {
 public:
  explicit LockedKernel(NccKernel& inner) : inner_(inner) {}

  const char* name() const override { return inner_.name(); }
  Status add_texture(const NccTexture& texture, int* id) override;
  Status update_texture(int id, const cv::Mat& patch) override;
  Status remove_texture(int id) override;
  Status run(std::span<const cv::Mat> images, std::span<const NccJob> jobs,
             std::span<NccResult> results, const NccRunOptions& options = {},
             NccMaps* maps = nullptr) override;
  int max_in_flight() const override { return inner_.max_in_flight(); }
  Status submit(std::span<const cv::Mat> images, std::span<const NccJob> jobs,
                std::span<NccResult> results, const NccRunOptions& options, NccMaps* maps,
                NccTicket* ticket) override;
  // Not under the mutex: collect() may overlap the other calls (NccKernel::submit), and a
  // thread waiting for the device must not hold up the sessions' texture updates.
  Status collect(NccTicket* ticket) override { return inner_.collect(ticket); }

  NccKernel& inner() { return inner_; }

 private:
  NccKernel& inner_;
  std::mutex mutex_;
};

// The same for the projection kernel the sessions' gaze stages share (chapter 6).
class LockedProjectionKernel final : public ProjectionKernel {
 public:
  explicit LockedProjectionKernel(ProjectionKernel& inner) : inner_(inner) {}
  const char* name() const override { return inner_.name(); }
  Status run(std::span<const cv::Mat> images, std::span<const ProjectionJob> jobs,
             std::span<ProjectionResult> results) override;

 private:
  ProjectionKernel& inner_;
  std::mutex mutex_;
};

}  // namespace gazeflow
