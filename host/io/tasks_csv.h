// The task timeline file of `--tasks FILE` (docs/analytics.md "Task timeline CSV").
#pragma once
#include <string>
#include <vector>

#include "base/status.h"
#include "engine/analytics/task_timeline.h"

namespace gazeflow {

// Opens and parses `path`; errors read "PATH: cannot open ..." or "PATH:LINE: problem".
Status read_tasks_csv(const std::string& path, std::vector<TaskInterval>* tasks);

}  // namespace gazeflow
