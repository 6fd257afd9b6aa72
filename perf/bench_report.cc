// `gazeflow report` on a 20-minute session (36 000 frames at 30 fps): the time to read OUT and
// write the page, and the page's size, without and with the evaluation against truth.csv.
// The session is the soak scenario's truth (no rendering), tracked as a tracker with 0.5 deg
// noise and a 1 s loss per minute would report it; its events and statistics come from the
// distraction analytics, as in a run. Written once to a temporary OUT, removed at the end.
#include <benchmark/benchmark.h>

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <memory>
#include <random>

#include "engine/analytics/analyse_offline.h"
#include "engine/geometry/rotation.h"
#include "host/eval/evaluator.h"
#include "host/io/atomic_file.h"
#include "host/io/events_csv.h"
#include "host/io/json.h"
#include "host/report/report_page.h"
#include "host/report/session_report.h"
#include "host/run/statistics_json.h"
#include "host/sim/simulator.h"

namespace {

namespace fs = std::filesystem;
using namespace gazeflow;

constexpr double kSeconds = 20 * 60;

struct Fixture {
  std::string out;
  std::vector<TruthRow> truth;
  bool ok = false;
};

Fixture make_fixture() {
  Fixture f;
  SimOptions o;
  o.scenario = "soak";
  o.seconds = kSeconds;
  std::unique_ptr<Simulator> sim;
  if (!Simulator::Create(o, &sim)) return f;
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0, 0.5);
  const TruthRow t0 = sim->truth(0);
  const cv::Matx33d R0 = rotation_from_ypr({t0.yaw_deg, t0.pitch_deg, t0.roll_deg});
  std::vector<PoseRow> poses;
  std::vector<GazeSample> samples;
  for (int i = 0; i < sim->frame_count(); ++i) {
    TruthRow t = sim->truth(i);
    PoseRow p;
    p.frame = i;
    p.time_s = t.time_s;
    p.success = (i % 1800) >= 30;  // one second lost per minute
    if (p.success) {
      const YawPitchRoll rel = ypr_from_rotation(
          rotation_from_ypr({t.yaw_deg, t.pitch_deg, t.roll_deg}) * R0.t());
      p.yaw_deg = rel.yaw_deg + noise(rng), p.pitch_deg = rel.pitch_deg + noise(rng);
      p.roll_deg = rel.roll_deg + noise(rng);
      p.tx_mm = t.tx_mm, p.ty_mm = t.ty_mm, p.tz_mm = t.tz_mm;
      p.n_features = 110, p.n_inliers = 90 + static_cast<int>(noise(rng) * 10);
      p.eye_open_right = p.eye_open_left = t.eye_open;
      p.zone = t.zone;
      p.gaze_source = "eyes";
    }
    samples.push_back({i, t.time_s, p.success, p.zone, t.eye_open});
    poses.push_back(p);
    f.truth.push_back(t);
  }
  std::vector<Event> events;
  SessionStatistics stats;
  if (!analyse_offline(samples, AnalyticsOptions{}, {}, &events, &stats)) return f;

  f.out = (fs::temp_directory_path() / ("gazeflow_bench_report_" + std::to_string(::getpid()))).string();
  fs::create_directories(f.out);
  PosesWriter pw;
  EventsWriter ew;
  if (!pw.open(f.out + "/poses.csv") || !ew.open(f.out + "/events.csv")) return f;
  for (const PoseRow& p : poses)
    if (!pw.write(p)) return f;
  for (const Event& e : events)
    if (!ew.write(e)) return f;
  if (!pw.close() || !ew.close()) return f;
  json::JsonWriter w;
  w.begin_object();
  w.key("frames").value(static_cast<int>(poses.size()));
  w.key("init_frame").value(0);
  w.key("fps").value(21.7);
  w.key("statistics");
  write_statistics_json(w, stats);
  w.end_object();
  f.ok = write_file_atomic(f.out + "/summary.json", w.str()).ok();
  return f;
}

// Made by the first benchmark that runs, so that a list-only run writes nothing.
std::unique_ptr<Fixture> g_fixture;
const Fixture& fixture() {
  if (!g_fixture) g_fixture = std::make_unique<Fixture>(make_fixture());
  return *g_fixture;
}

void BM_Report20Min(benchmark::State& state) {
  const Fixture& f = fixture();
  if (!f.ok) {
    state.SkipWithError("could not write the 20-minute session");
    return;
  }
  const bool with_eval = state.range(0) != 0;
  size_t bytes = 0;
  for (auto _ : state) {
    report::SessionInputs in;
    report::SessionInputOptions o;
    o.eval = false;  // the truth is scored below: the session has no frames to fingerprint
    if (!report::load_session_inputs(f.out, o, &in)) {
      state.SkipWithError("reading OUT failed");
      return;
    }
    if (with_eval) {
      if (!evaluate_rows(f.truth, in.poses, 0, EvalOptions{}, &in.eval, {}, &in.eval_frames)) {
        state.SkipWithError("evaluation failed");
        return;
      }
      in.have_eval = true;
    }
    std::string html;
    if (!report::render_page(report::session_page(in), &html)) {
      state.SkipWithError("rendering failed");
      return;
    }
    if (!write_file_atomic(f.out + "/report.html", html)) {
      state.SkipWithError("writing report.html failed");
      return;
    }
    bytes = html.size();
  }
  // GAZEFLOW_REPORT_KEEP=DIR keeps the page (DIR/report_20min_eval<0|1>.html), e.g. to time
  // its drawing in Chromium with tests/host/report/web/check_report.js.
  if (const char* keep = std::getenv("GAZEFLOW_REPORT_KEEP"))
    fs::copy_file(f.out + "/report.html",
                  std::string(keep) + "/report_20min_eval" + std::to_string(state.range(0)) + ".html",
                  fs::copy_options::overwrite_existing);
  state.counters["frames"] = static_cast<double>(f.truth.size());
  state.counters["html_MB"] = bytes / 1e6;
}

BENCHMARK(BM_Report20Min)->ArgName("eval")->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->MinTime(3.0);

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  if (g_fixture && !g_fixture->out.empty()) fs::remove_all(g_fixture->out);
  return 0;
}
