"""detector.sim.video_link: an encounter through one real H.264 stream (libx264 through PyAV)."""

import cv2
import numpy as np
import pytest

pytest.importorskip("av", reason="PyAV (extra 'video') is not installed")

from detector.sim.video_link import H264Link, check_h264_kbps, h264_frames  # noqa: E402


def _clip(n: int, shape=(240, 320), seed=0) -> list[np.ndarray]:
    """A textured scene panning 1 px a frame, with fresh sensor noise in each frame (what makes a real
    stream spend its bits)."""
    rng = np.random.default_rng(seed)
    h, w = shape
    scene = cv2.GaussianBlur(rng.normal(110, 35, (h, w + n)).astype(np.float32), (0, 0), 1.2)
    return [np.clip(scene[:, i:i + w] + rng.normal(0, 3, (h, w)), 0, 255).astype(np.uint8) for i in range(n)]


def test_every_frame_comes_back_in_order_lossy_at_about_the_rate_asked():
    frames = _clip(60)
    out = list(h264_frames(((f, i) for i, f in enumerate(frames)), fps=15, kbps=300))
    assert [i for _, i in out] == list(range(60))
    assert all(g.shape == f.shape and g.dtype == np.uint8 for (g, _), f in zip(out, frames, strict=True))
    psnr = [cv2.PSNR(f, g) for (g, _), f in zip(out, frames, strict=True)]
    assert 25 < np.median(psnr) < 50, psnr  # a lossy stream, not a copy, not garbage
    link = H264Link(frames[0].shape, 15, 300)
    for f in frames:
        assert len(link.send(f)) == 1  # live settings: one frame in, the same frame out
    assert link.close() == []
    assert 0.6 * 300 < link.kbps(15) < 1.25 * 300  # the encoder's rate control holds the target


def test_a_thinner_stream_loses_more_and_the_same_stream_decodes_the_same():
    frames = _clip(30, seed=1)
    thin, thick = (list(h264_frames(((f, 0) for f in frames), 15, k)) for k in (100, 1500))
    err = [np.median([cv2.PSNR(f, g) for (g, _), f in zip(o, frames, strict=True)]) for o in (thin, thick)]
    assert err[0] + 3 < err[1], err
    again = list(h264_frames(((f, 0) for f in frames), 15, 100))
    assert all(np.array_equal(a, b) for (a, _), (b, _) in zip(thin, again, strict=True))


def test_odd_sizes_come_back_at_their_size_and_bad_input_is_refused():
    frames = _clip(5, shape=(121, 161))
    out = list(h264_frames(((f, 0) for f in frames), 15, 200))
    assert [g.shape for g, _ in out] == [(121, 161)] * 5
    with pytest.raises(ValueError, match=r"bit rate must be in \[50, 100000\] kbit/s, not 10"):
        check_h264_kbps(10)
    with pytest.raises(ValueError, match=r"bit rate"):
        next(h264_frames(iter([(frames[0], 0)]), 15, 0))
    link = H264Link((121, 161), 15, 200)
    with pytest.raises(ValueError, match=r"expected a \(121, 161\) uint8 frame"):
        link.send(np.zeros((120, 160), np.uint8))
    with pytest.raises(ValueError, match=r"frame rate must be > 0"):
        H264Link((121, 161), 0, 200)


def test_without_pyav_the_evaluation_refuses_h264_naming_the_package(tmp_path, monkeypatch, capsys):
    import sys

    from detector.cli import main
    from detector.sim.video_link import require_av

    monkeypatch.setitem(sys.modules, "av", None)  # what `import av` meets where the extra is not installed
    with pytest.raises(ImportError, match=r"PyAV, the 'av' package: pip install 'below-horizon-saa\[video\]'"):
        require_av()
    suite = tmp_path / "suite.yaml"
    suite.write_text("encounters:\n  T1:\n    encounter: {kind: head-on}\n")
    assert main(["evaluate", "--suite", str(suite), "--max-frames", "2", "--methods", "framediff",
                 "--h264-kbps", "500", "--out", str(tmp_path / "rep")]) == 2  # fmt: skip
    err = capsys.readouterr().err
    assert "--h264-kbps: 500 is not allowed" in err and "'av' package" in err, err
