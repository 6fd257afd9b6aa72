// Task timeline file reader.
#include "host/io/tasks_csv.h"

#include <cerrno>
#include <cstring>
#include <fstream>

namespace gazeflow {

Status read_tasks_csv(const std::string& path, std::vector<TaskInterval>* tasks) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return Status::Error(path + ": cannot open: " + std::strerror(errno));
  return parse_task_timeline(in, path, tasks);
}

}  // namespace gazeflow
