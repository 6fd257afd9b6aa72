// libFuzzer targets for every parser of outside input (docs/fuzzing.md "Targets").
//
// One function per target turns arbitrary bytes into a call of the real parser and checks,
// beyond "no crash", what the parser promises:
//
//   rig_yaml     load_rig (rig.yml through cv::FileStorage, then check_rig); an accepted rig
//                passes check_rig, has positive sizes and a finite positive fps, and survives
//                save_rig -> load_rig unchanged
//   zones_yaml   load_zones; accepted zones have a name, a finite centre, a radius in (0, 180)
//   truth_csv    read_truth_csv; accepted rows re-read from format_truth_row unchanged
//   poses_csv    read_poses_csv; the same with format_pose_row
//   events_csv   read_events_csv (what `gazeflow report` reads); the same with
//                format_event_csv_row
//   tasks_csv    parse_task_timeline (what read_tasks_csv runs); accepted tasks pass Check()
//   json         json::parse; accepted numbers are finite, JsonWriter(parse(x)) is a fixed
//                point of parse-then-write
//   csv          csv::split and csv::parse on every line and field; accepted fields are whole
//                finite numbers that csv::num(v, 17) writes back exactly
//   grey_image   read_grey_image (frame files: libpng or cv::imdecode); accepted images are
//                8-bit grey; PNG chunk CRCs are repaired first so mutations get past them
//   session_dir  SessionReader::open on a directory built from the bytes (see session_dir()
//                in targets_impl.h for the encoding) and compared with a model of the
//                documented numbering rules; then every frame is read with next()
//   manifest     parse_user_manifest (a glob model) and parse_resolved_list on the bytes:
//                errors are one line naming the file; an accepted resolved list, and the bytes
//                as NUL-separated names, read back unchanged after resolved_list
//   slurm_script check_slurm_spec and slurm_script on a spec decoded from the bytes
//                (slurm_spec_input.h): refused with one line, or a script of only comments,
//                the expected #SBATCH lines (one sbatch argument each), `set -eu` and an exec
//                line whose shell words are exactly the spec's; write_slurm_job's manifest
//                reads back the given sessions (targets_lists_impl.h)
//
// Every error must start with the file name it was given (the "errors name the file" rule);
// an exception escaping a parser is a failure too. The bodies live in targets_impl.h so that
// tests/host/io/fuzz_corpus_test.cc (gcc, the normal build) runs the very same checks on the
// committed corpora and regressions.
#pragma once
#include <cstddef>
#include <cstdint>
#include <string>

#include "base/status.h"

namespace gazeflow::fuzz {

struct Outcome {
  Status status;          // what the parser returned (ok or an error: both are fine)
  std::string violation;  // non-empty: the parser broke one of its promises (a bug)
};

Outcome rig_yaml(const uint8_t* data, size_t size);
Outcome zones_yaml(const uint8_t* data, size_t size);
Outcome truth_csv(const uint8_t* data, size_t size);
Outcome poses_csv(const uint8_t* data, size_t size);
Outcome events_csv(const uint8_t* data, size_t size);
Outcome tasks_csv(const uint8_t* data, size_t size);
Outcome json(const uint8_t* data, size_t size);
Outcome csv(const uint8_t* data, size_t size);
Outcome grey_image(const uint8_t* data, size_t size);
Outcome session_dir(const uint8_t* data, size_t size);
Outcome manifest(const uint8_t* data, size_t size);
Outcome slurm_script(const uint8_t* data, size_t size);

// Every target by name; the name is also that of its fuzzer (<name>_fuzz), corpus
// (corpus/<name>/), dictionary (<name>.dict) and regressions (regressions/<name>/).
struct Target {
  const char* name;
  Outcome (*run)(const uint8_t* data, size_t size);
};
inline constexpr Target kTargets[] = {
    {"rig_yaml", rig_yaml},   {"zones_yaml", zones_yaml}, {"truth_csv", truth_csv},
    {"poses_csv", poses_csv}, {"tasks_csv", tasks_csv},   {"json", json},
    {"csv", csv},             {"grey_image", grey_image}, {"session_dir", session_dir},
    {"events_csv", events_csv}, {"manifest", manifest},     {"slurm_script", slurm_script},
};

// Silences OpenCV's own logging (a fuzzer feeds it garbage on purpose).
void quiet_opencv();
// Prints the violation and aborts, so that libFuzzer saves the input as a crash.
void die_on_violation(const char* target, const Outcome& outcome);

}  // namespace gazeflow::fuzz

// The whole of a <name>_fuzz.cc: GAZEFLOW_FUZZ_TARGET(rig_yaml)
#define GAZEFLOW_FUZZ_TARGET(name)                                              \
  extern "C" int LLVMFuzzerInitialize(int*, char***) {                          \
    gazeflow::fuzz::quiet_opencv();                                             \
    return 0;                                                                   \
  }                                                                             \
  extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {     \
    gazeflow::fuzz::die_on_violation(#name, gazeflow::fuzz::name(data, size));  \
    return 0;                                                                   \
  }
