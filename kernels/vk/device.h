// The Vulkan context shared by every kernel of a KernelSet: instance, physical device,
// one compute queue and the validation-message counter.
#pragma once
#include <atomic>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include <vulkan/vulkan.h>

#include "base/status.h"
#include "kernels/vk/vk_kernels.h"

namespace gazeflow::vk {

// A zero-initialised Vulkan struct with its sType set.
template <class T>
T vk_struct(VkStructureType type) {
  T v{};
  v.sType = type;
  return v;
}

// "vkFoo failed: VkResult -N" for error messages.
std::string vk_error(const char* call, VkResult r);

// An instance, optionally with VK_LAYER_KHRONOS_validation and a debug-utils messenger
// that counts warnings and errors. Owns nothing else.
class Instance {
 public:
  ~Instance();
  static Status create(bool validation, std::unique_ptr<Instance>* out);
  VkInstance handle() const { return instance_; }
  // Physical devices that run Vulkan 1.2 and have a compute queue, lavapipe included.
  Status compute_devices(std::vector<VkPhysicalDevice>* out) const;
  int validation_messages() const { return messages_.load(); }
  bool validation() const { return messenger_ != VK_NULL_HANDLE; }

 private:
  static VKAPI_ATTR VkBool32 VKAPI_CALL on_message(
      VkDebugUtilsMessageSeverityFlagBitsEXT severity, VkDebugUtilsMessageTypeFlagsEXT type,
      const VkDebugUtilsMessengerCallbackDataEXT* data, void* user);
  VkInstance instance_ = VK_NULL_HANDLE;
  VkDebugUtilsMessengerEXT messenger_ = VK_NULL_HANDLE;
  std::atomic<int> messages_{0};
};

DeviceInfo describe(VkPhysicalDevice device);

class Device {
 public:
  ~Device();
  Device(const Device&) = delete;
  Device& operator=(const Device&) = delete;
  // Device `index` of Instance::compute_devices().
  static Status create(int index, bool validation, std::shared_ptr<Device>* out);

  VkDevice handle() const { return device_; }
  VkPhysicalDevice physical() const { return physical_; }
  const DeviceInfo& info() const { return info_; }
  const VkPhysicalDeviceLimits& limits() const { return properties_.limits; }
  // CPU and integrated devices share memory with the host: no staging copies there.
  bool unified_memory() const;
  // First memory type with all of `required`, preferring one that also has `preferred`;
  // -1 when none.
  int memory_type(uint32_t type_bits, VkMemoryPropertyFlags required,
                  VkMemoryPropertyFlags preferred = 0) const;
  uint32_t queue_family() const { return queue_family_; }
  // Submits one recorded command buffer; `fence` (unsignalled) signals when it has run.
  Status submit(VkCommandBuffer cmd, VkFence fence);
  // Blocks until `fence` signals, then resets it.
  Status wait(VkFence fence);
  // submit() then wait().
  Status submit_and_wait(VkCommandBuffer cmd, VkFence fence);
  int validation_messages() const { return instance_->validation_messages(); }

 private:
  Device() = default;
  std::unique_ptr<Instance> instance_;
  VkPhysicalDevice physical_ = VK_NULL_HANDLE;
  VkPhysicalDeviceProperties properties_{};
  VkPhysicalDeviceMemoryProperties memory_{};
  DeviceInfo info_;
  VkDevice device_ = VK_NULL_HANDLE;
  uint32_t queue_family_ = 0;
  VkQueue queue_ = VK_NULL_HANDLE;
  std::mutex queue_mutex_;  // vkQueueSubmit needs the queue externally synchronised
};

}  // namespace gazeflow::vk
