"""The Python module (docs/python.md): run() equals `gazeflow run`, Tracker.process over the
frames equals run(), evaluate() equals `gazeflow eval`, errors are gazeflow.Error, and the GIL
is released while tracking. Run by ctest (python.gazeflow) with PYTHONPATH=build/python."""
import json
import os
import shutil
import subprocess
import sys
import threading
import time

import numpy as np
import pandas as pd
import pytest
from PIL import Image

import gazeflow

BINARY = os.environ["GAZEFLOW_BINARY"]
FRAMES = 45  # the shortest simulated session: 1.5 s at 30 fps


@pytest.fixture(scope="module")
def session(tmp_path_factory):
    root = tmp_path_factory.mktemp("py")
    subprocess.run([BINARY, "synth", "--scenario", "driving", "--seconds", str((FRAMES + 0.5) / 30),
                    "--seed", "5", "--out", str(root / "drive")], check=True, capture_output=True)
    return root / "drive"


def cli_run(session, out, *extra):
    subprocess.run([BINARY, "run", str(session), "-o", str(out), "--backend", "cpu", *extra],
                   check=True, capture_output=True)
    return pd.read_csv(out / "poses.csv", keep_default_na=True)


def test_run_returns_the_cli_rows_as_a_dataframe(session, tmp_path):
    expected = cli_run(session, tmp_path / "cli")
    got = gazeflow.run(session, tmp_path / "py", backend="cpu")
    assert list(got.columns) == list(expected.columns)
    assert len(got) == len(expected) == FRAMES
    numeric = [c for c in expected.columns if c not in ("zone", "gaze_source", "state")]
    np.testing.assert_allclose(got[numeric].to_numpy(float), expected[numeric].to_numpy(float),
                               rtol=0, atol=1e-9, equal_nan=True)
    assert (got["zone"].fillna("") == expected["zone"].fillna("")).all()
    assert got["zone"].isna().sum() == expected["zone"].isna().sum()  # empty cells are NaN
    assert got.attrs["summary"]["frames"] == FRAMES
    assert got.attrs["summary"]["init_frame"] >= 0
    # Without out_dir: a temporary directory; as_frame=False gives plain lists.
    plain = gazeflow.run(session, backend="cpu", max_frames=5, as_frame=False)
    assert plain["frame"] == [0, 1, 2, 3, 4]
    assert plain["summary"]["options"]["max_frames"] == 5


def test_tracker_frame_by_frame_equals_run(session, tmp_path):
    expected = gazeflow.run(session, tmp_path / "ref", backend="cpu")
    tracker = gazeflow.Tracker(session, backend="cpu")
    assert tracker.backend == "cpu"
    rows = []
    for i in range(FRAMES):
        left = np.asarray(Image.open(session / "left" / f"{i:06d}.png"))
        right = np.asarray(Image.open(session / "right" / f"{i:06d}.png"))
        rows.append(tracker.process(left, right))
    got = pd.DataFrame(rows)
    assert got["model_created"].sum() == 1
    for c in ("frame", "success", "yaw_deg", "pitch_deg", "roll_deg", "tx_mm", "gaze_dx"):
        np.testing.assert_allclose(got[c].to_numpy(float), expected[c].to_numpy(float),
                                   rtol=0, atol=1e-9, equal_nan=True, err_msg=c)
    assert tracker.stats()["frames"] == FRAMES


def test_bgr_images_and_bad_input(session):
    tracker = gazeflow.Tracker(session / "rig.yml", backend="cpu", gaze=False)
    grey = np.asarray(Image.open(session / "left" / "000000.png"))
    bgr = np.repeat(grey[:, :, None], 3, axis=2)
    row = tracker.process(bgr, bgr)
    assert row["frame"] == 0
    with pytest.raises(ValueError, match="uint8"):
        tracker.process(grey.astype(np.float32), grey)
    with pytest.raises(ValueError, match="rig.yml says"):
        tracker.process(grey[:10, :10], grey[:10, :10])
    with pytest.raises(ValueError, match="increasing order"):
        tracker.process(grey, grey, frame=0)
    with pytest.raises(gazeflow.Error, match="--backend must be"):
        gazeflow.Tracker(session, backend="gpu2")
    with pytest.raises(TypeError, match="unknown option 'frobnicate'"):
        gazeflow.run(session, frobnicate=1)
    with pytest.raises(gazeflow.Error, match="not a session directory"):
        gazeflow.run(session / "nowhere", backend="cpu")


def test_evaluate_equals_the_cli(session, tmp_path):
    out = tmp_path / "ev"
    gazeflow.run(session, out, backend="cpu")
    scores = gazeflow.evaluate(session, out)
    subprocess.run([BINARY, "eval", str(session), str(out)], check=True, capture_output=True)
    with open(out / "eval.json", encoding="utf-8") as f:
        assert json.load(f) == scores
    with pytest.raises(gazeflow.Error):
        gazeflow.evaluate(session, tmp_path / "none")


def test_the_gil_is_released_while_tracking(session):
    # With a switch interval of 1000 s, a thread gets the GIL only when its holder gives it
    # up: a counter that yields at each step (sleep(0)) counts during process() only if
    # process() releases the GIL; held, the count stays exactly where it was.
    images = [(np.asarray(Image.open(session / "left" / f"{i:06d}.png")),
               np.asarray(Image.open(session / "right" / f"{i:06d}.png"))) for i in range(8)]
    tracker = gazeflow.Tracker(session, backend="cpu")
    count, stop = [0], threading.Event()

    def counter():
        while not stop.is_set():
            count[0] += 1
            time.sleep(0)

    old = sys.getswitchinterval()
    sys.setswitchinterval(1000)
    try:
        c = threading.Thread(target=counter)
        c.start()
        before = count[0]
        for left, right in images:
            tracker.process(left, right)
        during = count[0] - before
        stop.set()
        c.join()
    finally:
        sys.setswitchinterval(old)
    assert during > 0


def test_two_trackers_in_two_threads_give_the_same_poses(session):
    images = [(np.asarray(Image.open(session / "left" / f"{i:06d}.png")),
               np.asarray(Image.open(session / "right" / f"{i:06d}.png"))) for i in range(8)]
    results = {}

    def track(name):
        t = gazeflow.Tracker(session, backend="cpu")
        results[name] = [t.process(l, r)["yaw_deg"] for l, r in images]

    workers = [threading.Thread(target=track, args=(n,)) for n in ("a", "b")]
    for w in workers:
        w.start()
    for w in workers:
        w.join()
    alone = gazeflow.Tracker(session, backend="cpu")
    expected = [alone.process(l, r)["yaw_deg"] for l, r in images]
    np.testing.assert_array_equal(np.array(results["a"]), np.array(expected))
    np.testing.assert_array_equal(np.array(results["b"]), np.array(expected))


LAST_FRAME = 999_999_999  # the largest frame number Tracker.process takes (docs/python.md)


def test_frame_numbers_at_their_limits_never_wrap(session):
    # frame= was a C++ int: 2**31 - 1 was taken, the next frame wrapped to -2**31, and an
    # earlier frame was accepted after it. Frames are 64-bit and checked against the limit.
    tracker = gazeflow.Tracker(session / "rig.yml", backend="cpu", gaze=False)
    img = np.asarray(Image.open(session / "left" / "000000.png"))
    for bad in (-1, -2**63, 2**31 - 1, 2**31, 2**63, 2**64 + 5, LAST_FRAME + 1):
        with pytest.raises(ValueError, match=f"frame {bad} is out of range .*0 to {LAST_FRAME}"):
            tracker.process(img, img, frame=bad)
    with pytest.raises(TypeError):
        tracker.process(img, img, frame=2.0)
    assert tracker.process(img, img, frame=np.int64(7))["frame"] == 7
    row = tracker.process(img, img, frame=LAST_FRAME)
    assert row["frame"] == LAST_FRAME
    assert row["time_s"] == pytest.approx(LAST_FRAME / 30)
    with pytest.raises(ValueError, match=f"increasing order \\(got 8 after {LAST_FRAME}\\)"):
        tracker.process(img, img, frame=8)
    with pytest.raises(ValueError, match=f"frame {LAST_FRAME + 1} is out of range"):
        tracker.process(img, img)  # the next frame by default is past the limit
    with pytest.raises(ValueError, match="time_s must be a finite"):
        gazeflow.Tracker(session / "rig.yml", backend="cpu").process(img, img, time_s=float("inf"))


def test_a_path_with_a_newline_is_a_path(session, tmp_path):
    # cv::FileStorage took a name holding a newline for YAML text: such a rig.yml was "not a
    # valid OpenCV YAML file". It is read as a file now, and a missing one says so.
    odd = tmp_path / "drive\nday 2"
    shutil.copytree(session, odd)
    tracker = gazeflow.Tracker(odd, backend="cpu")
    img = np.asarray(Image.open(odd / "left" / "000000.png"))
    assert tracker.process(img, img)["frame"] == 0
    assert gazeflow.Tracker(odd / "rig.yml", backend="cpu").backend == "cpu"
    out = tmp_path / "out\n1"
    subprocess.run([BINARY, "run", str(odd), "-o", str(out), "--backend", "cpu", "--max-frames", "3"],
                   check=True, capture_output=True)
    assert len(pd.read_csv(out / "poses.csv")) == 3
    with pytest.raises(gazeflow.Error, match="rig.yml: no such file"):
        gazeflow.Tracker(tmp_path / "nowhere\nat all" / "rig.yml", backend="cpu")
