// The TBB flow graph that runs one or many sessions (docs/graph.md). Per session:
//   source -> limiter(in_flight) -> decode -> sequencer -> token(1) -> prepare -> [kernel] -> finish
//          -> sequencer -> sink (-> limiter), finish -> token
// where [kernel] is one serial async node shared by every session that concatenates the
// requests pending at the same time into one NccKernel::submit (KernelBatcher) and leaves
// the wait to a completion thread, up to the kernel's max_in_flight batches at once; or, for
// a session with a kernel of its own (SessionSpec::kernel: the CPU path), a direct call from
// prepare.
//
//   SessionGraph graph(kernel, {});
//   graph.add_session(spec);  // source, processor, on_result, on_end
//   Status s = graph.run();   // blocks until every session ended
#pragma once
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "base/status.h"
#include "engine/pipeline/frame_result.h"
#include "graph/frame_feed.h"
#include "graph/frame_processor.h"
#include "graph/frame_source.h"
#include "graph/kernel_batcher.h"
#include "graph/locked_kernel.h"
#include "kernels/ncc.h"

namespace gazeflow {

struct SessionGraphOptions {
  // Frames of one session between its source and its sink: decoded ahead of tracking while
  // the tracker works on an earlier frame, as many at once as are in flight when the source
  // splits decoding (FrameSource::claim/decode: image folders). At least 1.
  int in_flight = 4;
  // Sessions running at the same time; the others start as these end (0 = all at once).
  int max_concurrent_sessions = 0;

  Status Check() const;
};

struct SessionSpec {
  FrameSource* source = nullptr;        // not owned; used by one thread at a time
  // Not owned; instead of `source`, for a live rig (push mode): frames are taken from the
  // feed as its capture thread pushes them, at most in_flight at once, and no TBB thread
  // ever waits for one. The session ends once the feed is closed and drained (or at an error).
  FrameFeed* feed = nullptr;
  FrameProcessor* processor = nullptr;  // not owned
  // Each frame's result, in frame order, one call at a time for this session (calls of
  // different sessions run concurrently). An error stops the session with that error.
  std::function<Status(const FrameResult&)> on_result;
  // Once, after the last on_result: Ok at the end of the frames, else why the session stopped
  // (read error, kernel error, exception in the processor, on_result error).
  std::function<void(const Status&)> on_end;
  // Called just before the session's first frame is read (it may wait for a slot).
  std::function<void()> on_start;
  // Not owned. When set, the session's textures and jobs go to this kernel, called from the
  // session's own chain with no lock and no batching: for CPU kernels, where a batch gains
  // nothing (the kernel is a parallel_for either way) and a TBB worker blocked on the shared
  // kernel's lock is a core lost (docs/graph.md). Null: the graph's shared, batched kernel.
  NccKernel* kernel = nullptr;
};

class SessionGraph {
 public:
  // `kernel` is wrapped in a LockedKernel; processors receive the wrapper. It must outlive
  // run(); use it directly again only once run() has returned.
  SessionGraph(NccKernel& kernel, const SessionGraphOptions& options);
  ~SessionGraph();
  SessionGraph(const SessionGraph&) = delete;
  SessionGraph& operator=(const SessionGraph&) = delete;

  // Sessions run in the order added when max_concurrent_sessions limits them. Returns the
  // session's index.
  int add_session(SessionSpec spec);

  // Runs every session added so far to its end. An error only when the graph itself failed
  // (session errors go to their on_end). Call once.
  Status run();

  // What the shared kernel node did (dispatches < requests when sessions were batched).
  BatchStats batch_stats() const { return batcher_.stats(); }
  NccKernel& shared_kernel() { return locked_; }

  struct Impl;  // the TBB nodes (session_graph.cc)

 private:
  SessionGraphOptions options_;
  LockedKernel locked_;
  KernelBatcher batcher_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace gazeflow
