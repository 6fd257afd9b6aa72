// `gazeflow calibrate`: chessboard stereo calibration to rig.yml (docs/calibration.md).
#include <cstdio>
#include <filesystem>

#include "host/calib/chessboard.h"
#include "host/calib/stereo_calibration.h"
#include "host/cli/args.h"
#include "host/cli/command.h"
#include "host/io/rig_yaml.h"

namespace gazeflow::cli {
namespace {

constexpr const char* kUsage =
    "usage: gazeflow calibrate --left GLOB --right GLOB --board COLSxROWS --square MM -o rig.yml\n"
    "       gazeflow calibrate --left-video FILE --right-video FILE [--every N] --board COLSxROWS\n"
    "                          --square MM -o rig.yml\n"
    "  Chessboard stereo calibration; the RIGHT camera is the reference (X_left = R X_right + T).\n"
    "  --left/--right   image files (quote the glob), paired by sorted file name\n"
    "  --board          inner corners, e.g. 9x6\n"
    "  --square         square side in mm (the unit of T)\n"
    "  --every N        video input: use every N-th frame (default 10)\n"
    "  --fps F          fps written to rig.yml (default: the video's, or 30 for images)\n";

int run_calibrate(int argc, char** argv) {
  Args args({"left", "right", "left-video", "right-video", "board", "square", "o", "output",
             "every", "fps"},
            {});
  auto fail = [](const std::string& msg, int code) {
    std::fprintf(stderr, "gazeflow calibrate: %s\n", msg.c_str());
    return code;
  };
  if (!args.parse(argc, argv)) return fail(args.error() + "\n" + kUsage, 2);
  if (args.help()) {
    std::printf("%s", kUsage);
    return 0;
  }
  if (!args.positional().empty()) return fail("unexpected argument " + args.positional()[0], 2);
  StereoCalibrationOptions options;
  StereoCalibrationInput input;
  input.left_glob = args.get_or("left", "");
  input.right_glob = args.get_or("right", "");
  input.left_video = args.get_or("left-video", "");
  input.right_video = args.get_or("right-video", "");
  const std::string out = args.get_or("o", args.get_or("output", ""));
  if (out.empty()) return fail("missing -o rig.yml", 2);
  if (!args.has("board")) return fail("--board COLSxROWS (inner corners, e.g. 9x6) is required", 2);
  if (!parse_board_size(*args.get("board"), &options.board))
    return fail("--board must be COLSxROWS inner corners, each 2 to 1000 (e.g. 9x6; got '" +
                    *args.get("board") + "')", 2);
  if (!args.has("square")) return fail("--square MM is required", 2);
  if (!args.get_double("square", &options.square_mm) || !args.get_int("every", &options.every) ||
      !args.get_double("fps", &options.fps))
    return fail(args.error(), 2);
  if (Status s = options.Check(); !s.ok()) return fail(s.message(), 2);

  // -o replaces an earlier rig.yml only: a file that does not read as one (an input image, a
  // video, anything else) is never overwritten.
  {
    std::error_code ec;
    StereoRig earlier;
    if (std::filesystem::exists(std::filesystem::symlink_status(out, ec)) &&
        !load_rig(out, &earlier).ok())
      return fail(out + ": exists and is not a rig.yml: not overwritten (choose another -o)", 2);
  }
  StereoCalibrationResult r;
  const Status s = calibrate_to_file(input, options, out, &r);
  for (const auto& b : r.bad) std::printf("skipped %s\n", b.c_str());
  if (!s) return fail(s.message(), 1);
  std::printf("pairs used: %zu of %d\n", r.used.size(), r.pairs_seen);
  for (size_t i = 0; i < r.used.size() && i < r.pair_rms_px.size(); ++i)
    std::printf("  %-60s rms %.3f px\n", r.used[i].c_str(), r.pair_rms_px[i]);
  std::printf("mono RMS: right %.3f px, left %.3f px\n", r.rms_right_px, r.rms_left_px);
  std::printf("stereo RMS reprojection error: %.3f px\n", r.rms_px);
  std::printf("epipolar error: %.3f px\n", r.epipolar_px);
  std::printf("baseline |T|: %.2f mm  T = [%.2f %.2f %.2f]\n", r.baseline_mm, r.rig.T[0],
              r.rig.T[1], r.rig.T[2]);
  std::printf("wrote %s\n", out.c_str());
  return 0;
}

}  // namespace

GAZEFLOW_COMMAND(calibrate, "calibrate", "stereo chessboard calibration to rig.yml",
                 run_calibrate);

}  // namespace gazeflow::cli
