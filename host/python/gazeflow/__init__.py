"""gazeflow: driver head pose, gaze and distraction from a calibrated stereo camera.

    import gazeflow
    poses = gazeflow.run("sessions/drive01", backend="cpu")   # pandas DataFrame
    poses.attrs["summary"]["init_frame"]
    tracker = gazeflow.Tracker("sessions/drive01")            # rig.yml (+ zones.yml)
    row = tracker.process(left, right)                        # numpy uint8 images -> dict
    scores = gazeflow.evaluate("sessions/drive01", "out/drive01")

Options are those of `gazeflow run --help`, as keywords with '_' for '-': backend="cpu",
max_frames=100, seed=2, gaze=False, tasks="tasks.csv", allow_gaps=True, export="openface".
Errors raise gazeflow.Error with gazeflow's one-line message. docs/python.md.
"""
import json
import os
import tempfile

from . import _gazeflow
from ._gazeflow import Error

__all__ = ["Error", "Tracker", "evaluate", "read_poses", "run"]

# Exit code 3 (no face was ever found) is a result, not an error: its rows all have success 0.
_NO_FACE = 3


def _frame(columns, as_frame):
    # Empty text cells are None (NaN in pandas), as pandas.read_csv reads poses.csv.
    for key in ("zone", "gaze_source"):
        if key in columns:
            columns[key] = [v if v else None for v in columns[key]]
    if not as_frame:
        return columns
    import pandas  # only here: the module itself needs no pandas

    return pandas.DataFrame(columns)


def read_poses(path, as_frame=True):
    """poses.csv (the columns of docs/formats.md) as a DataFrame, or a dict of lists."""
    return _frame(_gazeflow.read_poses(os.fspath(path)), as_frame)


def run(session_dir, out_dir=None, as_frame=True, **options):
    """Tracks a session directory like `gazeflow run SESSION -o OUT`.

    Writes OUT (a temporary directory, removed afterwards, when out_dir is None) and returns
    its poses.csv as a pandas DataFrame (a dict of lists with as_frame=False); the summary.json
    is in .attrs["summary"] of the DataFrame (the "summary" key of the dict). Raises
    gazeflow.Error for bad input, as `gazeflow run` exits with 1.
    """
    session_dir = os.fspath(session_dir)
    with tempfile.TemporaryDirectory(prefix="gazeflow-") as tmp:
        out = os.fspath(out_dir) if out_dir is not None else os.path.join(tmp, "out")
        r = _gazeflow.run(session_dir, out, options)
        if r["exit_code"] not in (0, _NO_FACE):
            raise Error(r["message"])
        with open(os.path.join(out, "summary.json"), encoding="utf-8") as f:
            summary = json.load(f)
        columns = _gazeflow.read_poses(os.path.join(out, "poses.csv"))
    if not as_frame:
        columns = _frame(columns, False)
        columns["summary"] = summary
        return columns
    frame = _frame(columns, True)
    frame.attrs["summary"] = summary
    return frame


def evaluate(session_dir, out_dir):
    """Scores OUT against SESSION/truth.csv like `gazeflow eval` and returns eval.json as a dict."""
    _gazeflow.evaluate(os.fspath(session_dir), os.fspath(out_dir))
    with open(os.path.join(os.fspath(out_dir), "eval.json"), encoding="utf-8") as f:
        return json.load(f)


class Tracker:
    """The per-frame pipeline of one stereo rig.

    rig: a rig.yml, or a session directory (its rig.yml, and its zones.yml if it has one).
    process(left, right[, frame, time_s]) takes two uint8 images (H x W grey or H x W x 3 BGR),
    returns the frame's poses.csv row as a dict (plus "model_created"). Frames count from 0
    unless given; time_s defaults to frame / fps of rig.yml. The GIL is released while tracking.
    """

    def __init__(self, rig, **options):
        self._t = _gazeflow.Tracker(os.fspath(rig), options)

    def process(self, left, right, frame=None, time_s=None):
        return self._t.process(left, right, frame, time_s)

    def stats(self):
        """Model creations, losses, frames with a pose so far (summary.json's counters)."""
        return self._t.stats()

    @property
    def backend(self):
        return self._t.backend
