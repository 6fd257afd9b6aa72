// Multisize ZNCC kernel: each backend against the cv::matchTemplate reference, edge cases.
#include <cmath>

#include "kernels/ncc_peak.h"
#include "tests/kernels/backend_fixture.h"
#include "tests/kernels/ncc_cases.h"

namespace gazeflow {
namespace {

// The kernel's per-size maps against the exact definition, everywhere in every window.
void expect_exact(const Run& got, const Case& c) {
  double worst = 0;
  for (size_t i = 0; i < c.jobs.size(); ++i) {
    const NccResult& r = got.results[i];
    if (!r.valid) continue;
    const NccTexture& t = c.textures[c.jobs[i].texture];
    const int h = t.sizes.back() / 2;
    for (size_t k = 0; k < t.sizes.size(); ++k) {
      const int hk = t.sizes[k] / 2;
      const cv::Mat templ = t.patch(cv::Rect(h - hk, h - hk, t.sizes[k], t.sizes[k]));
      for (int y = 0; y < r.window.height; ++y)
        for (int x = 0; x < r.window.width; ++x) {
          const double e = exact_zncc(c.images[c.jobs[i].image], templ, r.window.x + x, r.window.y + y);
          worst = std::max(worst, std::abs(e - got.maps.per_size[i][k].at<float>(y, x)));
        }
    }
  }
  EXPECT_LE(worst, 1e-4) << "max |score - exact ZNCC|";
}

// Against cv::matchTemplate: OpenCV computes in float through a DFT and is itself up to
// ~3e-4 from the exact ZNCC on these inputs, so maps agree to 1e-3; peaks must coincide.
void expect_equivalent(const Run& got, const Run& ref) {
  ASSERT_EQ(got.results.size(), ref.results.size());
  for (size_t i = 0; i < got.results.size(); ++i) {
    const NccResult& a = got.results[i];
    const NccResult& b = ref.results[i];
    ASSERT_EQ(a.valid, b.valid) << "job " << i;
    if (!a.valid) continue;
    ASSERT_EQ(a.window, b.window) << "job " << i;
    ASSERT_EQ(got.maps.per_size[i].size(), ref.maps.per_size[i].size());
    for (size_t k = 0; k < ref.maps.per_size[i].size(); ++k) {
      double diff = cv::norm(got.maps.per_size[i][k], ref.maps.per_size[i][k], cv::NORM_INF);
      EXPECT_LE(diff, 1e-3) << "job " << i << " size " << k;
    }
    EXPECT_EQ(a.peak, b.peak) << "job " << i;
    EXPECT_NEAR(a.subpixel.x, b.subpixel.x, 0.05) << "job " << i;
    EXPECT_NEAR(a.subpixel.y, b.subpixel.y, 0.05) << "job " << i;
    EXPECT_NEAR(a.score, b.score, 3e-3);
    for (int k = 0; k < a.n_sizes; ++k) EXPECT_NEAR(a.size_scores[k], b.size_scores[k], 1e-3);
  }
}

void expect_matches_reference(NccKernel& k, const Case& c) {
  auto ref = make_ncc_kernel_opencv();
  const Run got = run_case(k, c);
  expect_equivalent(got, run_case(*ref, c));
  expect_exact(got, c);
}

TEST_P(BackendTest, MatchesOpenCvOnRandomImagesTrackingSizes) {
  Case c = make_case({random_image(640, 480, 1), random_image(640, 480, 2)}, {21, 41, 61}, 24,
                     33, 33, 7);
  expect_matches_reference(ncc(), c);
}

TEST_P(BackendTest, MatchesOpenCvOnRealImagesStereoSizes) {
  cv::Mat left = sample_image("aloeL.jpg"), right = sample_image("aloeR.jpg");
  ASSERT_FALSE(left.empty()) << "opencv-doc sample images missing (scripts/setup installs them)";
  Case c = make_case({right, left}, {25, 61, 91}, 12, 96, 7, 11);
  expect_matches_reference(ncc(), c);
}

TEST_P(BackendTest, MatchesOpenCvOnPhotoWithFourSizes) {
  cv::Mat img = sample_image("baboon.jpg");
  ASSERT_FALSE(img.empty());
  Case c = make_case({img}, {9, 15, 31, 45}, 10, 20, 17, 3);
  expect_matches_reference(ncc(), c);
}

// Widths that are not a multiple of 4 (the Vulkan path pads rows to a word pitch), windows
// of every width from 1 to 70 (partial strips of candidates) and windows on the image edges.
TEST_P(BackendTest, MatchesOpenCvOnOddWidthsAndEveryWindowWidth) {
  Case c = make_case({random_image(333, 217, 3), random_image(301, 221, 4)}, {21, 41, 61}, 1,
                     9, 9, 5);
  c.jobs.clear();
  std::mt19937 rng(11);
  for (int w = 1; w <= 70; ++w) {
    std::uniform_int_distribution<int> ux(0, 333 - w), uy(0, 217 - 5);
    c.jobs.push_back({w % 2, 0, cv::Rect(ux(rng), uy(rng), w, 1 + w % 5)});
  }
  c.jobs.push_back({1, 0, cv::Rect(301 - 31 - 10, 221 - 31 - 3, 40, 12)});  // bottom right
  c.jobs.push_back({0, 0, cv::Rect(0, 0, 50, 40)});                         // top left
  expect_matches_reference(ncc(), c);
}

TEST_P(BackendTest, FindsTheCutPositionExactly) {
  cv::Mat img = random_image(400, 300, 5);
  NccTexture t;
  t.patch = img(cv::Rect(200 - 30, 150 - 30, 61, 61)).clone();
  t.sizes = {21, 41, 61};
  int id;
  ASSERT_TRUE(ncc().add_texture(t, &id).ok());
  NccJob j{0, id, cv::Rect(184, 140, 33, 33)};
  std::vector<NccResult> r(1);
  ASSERT_TRUE(ncc().run(std::span<const cv::Mat>(&img, 1), std::span<const NccJob>(&j, 1), r).ok());
  EXPECT_EQ(r[0].peak, cv::Point(200, 150));
  EXPECT_NEAR(r[0].subpixel.x, 200, 0.05);
  EXPECT_NEAR(r[0].subpixel.y, 150, 0.05);
  EXPECT_NEAR(r[0].score, 3.0, 1e-4);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(r[0].size_scores[k], 1.0, 1e-4);
  EXPECT_GT(r[0].peak_ratio, 1.0);
}

TEST_P(BackendTest, FlatPatchAndFlatWindowScoreZeroNotNaN) {
  cv::Mat img = random_image(300, 200, 9);
  img(cv::Rect(0, 0, 150, 200)).setTo(77);  // flat left half
  NccTexture flat{cv::Mat(41, 41, CV_8UC1, cv::Scalar(10)), {21, 41}};
  NccTexture textured{img(cv::Rect(200, 80, 41, 41)).clone(), {21, 41}};
  int a, b;
  ASSERT_TRUE(ncc().add_texture(flat, &a).ok());
  ASSERT_TRUE(ncc().add_texture(textured, &b).ok());
  std::vector<NccJob> jobs = {{0, a, cv::Rect(200, 80, 20, 20)},   // flat template
                              {0, b, cv::Rect(40, 60, 30, 30)}};   // flat image window
  std::vector<NccResult> r(2);
  NccRunOptions o;
  o.want_maps = o.want_size_maps = true;
  NccMaps maps;
  ASSERT_TRUE(ncc().run(std::span<const cv::Mat>(&img, 1), jobs, r, o, &maps).ok());
  for (int i = 0; i < 2; ++i) {
    ASSERT_TRUE(r[i].valid);
    EXPECT_FALSE(std::isnan(r[i].score));
    EXPECT_EQ(r[i].score, 0.f);
    EXPECT_EQ(cv::countNonZero(maps.combined[i] != 0), 0) << "job " << i;
  }
}

TEST_P(BackendTest, WindowPartlyOutsideIsClippedAndReported) {
  cv::Mat img = random_image(200, 150, 4);
  NccTexture t{img(cv::Rect(15, 0, 41, 41)).clone(), {21, 41}};
  int id;
  ASSERT_TRUE(ncc().add_texture(t, &id).ok());
  std::vector<NccJob> jobs = {{0, id, cv::Rect(-10, -5, 60, 40)},    // top-left corner
                              {0, id, cv::Rect(170, 120, 50, 50)},   // bottom-right
                              {0, id, cv::Rect(500, 500, 10, 10)}};  // entirely outside
  std::vector<NccResult> r(3);
  ASSERT_TRUE(ncc().run(std::span<const cv::Mat>(&img, 1), jobs, r).ok());
  EXPECT_TRUE(r[0].valid);
  EXPECT_EQ(r[0].window, cv::Rect(20, 20, 30, 15));
  EXPECT_EQ(r[0].peak, cv::Point(35, 20));
  EXPECT_TRUE(r[1].valid);
  EXPECT_EQ(r[1].window, cv::Rect(170, 120, 10, 10));
  EXPECT_FALSE(r[2].valid);
  EXPECT_TRUE(r[2].window.empty());
}

TEST_P(BackendTest, EmptyBatchIsFine) {
  std::vector<NccResult> r;
  EXPECT_TRUE(ncc().run({}, {}, r).ok());
}

TEST_P(BackendTest, TextureLargerThanImageIsAnError) {
  cv::Mat small = random_image(50, 40, 1);
  cv::Mat big = random_image(100, 100, 2);
  NccTexture t{big(cv::Rect(0, 0, 61, 61)).clone(), {21, 61}};
  int id;
  ASSERT_TRUE(ncc().add_texture(t, &id).ok());
  NccJob j{0, id, cv::Rect(0, 0, 10, 10)};
  std::vector<NccResult> r(1);
  Status s = ncc().run(std::span<const cv::Mat>(&small, 1), std::span<const NccJob>(&j, 1), r);
  EXPECT_FALSE(s.ok());
  EXPECT_NE(s.message().find("larger"), std::string::npos) << s.message();
}

TEST_P(BackendTest, BadTexturesAreRejected) {
  int id;
  EXPECT_FALSE(ncc().add_texture({cv::Mat(41, 41, CV_8UC1), {20, 41}}, &id).ok());  // even
  EXPECT_FALSE(ncc().add_texture({cv::Mat(41, 41, CV_8UC1), {41, 21}}, &id).ok());  // order
  EXPECT_FALSE(ncc().add_texture({cv::Mat(40, 41, CV_8UC1), {21, 41}}, &id).ok());  // shape
  EXPECT_FALSE(ncc().add_texture({cv::Mat(41, 41, CV_32F), {21, 41}}, &id).ok());   // type
  EXPECT_FALSE(ncc().update_texture(12345, cv::Mat(41, 41, CV_8UC1)).ok());
}

TEST_P(BackendTest, UpdatedTextureChangesResultsAndRemovedSlotIsReused) {
  cv::Mat img = random_image(300, 200, 6);
  NccTexture t{img(cv::Rect(50, 50, 41, 41)).clone(), {21, 41}};
  int id;
  ASSERT_TRUE(ncc().add_texture(t, &id).ok());
  NccJob j{0, id, cv::Rect(40, 40, 120, 100)};
  std::vector<NccResult> r(1);
  ASSERT_TRUE(ncc().run(std::span<const cv::Mat>(&img, 1), std::span<const NccJob>(&j, 1), r).ok());
  EXPECT_EQ(r[0].peak, cv::Point(70, 70));
  ASSERT_TRUE(ncc().update_texture(id, img(cv::Rect(100, 90, 41, 41)).clone()).ok());
  ASSERT_TRUE(ncc().run(std::span<const cv::Mat>(&img, 1), std::span<const NccJob>(&j, 1), r).ok());
  EXPECT_EQ(r[0].peak, cv::Point(120, 110));
  ASSERT_TRUE(ncc().remove_texture(id).ok());
  EXPECT_FALSE(ncc().run(std::span<const cv::Mat>(&img, 1), std::span<const NccJob>(&j, 1), r).ok());
  int id2;
  ASSERT_TRUE(ncc().add_texture(t, &id2).ok());
  EXPECT_EQ(id2, id);
}

INSTANTIATE_TEST_SUITE_P(Backends, BackendTest, ::testing::Values("cpu", "vulkan"),
                         backend_param_name);

}  // namespace
}  // namespace gazeflow
