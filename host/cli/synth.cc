// `gazeflow synth`: renders a simulated stereo session with ground truth (docs/simulator.md).
#include <cstdio>
#include <string>
#include <unistd.h>

#include "host/cli/args.h"
#include "host/cli/command.h"
#include "host/sim/simulator.h"

namespace gazeflow::cli {
namespace {

const char* const kUsage =
    "usage: gazeflow synth --scenario NAME --out DIR [options]\n"
    "\n"
    "Renders a stereo driver session: DIR/rig.yml, DIR/left/000000.png..., DIR/right/...,\n"
    "DIR/zones.yml and DIR/truth.csv (exact head pose, gaze, eyelids and lid closure per eye,\n"
    "zone, occlusion).\n"
    "\n"
    "scenarios: yaw_sweep (12 s), pitch_roll (12 s), driving (30 s), night (30 s), fast (10 s),\n"
    "           talking (30 s: driving on a phone call, the face talks, smiles, raises brows),\n"
    "           pitch_wide (15 s: pitch +-45, then yaw +-60 with pitch +-30),\n"
    "           sweep_repeat (30 s: three yaw sweeps +-90 with frontal holds),\n"
    "           drowsy (30 s: driving by a tired driver: eyes shut ~1.4, ~2.2 and ~3.4 s,\n"
    "           nodding, a ~4-5 s unresponsive stare, slow blinks, heavy and drooping\n"
    "           lids)\n"
    "\n"
    "options:\n"
    "  --scenario NAME      scenario to render (required)\n"
    "  --out DIR            session directory to write (required)\n"
    "  --seconds S          length (default: the scenario's)\n"
    "  --seed N             random seed (default 1)\n"
    "  --baseline MM        stereo baseline (default 200)\n"
    "  --convergence DEG    angle between the optical axes (default 15)\n"
    "  --width W --height H image size (default 1392 x 1040)\n"
    "  --focal PX           focal length in pixels (default 1400)\n"
    "  --distortion K1      radial distortion k1 of both cameras (default 0)\n"
    "  --distance MM        head distance from the right camera (default 750)\n"
    "  --fps F              frame rate (default 30)\n"
    "  --brightness MEAN    mean face grey level (default 80, night 40)\n"
    "  --noise SCALE        sensor noise scale, 0 = none (default 1)\n"
    "  --exposure MS        exposure time for motion blur (default 8, night 16)\n"
    "  --aperture MM        lens aperture for defocus, 0 = none (default 4)\n"
    "  --face PATH          face photo, or 'procedural' (default: skimage astronaut.png)\n"
    "  --eyes NAME          eye appearance: dark, light (an iris brighter than the sclera's\n"
    "                       edge, as under infrared), hooded (heavy upper lids) (default dark)\n"
    "  --expressions SCALE  facial expression amplitudes (jaw, smile, brows), 0 = rigid\n"
    "                       face, up to 2 (default 1; only talking has expressions)\n";

int run_synth(int argc, char** argv) {
  Args args({"scenario", "out", "seconds", "seed", "baseline", "convergence", "width", "height",
             "focal", "distortion", "distance", "fps", "brightness", "noise", "exposure",
             "aperture", "face", "eyes", "expressions"},
            {});
  if (!args.parse(argc, argv)) {
    std::fprintf(stderr, "gazeflow synth: %s (see --help)\n", args.error().c_str());
    return 2;
  }
  if (args.help()) {
    std::fputs(kUsage, stdout);
    return 0;
  }
  SimOptions o;
  const auto scenario = args.get("scenario");
  const auto out = args.get("out");
  if (!scenario || !out) {
    std::fprintf(stderr, "gazeflow synth: --scenario and --out are required (see --help)\n");
    return 2;
  }
  if (!args.positional().empty()) {
    std::fprintf(stderr, "gazeflow synth: unexpected argument '%s'\n", args.positional()[0].c_str());
    return 2;
  }
  o.scenario = *scenario;
  int seed = static_cast<int>(o.seed);
  const bool ok = args.get_double("seconds", &o.seconds) && args.get_int("seed", &seed) &&
                  args.get_double("baseline", &o.baseline_mm) &&
                  args.get_double("convergence", &o.convergence_deg) &&
                  args.get_int("width", &o.width) && args.get_int("height", &o.height) &&
                  args.get_double("focal", &o.focal_px) &&
                  args.get_double("distortion", &o.distortion_k1) &&
                  args.get_double("distance", &o.head_distance_mm) &&
                  args.get_double("fps", &o.fps) && args.get_double("brightness", &o.brightness) &&
                  args.get_double("noise", &o.noise) &&
                  args.get_double("exposure", &o.exposure_ms) &&
                  args.get_double("aperture", &o.aperture_mm) &&
                  args.get_double("expressions", &o.expressions);
  if (!ok) {
    std::fprintf(stderr, "gazeflow synth: %s\n", args.error().c_str());
    return 2;
  }
  if (seed < 0) {
    std::fprintf(stderr, "gazeflow synth: --seed must be non-negative\n");
    return 2;
  }
  o.seed = static_cast<uint32_t>(seed);
  o.face_photo = args.get_or("face", "");
  o.eyes = args.get_or("eyes", o.eyes);
  if (Status s = o.Check(); !s) {
    std::fprintf(stderr, "gazeflow synth: %s\n", s.message().c_str());
    return 2;
  }
  const bool tty = ::isatty(2);
  auto progress = [tty](int done, int total) {
    if (tty) std::fprintf(stderr, "\rgazeflow synth: frame %d/%d", done, total);
    if (tty && done == total) std::fprintf(stderr, "\n");
  };
  if (Status s = render_session(o, *out, progress); !s) {
    std::fprintf(stderr, "gazeflow synth: %s\n", s.message().c_str());
    return 1;
  }
  return 0;
}

}  // namespace

GAZEFLOW_COMMAND(synth, "synth", "render a simulated stereo driver session with ground truth",
                 run_synth);

}  // namespace gazeflow::cli
