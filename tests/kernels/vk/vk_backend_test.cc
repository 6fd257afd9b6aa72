// Vulkan-specific checks of the kernel backend on lavapipe: device probing, validation-clean
// runs, the texture atlas upload path and error handling (no GPU needed).
#include <cstdlib>
#include <optional>
#include <string>
#include <thread>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "kernels/ncc_peak.h"
#include "kernels/vk/device.h"
#include "kernels/vk/ncc_vk.h"
#include "kernels/vk/peak_record.h"
#include "kernels/vk/vk_kernels.h"

namespace gazeflow::vk {
namespace {

constexpr const char* kLavapipeIcd = "/usr/share/vulkan/icd.d/lvp_icd.x86_64.json";

// Sets an environment variable for one scope and restores the previous value.
class ScopedEnv {
 public:
  ScopedEnv(const char* name, const char* value) : name_(name) {
    if (const char* old = std::getenv(name)) old_ = old;
    setenv(name, value, 1);
  }
  ~ScopedEnv() {
    if (old_) setenv(name_, old_->c_str(), 1);
    else unsetenv(name_);
  }

 private:
  const char* name_;
  std::optional<std::string> old_;
};

// Index of lavapipe among probe_devices(); points the loader at its ICD explicitly when the
// default search finds nothing.
int lavapipe_index() {
  std::vector<DeviceInfo> devices;
  if (!probe_devices(&devices).ok()) {
    setenv("VK_ICD_FILENAMES", kLavapipeIcd, 1);
    setenv("VK_DRIVER_FILES", kLavapipeIcd, 1);
    if (!probe_devices(&devices).ok()) return -1;
  }
  for (size_t i = 0; i < devices.size(); ++i)
    if (devices[i].software) return static_cast<int>(i);
  return -1;
}

cv::Mat random_image(int w, int h, uint32_t seed) {
  cv::Mat img(h, w, CV_8UC1);
  cv::RNG rng(seed);
  rng.fill(img, cv::RNG::UNIFORM, 0, 256);
  cv::GaussianBlur(img, img, cv::Size(0, 0), 1.5);
  return img;
}

// cv::matchTemplate(TM_CCOEFF_NORMED) of size k of `patch` over the candidate centres `w`.
cv::Mat reference_map(const cv::Mat& image, const cv::Mat& patch, int size, const cv::Rect& w) {
  const int h = patch.rows / 2, hk = size / 2;
  const cv::Mat templ = patch(cv::Rect(h - hk, h - hk, size, size));
  const cv::Mat region = image(cv::Rect(w.x - hk, w.y - hk, w.width + 2 * hk, w.height + 2 * hk));
  cv::Mat out;
  cv::matchTemplate(region, templ, out, cv::TM_CCOEFF_NORMED);
  return out;
}

class VulkanBackend : public ::testing::Test {
 protected:
  void SetUp() override {
    index_ = lavapipe_index();
    ASSERT_GE(index_, 0) << "lavapipe (" << kLavapipeIcd << ") not found";
    Status s = create_kernels(index_, /*validation=*/true, &set_);
    ASSERT_TRUE(s.ok()) << s.message();
    ASSERT_TRUE(set_.validation_messages);
    ncc_ = dynamic_cast<NccKernelVk*>(set_.ncc.get());
    ASSERT_NE(ncc_, nullptr);
  }
  void TearDown() override {
    if (set_.validation_messages) {
      EXPECT_EQ(set_.validation_messages(), 0) << "Vulkan validation layer reported messages";
    }
  }
  int index_ = -1;
  KernelSet set_;
  NccKernelVk* ncc_ = nullptr;
};

TEST(VulkanProbe, ListsLavapipeAsSoftware) {
  ASSERT_GE(lavapipe_index(), 0);
  std::vector<DeviceInfo> devices;
  ASSERT_TRUE(probe_devices(&devices).ok());
  bool found = false;
  for (const auto& d : devices)
    if (d.software && d.name.find("llvmpipe") != std::string::npos) {
      found = true;
      EXPECT_GE(d.api_version, static_cast<uint32_t>(VK_API_VERSION_1_2));
    }
  EXPECT_TRUE(found) << "no software device named llvmpipe";
}

TEST(VulkanProbe, BadDeviceIndexIsAnError) {
  ASSERT_GE(lavapipe_index(), 0);
  for (int bad : {-1, 99}) {
    KernelSet set;
    Status s = create_kernels(bad, false, &set);
    EXPECT_FALSE(s.ok()) << bad;
    EXPECT_NE(s.message().find("out of range"), std::string::npos) << s.message();
    EXPECT_FALSE(set.ncc);
  }
}

TEST(VulkanProbe, MissingDriverIsAnErrorNotACrash) {
  ScopedEnv a("VK_ICD_FILENAMES", "/nonexistent/gazeflow_icd.json");
  ScopedEnv b("VK_DRIVER_FILES", "/nonexistent/gazeflow_icd.json");
  std::vector<DeviceInfo> devices;
  Status s = probe_devices(&devices);
  EXPECT_FALSE(s.ok());
  EXPECT_NE(s.message().find("no Vulkan device found"), std::string::npos) << s.message();
  KernelSet set;
  EXPECT_FALSE(create_kernels(0, false, &set).ok());
}

// Many jobs over two images in one batch: every per-size map matches matchTemplate and the
// results come back in job order; then a projections run. No validation message at all.
TEST_F(VulkanBackend, BatchMatchesMatchTemplateWithoutValidationMessages) {
  EXPECT_NE(set_.device.find("software"), std::string::npos) << set_.device;
  std::vector<cv::Mat> images = {random_image(320, 240, 1), random_image(300, 220, 2)};
  const std::vector<int> sizes = {21, 41, 61};
  std::vector<NccJob> jobs;
  std::vector<cv::Mat> patches;
  cv::RNG rng(7);
  for (int i = 0; i < 8; ++i) {
    const int x = rng.uniform(40, 260), y = rng.uniform(40, 180);
    NccTexture t{images[0](cv::Rect(x - 30, y - 30, 61, 61)).clone(), sizes};
    int id;
    ASSERT_TRUE(ncc_->add_texture(t, &id).ok());
    patches.push_back(t.patch);
    jobs.push_back({i % 2, id, cv::Rect(x - 9 + i, y - 7, 19 - i, 13 + i)});
  }
  std::vector<NccResult> results(jobs.size());
  NccRunOptions o;
  o.want_maps = o.want_size_maps = true;
  NccMaps maps;
  Status s = ncc_->run(images, jobs, results, o, &maps);
  ASSERT_TRUE(s.ok()) << s.message();
  for (size_t i = 0; i < jobs.size(); ++i) {
    const NccResult& r = results[i];
    ASSERT_TRUE(r.valid) << i;
    EXPECT_EQ(r.window.size(), jobs[i].window.size()) << i;  // inside: nothing clipped
    ASSERT_EQ(maps.per_size[i].size(), sizes.size());
    cv::Mat sum = cv::Mat::zeros(r.window.size(), CV_32F);
    for (size_t k = 0; k < sizes.size(); ++k) {
      const cv::Mat ref = reference_map(images[jobs[i].image], patches[i], sizes[k], r.window);
      EXPECT_LE(cv::norm(ref, maps.per_size[i][k], cv::NORM_INF), 1e-3) << "job " << i << " k " << k;
      sum += maps.per_size[i][k];
    }
    EXPECT_LE(cv::norm(sum, maps.combined[i], cv::NORM_INF), 1e-5) << i;
  }
  // The texture cut from image 0 is found where it was cut (jobs on image 0 contain it).
  EXPECT_NEAR(results[0].score, 3.0f, 1e-4);

  std::vector<ProjectionJob> pjobs = {{0, {10, 20, 64, 32}}, {1, {250, 200, 100, 100}}};
  std::vector<ProjectionResult> pres(2);
  ASSERT_TRUE(set_.projections->run(images, pjobs, pres).ok());
  ASSERT_EQ(pres[1].rect, cv::Rect(250, 200, 50, 20));
  for (size_t i = 0; i < pjobs.size(); ++i) {
    cv::Mat rows, cols;
    cv::reduce(images[pjobs[i].image](pres[i].rect), rows, 1, cv::REDUCE_AVG, CV_64F);
    cv::reduce(images[pjobs[i].image](pres[i].rect), cols, 0, cv::REDUCE_AVG, CV_64F);
    ASSERT_EQ(pres[i].row_means.size(), static_cast<size_t>(rows.rows));
    ASSERT_EQ(pres[i].col_means.size(), static_cast<size_t>(cols.cols));
    for (int y = 0; y < rows.rows; ++y) EXPECT_NEAR(pres[i].row_means[y], rows.at<double>(y), 1e-4);
    for (int x = 0; x < cols.cols; ++x) EXPECT_NEAR(pres[i].col_means[x], cols.at<double>(x), 1e-4);
  }
}

// The zero-message checks mean something only if the messenger counts: a buffer without
// usage flags is invalid usage (harmless to the driver), which the layer must report.
TEST(VulkanValidation, CounterSeesInvalidUsage) {
  const int index = lavapipe_index();
  ASSERT_GE(index, 0);
  KernelSet set;
  ASSERT_TRUE(create_kernels(index, true, &set).ok());
  ASSERT_EQ(set.validation_messages(), 0);
  auto device = std::static_pointer_cast<Device>(set.device_handle);
  auto info = vk_struct<VkBufferCreateInfo>(VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO);
  info.size = 64;
  info.usage = 0;
  VkBuffer buffer = VK_NULL_HANDLE;
  vkCreateBuffer(device->handle(), &info, nullptr, &buffer);
  if (buffer != VK_NULL_HANDLE) vkDestroyBuffer(device->handle(), buffer, nullptr);
  EXPECT_GT(set.validation_messages(), 0);
}

TEST_F(VulkanBackend, AtlasIsUploadedOnlyWhenItChanged) {
  cv::Mat img = random_image(200, 160, 3);
  NccTexture a{img(cv::Rect(30, 30, 41, 41)).clone(), {21, 41}};
  NccTexture b{img(cv::Rect(120, 90, 41, 41)).clone(), {21, 41}};
  int ia, ib;
  ASSERT_TRUE(ncc_->add_texture(a, &ia).ok());
  ASSERT_TRUE(ncc_->add_texture(b, &ib).ok());
  std::vector<NccJob> jobs = {{0, ia, cv::Rect(40, 40, 30, 30)}, {0, ib, cv::Rect(130, 100, 20, 20)}};
  std::vector<NccResult> r(2);
  auto run = [&] {
    Status s = ncc_->run(std::span<const cv::Mat>(&img, 1), jobs, r);
    ASSERT_TRUE(s.ok()) << s.message();
  };
  EXPECT_EQ(ncc_->atlas_uploads(), 0);
  run();
  EXPECT_EQ(ncc_->atlas_uploads(), 1);
  EXPECT_EQ(r[0].peak, cv::Point(50, 50));
  EXPECT_EQ(r[1].peak, cv::Point(140, 110));
  const uint64_t bytes = ncc_->atlas_bytes_uploaded();
  run();
  run();
  EXPECT_EQ(ncc_->atlas_uploads(), 1) << "unchanged atlas uploaded again";
  EXPECT_EQ(ncc_->atlas_bytes_uploaded(), bytes);

  // Swap texture a for the patch at (140, 110): only its bytes go up, and results change.
  ASSERT_TRUE(ncc_->update_texture(ia, b.patch).ok());
  jobs[0].window = cv::Rect(120, 95, 30, 30);
  run();
  EXPECT_EQ(ncc_->atlas_uploads(), 2);
  EXPECT_EQ(ncc_->atlas_bytes_uploaded() - bytes, static_cast<uint64_t>((41 * 41 + 3) / 4 * 4));
  EXPECT_EQ(r[0].peak, cv::Point(140, 110));
  EXPECT_NEAR(r[0].score, 2.0f, 1e-4);

  // Removing does not upload; the freed id and its bytes are reused by the next add.
  ASSERT_TRUE(ncc_->remove_texture(ib).ok());
  jobs.resize(1);
  run();
  EXPECT_EQ(ncc_->atlas_uploads(), 2);
  int ic;
  ASSERT_TRUE(ncc_->add_texture(a, &ic).ok());
  EXPECT_EQ(ic, ib);
  jobs[0] = {0, ic, cv::Rect(40, 40, 30, 30)};
  run();
  EXPECT_EQ(ncc_->atlas_uploads(), 3);
  EXPECT_EQ(r[0].peak, cv::Point(50, 50));
}

// Batches in flight (NccKernel::submit/collect) each keep the textures they were submitted
// with, match one-at-a-time runs exactly whatever order they are collected in and on
// whichever thread, need their images only until submit() returns, and a batch beyond
// max_in_flight() is refused.
TEST_F(VulkanBackend, BatchesInFlightKeepTheirTexturesAndMatchSoloRuns) {
  const cv::Mat img = random_image(200, 160, 7);
  const cv::Mat pa = img(cv::Rect(30, 30, 41, 41)).clone(), pb = img(cv::Rect(120, 90, 41, 41)).clone();
  int id = -1;
  ASSERT_TRUE(ncc_->add_texture({pa, {21, 41}}, &id).ok());
  const std::vector<NccJob> jobs = {{0, id, cv::Rect(25, 25, 60, 60)}, {0, id, cv::Rect(110, 80, 40, 40)}};
  // Solo references with each patch.
  std::vector<NccResult> ref_a(2), ref_b(2);
  ASSERT_TRUE(ncc_->run(std::span<const cv::Mat>(&img, 1), jobs, ref_a).ok());
  ASSERT_TRUE(ncc_->update_texture(id, pb).ok());
  ASSERT_TRUE(ncc_->run(std::span<const cv::Mat>(&img, 1), jobs, ref_b).ok());
  ASSERT_NE(ref_a[0].peak, ref_b[0].peak);

  ASSERT_EQ(ncc_->max_in_flight(), NccKernelVk::kInFlight);
  const cv::Mat patches[] = {pa, pb, pa};
  std::vector<std::vector<NccResult>> out(NccKernelVk::kInFlight, std::vector<NccResult>(2));
  std::vector<NccTicket> tickets(NccKernelVk::kInFlight);
  for (int k = 0; k < NccKernelVk::kInFlight; ++k) {
    ASSERT_TRUE(ncc_->update_texture(id, patches[k % 3]).ok());
    cv::Mat copy = img.clone();  // released right after submit
    Status s = ncc_->submit(std::span<const cv::Mat>(&copy, 1), jobs, out[k], {}, nullptr, &tickets[k]);
    ASSERT_TRUE(s.ok()) << s.message();
    ASSERT_GE(tickets[k].slot, 0);
  }
  std::vector<NccResult> extra(2);
  NccTicket refused;
  const Status full = ncc_->submit(std::span<const cv::Mat>(&img, 1), jobs, extra, {}, nullptr, &refused);
  EXPECT_FALSE(full.ok());
  EXPECT_NE(full.message().find("in flight"), std::string::npos) << full.message();

  // The middle batch is collected on another thread while this one changes the texture
  // again and, once the first batch is collected, submits into its slot.
  Status middle;
  std::thread collector([&] { middle = ncc_->collect(&tickets[1]); });
  ASSERT_TRUE(ncc_->collect(&tickets[0]).ok());
  ASSERT_TRUE(ncc_->update_texture(id, pb).ok());
  std::vector<NccResult> fourth(2);
  NccTicket t4;
  ASSERT_TRUE(ncc_->submit(std::span<const cv::Mat>(&img, 1), jobs, fourth, {}, nullptr, &t4).ok());
  collector.join();
  ASSERT_TRUE(middle.ok()) << middle.message();
  ASSERT_TRUE(ncc_->collect(&t4).ok());
  ASSERT_TRUE(ncc_->collect(&tickets[2]).ok());
  EXPECT_EQ(tickets[2].slot, -1);  // spent

  const std::vector<NccResult>* expected[] = {&ref_a, &ref_b, &ref_a};
  for (int k = 0; k < NccKernelVk::kInFlight; ++k)
    for (size_t j = 0; j < jobs.size(); ++j) {
      const std::string what = "batch " + std::to_string(k) + " job " + std::to_string(j);
      EXPECT_TRUE(out[k][j].valid) << what;
      EXPECT_EQ(out[k][j].peak, (*expected[k])[j].peak) << what;
      EXPECT_EQ(out[k][j].subpixel, (*expected[k])[j].subpixel) << what;
      EXPECT_EQ(out[k][j].score, (*expected[k])[j].score) << what;
      EXPECT_EQ(out[k][j].peak_ratio, (*expected[k])[j].peak_ratio) << what;
    }
  for (size_t j = 0; j < jobs.size(); ++j) {
    EXPECT_EQ(fourth[j].peak, ref_b[j].peak) << "fourth batch job " << j;
    EXPECT_EQ(fourth[j].score, ref_b[j].score) << "fourth batch job " << j;
  }
}

void expect_same_peak(const NccPeak& a, const NccPeak& b, int n_sizes, const std::string& what) {
  EXPECT_EQ(a.peak, b.peak) << what;
  EXPECT_EQ(a.subpixel, b.subpixel) << what;
  EXPECT_EQ(a.score, b.score) << what;
  for (int k = 0; k < n_sizes; ++k) {
    EXPECT_EQ(a.size_scores[k], b.size_scores[k]) << what << " size " << k;
    EXPECT_EQ(a.size_peaks[k], b.size_peaks[k]) << what << " size " << k;
  }
}

// The peaks found on the device (shaders/ncc_peaks.comp, fitted on the host) are exactly the
// host's analysis of the maps the device returns: every prefix, every size, ties, windows one
// candidate wide or tall, flat image regions, 1 to 4 sizes.
TEST_F(VulkanBackend, DevicePeaksAreTheHostAnalysisOfTheSameMaps) {
  cv::Mat textured = random_image(260, 200, 5);
  cv::Mat flat = textured.clone();
  flat(cv::Rect(100, 60, 120, 100)).setTo(90);  // zero variance: every score 0, all ties
  const std::vector<cv::Mat> images = {textured, flat};
  const std::vector<std::vector<int>> size_sets = {{21}, {11, 31}, {21, 41, 61}, {9, 15, 21, 27}};
  std::vector<NccJob> jobs;
  cv::RNG rng(11);
  for (int i = 0; i < 24; ++i) {
    const std::vector<int>& sizes = size_sets[i % size_sets.size()];
    const int S = sizes.back(), x = rng.uniform(40, 220), y = rng.uniform(40, 160);
    int id;
    ASSERT_TRUE(ncc_->add_texture({textured(cv::Rect(x - S / 2, y - S / 2, S, S)).clone(), sizes}, &id).ok());
    const int w = i % 6 == 0 ? 1 : rng.uniform(2, 40), h = i % 6 == 1 ? 1 : rng.uniform(2, 30);
    jobs.push_back({i % 2, id, cv::Rect(x - w / 2 + rng.uniform(-3, 4), y - h / 2, w, h)});
  }
  jobs.push_back({1, jobs[2].texture, cv::Rect(130, 90, 40, 30)});  // inside the flat region
  std::vector<NccResult> results(jobs.size());
  NccRunOptions o;
  o.want_maps = o.want_size_maps = true;
  NccMaps maps;
  ASSERT_TRUE(ncc_->run(images, jobs, results, o, &maps).ok());
  for (size_t i = 0; i < jobs.size(); ++i) {
    const NccResult& d = results[i];
    ASSERT_TRUE(d.valid) << i;
    std::vector<const float*> per_size;
    for (const cv::Mat& m : maps.per_size[i]) per_size.push_back(m.ptr<float>());
    NccResult h;
    analyse_ncc_peak(maps.combined[i].ptr<float>(), per_size, d.window, &h);
    const std::string what = "job " + std::to_string(i);
    ASSERT_EQ(d.n_sizes, h.n_sizes) << what;
    EXPECT_EQ(d.peak_ratio, h.peak_ratio) << what;
    expect_same_peak({d.peak, d.subpixel, d.score, d.size_scores, {}},
                     {h.peak, h.subpixel, h.score, h.size_scores, {}}, d.n_sizes, what);
    for (int j = 0; j < d.n_sizes; ++j)
      expect_same_peak(d.prefix_peaks[j], h.prefix_peaks[j], d.n_sizes,
                       what + " prefix " + std::to_string(j));
  }
  EXPECT_EQ(results.back().score, 0.0f);  // the flat job: all ties, the first candidate
  EXPECT_EQ(results.back().peak, cv::Point(130, 90));

  // Without maps only the peak records are read back: 560 bytes a job.
  ASSERT_TRUE(ncc_->run(images, jobs, results).ok());
  EXPECT_EQ(ncc_->bytes_downloaded(), jobs.size() * sizeof(PeakRecord));
}

TEST_F(VulkanBackend, EmptyBatchesDispatchNothing) {
  std::vector<NccResult> r;
  EXPECT_TRUE(ncc_->run({}, {}, r).ok());
  // Only a window entirely outside: no candidate, no dispatch, so the atlas stays pending.
  cv::Mat img = random_image(100, 100, 4);
  int id;
  ASSERT_TRUE(ncc_->add_texture({img(cv::Rect(0, 0, 21, 21)).clone(), {21}}, &id).ok());
  NccJob j{0, id, cv::Rect(500, 500, 5, 5)};
  r.resize(1);
  ASSERT_TRUE(ncc_->run(std::span<const cv::Mat>(&img, 1), std::span<const NccJob>(&j, 1), r).ok());
  EXPECT_FALSE(r[0].valid);
  EXPECT_EQ(ncc_->atlas_uploads(), 0);
}

// The shader keeps every sum in 32-bit integers, exact up to 255 px patches.
TEST_F(VulkanBackend, TextureBeyondTheExactSumLimitIsRejected) {
  const int side = ncc_->max_patch() + 2;
  int id;
  Status s = ncc_->add_texture({cv::Mat(side, side, CV_8UC1, cv::Scalar(3)), {side}}, &id);
  EXPECT_FALSE(s.ok());
  EXPECT_NE(s.message().find("exceeds"), std::string::npos) << s.message();
  EXPECT_EQ(ncc_->max_patch(), 255);
}

TEST_F(VulkanBackend, TextureLargerThanImageNamesJobAndTexture) {
  cv::Mat small = random_image(40, 40, 5);
  int id;
  ASSERT_TRUE(ncc_->add_texture({cv::Mat(61, 61, CV_8UC1, cv::Scalar(9)), {21, 61}}, &id).ok());
  NccJob j{0, id, cv::Rect(0, 0, 10, 10)};
  std::vector<NccResult> r(1);
  Status s = ncc_->run(std::span<const cv::Mat>(&small, 1), std::span<const NccJob>(&j, 1), r);
  EXPECT_FALSE(s.ok());
  EXPECT_NE(s.message().find("job 0"), std::string::npos) << s.message();
  EXPECT_NE(s.message().find("texture " + std::to_string(id)), std::string::npos) << s.message();
}

}  // namespace
}  // namespace gazeflow::vk
