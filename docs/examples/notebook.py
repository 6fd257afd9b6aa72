"""A notebook-style walk through gazeflow's Python module (docs/python.md): render a simulated
session, track it, look at the head pose and the zones, score it, then track it frame by frame.

    python3 docs/examples/notebook.py [WORKDIR]
"""
import subprocess
import sys
from pathlib import Path

import numpy as np
from PIL import Image

import gazeflow

work = Path(sys.argv[1] if len(sys.argv) > 1 else "gazeflow-notebook")
session = work / "drive"
binary = Path(__file__).resolve().parents[2] / "build" / "gazeflow"

# 1. A session: 5 s of simulated driving with ground truth (or use your own recording).
if not (session / "rig.yml").exists():
    subprocess.run([str(binary), "synth", "--scenario", "driving", "--seconds", "5",
                    "--out", str(session)], check=True)

# 2. Track it: poses.csv as a DataFrame, summary.json in .attrs.
poses = gazeflow.run(session, work / "out", backend="cpu")
print(f"{len(poses)} frames, model at frame {poses.attrs['summary']['init_frame']}, "
      f"{poses['success'].mean():.1%} with a pose")
print(poses[["time_s", "yaw_deg", "pitch_deg", "roll_deg", "zone"]].describe(include="all"))

# 3. Where the eyes went: share of frames per fixation zone.
print(poses["zone"].fillna("(none)").value_counts(normalize=True).round(3))

# 4. Score against the simulator's truth (thesis Table 7.1).
scores = gazeflow.evaluate(session, work / "out")
print({k: scores[k] for k in list(scores)[:6]})

# 5. Frame by frame, as from a live capture: the same rows.
tracker = gazeflow.Tracker(session, backend="cpu")
yaw = []
for i in range(len(poses)):
    left = np.asarray(Image.open(session / "left" / f"{i:06d}.png"))
    right = np.asarray(Image.open(session / "right" / f"{i:06d}.png"))
    yaw.append(tracker.process(left, right)["yaw_deg"])
same = np.allclose(np.array(yaw, float), poses["yaw_deg"].to_numpy(float), equal_nan=True)
print("frame by frame equals run():", same)
