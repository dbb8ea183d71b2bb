"""Scoring against box labels as the AOT challenge does (detector.evaluation.aot); ``companion footage
--labels`` is tested in tests/test_footage.py."""

from __future__ import annotations

import re

import pytest

from detector.evaluation.aot import LabelFileError, eiou, read_box_labels, score_reports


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
    b in 0-39 with nothing reported. Track 7 matches a from frame 10 on: detected at its 15th match, frame
    24. A report on an empty frame (60) is false; so is one far from every label."""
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
    assert enc[("a", 0)].detected_frame == 24 and enc[("a", 0)].track_id == 7 and enc[("a", 0)].matched_frames == 30
    assert enc[("a", 50)].detected_frame is None and not enc[("a", 50)].scored_as_challenge
    assert enc[("b", 0)].detected_frame is None and enc[("b", 0)].scored_as_challenge
    assert sc.false_track_ids == {9, 11} and sc.false_reports == 2
    assert sc.false_alarms_per_hour == pytest.approx(2 / (61 / 15.0 / 3600.0))
    assert sc.detection_rate == pytest.approx(1 / 3)


def test_an_image_folders_labels_name_its_files(tmp_path):
    labels = read_box_labels(_rows(tmp_path, "b.png,1,2,3,4\n"), names=["a.png", "b.png"])
    assert labels == {1: [((1.0, 2.0, 3.0, 4.0), "1")]}


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("0,1,2,3\n", ":1: expected frame,x,y,w,h[,object], got 4 fields"),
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

