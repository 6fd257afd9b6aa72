// Stereo calibration on OpenCV's own 13 chessboard pairs (opencv-doc), the rig.yml it
// writes, and the errors for missing, mismatched or insufficient input.
#include "host/calib/stereo_calibration.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "engine/geometry/rotation.h"
#include "host/calib/chessboard.h"
#include "host/io/rig_yaml.h"

namespace gazeflow {
namespace {

namespace fs = std::filesystem;
const std::string kData = GAZEFLOW_OPENCV_SAMPLES;
// stereo_calib.xml in the same folder lists these pairs (10 is missing from the set).
const int kPairIds[] = {1, 2, 3, 4, 5, 6, 7, 8, 9, 11, 12, 13, 14};

std::string sample(const char* side, int id) {
  char name[32];
  std::snprintf(name, sizeof name, "%s%02d.jpg", side, id);
  return kData + "/" + name;
}

class TempDir {
 public:
  explicit TempDir(const std::string& name)
      : path_(fs::temp_directory_path() /
              ("gazeflow_calib_" + name + "_" + std::to_string(::getpid()))) {
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  const fs::path& path() const { return path_; }
  std::string operator/(const std::string& name) const { return (path_ / name).string(); }

 private:
  fs::path path_;
};

std::string read_text(const std::string& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

StereoCalibrationInput sample_globs() {
  StereoCalibrationInput in;
  in.left_glob = kData + "/left[0-9][0-9].jpg";  // not left.jpg, a scene without a board
  in.right_glob = kData + "/right[0-9][0-9].jpg";
  return in;
}

// Copies sample pairs `ids` into dir as l_XX.jpg / r_XX.jpg.
void copy_pairs(const TempDir& dir, std::initializer_list<int> ids) {
  for (int id : ids) {
    char tag[8];
    std::snprintf(tag, sizeof tag, "%02d", id);
    fs::copy_file(sample("left", id), dir / ("l_" + std::string(tag) + ".jpg"));
    fs::copy_file(sample("right", id), dir / ("r_" + std::string(tag) + ".jpg"));
  }
}

StereoCalibrationInput dir_globs(const TempDir& dir) {
  StereoCalibrationInput in;
  in.left_glob = dir / "l_*.jpg";
  in.right_glob = dir / "r_*.jpg";
  return in;
}

TEST(StereoCalibration, OpenCvSamplePairs) {
  TempDir dir("sample");
  const std::string out = dir / "rig.yml";
  StereoCalibrationOptions opt;  // 9x6 inner corners; the square size is unknown: 25 mm
  StereoCalibrationResult r;
  const Status s = calibrate_to_file(sample_globs(), opt, out, &r);
  ASSERT_TRUE(s.ok()) << s.message();
  EXPECT_EQ(r.pairs_seen, 13);
  EXPECT_EQ(r.used.size(), 13u);
  EXPECT_TRUE(r.bad.empty());
  EXPECT_LT(r.rms_px, 0.5);
  EXPECT_LT(r.rms_right_px, 0.5);
  EXPECT_LT(r.rms_left_px, 0.5);
  EXPECT_LT(r.epipolar_px, 0.3);
  ASSERT_EQ(r.pair_rms_px.size(), 13u);
  for (double e : r.pair_rms_px) EXPECT_LT(e, 0.6);
  // A side-by-side rig about 3.3 squares wide. T = position of the right camera's origin
  // in the left camera frame: the left camera sits at -x of the right one, so T.x > 0.
  EXPECT_GT(r.baseline_mm, 70);
  EXPECT_LT(r.baseline_mm, 100);
  EXPECT_GT(r.rig.T[0], 0.95 * r.baseline_mm);
  EXPECT_LT(rotation_angle_deg(r.rig.R, cv::Matx33d::eye()), 3.0);
  for (const auto* cam : {&r.rig.right, &r.rig.left}) {
    EXPECT_NEAR(cam->K(0, 0), 537, 25);  // VGA, ~60 degree field of view
    EXPECT_NEAR(cam->K(0, 0), cam->K(1, 1), 5);
    EXPECT_NEAR(cam->K(0, 2), 320, 40);
    EXPECT_NEAR(cam->K(1, 2), 240, 40);
  }
  EXPECT_EQ(r.rig.image_width, 640);
  EXPECT_EQ(r.rig.image_height, 480);
  EXPECT_EQ(r.rig.fps, 30.0);

  // rig.yml round-trips.
  StereoRig loaded;
  ASSERT_TRUE(load_rig(out, &loaded).ok());
  EXPECT_LT(cv::norm(cv::Vec3d(loaded.T) - r.rig.T), 1e-9);
  EXPECT_LT(cv::norm(cv::Mat(loaded.left.K), cv::Mat(r.rig.left.K)), 1e-9);

  // X_left = R X_right + T: the board pose seen by each camera alone must agree with it.
  std::vector<cv::Point2f> cr, cl;
  ASSERT_TRUE(detect_chessboard(cv::imread(sample("right", 3)), opt.board, &cr));
  ASSERT_TRUE(detect_chessboard(cv::imread(sample("left", 3)), opt.board, &cl));
  const auto obj = chessboard_object_points(opt.board, opt.square_mm);
  cv::Mat rr, tr, rl, tl;
  ASSERT_TRUE(cv::solvePnP(obj, cr, cv::Mat(r.rig.right.K), cv::Mat(r.rig.right.D), rr, tr));
  ASSERT_TRUE(cv::solvePnP(obj, cl, cv::Mat(r.rig.left.K), cv::Mat(r.rig.left.D), rl, tl));
  cv::Mat Rr, Rl;
  cv::Rodrigues(rr, Rr);
  cv::Rodrigues(rl, Rl);
  const cv::Matx33d R_right(Rr), R_left(Rl);
  const cv::Vec3d t_right(tr), t_left(tl);
  EXPECT_LT(rotation_angle_deg(r.rig.R * R_right, R_left), 0.5);
  EXPECT_LT(cv::norm(r.rig.R * t_right + r.rig.T - t_left), 0.02 * cv::norm(t_left));
}

TEST(StereoCalibration, PairWithoutBoardIsListedAndSkipped) {
  TempDir dir("badpair");
  copy_pairs(dir, {1, 3, 5, 7});
  // Pair 99: a left view with a board, a right view of a blank wall.
  fs::copy_file(sample("left", 9), dir / "l_99.jpg");
  cv::imwrite(dir / "r_99.jpg", cv::Mat(480, 640, CV_8UC1, cv::Scalar(128)));
  StereoCalibrationResult r;
  const Status s = calibrate_to_file(dir_globs(dir), {}, dir / "rig.yml", &r);
  ASSERT_TRUE(s.ok()) << s.message();
  EXPECT_EQ(r.pairs_seen, 5);
  EXPECT_EQ(r.used.size(), 4u);
  ASSERT_EQ(r.bad.size(), 1u);
  EXPECT_NE(r.bad[0].find("r_99.jpg"), std::string::npos) << r.bad[0];
  EXPECT_NE(r.bad[0].find("not found in the right view"), std::string::npos) << r.bad[0];
  EXPECT_LT(r.rms_px, 0.5);
}

TEST(StereoCalibration, TooFewPairsFailsAndKeepsExistingRig) {
  TempDir dir("toofew");
  copy_pairs(dir, {2, 4});
  const std::string out = dir / "rig.yml";
  std::ofstream(out) << "previous calibration\n";
  StereoCalibrationResult r;
  const Status s = calibrate_to_file(dir_globs(dir), {}, out, &r);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("only 2 of 2 pairs"), std::string::npos) << s.message();
  EXPECT_EQ(read_text(out), "previous calibration\n");
  for (const auto& e : fs::directory_iterator(dir.path()))  // no temp file left behind
    EXPECT_EQ(e.path().string().find(".tmp."), std::string::npos) << e.path();
}

TEST(StereoCalibration, WrongBoardSizeFindsNoPairs) {
  TempDir dir("wrongboard");
  copy_pairs(dir, {1, 2, 3});
  StereoCalibrationOptions opt;
  opt.board = cv::Size(7, 5);
  StereoCalibrationResult r;
  const Status s = calibrate_to_file(dir_globs(dir), opt, dir / "rig.yml", &r);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("7x5 board"), std::string::npos) << s.message();
  EXPECT_FALSE(fs::exists(dir / "rig.yml"));
}

TEST(StereoCalibration, ImageSizeMismatchNamesTheFile) {
  TempDir dir("size");
  copy_pairs(dir, {1, 2});
  fs::copy_file(sample("left", 3), dir / "l_03.jpg");
  cv::Mat small;
  cv::resize(cv::imread(sample("right", 3)), small, cv::Size(320, 240));
  cv::imwrite(dir / "r_03.jpg", small);
  const std::string out = dir / "rig.yml";
  std::ofstream(out) << "keep\n";
  StereoCalibrationResult r;
  const Status s = calibrate_to_file(dir_globs(dir), {}, out, &r);
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.message().rfind(dir / "r_03.jpg", 0), 0u) << s.message();
  EXPECT_NE(s.message().find("is 320x240, expected 640x480"), std::string::npos) << s.message();
  EXPECT_EQ(read_text(out), "keep\n");
}

TEST(StereoCalibration, MissingOrMismatchedInputIsAnError) {
  TempDir dir("missing");
  copy_pairs(dir, {1, 2, 3});
  StereoCalibrationResult r;
  const std::string out = dir / "rig.yml";
  StereoCalibrationInput in = dir_globs(dir);
  in.left_glob = dir / "nothing_*.png";
  Status s = calibrate_to_file(in, {}, out, &r);
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.message(), in.left_glob + ": no file matches");

  fs::remove(dir / "r_02.jpg");
  s = calibrate_to_file(dir_globs(dir), {}, out, &r);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("matches 3 files but"), std::string::npos) << s.message();

  fs::copy_file(kData + "/left_intrinsics.yml", dir / "r_02.jpg");  // not an image
  s = calibrate_to_file(dir_globs(dir), {}, out, &r);
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.message(),
            (dir / "r_02.jpg") + ": unreadable image (not a PNG, JPEG, PNM, BMP or TIFF file)");

  StereoCalibrationInput both = dir_globs(dir);
  both.left_video = dir / "l.avi";
  both.right_video = dir / "r.avi";
  EXPECT_FALSE(calibrate_to_file(both, {}, out, &r).ok());
  StereoCalibrationInput video;
  video.left_video = dir / "l.avi";
  video.right_video = dir / "r.avi";
  s = calibrate_to_file(video, {}, out, &r);
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.message(), video.left_video + ": no such file");
  std::ofstream(video.left_video) << "not a video\n";  // exists, but no container
  std::ofstream(video.right_video) << "not a video\n";
  s = calibrate_to_file(video, {}, out, &r);
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.message(), video.left_video + ": cannot open video");
  StereoCalibrationInput half;
  half.left_glob = dir / "l_*.jpg";
  EXPECT_FALSE(calibrate_to_file(half, {}, out, &r).ok());
  EXPECT_FALSE(fs::exists(out));
}

TEST(StereoCalibration, VideoFramesEveryN) {
  TempDir dir("video");
  // Each pair is held for 3 frames and the cameras are sampled every 3rd frame.
  const double fps = 15;
  cv::VideoWriter lw, rw;
  const int fourcc = cv::VideoWriter::fourcc('M', 'J', 'P', 'G');
  ASSERT_TRUE(lw.open(dir / "left.avi", cv::CAP_OPENCV_MJPEG, fourcc, fps, {640, 480}, true));
  ASSERT_TRUE(rw.open(dir / "right.avi", cv::CAP_OPENCV_MJPEG, fourcc, fps, {640, 480}, true));
  for (int id : kPairIds) {
    const cv::Mat l = cv::imread(sample("left", id)), r = cv::imread(sample("right", id));
    for (int k = 0; k < 3; ++k) lw.write(l), rw.write(r);
  }
  lw.release();
  rw.release();
  StereoCalibrationInput in;
  in.left_video = dir / "left.avi";
  in.right_video = dir / "right.avi";
  StereoCalibrationOptions opt;
  opt.every = 3;
  StereoCalibrationResult r;
  const Status s = calibrate_to_file(in, opt, dir / "rig.yml", &r);
  ASSERT_TRUE(s.ok()) << s.message();
  EXPECT_EQ(r.pairs_seen, 13);
  EXPECT_EQ(r.used.size(), 13u);
  EXPECT_NE(r.used[1].find("left.avi#3"), std::string::npos) << r.used[1];
  EXPECT_EQ(r.rig.fps, fps);
  EXPECT_LT(r.rms_px, 0.5);
  EXPECT_GT(r.baseline_mm, 70);
  EXPECT_LT(r.baseline_mm, 100);
}

TEST(Chessboard, ParseBoardSize) {
  cv::Size s;
  ASSERT_TRUE(parse_board_size("9x6", &s));
  EXPECT_EQ(s, cv::Size(9, 6));
  ASSERT_TRUE(parse_board_size("11X8", &s));
  EXPECT_EQ(s, cv::Size(11, 8));
  for (const char* bad : {"", "9", "x6", "9x", "9x6x", "1x6", "9x-6", "a9x6", "9 x 6"})
    EXPECT_FALSE(parse_board_size(bad, &s)) << bad;
}

TEST(Chessboard, ObjectPointsAreRowMajorInMillimetres) {
  const auto p = chessboard_object_points({4, 3}, 20);
  ASSERT_EQ(p.size(), 12u);
  EXPECT_EQ(p[1], cv::Point3f(20, 0, 0));
  EXPECT_EQ(p[4], cv::Point3f(0, 20, 0));
  EXPECT_EQ(p[11], cv::Point3f(60, 40, 0));
}

int run(const std::string& args, const std::string& log) {
  const std::string cmd = std::string(GAZEFLOW_BINARY) + " " + args + " >" + log + " 2>&1";
  const int rc = std::system(cmd.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

TEST(CalibrateCli, WritesRigAndReportsErrors) {
  TempDir dir("cli");
  copy_pairs(dir, {1, 4, 6, 8, 12});
  const std::string log = dir / "log.txt", out = dir / "rig.yml";
  const std::string inputs = "--left '" + (dir / "l_*.jpg") + "' --right '" + (dir / "r_*.jpg") + "'";
  ASSERT_EQ(run("calibrate " + inputs + " --board 9x6 --square 25 -o " + out, log), 0)
      << read_text(log);
  EXPECT_NE(read_text(log).find("stereo RMS reprojection error"), std::string::npos);
  StereoRig rig;
  EXPECT_TRUE(load_rig(out, &rig).ok());
  EXPECT_EQ(run("calibrate " + inputs + " --square 25 -o " + out, log), 2);
  EXPECT_NE(read_text(log).find("--board"), std::string::npos);
  EXPECT_EQ(run("calibrate " + inputs + " --board 9x6 --square 25 --every 0 -o " + out, log), 2);
  EXPECT_EQ(run("calibrate --left '" + (dir / "none*.jpg") + "' --right '" + (dir / "r_*.jpg") +
                    "' --board 9x6 --square 25 -o " + out,
                log),
            1);
  EXPECT_EQ(read_text(log), "gazeflow calibrate: " + (dir / "none*.jpg") + ": no file matches\n");
  // Strict options (docs/guarantees.md "Strict input"): a bad --board says what is wrong with it,
  // --square inf is refused before OpenCV sees it (it used to end in OpenCV's assertion), and the
  // rig already written is kept.
  const std::string before = read_text(out);
  EXPECT_EQ(run("calibrate " + inputs + " --board 0x0 --square 25 -o " + out, log), 2);
  EXPECT_EQ(read_text(log),
            "gazeflow calibrate: --board must be COLSxROWS inner corners, each 2 to 1000 (e.g. "
            "9x6; got '0x0')\n");
  for (const char* square : {"inf", "nan", "-inf", "0"}) {
    EXPECT_EQ(run("calibrate " + inputs + " --board 9x6 --square " + square + " -o " + out, log), 2)
        << square;
    const std::string text = read_text(log);
    EXPECT_NE(text.find("--square"), std::string::npos) << text;
    EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 1) << text;
  }
  EXPECT_EQ(read_text(out), before);
}

}  // namespace
}  // namespace gazeflow
