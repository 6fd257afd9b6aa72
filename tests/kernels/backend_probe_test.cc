// The auto backend's probe: the timing runs and cleans up after itself, the cache file keeps
// one line per key and survives garbage.
#include "kernels/backend_probe.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <unistd.h>

namespace gazeflow {
namespace {

namespace fs = std::filesystem;

fs::path temp_dir(const char* what) {
  const fs::path d = fs::temp_directory_path() /
                     (std::string("gazeflow-") + what + "-" + std::to_string(::getpid()));
  fs::remove_all(d);
  return d;
}

TEST(BackendProbe, TimesTheTrackingBatchAndRemovesItsTextures) {
  auto cpu = make_ncc_kernel_cpu();
  double ms = -1;
  ASSERT_TRUE(time_tracking_batch(*cpu, 3, &ms).ok());
  EXPECT_GT(ms, 0);
  // A second probe on the same kernel adds its 160 textures again and runs the same way.
  double again = -1;
  ASSERT_TRUE(time_tracking_batch(*cpu, 1, &again).ok());
  EXPECT_GT(again, 0);
  EXPECT_FALSE(time_tracking_batch(*cpu, 0, &again).ok());
}

TEST(BackendProbe, CacheKeepsOneLinePerKey) {
  const fs::path dir = temp_dir("probe-cache");
  const std::string path = (dir / "sub" / "probe.tsv").string();
  ProbeTiming t;
  EXPECT_FALSE(read_probe_cache(path, "gpu a", &t)) << "no file yet";
  ASSERT_TRUE(write_probe_cache(path, "gpu a", {10.5, 0.5, false}).ok());
  ASSERT_TRUE(write_probe_cache(path, "gpu b", {11.0, 30.0, false}).ok());
  ASSERT_TRUE(write_probe_cache(path, "gpu a", {12.0, 0.25, false}).ok());
  ASSERT_TRUE(read_probe_cache(path, "gpu a", &t));
  EXPECT_TRUE(t.cached);
  EXPECT_DOUBLE_EQ(t.cpu_ms, 12.0);
  EXPECT_DOUBLE_EQ(t.vulkan_ms, 0.25);
  ASSERT_TRUE(read_probe_cache(path, "gpu b", &t));
  EXPECT_DOUBLE_EQ(t.vulkan_ms, 30.0);
  EXPECT_FALSE(read_probe_cache(path, "gpu", &t)) << "a key's prefix is not the key";
  int lines = 0;
  std::ifstream in(path);
  for (std::string l; std::getline(in, l);) ++lines;
  EXPECT_EQ(lines, 2);
  EXPECT_FALSE(write_probe_cache(path, "bad\tkey", t).ok());
  fs::remove_all(dir);
}

TEST(BackendProbe, GarbageInTheCacheReadsAsNotCached) {
  const fs::path dir = temp_dir("probe-garbage");
  fs::create_directories(dir);
  const std::string path = (dir / "probe.tsv").string();
  std::ofstream(path) << "gpu a\tnot-a-number\t1\ngpu b\t-3\t1\nno tab here\n";
  ProbeTiming t;
  EXPECT_FALSE(read_probe_cache(path, "gpu a", &t));
  EXPECT_FALSE(read_probe_cache(path, "gpu b", &t));
  ASSERT_TRUE(write_probe_cache(path, "gpu a", {2, 1, false}).ok());
  EXPECT_TRUE(read_probe_cache(path, "gpu a", &t));
  fs::remove_all(dir);
}

TEST(BackendProbe, CpuDescriptionNamesTheThreads) {
  EXPECT_NE(cpu_description().find(" x"), std::string::npos);
}

}  // namespace
}  // namespace gazeflow
