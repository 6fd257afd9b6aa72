// Run-time backend choice: auto takes a hardware GPU when the probe measures it faster than
// the CPU path, and never a software rasteriser (there our native CPU code is far faster).
#include "kernels/kernel_set.h"

#include <cstdio>

#include "kernels/backend_probe.h"
#include "kernels/vk/vk_kernels.h"

namespace gazeflow {
namespace {

void make_cpu(KernelSet* out, const std::string& why) {
  out->backend = Backend::kCpu;
  out->device = "cpu";
  out->ncc = make_ncc_kernel_cpu();
  out->projections = make_projection_kernel_cpu();
  out->device_handle.reset();
  out->validation_messages = nullptr;
  out->make_session_ncc = [] { return make_ncc_kernel_cpu(); };
  out->make_session_projections = [] { return make_projection_kernel_cpu(); };
  out->log = "backend cpu (" + why + ")";
}

std::string probe_key(const vk::DeviceInfo& d) {
  char ids[96];
  std::snprintf(ids, sizeof ids, " [%04x:%04x] driver %u api %u", d.vendor_id, d.device_id,
                d.driver_version, d.api_version);
  return std::string("gazeflow " GAZEFLOW_VERSION " | ") + d.name + ids + " | " + cpu_description();
}

std::string ms(double v) {
  char b[32];
  std::snprintf(b, sizeof b, v < 10 ? "%.2f ms" : "%.1f ms", v);
  return b;
}

// `out` holds the Vulkan kernels of `dev`: keeps them when the probe finds them faster than
// the CPU path, else replaces them with the CPU kernels.
Status choose_by_probe(const KernelSetOptions& options, const vk::DeviceInfo& dev, KernelSet* out) {
  const std::string path = options.probe_cache == "off" ? ""
                           : options.probe_cache.empty() ? default_probe_cache_path()
                                                         : options.probe_cache;
  const std::string key = probe_key(dev);
  ProbeTiming t;
  std::string note;
  if (path.empty() || !read_probe_cache(path, key, &t)) {
    auto cpu = make_ncc_kernel_cpu();
    if (Status s = time_tracking_batch(*cpu, options.probe_runs, &t.cpu_ms); !s.ok()) return s;
    if (Status s = time_tracking_batch(*out->ncc, options.probe_runs, &t.vulkan_ms); !s.ok()) {
      make_cpu(out, "auto: " + dev.name + " failed the probe: " + s.message());
      return Status::Ok();
    }
    if (!path.empty()) {
      const Status w = write_probe_cache(path, key, t);
      note = w.ok() ? "measured, cached in " + path : "measured; not cached: " + w.message();
    } else {
      note = "measured";
    }
  } else {
    note = "cached in " + path;
  }
  const std::string figures = "tracking batch " + ms(t.vulkan_ms) + " on " + out->device +
                              " against " + ms(t.cpu_ms) + " on the CPU, " + note;
  if (t.vulkan_ms < t.cpu_ms) {
    out->log = "backend vulkan on " + out->device + " (auto: " + figures + ")";
    return Status::Ok();
  }
  make_cpu(out, "auto: CPU path faster: " + figures);
  return Status::Ok();
}

}  // namespace

Status make_kernel_set(const KernelSetOptions& options, KernelSet* out) {
  if (options.backend == Backend::kCpu) {
    make_cpu(out, "requested");
    return Status::Ok();
  }
  std::vector<vk::DeviceInfo> devices;
  Status probe = vk::probe_devices(&devices);
  if (options.backend == Backend::kVulkan) {
    if (!probe.ok()) return Status::Error("--backend vulkan: " + probe.message());
    // Prefer hardware, but take lavapipe when it is all there is.
    int pick = 0;
    for (size_t i = 0; i < devices.size(); ++i)
      if (!devices[i].software) { pick = static_cast<int>(i); break; }
    Status s = vk::create_kernels(pick, options.validation, out);
    if (!s.ok()) return Status::Error("--backend vulkan: " + s.message());
    out->log = "backend vulkan on " + out->device + " (requested)";
    return Status::Ok();
  }
  // auto
  if (!probe.ok()) {
    make_cpu(out, "auto: " + probe.message());
    return Status::Ok();
  }
  int pick = -1;
  for (size_t i = 0; i < devices.size() && pick < 0; ++i)
    if (!devices[i].software || options.probe_software) pick = static_cast<int>(i);
  if (pick < 0) {
    make_cpu(out, "auto: only software Vulkan (" + devices.front().name +
                      "), not probed: it runs the tracking batch ~36x slower than the CPU path");
    return Status::Ok();
  }
  const vk::DeviceInfo& dev = devices[pick];
  if (Status s = vk::create_kernels(pick, options.validation, out); !s.ok()) {
    make_cpu(out, "auto: " + dev.name + " failed: " + s.message());
    return Status::Ok();
  }
  return choose_by_probe(options, dev, out);
}

}  // namespace gazeflow
