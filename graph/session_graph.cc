// Wiring of the session graph (see session_graph.h and docs/graph.md for the design).
#include "graph/session_graph.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <exception>
#include <mutex>
#include <thread>
#include <tuple>

#include <tbb/flow_graph.h>
#include <tbb/task_arena.h>

namespace gazeflow {
namespace flow = tbb::flow;

namespace {

struct Session;

// One frame travelling through a session's chain (or the session's end marker). The kernel
// node sees it as a KernelRequest.
struct FrameWork final : KernelRequest {
  Session* session = nullptr;
  size_t seq = 0;     // position in the session: what both sequencers order by
  bool end = false;   // end-of-session marker, the last seq of its session
  bool skip = false;  // the session stopped at an earlier frame: passes through untouched
  int claim = -1;     // >= 0: claimed from a source that splits decoding, decoded by `decode`
  Status decoded;     // that decoding's outcome, acted on in frame order by prepare
  double decode_us = 0;  // reading this frame (StageTimes; diagnostics only)
  StereoFrame frame;
  cv::Mat image_store[2];  // {right, left}: what TrackRequest jobs index
  TrackRequest request;
  std::vector<NccResult> kernel_results;
  FrameResult result;
};
using WorkPtr = std::shared_ptr<FrameWork>;
using TwoPorts = std::tuple<WorkPtr, flow::continue_msg>;
using Stage = flow::multifunction_node<WorkPtr, TwoPorts>;

std::string exception_text(std::exception_ptr e) {
  try {
    std::rethrow_exception(e);
  } catch (const std::exception& x) {
    return x.what();
  } catch (...) {
    return "unknown exception";
  }
}

double micros_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
}

std::string frame_prefix(const FrameWork& w) {
  return "frame " + std::to_string(w.frame.index) + ": ";
}

}  // namespace

struct SessionGraph::Impl {
  using KernelNode = flow::async_node<flow::continue_msg, flow::continue_msg>;

  Impl(SessionGraph& owner)
      : owner(owner),
        kernel_node(g, flow::serial,
                    [this](const flow::continue_msg&, KernelNode::gateway_type& gateway) {
                      submit_pending(gateway);
                    }),
        background_node(g, flow::unlimited, [](const std::shared_ptr<BackgroundJob>& job) {
          job->run();  // a no-op when the tracker already ran it itself
          return flow::continue_msg();
        }) {}
  // Tasks spawned while wiring (buffer forwarding) may still be queued when run() was never
  // called: let them finish before the nodes they point at are destroyed.
  ~Impl() {
    try {
      g.wait_for_all();
    } catch (...) {
    }
  }

  void submit_pending(KernelNode::gateway_type& gateway);
  void complete_batches();
  void start_next();

  SessionGraph& owner;
  flow::graph g;
  // Shared by every session: each prepare that queued a request sends one tick; a tick
  // submits whatever is queued by then as one batch (later ticks may find nothing) unless
  // the kernel already has max_in_flight batches, and returns without waiting for it.
  KernelNode kernel_node;
  // Batches submitted and not yet completed. The completion thread waits for each on the
  // device, hands its frames to their sessions' finish and ticks the kernel node again, so
  // that no TBB worker ever waits for the device and packing batch k+1 overlaps batch k.
  int max_in_flight = 1;
  std::atomic<int> in_flight{0};
  std::mutex submitted_mutex;
  std::condition_variable submitted_cv;
  std::deque<std::unique_ptr<KernelBatch>> submitted;
  bool stopping = false;
  // Work off the frame path (bundle adjustment, §5.4.2), any number at a time. Results are
  // applied at a frame fixed when the job was handed over, so timing never changes them.
  flow::function_node<std::shared_ptr<BackgroundJob>, flow::continue_msg> background_node;
  std::vector<std::unique_ptr<Session>> sessions;
  std::mutex start_mutex;
  size_t next_to_start = 0;
};

namespace {

struct Session {
  Session(SessionGraph::Impl& impl, SessionSpec spec, NccKernel& kernel, KernelBatcher& batcher,
          int in_flight)
      : impl(impl),
        spec(std::move(spec)),
        kernel(this->spec.kernel ? *this->spec.kernel : kernel),
        batcher(batcher),
        source(impl.g, [this](tbb::flow_control& fc) { return read(fc); }),
        limiter(impl.g, static_cast<size_t>(in_flight)),
        decode(impl.g, flow::unlimited, [this](const WorkPtr& w) { return run_decode(w); }),
        order_in(impl.g, [](const WorkPtr& w) { return w->seq; }),
        token(impl.g, 1),
        prepare(impl.g, flow::serial,
                [this](const WorkPtr& w, Stage::output_ports_type& out) { run_prepare(w, out); }),
        finish(impl.g, flow::serial,
               [this](const WorkPtr& w, Stage::output_ports_type& out) { run_finish(w, out); }),
        order_out(impl.g, [](const WorkPtr& w) { return w->seq; }),
        sink(impl.g, flow::serial, [this](const WorkPtr& w) { return write(w); }) {
    feed_limit = in_flight;
    // Frames in flight: source → limiter … sink → limiter.decrementer().
    flow::make_edge(source, limiter);
    flow::make_edge(limiter, decode);
    flow::make_edge(decode, order_in);
    // Token of 1 around prepare…finish: prepare(n+1) waits for finish(n), whose pose the
    // tracker needs for its prediction; reading runs ahead meanwhile.
    flow::make_edge(order_in, token);
    flow::make_edge(token, prepare);
    flow::make_edge(flow::output_port<0>(prepare), finish);
    flow::make_edge(flow::output_port<1>(prepare), impl.kernel_node);
    flow::make_edge(flow::output_port<1>(finish), token.decrementer());
    flow::make_edge(flow::output_port<0>(finish), order_out);
    flow::make_edge(order_out, sink);
    flow::make_edge(sink, limiter.decrementer());
  }

  // The first error by frame order wins, so the reported error never depends on timing.
  void fail(size_t seq, Status s) {
    std::lock_guard<std::mutex> lock(error_mutex);
    if (error.ok() || seq < error_seq) {
      error = std::move(s);
      error_seq = seq;
    }
    stop_reading = true;
  }
  Status final_status() {
    std::lock_guard<std::mutex> lock(error_mutex);
    return error;
  }

  // Push mode: called on a capture thread after each push, and from the sink as frames leave.
  // Takes queued frames while fewer than in_flight are out; the end marker once the feed is
  // closed and empty, or the session stopped at an error.
  void pull_feed() {
    std::vector<WorkPtr> out;
    {
      std::lock_guard<std::mutex> lock(feed_mutex);
      while (!end_sent && feed_out < feed_limit) {
        auto w = std::make_shared<FrameWork>();
        w->session = this;
        bool closed = stop_reading.load();
        Status why;
        if (!closed && spec.feed->pop(&w->frame, &closed, &why)) {
          w->seq = next_seq++;
          ++feed_out;
          out.push_back(std::move(w));
          continue;
        }
        if (!closed) break;
        w->seq = next_seq++;
        if (!why.ok()) fail(w->seq, why);
        w->end = true;
        end_sent = true;
        out.push_back(std::move(w));
      }
    }
    for (auto& w : out) decode.try_put(w);
  }
  void start_feed() {
    started = true;
    if (spec.on_start) spec.on_start();
    spec.feed->set_listener([this] { pull_feed(); });
    pull_feed();
  }

  WorkPtr read(tbb::flow_control& fc) {
    if (end_sent) {
      fc.stop();
      return nullptr;
    }
    if (!started) {
      started = true;
      splits = spec.source->splits_decoding();
      if (spec.on_start) spec.on_start();
    }
    auto w = std::make_shared<FrameWork>();
    w->session = this;
    w->seq = next_seq++;
    if (!stop_reading) {
      Status st;
      bool got = false;
      try {
        const auto t0 = std::chrono::steady_clock::now();
        got = splits ? spec.source->claim(&w->claim, &st) : spec.source->next(&w->frame, &st);
        if (!splits) w->decode_us = micros_since(t0);
      } catch (...) {
        st = Status::Error("frame source: " + exception_text(std::current_exception()));
        got = false;
      }
      if (got) return w;
      if (!st.ok()) fail(w->seq, st);
    }
    w->end = true;
    end_sent = true;
    return w;
  }

  // Frames in flight decode at the same time, in any order; every claimed frame is decoded
  // (never skipped on timing), and a failure counts only when prepare reaches that frame.
  WorkPtr run_decode(const WorkPtr& w) {
    if (w->end || w->claim < 0) return w;
    try {
      const auto t0 = std::chrono::steady_clock::now();
      w->decoded = spec.source->decode(w->claim, &w->frame);
      w->decode_us = micros_since(t0);
    } catch (...) {
      w->decoded = Status::Error("frame source: " + exception_text(std::current_exception()));
    }
    return w;
  }

  void run_prepare(const WorkPtr& w, Stage::output_ports_type& out) {
    if (w->end) {
      std::get<0>(out).try_put(w);
      return;
    }
    // Set by finish(k) or prepare(k) only, which ran before this prepare (token order), so
    // the frames skipped after a failure are always the same ones.
    if (processing_failed) {
      w->skip = true;
      std::get<0>(out).try_put(w);
      return;
    }
    if (!w->decoded.ok()) {  // as a read error of next(): the session ends before this frame
      processing_failed = true;
      w->skip = true;
      fail(w->seq, w->decoded);
      std::get<0>(out).try_put(w);
      return;
    }
    Status st;
    try {
      st = spec.processor->prepare(w->frame, kernel, &w->request);
    } catch (...) {
      st = Status::Error(exception_text(std::current_exception()));
    }
    if (!st.ok()) {
      stop_processing(*w, "prepare: " + st.message());
      std::get<0>(out).try_put(w);
      return;
    }
    w->request.times[PipelineStage::kDecode] = w->decode_us;
    if (w->request.has_ready || w->request.jobs.empty()) {
      std::get<0>(out).try_put(w);
      return;
    }
    w->image_store[0] = w->frame.right;
    w->image_store[1] = w->frame.left;
    w->images = std::span<const cv::Mat>(w->image_store, 2);
    w->jobs = w->request.jobs;
    w->kernel_results.assign(w->request.jobs.size(), NccResult{});
    w->results = w->kernel_results;
    if (spec.kernel) {
      run_own_kernel(*w);
      std::get<0>(out).try_put(w);
      return;
    }
    batcher.submit(w);
    std::get<1>(out).try_put(flow::continue_msg());
  }

  // Isolated so that a thread waiting in the kernel's parallel_for takes none of another
  // session's graph tasks, which would hold this frame until that task ends (latency).
  void run_own_kernel(FrameWork& w) {
    try {
      const auto t0 = std::chrono::steady_clock::now();
      w.status = tbb::this_task_arena::isolate([&] {
        return spec.kernel->run(w.images, w.jobs, w.results);
      });
      w.kernel_us = micros_since(t0);
    } catch (...) {
      w.status = Status::Error(exception_text(std::current_exception()));
    }
  }

  void run_finish(const WorkPtr& w, Stage::output_ports_type& out) {
    if (!w->end && !w->skip) {
      if (!w->status.ok()) {
        stop_processing(*w, "NCC kernel: " + w->status.message());
      } else {
        w->request.times[PipelineStage::kNcc] = w->kernel_us;
        Status st;
        try {
          st = spec.processor->finish(w->frame, kernel, w->request, w->kernel_results, &w->result);
        } catch (...) {
          st = Status::Error(exception_text(std::current_exception()));
        }
        if (!st.ok()) stop_processing(*w, "finish: " + st.message());
        else if (auto job = spec.processor->take_background_job()) impl.background_node.try_put(job);
      }
    }
    // The images are not needed downstream: free them while the row waits for the sink.
    w->frame.right.release();
    w->frame.left.release();
    w->image_store[0].release();
    w->image_store[1].release();
    w->images = {};
    std::get<0>(out).try_put(w);
    std::get<1>(out).try_put(flow::continue_msg());  // prepare(n+1) may start
  }

  flow::continue_msg write(const WorkPtr& w) {
    if (w->end) {
      const Status s = final_status();
      if (spec.on_end) {
        try {
          spec.on_end(s);
        } catch (...) {
        }
      }
      ended = true;
      if (spec.feed) {
        spec.feed->set_listener(nullptr);  // no capture thread calls into this session now
        impl.g.release_wait();             // reserved by run()
      }
      impl.start_next();
    } else if (!w->skip && !sink_failed) {
      Status s;
      try {
        s = spec.on_result ? spec.on_result(w->result) : Status::Ok();
      } catch (...) {
        s = Status::Error("result sink: " + exception_text(std::current_exception()));
      }
      if (!s.ok()) {
        sink_failed = true;
        fail(w->seq, s);
      }
    }
    if (spec.feed && !w->end) {
      {
        std::lock_guard<std::mutex> lock(feed_mutex);
        --feed_out;
      }
      // Not pull_feed() here: the next frame would be spawned on this worker's own deque,
      // which TBB runs (LIFO) before anything else, so the rigs already on the workers kept
      // every core and the others starved (bench_live, 4 rigs on 2 cores: two at 11 fps, two
      // at 0.1 fps). Enqueued tasks are served first-in first-out across the rigs.
      impl.g.reserve_wait();  // the graph is not done while the task waits
      tbb::this_task_arena::enqueue([this] {
        pull_feed();
        impl.g.release_wait();
      });
    }
    return flow::continue_msg();
  }

  void stop_processing(FrameWork& w, const std::string& why) {
    processing_failed = true;
    w.skip = true;
    fail(w.seq, Status::Error(frame_prefix(w) + why));
  }

  SessionGraph::Impl& impl;
  SessionSpec spec;
  NccKernel& kernel;
  KernelBatcher& batcher;

  // Source state (source body only: input_node calls it serially; in push mode, feed_mutex).
  std::mutex feed_mutex;
  int feed_out = 0, feed_limit = 1;  // push mode: frames between feed and sink, and their cap
  size_t next_seq = 0;
  bool end_sent = false, started = false, splits = false;
  std::atomic<bool> stop_reading{false};     // any failure: read no further frames
  std::atomic<bool> processing_failed{false};  // prepare/kernel/finish failed at some frame
  bool sink_failed = false;                  // sink body only
  std::atomic<bool> ended{false};
  std::mutex error_mutex;
  Status error;
  size_t error_seq = 0;

  flow::input_node<WorkPtr> source;
  flow::limiter_node<WorkPtr> limiter;
  flow::function_node<WorkPtr, WorkPtr> decode;
  flow::sequencer_node<WorkPtr> order_in;
  flow::limiter_node<WorkPtr> token;
  Stage prepare;
  Stage finish;
  flow::sequencer_node<WorkPtr> order_out;
  flow::function_node<WorkPtr, flow::continue_msg> sink;
};

}  // namespace

void SessionGraph::Impl::submit_pending(KernelNode::gateway_type& gateway) {
  if (in_flight.load() >= max_in_flight) return;  // complete_batches() ticks again
  // An exception here fails the graph (SessionGraph::run), never hangs it.
  std::unique_ptr<KernelBatch> batch = owner.batcher_.submit_pending();
  if (!batch) return;
  ++in_flight;
  gateway.reserve_wait();  // the graph is not done while the batch is out
  {
    std::lock_guard<std::mutex> lock(submitted_mutex);
    submitted.push_back(std::move(batch));
  }
  submitted_cv.notify_one();
}

void SessionGraph::Impl::complete_batches() {
  for (;;) {
    std::unique_ptr<KernelBatch> batch;
    {
      std::unique_lock<std::mutex> lock(submitted_mutex);
      submitted_cv.wait(lock, [this] { return stopping || !submitted.empty(); });
      if (submitted.empty()) return;  // stopping, and nothing left
      batch = std::move(submitted.front());
      submitted.pop_front();
    }
    const auto requests = batch->requests;
    std::vector<std::shared_ptr<KernelRequest>> done;
    try {
      done = owner.batcher_.complete(std::move(batch));
    } catch (...) {
      const Status s = Status::Error(exception_text(std::current_exception()));
      for (const auto& r : requests) r->status = s;
      done = requests;
    }
    for (auto& r : done) {
      auto w = std::static_pointer_cast<FrameWork>(r);
      w->session->finish.try_put(w);
    }
    --in_flight;
    kernel_node.try_put(flow::continue_msg());  // requests queued while the kernel was full
    kernel_node.gateway().release_wait();
  }
}

void SessionGraph::Impl::start_next() {
  std::lock_guard<std::mutex> lock(start_mutex);
  if (next_to_start >= sessions.size()) return;
  Session& s = *sessions[next_to_start++];
  if (s.spec.feed) s.start_feed();
  else s.source.activate();
}

Status SessionGraphOptions::Check() const {
  if (in_flight < 1)
    return Status::Error("in_flight must be at least 1 (got " + std::to_string(in_flight) + ")");
  if (max_concurrent_sessions < 0)
    return Status::Error("max_concurrent_sessions must be >= 0 (got " +
                         std::to_string(max_concurrent_sessions) + ")");
  return Status::Ok();
}

SessionGraph::SessionGraph(NccKernel& kernel, const SessionGraphOptions& options)
    : options_(options), locked_(kernel), batcher_(locked_), impl_(std::make_unique<Impl>(*this)) {}

SessionGraph::~SessionGraph() = default;

int SessionGraph::add_session(SessionSpec spec) {
  impl_->sessions.push_back(std::make_unique<Session>(*impl_, std::move(spec), locked_, batcher_,
                                                      std::max(1, options_.in_flight)));
  return static_cast<int>(impl_->sessions.size()) - 1;
}

Status SessionGraph::run() {
  if (Status s = options_.Check(); !s.ok()) return Status::Error("session graph: " + s.message());
  for (const auto& s : impl_->sessions)
    if (!s->spec.source == !s->spec.feed || !s->spec.processor)
      return Status::Error(
          "session graph: a session needs a processor and either a source or a feed");
  const size_t n = impl_->sessions.size();
  const size_t first = options_.max_concurrent_sessions > 0
                           ? std::min(n, static_cast<size_t>(options_.max_concurrent_sessions))
                           : n;
  impl_->max_in_flight = std::max(1, locked_.max_in_flight());
  impl_->stopping = false;
  std::thread completer([this] { impl_->complete_batches(); });
  Status failed;
  try {
    // A live session may have no work in the graph while it waits for its camera.
    for (const auto& s : impl_->sessions)
      if (s->spec.feed) impl_->g.reserve_wait();
    for (size_t i = 0; i < first; ++i) impl_->start_next();
    impl_->g.wait_for_all();
  } catch (...) {
    failed = Status::Error("session graph: " + exception_text(std::current_exception()));
  }
  {
    std::lock_guard<std::mutex> lock(impl_->submitted_mutex);
    impl_->stopping = true;
  }
  impl_->submitted_cv.notify_one();
  completer.join();
  if (!failed.ok()) return failed;
  for (size_t i = 0; i < n; ++i)
    if (!impl_->sessions[i]->ended)
      return Status::Error("session graph: session " + std::to_string(i) + " did not finish");
  return Status::Ok();
}

}  // namespace gazeflow
