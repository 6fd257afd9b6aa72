// Automatic model creation from one stereo frame (thesis §4.1-4.2): Viola-Jones in both
// cameras, Harris corners on a grid over the right face, multisize stereo matching along
// the epipolar band, triangulation, and the cylinder-filtered face model.
#pragma once
#include <random>

#include "engine/model/face_model.h"
#include "engine/pipeline/face_detector.h"
#include "engine/pipeline/stereo_frame.h"
#include "base/status.h"
#include "kernels/ncc.h"

namespace gazeflow {

struct TrackerOptions;

enum class InitOutcome { kOk, kNoFace, kFewCorners, kFewMatches, kModelRejected, kNotFrontal };
const char* init_outcome_name(InitOutcome o);

// Builds `model` from `frame` (textures not yet in the kernel atlas). When no model can be
// built from this frame, `model` is untouched and *outcome says why; a Status error is a
// kernel failure, never a property of the frame.
Status initialise_model(const StereoRig& rig, const TrackerOptions& options,
                        FaceDetector& detector, const StereoFrame& frame, NccKernel& kernel,
                        std::mt19937& rng, FaceModel* model, InitOutcome* outcome);

}  // namespace gazeflow
