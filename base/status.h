// Status values that cross module boundaries (no exceptions through graph nodes or Vulkan).
// The base layer: kernels, engine, graph and host all use it; it depends on nothing.
#pragma once
#include <string>
#include <utility>

namespace gazeflow {

class Status {
 public:
  Status() = default;
  static Status Ok() { return {}; }
  static Status Error(std::string message) { return Status(std::move(message)); }
  bool ok() const { return !failed_; }
  const std::string& message() const { return message_; }
  explicit operator bool() const { return ok(); }

 private:
  explicit Status(std::string m) : failed_(true), message_(std::move(m)) {}
  bool failed_ = false;
  std::string message_;
};

}  // namespace gazeflow
