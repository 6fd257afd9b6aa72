// Renders an EvalReport as eval.json (keys read by other tools: init_frame, success_rate,
// geodesic_deg.{mean,median,p95}, table.{yaw,pitch,roll}[{bin,frames,mean_abs_err,thesis}])
// and as the readable table `gazeflow eval` prints.
#pragma once
#include <string>

#include "host/eval/eval_report.h"

namespace gazeflow {

std::string eval_report_json(const EvalReport& r);
std::string format_eval_table(const EvalReport& r);

}  // namespace gazeflow
