// Entry points of the Vulkan compute backend, used by make_kernel_set().
#pragma once
#include <string>
#include <vector>

#include "kernels/kernel_set.h"
#include "base/status.h"

namespace gazeflow::vk {

struct DeviceInfo {
  std::string name;
  bool software = false;  // VK_PHYSICAL_DEVICE_TYPE_CPU (Mesa lavapipe, SwiftShader)
  uint32_t api_version = 0;
  uint32_t driver_version = 0, vendor_id = 0, device_id = 0;  // what the probe cache keys on
};

// Lists the Vulkan 1.2 compute-capable devices. A missing loader or no device is an
// error status (never a crash).
Status probe_devices(std::vector<DeviceInfo>* devices);

// Creates the Vulkan kernels on device `index` of probe_devices() and fills `out`
// (backend, device, ncc, projections, device_handle, validation_messages).
Status create_kernels(int index, bool validation, KernelSet* out);

}  // namespace gazeflow::vk
