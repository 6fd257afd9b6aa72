// The folder a simulated session is rendered into: new, empty, or an earlier rendering (it
// carries a marker file), never a folder of someone else's files (docs/guarantees.md).
#pragma once
#include <string>

#include "base/status.h"

namespace gazeflow {

// The marker render_session writes first into every session folder it renders.
inline constexpr const char* kSimMarker = ".gazeflow-synth";

// Makes `dir` ready for a rendering: creates it when absent; an empty folder is used as it
// is; a folder with the marker has the files of its earlier rendering removed (rig.yml,
// zones.yml, truth.csv, left/ and right/ NNNNNN.png: one by one, so that frames of a longer
// earlier rendering do not stay behind); any other folder is an error and is left untouched.
Status prepare_sim_session_dir(const std::string& dir);

}  // namespace gazeflow
