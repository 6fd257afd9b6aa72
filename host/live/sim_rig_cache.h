// sim:// rigs are rendered once into a cache folder (the simulator is far from real time:
// ~0.2 s a stereo frame on one core) and then replayed in real time from memory (docs/live.md).
#pragma once
#include <functional>
#include <string>

#include "base/status.h"
#include "host/live/rig_spec.h"

namespace gazeflow {

// $GAZEFLOW_SIM_CACHE, else $XDG_CACHE_HOME/gazeflow/sim, else ~/.cache/gazeflow/sim.
std::string default_sim_cache();

// Sets spec->session_dir to the rendered session of spec's scenario, seed and length under
// `cache_dir`, rendering it first when absent (into a temporary folder renamed when complete,
// so an interrupted render is never reused). progress(frame, count) while rendering.
Status prepare_sim_rig(RigSpec* spec, const std::string& cache_dir,
                       const std::function<void(int, int)>& progress = {});

}  // namespace gazeflow
