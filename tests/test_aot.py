"""Scoring against box labels as the AOT challenge does (detector.evaluation.aot); ``companion footage
--labels`` is tested in tests/test_footage.py."""

from __future__ import annotations

import json
import math
import re

import pytest

from detector.evaluation.aot import Label, LabelFileError, eiou, read_aot_groundtruth, read_box_labels, score_reports


def test_extended_iou_grows_small_boxes_to_100_px2():
    assert eiou((10, 10, 20, 20), (10, 10, 20, 20)) == pytest.approx(1.0)
    # 3x3 boxes 2 px apart: plain IoU 3/15 = 0.2; each grown to 10x10 about its centre, 80/120
    assert eiou((0, 0, 3, 3), (2, 0, 3, 3)) == pytest.approx(80 / 120)
    assert eiou((0, 0, 3, 3), (30, 0, 3, 3)) == 0.0
    # a 40x40 label is not grown; a 4x4 report inside it is grown to 10x10: 100/1600
    assert eiou((100, 100, 40, 40), (118, 118, 4, 4)) == pytest.approx(100 / 1600)


def _rows(tmp_path, text):
    p = tmp_path / "labels.csv"
    p.write_text(text)
    return p


def test_encounters_split_at_gaps_and_are_detected_at_15_matches_in_30_frames(tmp_path):
    """Object a labelled in frames 0-39, then 50-59 (a gap of more than 3 frames: a second encounter); object
    b in 0-39 with nothing reported. Track 7 matches a from frame 10 on: its 15th match is frame 24, but the
    challenge's rolling window counts only from an encounter's 30th labelled frame: detected at frame 29
    (20 of 30). A report on an empty frame (60) is false; so is one far from every label."""
    rows = ["frame,x,y,w,h,object"]
    rows += [f"{f},100,100,6,4,a" for f in [*range(40), *range(50, 60)]]
    rows += [f"{f},500,300,6,4,b" for f in range(40)]
    rows += ["60,,,,,"]
    labels = read_box_labels(_rows(tmp_path, "\n".join(rows)))
    reports = [(f, 7, (101, 100, 5, 4)) for f in range(10, 40)]
    reports += [(60, 9, (100, 100, 5, 4)), (5, 11, (900, 700, 5, 4))]
    sc = score_reports(reports, labels, frames=61, fps=15.0)
    enc = {(e.object_id, e.first_frame): e for e in sc.encounters}
    assert sorted(enc) == [("a", 0), ("a", 50), ("b", 0)]
    assert enc[("a", 0)].detected_frame == 29 and enc[("a", 0)].track_id == 7 and enc[("a", 0)].matched_frames == 30
    assert enc[("a", 50)].detected_frame is None and enc[("b", 0)].detected_frame is None
    assert not any(e.counted for e in enc.values()) and math.isnan(sc.edr)  # no ranges: no EDR
    assert sc.false_track_ids == {9, 11} and sc.false_reports == 2
    assert sc.false_alarms_per_hour == pytest.approx(2 / (61 / 15.0 / 3600.0))
    assert sc.detection_rate == pytest.approx(1 / 3)


def test_an_image_folders_labels_name_its_files(tmp_path):
    labels = read_box_labels(_rows(tmp_path, "b.png,1,2,3,4\n"), names=["a.png", "b.png"])
    assert labels == {1: [Label((1.0, 2.0, 3.0, 4.0), "1", None)]}


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("0,1,2,3\n", ":1: expected frame,x,y,w,h[,object[,range_m]], got 4 fields"),
        ("0,1,2,3,4,a,-5\n", ":1: range_m must be positive"),
        ("frame,x,y,w,h\n0,1,2,0,4\n", ":2: box width and height must be positive"),
        ("x.png,1,2,3,4\n", ":1: frame 'x.png' is not a frame index"),
        ("0,a,2,3,4\n", ":1: box values must be numbers"),
        ("# nothing\n", "no label rows"),
    ],
)
def test_bad_label_rows_name_the_file_and_line(text, message, tmp_path):
    with pytest.raises(LabelFileError, match=re.escape(message)):
        read_box_labels(_rows(tmp_path, text))


def test_missing_label_file_is_named(tmp_path):
    with pytest.raises(LabelFileError, match="cannot read the label file"):
        read_box_labels(tmp_path / "none.csv")



def _aot(tmp_path, flights):
    """A groundtruth.json as the AOT challenge ships it: samples -> flight -> entities."""
    p = tmp_path / "groundtruth.json"
    p.write_text(json.dumps({"metadata": {}, "samples": {f: {"metadata": {}, "entities": e}
                                                         for f, e in flights.items()}}))  # fmt: skip
    return p


def _entity(flight, frame, oid=None, bb=None, rng=None):
    e = {"time": 1_550_844_897_919_368_155 + frame * 100_000_000, "blob": {"frame": frame},
         "flight_id": flight, "img_name": f"{frame:04d}{flight}.png", "labels": {"is_above_horizon": -1}}  # fmt: skip
    if oid is not None:
        e |= {"id": oid, "bb": bb}
        e["blob"]["range_distance_m"] = float("nan") if rng is None else rng
    return e


def test_the_challenges_groundtruth_with_ranges_gives_its_encounter_detection_rate(tmp_path):
    """A planned aircraft closing from 1000 m to 250 m over frames 0-75 (10 m a frame) and a bird (no
    range): only the planned aircraft's frames at 700 m or nearer (30-75) make its encounter, counted (46
    frames, within 330 m). Matched from its first frame: detected at its 30th, frame 59 (410 m; a 15th match
    at frame 44, 560 m, is too early for the challenge's window): detected for the EDR. A report on the
    bird is not false. Read by image name for a folder of the flight's frames, by blob.frame otherwise."""
    ents = [_entity("f1", f, "Airplane1", [400.0, 300.0, 8.0, 6.0], 1000.0 - 10.0 * f) for f in range(76)]
    ents += [_entity("f1", f, "Bird2", [900.0, 100.0, 5.0, 5.0]) for f in range(20)]
    ents += [_entity("f1", f) for f in range(76, 90)]  # frames with nothing in them
    path = _aot(tmp_path, {"f1": ents})
    names = [f"{f:04d}f1.png" for f in range(90)]
    labels = read_aot_groundtruth(path, names=names)
    assert labels == read_aot_groundtruth(path) and len(labels) == 90 and labels[80] == []
    reports = [(f, 3, (401.0, 300.0, 7.0, 6.0)) for f in range(30, 76)] + [(5, 8, (900.0, 100.0, 5.0, 5.0))]
    sc = score_reports(reports, labels, frames=90, fps=10.0)
    enc = {e.object_id: e for e in sc.encounters}
    plane = enc["Airplane1"]
    assert (plane.first_frame, plane.labelled_frames, plane.min_range_m) == (30, 46, 250.0)
    assert plane.counted and plane.detected_frame == 59 and plane.detected_range_m == 410.0 and plane.detected_for_edr
    assert not enc["Bird2"].counted and sc.edr == 1.0 and sc.false_track_ids == set()
    assert plane.horizon == "below" and sc.edr_by_horizon() == {"below": (1, 1)}
    assert labels.fps == pytest.approx(10.0)  # the entities' capture times, 100 ms apart
    # detected only at 290 m (frame 71), more than 30 frames after the encounter's start: not for the EDR
    late = score_reports([(f, 3, (401.0, 300.0, 7.0, 6.0)) for f in range(57, 76)], labels, frames=90, fps=10.0)
    (p2,) = [e for e in late.encounters if e.object_id == "Airplane1"]
    assert p2.detected_frame == 71 and p2.detected_range_m == 290.0 and not p2.detected_for_edr and late.edr == 0.0


def test_a_groundtruth_with_several_flights_is_read_for_the_folders_flight(tmp_path):
    path = _aot(tmp_path, {"f1": [_entity("f1", 0, "A", [1, 2, 3, 4], 500.0)],
                           "f2": [_entity("f2", 0, "B", [5, 6, 7, 8], 600.0)]})  # fmt: skip
    labels = read_aot_groundtruth(path, names=["0000f2.png"])
    assert labels == {0: [Label((5.0, 6.0, 7.0, 8.0), "B", 600.0, -1)]}
    with pytest.raises(LabelFileError, match="2 flights; a video's frames cannot say which"):
        read_aot_groundtruth(path)
    assert read_box_labels(path, names=["0000f1.png"])[0][0].object_id == "A"  # .json goes here too
    bad = tmp_path / "bad.json"
    bad.write_text("{}")
    with pytest.raises(LabelFileError, match="not an AOT groundtruth.json"):
        read_box_labels(bad)


def test_the_simulators_truth_is_read_as_labels(tmp_path):
    """A rendered flight's truth.jsonl scores as a labelled one: each visible aircraft a planned object with
    its range (so the EDR's rules apply), below the horizon where its elevation is negative, out of view
    (bbox null) unlabelled; the frames' capture times and rate. A torn line names its file and line."""
    rows = [{"frame_index": i, "t_us": 1_000_000 + i * 66_667,
             "aircraft": [{"id": 1, "range_m": 900.0 - 10 * i, "bbox": [100 + i, 50, 12, 5], "el_ned_deg": -1.5},
                          {"id": 2, "range_m": 2500.0, "bbox": None if i % 2 else [400, 20, 4, 2], "el_ned_deg": 0.4}]}
            for i in range(4)]  # fmt: skip
    p = tmp_path / "truth.jsonl"
    p.write_text("".join(json.dumps(r) + "\n" for r in rows))
    labels = read_box_labels(p)
    assert sorted(labels) == [0, 1, 2, 3] and [lb.object_id for lb in labels[1]] == ["1"]
    (a, b) = labels[2]
    assert a.box == (102.0, 50.0, 12.0, 5.0) and a.range_m == 880.0 and a.horizon == -1 and b.horizon == 1
    assert labels.times_us[3] == 3 * 66_667 and labels.fps == pytest.approx(15.0, rel=1e-4)
    p.write_text(json.dumps(rows[0]) + "\n{\"frame_index\": 1}\n")
    with pytest.raises(LabelFileError, match=r"truth.jsonl:2: not a simulator truth line"):
        read_box_labels(p)


def test_csv_rows_naming_images_the_folder_does_not_hold_are_skipped_and_counted(tmp_path):
    """A CSV for a whole flight scored on a folder holding part of it: rows naming other images are skipped
    and counted (as the challenge's groundtruth.json skips them), not an error; a word that is neither an
    index nor an image name still is, and so is a file none of whose rows names an image of the folder."""
    names = ["000001.png", "000002.png"]
    p = _rows(tmp_path, "frame,x,y,w,h\n000001.png,1,2,3,4\n000007.png,1,2,3,4\n000008.png,1,2,3,4\n")
    labels = read_box_labels(p, names)
    assert sorted(labels) == [0] and labels.not_in_folder == 2
    with pytest.raises(LabelFileError, match="frame 'nope' is not a frame index or a file name of the folder"):
        read_box_labels(_rows(tmp_path, "frame,x,y,w,h\nnope,1,2,3,4\n"), names)
    with pytest.raises(LabelFileError, match="none of its 1 rows names an image of this folder"):
        read_box_labels(_rows(tmp_path, "frame,x,y,w,h\n000009.png,1,2,3,4\n"), names)
