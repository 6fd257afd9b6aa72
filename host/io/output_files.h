// The file names of a session's output directory (docs/formats.md "Outputs of a session",
// docs/guarantees.md).
#pragma once

namespace gazeflow::output_files {

inline constexpr const char* kPoses = "poses.csv";
inline constexpr const char* kEvents = "events.csv";
inline constexpr const char* kSummary = "summary.json";  // written last: the run is complete
inline constexpr const char* kEval = "eval.json";        // `gazeflow eval`
inline constexpr const char* kOpenFace = "openface.csv"; // --export openface
inline constexpr const char* kReport = "report.html";   // `gazeflow report`
inline constexpr const char* kLive = "live.json";        // `gazeflow live`, per rig
// Present while a run writes into the directory (and left behind by a killed one).
inline constexpr const char* kRunMarker = ".gazeflow-run";

// Every name above: what a session's output directory holds when gazeflow made all of it.
inline constexpr const char* kAll[] = {kPoses, kEvents, kSummary, kEval,   kOpenFace,
                                       kReport, kLive,   kRunMarker};

}  // namespace gazeflow::output_files
