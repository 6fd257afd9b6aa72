// Names of the pipeline stages for cost tables and JSON (docs/pipeline.md, "Cost per stage").
#include "engine/pipeline/stage_times.h"

namespace gazeflow {

const char* pipeline_stage_name(PipelineStage s) {
  switch (s) {
    case PipelineStage::kDecode: return "decode";
    case PipelineStage::kInitialise: return "initialise";
    case PipelineStage::kDetect: return "detect";
    case PipelineStage::kBaApply: return "ba_apply";
    case PipelineStage::kPrediction: return "prediction";
    case PipelineStage::kWarp: return "warp";
    case PipelineStage::kNcc: return "ncc";
    case PipelineStage::kPeaks: return "peaks";
    case PipelineStage::kPose: return "ransac_lm";
    case PipelineStage::kHealth: return "health";
    case PipelineStage::kReregister: return "reregister";
    case PipelineStage::kExtension: return "extension";
    case PipelineStage::kBaSchedule: return "ba_schedule";
    case PipelineStage::kGaze: return "gaze";
    case PipelineStage::kAnalytics: return "analytics";
    case PipelineStage::kOutput: return "output";
  }
  return "?";
}

}  // namespace gazeflow
