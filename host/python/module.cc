// gazeflow's Python module (_gazeflow, wrapped by host/python/gazeflow/__init__.py): run a
// session, track frames given as numpy arrays, score an output. The GIL is released while
// C++ tracks, so Python threads (and several trackers) run meanwhile (docs/python.md).
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <utility>
#include <string>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "engine/pipeline/face_tracker.h"
#include "host/eval/evaluator.h"
#include "host/io/poses_csv.h"
#include "host/io/rig_yaml.h"
#include "host/io/zones_yaml.h"
#include "host/run/pose_row.h"
#include "host/run/run_options.h"
#include "host/run/session_runner.h"
#include "kernels/kernel_set.h"

namespace py = pybind11;

namespace gazeflow {
namespace {

// A failed call raises gazeflow.Error (set up in PYBIND11_MODULE) with gazeflow's message.
struct Failure : std::runtime_error {
  using std::runtime_error::runtime_error;
};

void check(const Status& s) {
  if (!s.ok()) throw Failure(s.message());
}

// Keyword options -> the strings `gazeflow run` parses, so that Python and the CLI accept
// the same values and reject the same mistakes with the same messages.
RunOptions run_options(const py::dict& kwargs) {
  std::map<std::string, std::string> given;
  std::set<std::string> known(run_option_names().begin(), run_option_names().end());
  for (const auto& f : run_flag_names()) known.insert(f);
  for (const auto& [k, v] : kwargs) {
    std::string name = py::str(k);
    for (char& c : name)
      if (c == '_') c = '-';
    if (!known.count(name)) throw py::type_error("gazeflow: unknown option '" + std::string(py::str(k)) + "'");
    if (py::isinstance<py::bool_>(v)) {
      const bool on = v.cast<bool>();
      if (name == "allow-gaps") {
        if (on) given[name] = "";
        continue;
      }
      given[name] = on ? "on" : "off";
    } else if (!v.is_none()) {
      given[name] = py::str(v);
    }
  }
  RunOptions o;
  check(parse_run_options(
      [&](const std::string& k) -> std::optional<std::string> {
        auto it = given.find(k);
        if (it == given.end()) return std::nullopt;
        return it->second;
      },
      &o));
  check(load_run_tasks(&o));
  return o;
}

// The poses.csv columns as a dict of equal-length lists (floats: NaN for empty cells).
py::dict columns(const std::vector<PoseRow>& rows) {
  py::dict out;
  auto col = [&](const char* name, auto get) {
    py::list l;
    for (const PoseRow& r : rows) l.append(get(r));
    out[name] = l;
  };
  col("frame", [](const PoseRow& r) { return r.frame; });
  col("time_s", [](const PoseRow& r) { return r.time_s; });
  col("success", [](const PoseRow& r) { return r.success ? 1 : 0; });
  col("confidence", [](const PoseRow& r) { return r.confidence; });
  col("yaw_deg", [](const PoseRow& r) { return r.yaw_deg; });
  col("pitch_deg", [](const PoseRow& r) { return r.pitch_deg; });
  col("roll_deg", [](const PoseRow& r) { return r.roll_deg; });
  col("tx_mm", [](const PoseRow& r) { return r.tx_mm; });
  col("ty_mm", [](const PoseRow& r) { return r.ty_mm; });
  col("tz_mm", [](const PoseRow& r) { return r.tz_mm; });
  col("n_features", [](const PoseRow& r) { return r.n_features; });
  col("n_inliers", [](const PoseRow& r) { return r.n_inliers; });
  col("reproj_px", [](const PoseRow& r) { return r.reproj_px; });
  const char* const o[3] = {"gaze_ox", "gaze_oy", "gaze_oz"};
  const char* const d[3] = {"gaze_dx", "gaze_dy", "gaze_dz"};
  for (int k = 0; k < 3; ++k) col(o[k], [k](const PoseRow& r) { return r.gaze_o[k]; });
  for (int k = 0; k < 3; ++k) col(d[k], [k](const PoseRow& r) { return r.gaze_d[k]; });
  col("eye_open_right", [](const PoseRow& r) { return r.eye_open_right; });
  col("eye_open_left", [](const PoseRow& r) { return r.eye_open_left; });
  col("zone", [](const PoseRow& r) { return r.zone; });
  col("gaze_source", [](const PoseRow& r) { return r.gaze_source; });
  col("eye_yaw_deg", [](const PoseRow& r) { return r.eye_yaw_deg; });
  col("eye_pitch_deg", [](const PoseRow& r) { return r.eye_pitch_deg; });
  col("closure_right", [](const PoseRow& r) { return r.closure_right; });
  col("closure_left", [](const PoseRow& r) { return r.closure_left; });
  col("closure", [](const PoseRow& r) { return r.closure; });
  col("state", [](const PoseRow& r) { return r.state; });
  return out;
}

// gazeflow.run: `gazeflow run SESSION -o OUT` in this process. Returns the exit code, the
// message, and the path of summary.json; the wrapper reads poses.csv into a DataFrame.
py::dict run(const std::string& session_dir, const std::string& out_dir, const py::dict& kwargs) {
  RunOptions options = run_options(kwargs);
  int code = kExitOk;
  std::string message;
  {
    py::gil_scoped_release unlocked;
    KernelSet kernels;
    check(make_kernel_set(KernelSetOptions::of(options.backend), &kernels));
    std::vector<SessionReport> reports;
    check(run_sessions({{session_dir, out_dir, ""}}, options, kernels, nullptr, &reports));
    code = reports.at(0).exit_code;
    message = reports.at(0).message;
  }
  py::dict r;
  r["exit_code"] = code;
  r["message"] = message;
  return r;
}

py::dict read_poses(const std::string& path) {
  std::vector<PoseRow> rows;
  check(read_poses_csv(path, &rows));
  return columns(rows);
}

void evaluate_output(const std::string& session_dir, const std::string& out_dir) {
  py::gil_scoped_release unlocked;
  EvalReport report;
  check(evaluate(session_dir, out_dir, &report));
}

// An 8-bit image from numpy, H x W grey or H x W x 3 (BGR, as OpenCV reads it): its
// {H, W}, checked before any cv::Mat is made (numpy's sizes are 64-bit, cv::Mat's int).
std::pair<py::ssize_t, py::ssize_t> image_size(const py::array& a, const char* which) {
  if (a.dtype().kind() != 'u' || a.itemsize() != 1)
    throw py::value_error(std::string("gazeflow: the ") + which + " image must be uint8");
  if (a.ndim() == 2 || (a.ndim() == 3 && a.shape(2) == 3)) return {a.shape(0), a.shape(1)};
  throw py::value_error(std::string("gazeflow: the ") + which +
                        " image must be H x W (grey) or H x W x 3 (BGR)");
}

// The image as grey, once image_size() and the rig's size accepted it.
cv::Mat grey(const py::array& a) {
  const auto arr = py::array_t<uint8_t, py::array::c_style | py::array::forcecast>::ensure(a);
  const int rows = static_cast<int>(arr.shape(0)), cols = static_cast<int>(arr.shape(1));
  if (arr.ndim() == 2)
    return cv::Mat(rows, cols, CV_8UC1, const_cast<uint8_t*>(arr.data())).clone();
  cv::Mat g;
  cv::cvtColor(cv::Mat(rows, cols, CV_8UC3, const_cast<uint8_t*>(arr.data())), g,
               cv::COLOR_BGR2GRAY);
  return g;
}

// The largest frame number Tracker.process takes (docs/python.md): that of a session's file
// names (at most 9 digits, host/io/session_reader.cc). The engine numbers frames with int and
// adds to them (the next frame, a bundle adjustment due a few frames later), so a limit well
// below INT_MAX keeps that arithmetic in range.
constexpr int64_t kMaxFrame = 999'999'999;

[[noreturn]] void frame_out_of_range(const std::string& frame) {
  throw py::value_error("gazeflow: frame " + frame + " is out of range (frame numbers are 0 to " +
                        std::to_string(kMaxFrame) + ")");
}

// `frame=` of Tracker.process as a 64-bit number: any Python integer (numpy's too, through
// __index__), range-checked here rather than wrapped or refused as a type mismatch.
std::optional<int64_t> frame_number(const py::object& frame) {
  if (frame.is_none()) return std::nullopt;
  const py::object index = py::reinterpret_steal<py::object>(PyNumber_Index(frame.ptr()));
  if (!index) throw py::error_already_set();  // TypeError: not an integer
  int overflow = 0;
  const long long n = PyLong_AsLongLongAndOverflow(index.ptr(), &overflow);
  if (n == -1 && PyErr_Occurred()) throw py::error_already_set();
  if (overflow != 0 || n < 0 || n > kMaxFrame) frame_out_of_range(py::str(index));
  return n;
}

// gazeflow.Tracker: the per-frame pipeline of one rig, fed frame by frame from Python.
class Tracker {
 public:
  Tracker(const std::string& rig_or_session, const py::dict& kwargs) {
    options_ = run_options(kwargs);
    namespace fs = std::filesystem;
    std::error_code ec;
    const bool dir = fs::is_directory(rig_or_session, ec);
    const std::string rig_path = dir ? rig_or_session + "/rig.yml" : rig_or_session;
    check(load_rig(rig_path, &rig_));
    TrackerOptions t = tracker_options(options_);
    t.gaze.zones = default_cabin_zones();
    if (dir && fs::exists(rig_or_session + "/zones.yml", ec))
      check(load_zones(rig_or_session + "/zones.yml", &t.gaze.zones));
    check(make_kernel_set(KernelSetOptions::of(options_.backend), &kernels_));
    if (kernels_.make_session_ncc) {
      ncc_ = kernels_.make_session_ncc();
      projections_ = kernels_.make_session_projections();
    }
    ProjectionKernel* proj = projections_ ? projections_.get() : kernels_.projections.get();
    check(FaceTracker::Create(rig_, t, options_.gaze ? proj : nullptr, &tracker_));
  }
  ~Tracker() {
    if (tracker_) (void)tracker_->release(kernel());  // the atlas goes with the kernels anyway
  }

  py::dict process(const py::array& left, const py::array& right, const py::object& frame,
                   std::optional<double> time_s) {
    // The order is checked in 64 bits, before the number is narrowed to the engine's int.
    const int64_t index = frame_number(frame).value_or(next_frame_);
    if (index > kMaxFrame) frame_out_of_range(std::to_string(index));  // after kMaxFrame itself
    if (index < next_frame_)
      throw py::value_error("gazeflow: frames must come in increasing order (got " +
                            std::to_string(index) + " after " + std::to_string(next_frame_ - 1) + ")");
    if (time_s && !std::isfinite(*time_s))
      throw py::value_error("gazeflow: time_s must be a finite number of seconds");
    const auto [rows, cols] = image_size(right, "right");
    if (image_size(left, "left") != std::pair(rows, cols))
      throw py::value_error("gazeflow: the left and right images differ in size");
    if (cols != rig_.image_width || rows != rig_.image_height)
      throw py::value_error("gazeflow: the images are " + std::to_string(cols) + "x" +
                            std::to_string(rows) + ", rig.yml says " +
                            std::to_string(rig_.image_width) + "x" +
                            std::to_string(rig_.image_height));
    StereoFrame f;
    f.left = grey(left);
    f.right = grey(right);
    f.index = static_cast<int>(index);  // <= kMaxFrame
    f.time_s = time_s.value_or(static_cast<double>(index) / (rig_.fps > 0 ? rig_.fps : 30.0));
    next_frame_ = index + 1;
    FrameResult result;
    {
      py::gil_scoped_release unlocked;
      NccKernel& k = kernel();
      TrackRequest req;
      check(tracker_->prepare(f, k, &req));
      std::vector<NccResult> res(req.jobs.size());
      if (!req.has_ready && !req.jobs.empty()) {
        const cv::Mat images[2] = {f.right, f.left};
        check(k.run(images, req.jobs, res));
      }
      check(tracker_->finish(f, k, req, res, &result));
    }
    py::dict row = columns({to_pose_row(result)});
    py::dict one;
    for (const auto& [key, value] : row) one[key] = value.cast<py::list>()[0];
    one["model_created"] = result.model_created;
    return one;
  }

  py::dict stats() const {
    const TrackerStats s = tracker_->stats();
    py::dict d;
    d["init_frame"] = s.init_frame;
    d["frames"] = s.frames;
    d["frames_with_pose"] = s.frames_with_pose;
    d["models_built"] = s.models_built;
    d["losses"] = s.losses;
    d["reacquired"] = s.reacquired;
    d["features"] = s.features;
    return d;
  }
  std::string backend() const { return std::string(backend_name(kernels_.backend)); }

 private:
  NccKernel& kernel() { return ncc_ ? *ncc_ : *kernels_.ncc; }

  RunOptions options_;
  StereoRig rig_;
  KernelSet kernels_;
  std::unique_ptr<NccKernel> ncc_;
  std::unique_ptr<ProjectionKernel> projections_;
  std::unique_ptr<FaceTracker> tracker_;
  int64_t next_frame_ = 0;  // 64-bit: one past kMaxFrame still compares right
};

}  // namespace
}  // namespace gazeflow

PYBIND11_MODULE(_gazeflow, m) {
  using namespace gazeflow;
  m.doc() = "gazeflow: stereo driver head pose, gaze and distraction (C++ core)";
  static py::exception<Failure> error(m, "Error", PyExc_RuntimeError);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const Failure& e) {
      error(e.what());
    }
  });
  m.def("run", &run, py::arg("session_dir"), py::arg("out_dir"), py::arg("options"));
  m.def("read_poses", &read_poses, py::arg("path"));
  m.def("evaluate", &evaluate_output, py::arg("session_dir"), py::arg("out_dir"));
  py::class_<Tracker>(m, "Tracker")
      .def(py::init<const std::string&, const py::dict&>(), py::arg("rig"), py::arg("options"))
      .def("process", &Tracker::process, py::arg("left"), py::arg("right"),
           py::arg("frame") = py::none(), py::arg("time_s") = py::none())
      .def("stats", &Tracker::stats)
      .def_property_readonly("backend", &Tracker::backend);
}
