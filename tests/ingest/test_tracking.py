"""Tracking markers between full detections gives what the full detection gives."""

from __future__ import annotations

import cv2
import numpy as np
import pandas as pd
import pytest

from routetools.ingest import IngestOptions, ingest_bag, pinhole_camera
from routetools.ingest.detect import DetectConfig, MarkerDetector
from routetools.ingest.options import IdFilter, MarkerSizes
from routetools.render import RenderOptions, render_run


def test_tracked_frames_find_what_full_detection_finds(tmp_path, run_factory, marker_truth):
    world_run = run_factory(48)
    bag = tmp_path / "rec.mcap"
    render_run(world_run, bag, RenderOptions())
    full = ingest_bag(bag, IngestOptions(full_pass_every=1)).sightings
    tracked = ingest_bag(bag, IngestOptions(full_pass_every=4)).sightings
    key = ["tick", "id"]
    assert len(marker_truth(world_run)) > 40 and len(full) > 40
    assert sorted(map(tuple, tracked[key].to_numpy().tolist())) == sorted(
        map(tuple, full[key].to_numpy().tolist())
    )
    both = full.merge(tracked, on=key, suffixes=("_full", "_tracked"))
    diff = np.abs(both["center_dir_deg_full"] - both["center_dir_deg_tracked"])
    assert np.median(diff) < 1e-9 and diff.max() < 0.25
    # against the truth (trigonometry), tracking is as accurate as the full detection
    truth = pd.DataFrame(marker_truth(world_run))[["tick", "id", "dir_deg"]]
    errors = both.merge(truth, on=key)
    assert len(errors) > 40
    full_err = np.abs(errors["center_dir_deg_full"] - errors["dir_deg"])
    tracked_err = np.abs(errors["center_dir_deg_tracked"] - errors["dir_deg"])
    assert np.median(tracked_err) <= np.median(full_err) + 0.01
    assert tracked_err.max() <= full_err.max() + 0.1


def test_a_marker_only_the_full_detection_finds_is_kept_by_tracking(realdata):
    # In this photo OpenCV's full detection (threshold windows 3, 13, 23 px) finds all 17
    # markers of the board, the fast pass alone (13 px) misses marker 0.
    gray = cv2.imread(str(realdata / "opencv_contrib_aruco" / "img_02.jpg"), cv2.IMREAD_GRAYSCALE)
    detector = MarkerDetector(
        DetectConfig("DICT_6X6_250", IdFilter(), MarkerSizes(), pinhole_camera(640, 480, 60))
    )
    full = detector.detect_markers(gray)
    assert sorted(i for i, _ in full) == list(range(17))
    fast_only = detector.detect_markers(gray, previous=[])
    if 0 in {i for i, _ in fast_only}:
        pytest.skip("this OpenCV finds marker 0 with one threshold window too")
    tracked = detector.detect_markers(gray, previous=full)
    assert sorted(i for i, _ in tracked) == list(range(17))
    again = dict(tracked)[0]
    assert np.abs(again - dict(full)[0]).max() < 0.01  # the same corners
