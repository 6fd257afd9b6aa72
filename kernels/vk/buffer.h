// Storage buffers: a device buffer with its host side (a staging buffer on discrete GPUs,
// the same mapped buffer on unified-memory devices such as lavapipe).
#pragma once
#include <memory>

#include <vulkan/vulkan.h>

#include "base/status.h"
#include "kernels/vk/device.h"

namespace gazeflow::vk {

// One VkBuffer bound to its own allocation; host-visible kinds stay mapped.
class Buffer {
 public:
  enum class Kind {
    kDevice,    // device-local, not mappable
    kUpload,    // host-visible, coherent: host writes, transfer reads
    kReadback,  // host-visible, coherent, cached when possible: transfer writes, host reads
    kShared,    // device-local and host-visible (unified memory): no copies at all
  };
  ~Buffer();
  Buffer(const Buffer&) = delete;
  Buffer& operator=(const Buffer&) = delete;
  static Status create(std::shared_ptr<Device> device, VkDeviceSize bytes,
                       VkBufferUsageFlags usage, Kind kind, std::unique_ptr<Buffer>* out);
  VkBuffer handle() const { return buffer_; }
  void* mapped() const { return mapped_; }
  VkDeviceSize size() const { return size_; }

 private:
  Buffer() = default;
  std::shared_ptr<Device> device_;
  VkBuffer buffer_ = VK_NULL_HANDLE;
  VkDeviceMemory memory_ = VK_NULL_HANDLE;
  void* mapped_ = nullptr;
  VkDeviceSize size_ = 0;
};

// A storage buffer the shaders read (kUpload) or write (kDownload), with a host copy.
class StagedBuffer {
 public:
  enum class Direction { kUpload, kDownload };
  StagedBuffer(std::shared_ptr<Device> device, Direction direction)
      : device_(std::move(device)), direction_(direction) {}
  // Grows to at least `bytes` (never shrinks), keeping the host contents. Sets
  // *reallocated when the device buffer changed: descriptors must be rebound and the
  // device contents are gone.
  Status reserve(VkDeviceSize bytes, bool* reallocated = nullptr);
  void* host() const { return host_ ? host_->mapped() : nullptr; }
  VkBuffer device_buffer() const { return device_buf_ ? device_buf_->handle() : host_->handle(); }
  VkDeviceSize capacity() const { return host_ ? host_->size() : 0; }
  // True when host() is the device buffer itself (unified memory).
  bool unified() const { return !device_buf_; }
  // Copies host bytes [offset, offset + bytes) to the device buffer (no-op when unified).
  void record_upload(VkCommandBuffer cmd, VkDeviceSize offset, VkDeviceSize bytes) const;
  // Copies device bytes [0, bytes) back to host() (no-op when unified).
  void record_download(VkCommandBuffer cmd, VkDeviceSize bytes) const;

 private:
  std::shared_ptr<Device> device_;
  Direction direction_;
  std::unique_ptr<Buffer> host_;        // mapped
  std::unique_ptr<Buffer> device_buf_;  // null on unified memory
};

}  // namespace gazeflow::vk
