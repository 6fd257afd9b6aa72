// Options of the stereo driver simulator (`gazeflow synth`, docs/simulator.md): rig, scenario
// and camera effects. Zero for a scenario-dependent field means "the scenario's default".
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "base/status.h"

namespace gazeflow {

struct SimOptions {
  // Scenario: yaw_sweep, pitch_roll, driving, night, fast, talking, pitch_wide, sweep_repeat, drowsy,
  // or the hour-long soak (see scenario.h).
  std::string scenario = "driving";
  double seconds = 0;     // session length; 0 = the scenario's default
  uint32_t seed = 1;      // every random choice derives from it (std::mt19937)
  // Scale of every facial expression amplitude (jaw, smile, brows; only `talking` has any):
  // 0 = a rigid face, 1 = nominal, up to 2 = exaggerated.
  double expressions = 1;

  // Rig (§7.1): two 1392x1040 grey cameras at 30 fps, 9 mm lenses (f ~ 1400 px), 200 mm
  // baseline, optical axes converging at 15 deg; the right camera is the reference frame.
  int width = 1392;
  int height = 1040;
  double fps = 30;
  double focal_px = 1400;
  double baseline_mm = 200;
  double convergence_deg = 15;  // angle between the two optical axes
  double distortion_k1 = 0;     // radial k1 of both cameras (OpenCV model); rendered with it
  double head_distance_mm = 750;  // head centre from the right camera at the start (600–1000)

  // Camera effects.
  double brightness = 0;    // mean face grey level at the start; 0 = scenario (80, night 40)
  double noise = 1;         // scale of shot + read noise; 0 = noiseless
  double exposure_ms = 0;   // motion blur integration time; 0 = scenario (8 ms, night 16 ms)
  double aperture_mm = 4;   // lens aperture diameter for defocus; 0 = pinhole (no defocus)
  double focus_mm = 0;      // focus distance; 0 = head_distance_mm
  bool illumination_changes = true;  // sunlight / headlight / IR-power variations
  bool occluders = true;              // hands crossing the face (scenario dependent)

  // Face texture: "" finds skimage's astronaut.png and falls back to a procedural face when
  // absent; "procedural" forces the fallback; anything else is a path that must load.
  std::string face_photo;
  // Eyes: a variant of eye_appearance.h (dark, light, hooded).
  std::string eyes = "dark";
  // The lids follow the eye's vertical rotation as real lids do (eye_appearance.h); off, they
  // stay where they are at rest whatever the eye does (the simulator before it had this).
  bool lids_follow_eyes = true;

  // Test aids: head-frame points drawn as bright unshaded discs on the head surface.
  std::vector<cv::Vec3d> markers;
  double marker_radius_mm = 2.5;

  // One-line description of the first invalid field, or Ok.
  Status Check() const;
};

// The scenario names accepted by SimOptions::scenario, in help order.
const std::vector<std::string>& sim_scenario_names();
// Also accepted, but not listed with the others: hour-long scenarios meant to be rendered in
// memory (perf/bench_soak.cc), not written out as PNG sessions ("soak").
const std::vector<std::string>& sim_long_scenario_names();

}  // namespace gazeflow
