// Reads the start of a file.
#include "host/io/file_head.h"

#include <fstream>

namespace gazeflow {

std::string file_head(const std::string& path, size_t max_bytes) {
  std::ifstream in(path, std::ios::binary);
  std::string head(max_bytes, '\0');
  if (!in) return "";
  in.read(head.data(), static_cast<std::streamsize>(head.size()));
  head.resize(static_cast<size_t>(in.gcount()));
  return head;
}

std::string file_first_line(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::string line;
  if (in) std::getline(in, line);
  return line;
}

}  // namespace gazeflow
