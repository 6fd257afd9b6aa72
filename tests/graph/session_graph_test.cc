// Session graph with fake trackers on the real CPU NCC kernel: frame order, exactly-once,
// bounded frames in flight, cross-session batching, determinism, per-session failures.
#include "graph/session_graph.h"

#include <gtest/gtest.h>

#include <map>
#include <memory>

#include "tests/graph/fake_session.h"

namespace gazeflow {
namespace {

using testing::AsyncKernel;
using testing::CountingKernel;
using testing::FakeProcessor;
using testing::MemorySource;

struct SessionRun {
  std::vector<FrameResult> results;
  Status end = Status::Error("on_end not called");
  int end_calls = 0;
  int violations = 0;
};

struct SessionSetup {
  uint32_t seed;
  int frames;
  int fail_at;
  FakeProcessor::Options processor;
};

SessionSetup setup(uint32_t seed, int frames, int fail_at = -1, FakeProcessor::Options p = {}) {
  return {seed, frames, fail_at, p};
}

SessionSpec spec_of(FrameSource* source, FrameProcessor* processor,
                    std::function<Status(const FrameResult&)> on_result,
                    std::function<void(const Status&)> on_end) {
  SessionSpec s;
  s.source = source;
  s.processor = processor;
  s.on_result = std::move(on_result);
  s.on_end = std::move(on_end);
  return s;
}

struct GraphRun {
  std::vector<SessionRun> sessions;
  BatchStats stats;
  int kernel_runs = 0, overlapping_runs = 0;
  int max_active = 0;
  int max_decoding = 0;  // most decodes of one session at once (split sources)
};

// own_kernels: each session calls a CPU kernel of its own (SessionSpec::kernel), counted in
// own_runs, instead of the graph's shared one.
GraphRun run_graph(const std::vector<SessionSetup>& setups, SessionGraphOptions options,
                   int kernel_sleep_us = 0, bool split_decoding = false,
                   bool wait_for_company = false, bool own_kernels = false,
                   std::vector<int>* own_runs = nullptr) {
  auto cpu = make_ncc_kernel_cpu();
  CountingKernel kernel(*cpu, kernel_sleep_us);
  std::vector<std::unique_ptr<NccKernel>> own_cpu;
  std::vector<std::unique_ptr<CountingKernel>> own;
  std::vector<std::unique_ptr<MemorySource>> sources;
  std::vector<std::unique_ptr<FakeProcessor>> processors;
  GraphRun out;
  out.sessions.resize(setups.size());
  std::atomic<int> active{0}, max_active{0};
  {
    SessionGraph graph(kernel, options);
    for (size_t i = 0; i < setups.size(); ++i) {
      sources.push_back(std::make_unique<MemorySource>(setups[i].seed, setups[i].frames,
                                                       setups[i].fail_at, split_decoding,
                                                       wait_for_company));
      processors.push_back(std::make_unique<FakeProcessor>(setups[i].processor));
      SessionRun* run = &out.sessions[i];
      SessionSpec spec;
      spec.source = sources.back().get();
      spec.processor = processors.back().get();
      if (own_kernels) {
        own_cpu.push_back(make_ncc_kernel_cpu());
        own.push_back(std::make_unique<CountingKernel>(*own_cpu.back(), kernel_sleep_us));
        spec.kernel = own.back().get();
      }
      spec.on_start = [&] {
        const int a = ++active;
        int m = max_active.load();
        while (a > m && !max_active.compare_exchange_weak(m, a)) {
        }
      };
      spec.on_result = [run](const FrameResult& r) {
        run->results.push_back(r);
        return Status::Ok();
      };
      spec.on_end = [run, &active](const Status& s) {
        run->end = s;
        ++run->end_calls;
        --active;
      };
      graph.add_session(std::move(spec));
    }
    const Status s = graph.run();
    EXPECT_TRUE(s.ok()) << s.message();
    out.stats = graph.batch_stats();
  }
  for (size_t i = 0; i < setups.size(); ++i) {
    out.sessions[i].violations = processors[i]->violations;
    out.max_decoding = std::max(out.max_decoding, sources[i]->max_decoding.load());
    processors[i]->release(own_kernels ? *own_cpu[i] : *cpu);
    if (own_kernels) {
      EXPECT_EQ(own[i]->overlapping_runs, 0) << "session " << i;
      if (own_runs) own_runs->push_back(own[i]->runs);
    }
  }
  out.kernel_runs = kernel.runs;
  out.overlapping_runs = kernel.overlapping_runs;
  out.max_active = max_active;
  return out;
}

void expect_same(const std::vector<FrameResult>& a, const std::vector<FrameResult>& b,
                 const std::string& what) {
  ASSERT_EQ(a.size(), b.size()) << what;
  for (size_t i = 0; i < a.size(); ++i) {
    SCOPED_TRACE(what + ", row " + std::to_string(i));
    EXPECT_EQ(a[i].frame, b[i].frame);
    EXPECT_EQ(a[i].success, b[i].success);
    EXPECT_EQ(a[i].rotation.yaw_deg, b[i].rotation.yaw_deg);
    EXPECT_EQ(a[i].rotation.pitch_deg, b[i].rotation.pitch_deg);
    EXPECT_EQ(a[i].translation_mm, b[i].translation_mm);
    EXPECT_EQ(a[i].n_inliers, b[i].n_inliers);
    EXPECT_EQ(a[i].state, b[i].state);
  }
}

void expect_frames_in_order(const SessionRun& r, int n) {
  ASSERT_EQ(static_cast<int>(r.results.size()), n);
  for (int i = 0; i < n; ++i) EXPECT_EQ(r.results[i].frame, i);
}

TEST(SessionGraph, ResultsInFrameOrderExactlyOnce) {
  SessionGraphOptions o;
  o.in_flight = 6;
  const GraphRun g = run_graph({setup(7, 40, -1, {.ready_every = 5})}, o);
  const SessionRun& r = g.sessions[0];
  EXPECT_TRUE(r.end.ok()) << r.end.message();
  EXPECT_EQ(r.end_calls, 1);
  EXPECT_EQ(r.violations, 0);
  expect_frames_in_order(r, 40);
  // Every 5th frame needs no kernel work and goes straight from prepare to finish.
  EXPECT_EQ(g.stats.requests, 32);
  EXPECT_EQ(g.overlapping_runs, 0);
  // The fake really tracks: most frames find the texture.
  int ok = 0;
  for (const auto& x : r.results) ok += x.success;
  EXPECT_GE(ok, 30);
}

TEST(SessionGraph, InFlightBoundsReadAhead) {
  // A slow finish lets the source run ahead; the limiter bounds how far.
  auto cpu = make_ncc_kernel_cpu();
  for (int in_flight : {1, 3}) {
    MemorySource source(3, 30);
    FakeProcessor processor({.finish_sleep_us = 2000});
    int max_ahead = 0, written = 0;
    SessionGraphOptions o;
    o.in_flight = in_flight;
    SessionGraph graph(*cpu, o);
    graph.add_session(spec_of(&source, &processor, [&](const FrameResult&) {
      max_ahead = std::max(max_ahead, source.reads.load() - written);
      ++written;
      return Status::Ok();
    }, nullptr));
    ASSERT_TRUE(graph.run().ok());
    EXPECT_EQ(written, 30);
    EXPECT_EQ(processor.violations, 0);
    // The source may hold one frame it read while the limiter was full.
    EXPECT_LE(max_ahead, in_flight + 1) << "in_flight " << in_flight;
    if (in_flight > 1) {
      EXPECT_GE(max_ahead, 2) << "frames were not read ahead";
    }
    processor.release(*cpu);
  }
}

TEST(SessionGraph, SessionsShareDispatchesAndMatchTheirSoloRuns) {
  const std::vector<SessionSetup> setups{setup(11, 24), setup(12, 24), setup(13, 24), setup(14, 24)};
  SessionGraphOptions o;
  // Each kernel call takes >= 3 ms, so the other sessions' requests queue up behind it.
  const GraphRun together = run_graph(setups, o, 3000);
  int requests = 0;
  for (const auto& s : together.sessions) {
    EXPECT_TRUE(s.end.ok()) << s.end.message();
    EXPECT_EQ(s.violations, 0);
    expect_frames_in_order(s, 24);
    requests += 24;
  }
  EXPECT_EQ(together.stats.requests, requests);
  EXPECT_EQ(together.stats.dispatches, together.kernel_runs);
  EXPECT_LT(together.stats.dispatches, requests) << "no request was batched with another";
  EXPECT_GE(together.stats.max_requests, 2);
  EXPECT_EQ(together.overlapping_runs, 0);
  for (size_t i = 0; i < setups.size(); ++i) {
    const GraphRun alone = run_graph({setups[i]}, o);
    EXPECT_EQ(alone.stats.dispatches, 24);  // one session: one request per dispatch
    expect_same(together.sessions[i].results, alone.sessions[0].results,
                "session " + std::to_string(i));
  }
}

// With a kernel that has batches in flight (Vulkan), the graph submits the next batch while
// earlier ones are out, never more than max_in_flight, waits for them on its completion
// thread rather than on a TBB worker, and the results are those of the synchronous path.
TEST(SessionGraph, AsyncKernelOverlapsBatchesOffTheWorkers) {
  const std::vector<SessionSetup> setups{setup(21, 24), setup(22, 24), setup(23, 24, 11), setup(24, 24)};
  const GraphRun sync = run_graph(setups, {});
  auto cpu = make_ncc_kernel_cpu();
  AsyncKernel kernel(*cpu, 3, 2000);
  std::vector<std::unique_ptr<MemorySource>> sources;
  std::vector<std::unique_ptr<FakeProcessor>> processors;
  std::vector<SessionRun> runs(setups.size());
  BatchStats stats;
  {
    SessionGraph graph(kernel, {});
    for (size_t i = 0; i < setups.size(); ++i) {
      sources.push_back(std::make_unique<MemorySource>(setups[i].seed, setups[i].frames, setups[i].fail_at));
      processors.push_back(std::make_unique<FakeProcessor>(setups[i].processor));
      SessionRun* run = &runs[i];
      graph.add_session(spec_of(
          sources.back().get(), processors.back().get(),
          [run](const FrameResult& r) {
            run->results.push_back(r);
            return Status::Ok();
          },
          [run](const Status& s) { run->end = s; }));
    }
    const Status s = graph.run();
    ASSERT_TRUE(s.ok()) << s.message();
    stats = graph.batch_stats();
  }
  // Every wait on the device happened on one thread that never ran a graph task (the
  // kernel node's submits run on the TBB workers and the thread in graph.run()).
  EXPECT_EQ(kernel.collect_threads.size(), 1u);
  for (const auto& t : kernel.collect_threads)
    EXPECT_EQ(kernel.submit_threads.count(t), 0u) << "a graph thread waited for the device";
  EXPECT_EQ(kernel.breaches, 0);
  EXPECT_LE(kernel.max_seen, 3);
  EXPECT_GE(kernel.max_seen, 2) << "no batch was submitted while another was out";
  EXPECT_GT(stats.dispatches, 0);
  for (size_t i = 0; i < setups.size(); ++i) {
    EXPECT_EQ(runs[i].end.ok(), sync.sessions[i].end.ok()) << "session " << i;
    EXPECT_EQ(runs[i].end.message(), sync.sessions[i].end.message());
    EXPECT_EQ(processors[i]->violations, 0);
    expect_same(runs[i].results, sync.sessions[i].results, "session " + std::to_string(i));
    processors[i]->release(*cpu);
  }
}

TEST(SessionGraph, OwnKernelsBypassTheSharedNodeWithTheSameResults) {
  const std::vector<SessionSetup> setups{setup(15, 20), setup(16, 20), setup(17, 20, 9)};
  SessionGraphOptions o;
  const GraphRun shared = run_graph(setups, o, 500);
  std::vector<int> own_runs;
  const GraphRun own = run_graph(setups, o, 500, false, false, true, &own_runs);
  EXPECT_EQ(own.stats.requests, 0) << "a session with its own kernel used the shared node";
  EXPECT_EQ(own.kernel_runs, 0);
  ASSERT_EQ(own_runs.size(), setups.size());
  int own_total = 0;
  for (size_t i = 0; i < setups.size(); ++i) {
    own_total += own_runs[i];
    EXPECT_GT(own_runs[i], 0) << "session " << i;
    EXPECT_EQ(own.sessions[i].violations, 0);
    EXPECT_EQ(own.sessions[i].end.ok(), shared.sessions[i].end.ok()) << "session " << i;
    EXPECT_EQ(own.sessions[i].end.message(), shared.sessions[i].end.message());
    expect_same(own.sessions[i].results, shared.sessions[i].results,
                "session " + std::to_string(i));
  }
  EXPECT_EQ(own_total, shared.stats.requests);  // one call per request, none batched
}

TEST(SessionGraph, ResultsDoNotDependOnFramesInFlight) {
  SessionGraphOptions one, many;
  one.in_flight = 1;
  many.in_flight = 8;
  const GraphRun a = run_graph({setup(21, 30), setup(22, 30)}, one);
  const GraphRun b = run_graph({setup(21, 30), setup(22, 30)}, many, 1000);
  for (int i = 0; i < 2; ++i)
    expect_same(a.sessions[i].results, b.sessions[i].results, "session " + std::to_string(i));
}

TEST(SessionGraph, ReadErrorStopsOnlyThatSession) {
  const GraphRun g = run_graph({setup(31, 20), setup(32, 20, 7), setup(33, 20)}, {}, 500);
  for (int i : {0, 2}) {
    EXPECT_TRUE(g.sessions[i].end.ok()) << g.sessions[i].end.message();
    expect_frames_in_order(g.sessions[i], 20);
  }
  const SessionRun& bad = g.sessions[1];
  EXPECT_FALSE(bad.end.ok());
  EXPECT_EQ(bad.end.message(), "session32/right/7.png: unreadable image");
  EXPECT_EQ(bad.end_calls, 1);
  expect_frames_in_order(bad, 7);  // every frame before the error, none after
  // The survivors are unaffected by the failure.
  const GraphRun alone = run_graph({setup(31, 20)}, {});
  expect_same(g.sessions[0].results, alone.sessions[0].results, "session 0");
}

// Sources that split decoding (image folders) decode the frames in flight at once, finishing
// in any order; the results are those of reading them one by one.
TEST(SessionGraph, SplitDecodingRunsAheadInParallelWithTheSameResults) {
  SessionGraphOptions o;
  o.in_flight = 6;
  const GraphRun serial = run_graph({setup(41, 30), setup(42, 30)}, o);
  const GraphRun split = run_graph({setup(41, 30), setup(42, 30)}, o, 0, true);
  for (int i = 0; i < 2; ++i) {
    EXPECT_TRUE(split.sessions[i].end.ok()) << split.sessions[i].end.message();
    EXPECT_EQ(split.sessions[i].violations, 0);
    expect_same(split.sessions[i].results, serial.sessions[i].results, "session " + std::to_string(i));
  }
  EXPECT_EQ(serial.max_decoding, 0);
  // Frame 1's decode waits for a second one to start beside it.
  const GraphRun waiting = run_graph({setup(41, 30)}, o, 0, true, true);
  expect_same(waiting.sessions[0].results, serial.sessions[0].results, "waiting session");
  if (std::thread::hardware_concurrency() >= 2) {
    EXPECT_GE(waiting.max_decoding, 2);
  }
}

// A decoding error ends the session exactly as a read error does, whatever the order in which
// the frames in flight finished decoding: every frame before it, none after, its message.
TEST(SessionGraph, SplitDecodingErrorEndsTheSessionAtThatFrame) {
  SessionGraphOptions o;
  o.in_flight = 6;
  const GraphRun g = run_graph({setup(43, 20, 7), setup(44, 20)}, o, 0, true);
  const SessionRun& bad = g.sessions[0];
  EXPECT_EQ(bad.end.message(), "session43/right/7.png: unreadable image");
  EXPECT_EQ(bad.end_calls, 1);
  expect_frames_in_order(bad, 7);
  EXPECT_TRUE(g.sessions[1].end.ok()) << g.sessions[1].end.message();
  expect_frames_in_order(g.sessions[1], 20);
}

TEST(SessionGraph, ProcessorExceptionStopsOnlyThatSession) {
  const GraphRun g = run_graph({setup(41, 16, -1, {.throw_in_finish_at = 5}), setup(42, 16)}, {});
  const SessionRun& bad = g.sessions[0];
  EXPECT_FALSE(bad.end.ok());
  EXPECT_EQ(bad.end.message(), "frame 5: finish: fake tracker failure");
  expect_frames_in_order(bad, 5);
  EXPECT_TRUE(g.sessions[1].end.ok());
  expect_frames_in_order(g.sessions[1], 16);
}

TEST(SessionGraph, ProcessorErrorStatusStopsOnlyThatSession) {
  const GraphRun g = run_graph({setup(43, 16), setup(44, 16, -1, {.error_in_prepare_at = 6})}, {});
  const SessionRun& bad = g.sessions[1];
  EXPECT_EQ(bad.end.message(), "frame 6: prepare: atlas full");
  expect_frames_in_order(bad, 6);
  EXPECT_TRUE(g.sessions[0].end.ok());
  expect_frames_in_order(g.sessions[0], 16);
}

TEST(SessionGraph, KernelErrorIsChargedToTheRequestThatCausedIt) {
  const std::vector<SessionSetup> setups{setup(51, 16), setup(52, 16, -1, {.bad_job_at = 4}), setup(53, 16)};
  const GraphRun g = run_graph(setups, {}, 2000);
  const SessionRun& bad = g.sessions[1];
  EXPECT_FALSE(bad.end.ok());
  EXPECT_NE(bad.end.message().find("frame 4: NCC kernel:"), std::string::npos)
      << bad.end.message();
  expect_frames_in_order(bad, 4);
  for (int i : {0, 2}) {
    EXPECT_TRUE(g.sessions[i].end.ok()) << g.sessions[i].end.message();
    const GraphRun alone = run_graph({setups[i]}, {});
    expect_same(g.sessions[i].results, alone.sessions[0].results, "session " + std::to_string(i));
  }
}

TEST(SessionGraph, ResultSinkErrorStopsTheSession) {
  auto cpu = make_ncc_kernel_cpu();
  MemorySource source(61, 20);
  FakeProcessor processor;
  int written = 0;
  Status end;
  SessionGraph graph(*cpu, {});
  graph.add_session(spec_of(
      &source, &processor,
      [&](const FrameResult& r) {
        if (r.frame == 9) return Status::Error("out/poses.csv: write failed");
        ++written;
        return Status::Ok();
      },
      [&](const Status& s) { end = s; }));
  ASSERT_TRUE(graph.run().ok());
  EXPECT_EQ(written, 9);
  EXPECT_EQ(end.message(), "out/poses.csv: write failed");
  processor.release(*cpu);
}

TEST(SessionGraph, ConcurrentSessionLimit) {
  SessionGraphOptions o;
  o.max_concurrent_sessions = 2;
  const GraphRun g = run_graph({setup(71, 8), setup(72, 8), setup(73, 8), setup(74, 8), setup(75, 8)}, o, 500);
  EXPECT_LE(g.max_active, 2);
  for (const auto& s : g.sessions) {
    EXPECT_TRUE(s.end.ok());
    expect_frames_in_order(s, 8);
  }
  o.max_concurrent_sessions = 1;
  const GraphRun serial = run_graph({setup(71, 8), setup(72, 8), setup(73, 8)}, o);
  EXPECT_EQ(serial.max_active, 1);
  EXPECT_EQ(serial.stats.dispatches, serial.stats.requests);  // nothing to batch with
  expect_same(serial.sessions[2].results, g.sessions[2].results, "session 2");
}

TEST(SessionGraph, EmptySessionEndsCleanly) {
  const GraphRun g = run_graph({setup(81, 0), setup(82, 5)}, {});
  EXPECT_TRUE(g.sessions[0].end.ok());
  EXPECT_EQ(g.sessions[0].end_calls, 1);
  EXPECT_TRUE(g.sessions[0].results.empty());
  expect_frames_in_order(g.sessions[1], 5);
}

TEST(SessionGraph, RejectsBadOptions) {
  auto cpu = make_ncc_kernel_cpu();
  SessionGraphOptions o;
  o.in_flight = 0;
  SessionGraph graph(*cpu, o);
  MemorySource source(1, 3);
  FakeProcessor processor;
  graph.add_session(spec_of(&source, &processor, nullptr, nullptr));
  const Status s = graph.run();
  EXPECT_FALSE(s.ok());
  EXPECT_NE(s.message().find("in_flight"), std::string::npos);
}

}  // namespace
}  // namespace gazeflow
