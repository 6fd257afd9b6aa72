// Vulkan instance and device creation. CPU-type devices (lavapipe) are listed like any
// other: the caller decides whether a software device is acceptable.
#include "kernels/vk/device.h"

#include <cstdio>
#include <cstring>

namespace gazeflow::vk {
namespace {

constexpr const char* kValidationLayer = "VK_LAYER_KHRONOS_validation";

bool has_layer(const char* name) {
  uint32_t n = 0;
  if (vkEnumerateInstanceLayerProperties(&n, nullptr) != VK_SUCCESS) return false;
  std::vector<VkLayerProperties> layers(n);
  if (vkEnumerateInstanceLayerProperties(&n, layers.data()) != VK_SUCCESS) return false;
  for (const auto& l : layers)
    if (std::strcmp(l.layerName, name) == 0) return true;
  return false;
}

bool has_instance_extension(const char* layer, const char* name) {
  uint32_t n = 0;
  if (vkEnumerateInstanceExtensionProperties(layer, &n, nullptr) != VK_SUCCESS) return false;
  std::vector<VkExtensionProperties> ext(n);
  if (vkEnumerateInstanceExtensionProperties(layer, &n, ext.data()) != VK_SUCCESS) return false;
  for (const auto& e : ext)
    if (std::strcmp(e.extensionName, name) == 0) return true;
  return false;
}

int compute_queue_family(VkPhysicalDevice device) {
  uint32_t n = 0;
  vkGetPhysicalDeviceQueueFamilyProperties(device, &n, nullptr);
  std::vector<VkQueueFamilyProperties> families(n);
  vkGetPhysicalDeviceQueueFamilyProperties(device, &n, families.data());
  // A compute-only family (async compute) first, else any family with compute.
  for (uint32_t i = 0; i < n; ++i)
    if ((families[i].queueFlags & VK_QUEUE_COMPUTE_BIT) &&
        !(families[i].queueFlags & VK_QUEUE_GRAPHICS_BIT))
      return static_cast<int>(i);
  for (uint32_t i = 0; i < n; ++i)
    if (families[i].queueFlags & VK_QUEUE_COMPUTE_BIT) return static_cast<int>(i);
  return -1;
}

}  // namespace

std::string vk_error(const char* call, VkResult r) {
  return std::string(call) + " failed: VkResult " + std::to_string(static_cast<int>(r));
}

VKAPI_ATTR VkBool32 VKAPI_CALL Instance::on_message(
    VkDebugUtilsMessageSeverityFlagBitsEXT severity, VkDebugUtilsMessageTypeFlagsEXT type,
    const VkDebugUtilsMessengerCallbackDataEXT* data, void* user) {
  auto* self = static_cast<Instance*>(user);
  self->messages_.fetch_add(1);
  std::fprintf(stderr, "[vulkan validation] %s\n", data && data->pMessage ? data->pMessage : "");
  return VK_FALSE;
}

Instance::~Instance() {
  if (messenger_ != VK_NULL_HANDLE) {
    auto destroy = reinterpret_cast<PFN_vkDestroyDebugUtilsMessengerEXT>(
        vkGetInstanceProcAddr(instance_, "vkDestroyDebugUtilsMessengerEXT"));
    if (destroy) destroy(instance_, messenger_, nullptr);
  }
  if (instance_ != VK_NULL_HANDLE) vkDestroyInstance(instance_, nullptr);
}

Status Instance::create(bool validation, std::unique_ptr<Instance>* out) {
  auto inst = std::unique_ptr<Instance>(new Instance());
  uint32_t version = 0;
  if (vkEnumerateInstanceVersion(&version) != VK_SUCCESS || version < VK_API_VERSION_1_2)
    return Status::Error("no Vulkan device found (the loader does not offer Vulkan 1.2)");

  auto app = vk_struct<VkApplicationInfo>(VK_STRUCTURE_TYPE_APPLICATION_INFO);
  app.pApplicationName = "gazeflow";
  app.pEngineName = "gazeflow";
  app.apiVersion = VK_API_VERSION_1_2;

  std::vector<const char*> layers, extensions;
  // Warnings and errors count; info and verbose chatter (layer banners) does not.
  auto messenger = vk_struct<VkDebugUtilsMessengerCreateInfoEXT>(VK_STRUCTURE_TYPE_DEBUG_UTILS_MESSENGER_CREATE_INFO_EXT);
  messenger.messageSeverity = VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT |
                              VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT;
  messenger.messageType = VK_DEBUG_UTILS_MESSAGE_TYPE_GENERAL_BIT_EXT |
                          VK_DEBUG_UTILS_MESSAGE_TYPE_VALIDATION_BIT_EXT |
                          VK_DEBUG_UTILS_MESSAGE_TYPE_PERFORMANCE_BIT_EXT;
  messenger.pfnUserCallback = &Instance::on_message;
  messenger.pUserData = inst.get();
  if (validation) {
    if (!has_layer(kValidationLayer))
      return Status::Error(std::string("validation requested but ") + kValidationLayer +
                           " is not installed");
    if (!has_instance_extension(nullptr, VK_EXT_DEBUG_UTILS_EXTENSION_NAME) &&
        !has_instance_extension(kValidationLayer, VK_EXT_DEBUG_UTILS_EXTENSION_NAME))
      return Status::Error("validation requested but VK_EXT_debug_utils is missing");
    layers.push_back(kValidationLayer);
    extensions.push_back(VK_EXT_DEBUG_UTILS_EXTENSION_NAME);
  }

  auto info = vk_struct<VkInstanceCreateInfo>(VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO);
  info.pApplicationInfo = &app;
  info.enabledLayerCount = static_cast<uint32_t>(layers.size());
  info.ppEnabledLayerNames = layers.data();
  info.enabledExtensionCount = static_cast<uint32_t>(extensions.size());
  info.ppEnabledExtensionNames = extensions.data();
  // Also catches messages from vkCreateInstance/vkDestroyInstance themselves.
  if (validation) info.pNext = &messenger;
  VkResult r = vkCreateInstance(&info, nullptr, &inst->instance_);
  if (r != VK_SUCCESS) {
    inst->instance_ = VK_NULL_HANDLE;
    return Status::Error("no Vulkan device found (" + vk_error("vkCreateInstance", r) + ")");
  }
  if (validation) {
    auto create = reinterpret_cast<PFN_vkCreateDebugUtilsMessengerEXT>(
        vkGetInstanceProcAddr(inst->instance_, "vkCreateDebugUtilsMessengerEXT"));
    if (!create) return Status::Error("vkCreateDebugUtilsMessengerEXT is unavailable");
    r = create(inst->instance_, &messenger, nullptr, &inst->messenger_);
    if (r != VK_SUCCESS) return Status::Error(vk_error("vkCreateDebugUtilsMessengerEXT", r));
  }
  *out = std::move(inst);
  return Status::Ok();
}

Status Instance::compute_devices(std::vector<VkPhysicalDevice>* out) const {
  out->clear();
  uint32_t n = 0;
  VkResult r = vkEnumeratePhysicalDevices(instance_, &n, nullptr);
  if (r != VK_SUCCESS) return Status::Error("no Vulkan device found (" + vk_error("vkEnumeratePhysicalDevices", r) + ")");
  std::vector<VkPhysicalDevice> all(n);
  r = vkEnumeratePhysicalDevices(instance_, &n, all.data());
  if (r != VK_SUCCESS && r != VK_INCOMPLETE)
    return Status::Error("no Vulkan device found (" + vk_error("vkEnumeratePhysicalDevices", r) + ")");
  all.resize(n);
  for (VkPhysicalDevice d : all) {
    VkPhysicalDeviceProperties p;
    vkGetPhysicalDeviceProperties(d, &p);
    if (p.apiVersion < VK_API_VERSION_1_2 || compute_queue_family(d) < 0) continue;
    out->push_back(d);
  }
  if (out->empty()) return Status::Error("no Vulkan device found");
  return Status::Ok();
}

DeviceInfo describe(VkPhysicalDevice device) {
  VkPhysicalDeviceProperties p;
  vkGetPhysicalDeviceProperties(device, &p);
  DeviceInfo info;
  info.name = p.deviceName;
  info.software = p.deviceType == VK_PHYSICAL_DEVICE_TYPE_CPU;
  info.api_version = p.apiVersion;
  info.driver_version = p.driverVersion;
  info.vendor_id = p.vendorID;
  info.device_id = p.deviceID;
  return info;
}

Device::~Device() {
  if (device_ != VK_NULL_HANDLE) {
    vkDeviceWaitIdle(device_);
    vkDestroyDevice(device_, nullptr);
  }
}

Status Device::create(int index, bool validation, std::shared_ptr<Device>* out) {
  std::shared_ptr<Device> dev(new Device());
  Status s = Instance::create(validation, &dev->instance_);
  if (!s.ok()) return s;
  std::vector<VkPhysicalDevice> devices;
  s = dev->instance_->compute_devices(&devices);
  if (!s.ok()) return s;
  if (index < 0 || index >= static_cast<int>(devices.size()))
    return Status::Error("Vulkan device index " + std::to_string(index) + " out of range (" +
                         std::to_string(devices.size()) + " device(s))");
  dev->physical_ = devices[index];
  dev->info_ = describe(dev->physical_);
  vkGetPhysicalDeviceProperties(dev->physical_, &dev->properties_);
  vkGetPhysicalDeviceMemoryProperties(dev->physical_, &dev->memory_);
  dev->queue_family_ = static_cast<uint32_t>(compute_queue_family(dev->physical_));

  const float priority = 1.0f;
  auto queue = vk_struct<VkDeviceQueueCreateInfo>(VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO);
  queue.queueFamilyIndex = dev->queue_family_;
  queue.queueCount = 1;
  queue.pQueuePriorities = &priority;
  // Core Vulkan 1.2 only: the shaders pack pixels in uint words and do 64-bit integer
  // arithmetic with umulExtended, so no optional feature is needed.
  auto info = vk_struct<VkDeviceCreateInfo>(VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO);
  info.queueCreateInfoCount = 1;
  info.pQueueCreateInfos = &queue;
  VkResult r = vkCreateDevice(dev->physical_, &info, nullptr, &dev->device_);
  if (r != VK_SUCCESS) {
    dev->device_ = VK_NULL_HANDLE;
    return Status::Error(dev->info_.name + ": " + vk_error("vkCreateDevice", r));
  }
  vkGetDeviceQueue(dev->device_, dev->queue_family_, 0, &dev->queue_);
  *out = std::move(dev);
  return Status::Ok();
}

bool Device::unified_memory() const {
  return properties_.deviceType == VK_PHYSICAL_DEVICE_TYPE_CPU ||
         properties_.deviceType == VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU;
}

int Device::memory_type(uint32_t type_bits, VkMemoryPropertyFlags required,
                        VkMemoryPropertyFlags preferred) const {
  int fallback = -1;
  for (uint32_t i = 0; i < memory_.memoryTypeCount; ++i) {
    if (!(type_bits & (1u << i))) continue;
    const VkMemoryPropertyFlags f = memory_.memoryTypes[i].propertyFlags;
    if ((f & required) != required) continue;
    if ((f & preferred) == preferred) return static_cast<int>(i);
    if (fallback < 0) fallback = static_cast<int>(i);
  }
  return fallback;
}

Status Device::submit(VkCommandBuffer cmd, VkFence fence) {
  auto submit = vk_struct<VkSubmitInfo>(VK_STRUCTURE_TYPE_SUBMIT_INFO);
  submit.commandBufferCount = 1;
  submit.pCommandBuffers = &cmd;
  VkResult r;
  {
    std::lock_guard<std::mutex> lock(queue_mutex_);
    r = vkQueueSubmit(queue_, 1, &submit, fence);
  }
  if (r != VK_SUCCESS) return Status::Error(vk_error("vkQueueSubmit", r));
  return Status::Ok();
}

Status Device::wait(VkFence fence) {
  VkResult r = vkWaitForFences(device_, 1, &fence, VK_TRUE, UINT64_MAX);
  if (r != VK_SUCCESS) return Status::Error(vk_error("vkWaitForFences", r));
  r = vkResetFences(device_, 1, &fence);
  if (r != VK_SUCCESS) return Status::Error(vk_error("vkResetFences", r));
  return Status::Ok();
}

Status Device::submit_and_wait(VkCommandBuffer cmd, VkFence fence) {
  Status s = submit(cmd, fence);
  return s.ok() ? wait(fence) : s;
}

}  // namespace gazeflow::vk
