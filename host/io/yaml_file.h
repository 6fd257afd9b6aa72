// Opening rig.yml and zones.yml with cv::FileStorage without letting hostile YAML hang or
// crash gazeflow: found by fuzzing (docs/fuzzing.md, perf/fuzz/regressions/).
//  - OpenCV 4.6's YAML parser loops forever on some base64 (`!!binary`) values, on some lines
//    with a NUL byte, and on a line starting with '-' after a first document: no rig.yml or
//    zones.yml has any of these (they are one map; save_rig/save_zones never write base64), so
//    such a file is rejected before OpenCV sees it.
//  - cv::FileStorage::open throws cv::Exception on malformed YAML, and std::length_error on a
//    map with an empty key (`{ :`): both are caught here.
// Reading nodes of an opened file can still throw cv::Exception (fs["key"] on a document
// whose root is not a map): callers keep their reads inside a try as well.
#pragma once
#include <string>

#include <opencv2/core/persistence.hpp>

#include "base/status.h"

namespace gazeflow {

// Opens `path` for reading as YAML: its bytes are read here and parsed from memory, so any
// path works, one holding a newline too. Errors: "PATH: no such file", "PATH: is a
// directory, not a file", "PATH: cannot open", "PATH: not a valid OpenCV YAML file", "PATH:
// not a text file (a NUL byte ...)", "PATH: base64 data (!!binary) is not supported", "PATH:
// expected a single YAML document (a map of keys)".
Status open_yaml(const std::string& path, cv::FileStorage* fs);

}  // namespace gazeflow
