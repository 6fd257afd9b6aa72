// Guarded cv::FileStorage opening (see yaml_file.h).
#include "host/io/yaml_file.h"

#include <cerrno>
#include <cstring>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string_view>

namespace gazeflow {
namespace {

// rig.yml and zones.yml are one document whose root is a block map at column 0. OpenCV 4.6
// loops forever when something follows the end of the first document (a root that ends
// early, e.g. one indented, then a line starting with '-'): its stream loop skips three
// characters, expecting "---", and then neither parses nor skips what it finds. So the text
// must be: directives and at most one bare "---" line, then lines where the first content
// line and every line at column 0 is a key (not '-', '[', '{', '!' or indented), and nothing
// after a "..." end marker, on its line or later. Blank and comment lines are free. A root key
// that starts with a tag ("!!opencv-matrix" at column 0) followed by any other root line also
// loops forever.
bool single_map_document(const std::string& text) {
  bool content = false, ended = false, marker = false;
  for (size_t from = 0; from < text.size();) {
    size_t to = text.find('\n', from);
    if (to == std::string::npos) to = text.size();
    const std::string_view line(text.data() + from, to - from);
    from = to + 1;
    const size_t first = line.find_first_not_of(" \t\r");
    if (first == std::string_view::npos || line[first] == '#') continue;  // blank, comment
    if (ended) return false;
    if (line.substr(0, 3) == "...") {  // the end marker, alone on its line
      const size_t rest = line.find_first_not_of(" \t\r", 3);
      if (rest != std::string_view::npos && line[rest] != '#') return false;
      ended = true;
      continue;
    }
    if (!content) {
      if (line[0] == '%') continue;  // a directive (%YAML:1.0)
      if (line.substr(0, 3) == "---") {
        const size_t rest = line.find_first_not_of(" \t\r", 3);
        if (marker || (rest != std::string_view::npos && line[rest] != '#')) return false;
        marker = true;
        continue;
      }
      if (first != 0) return false;  // an indented root
      content = true;
    }
    if (first == 0 && (line[0] == '-' || line[0] == '[' || line[0] == '{' || line[0] == '!'))
      return false;
  }
  return true;
}

}  // namespace

Status open_yaml(const std::string& path, cv::FileStorage* fs) {
  std::error_code ec;
  const std::filesystem::file_status st = std::filesystem::status(path, ec);
  if (st.type() == std::filesystem::file_type::not_found)
    return Status::Error(path + ": no such file");
  if (st.type() == std::filesystem::file_type::directory)
    return Status::Error(path + ": is a directory, not a file");
  std::ifstream in(path, std::ios::binary);
  if (!in) return Status::Error(path + ": cannot open (" + std::strerror(errno) + ")");
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) return Status::Error(path + ": read error");
  // perf/fuzz/regressions/*/binary_hangs_opencv.yml, */nul_byte_hangs_opencv.yml
  if (const size_t nul = text.find('\0'); nul != std::string::npos)
    return Status::Error(path + ": not a text file (a NUL byte at offset " + std::to_string(nul) + ")");
  if (text.find("!!binary") != std::string::npos)
    return Status::Error(path + ": base64 data (!!binary) is not supported");
  // */second_document_hangs_opencv.yml
  if (!single_map_document(text))
    return Status::Error(path + ": expected a single YAML document (a map of keys)");
  // OpenCV parses the bytes checked above, from memory: given a name, FileStorage reads one
  // holding a newline as YAML text, not as a file name, and reading the file again would
  // parse whatever it holds by then.
  try {
    const int flags = cv::FileStorage::READ | cv::FileStorage::MEMORY | cv::FileStorage::FORMAT_YAML;
    if (!fs->open(text, flags))
      return Status::Error(path + ": not a valid OpenCV YAML file");
  } catch (const std::exception&) {  // cv::Exception, std::length_error
    return Status::Error(path + ": not a valid OpenCV YAML file");
  }
  return Status::Ok();
}

}  // namespace gazeflow
