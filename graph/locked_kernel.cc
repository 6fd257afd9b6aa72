// Mutex-serialised NccKernel forwarding (see locked_kernel.h for the isolation argument).
#include "graph/locked_kernel.h"

#include <tbb/task_arena.h>

namespace gazeflow {

namespace {

template <class F>
Status locked(std::mutex& m, F&& f) {
  std::lock_guard<std::mutex> lock(m);
  return tbb::this_task_arena::isolate(std::forward<F>(f));
}

}  // namespace

Status LockedKernel::add_texture(const NccTexture& texture, int* id) {
  return locked(mutex_, [&] { return inner_.add_texture(texture, id); });
}

Status LockedKernel::update_texture(int id, const cv::Mat& patch) {
  return locked(mutex_, [&] { return inner_.update_texture(id, patch); });
}

Status LockedKernel::remove_texture(int id) {
  return locked(mutex_, [&] { return inner_.remove_texture(id); });
}

Status LockedKernel::run(std::span<const cv::Mat> images, std::span<const NccJob> jobs,
                         std::span<NccResult> results, const NccRunOptions& options,
                         NccMaps* maps) {
  return locked(mutex_, [&] { return inner_.run(images, jobs, results, options, maps); });
}

Status LockedKernel::submit(std::span<const cv::Mat> images, std::span<const NccJob> jobs,
                            std::span<NccResult> results, const NccRunOptions& options,
                            NccMaps* maps, NccTicket* ticket) {
  return locked(mutex_, [&] { return inner_.submit(images, jobs, results, options, maps, ticket); });
}

Status LockedProjectionKernel::run(std::span<const cv::Mat> images,
                                   std::span<const ProjectionJob> jobs,
                                   std::span<ProjectionResult> results) {
  return locked(mutex_, [&] { return inner_.run(images, jobs, results); });
}

}  // namespace gazeflow
