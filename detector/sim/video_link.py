"""An H.264 video link: frames as a companion receives them from an IP camera's or a downlink's stream.

Real cameras rarely hand the companion raw pixels. An IP camera or a digital video link sends H.264 at a
fixed bit rate, and the encoder spends few bits on what it judges detail: a few-pixel aircraft in ground
clutter, and the clutter itself, which the quantiser turns into blocks and smears. `H264Link` reproduces
that with libx264 through PyAV (the optional ``video`` extra): a live-streaming encoder (``tune
zerolatency``: no B-frames, no lookahead, one frame in and one out), a bit-rate target with a VBV buffer
of half a second as a camera's rate control keeps it, and a keyframe every two seconds (the pulse in
quality a stream has at each one). Grey frames travel as the luma plane, chroma flat. The encoder runs
one thread: with threads, x264's rate control makes a slightly different stream on each run, and the
evaluation caches its records by the stream's settings (`stream_tag`).

`h264_frames` passes an encounter's (frame, truth) pairs through one link, in order: each frame is
predicted from the ones before it, as on the real link, so a link is one encounter's stream.
"""

from __future__ import annotations

from collections import deque
from collections.abc import Iterable, Iterator
from fractions import Fraction
from typing import Any, TypeVar

import numpy as np

__all__ = ["H264Link", "KBPS_RANGE", "check_h264_kbps", "h264_frames", "require_av", "stream_tag"]

KBPS_RANGE = (50, 100_000)  # kbit/s: a thin telemetry-radio video link to a near-lossless stream
PRESET = "veryfast"  # libx264's speed/quality trade; a camera's hardware encoder does no better per bit
KEYFRAME_S = 2.0  # an IP camera's usual keyframe interval
VBV_S = 0.5  # the rate control's buffer: bits a burst may borrow, in seconds of the target rate
T = TypeVar("T")


def check_h264_kbps(kbps: int) -> None:
    """Raise ValueError unless ``kbps`` is a bit rate `H264Link` takes."""
    lo, hi = KBPS_RANGE
    if not lo <= kbps <= hi:
        raise ValueError(f"the H.264 bit rate must be in [{lo}, {hi}] kbit/s, not {kbps}")


def stream_tag(kbps: int) -> str:
    """What an `H264Link` at ``kbps`` makes of a sequence depends on: the encoder's settings and the
    library's version (the evaluation's cache key, detector.evaluation.runner.h264_source)."""
    av = require_av()
    return f"h264-{int(kbps)}k-{PRESET}-k{KEYFRAME_S:g}s-vbv{VBV_S:g}s-t1-av{av.__version__}"


def require_av() -> Any:
    try:
        import av
    except ImportError:
        raise ImportError("H.264 needs PyAV, the 'av' package: pip install 'below-horizon-saa[video]'") from None
    return av


class H264Link:
    """One H.264 stream of grey frames of one size: `send` a frame, get the frames the decoder gives back
    (with this encoder's settings, the same frame at once); `close` flushes what is left."""

    def __init__(self, shape: tuple[int, int], fps: float, kbps: int):
        check_h264_kbps(kbps)
        if fps <= 0:
            raise ValueError(f"the frame rate must be > 0, not {fps}")
        self._av = av = require_av()
        self.shape = (int(shape[0]), int(shape[1]))
        h, w = self.shape
        self._coded = ch, cw = h + h % 2, w + w % 2  # 4:2:0 wants even sizes: an odd edge is repeated, then cut off
        self._yuv = np.full((ch * 3 // 2, cw), 128, np.uint8)  # luma rows, then flat chroma; reused per frame
        rate = Fraction(fps).limit_denominator(1001)
        enc = av.CodecContext.create("libx264", "w")
        enc.width, enc.height = cw, ch
        enc.pix_fmt = "yuv420p"
        enc.time_base, enc.framerate = 1 / rate, rate
        enc.bit_rate = int(kbps) * 1000
        enc.gop_size = max(1, round(KEYFRAME_S * fps))
        enc.options = {"tune": "zerolatency", "preset": PRESET, "maxrate": f"{int(kbps)}k",
                       "bufsize": f"{max(1, round(kbps * VBV_S))}k", "threads": "1"}  # fmt: skip
        self._enc, self._dec = enc, av.CodecContext.create("h264", "r")
        self.bytes_sent = 0
        self.frames_sent = 0

    def _decode(self, packets: Iterable[Any]) -> list[np.ndarray]:
        h, w = self.shape
        out = []
        for packet in packets:
            self.bytes_sent += 0 if packet is None else packet.size
            for frame in self._dec.decode(packet):  # None drains the decoder
                out.append(np.ascontiguousarray(frame.to_ndarray()[:h, :w]))  # yuv420p: luma rows first
        return out

    def send(self, image: np.ndarray) -> list[np.ndarray]:
        """Encode ``image`` (uint8, this link's shape) and return the decoded frames that came out."""
        if image.dtype != np.uint8 or image.shape != self.shape:
            raise ValueError(f"H264Link: expected a {self.shape} uint8 frame, got {image.shape} {image.dtype}")
        (h, w), (ch, cw), yuv = self.shape, self._coded, self._yuv
        yuv[:h, :w] = image
        if cw > w:
            yuv[:h, w] = image[:, -1]
        if ch > h:
            yuv[h, :cw] = yuv[h - 1, :cw]
        frame = self._av.VideoFrame.from_ndarray(yuv, format="yuv420p")  # copies: the buffer can be reused
        frame.pts = self.frames_sent
        self.frames_sent += 1
        return self._decode(self._enc.encode(frame))

    def close(self) -> list[np.ndarray]:
        """Flush the encoder and the decoder; the frames still inside them."""
        out = self._decode(self._enc.encode(None))
        out += self._decode([None])
        return out

    def kbps(self, fps: float) -> float:
        """The bit rate the stream actually used so far, at ``fps``."""
        return self.bytes_sent * 8 * fps / max(1, self.frames_sent) / 1000


def h264_frames(pairs: Iterable[tuple[np.ndarray, T]], fps: float, kbps: int,
                ) -> Iterator[tuple[np.ndarray, T]]:  # fmt: skip
    """``pairs`` of (frame, anything) with each frame replaced by its decoded copy after one `H264Link`
    (created at the first frame's size), in order, none lost or reordered."""
    link: H264Link | None = None
    waiting: deque[T] = deque()
    for frame, tag in pairs:
        if link is None:
            link = H264Link(frame.shape[:2], fps, kbps)
        waiting.append(tag)
        for decoded in link.send(frame):
            yield decoded, waiting.popleft()
    if link is not None:
        for decoded in link.close():
            yield decoded, waiting.popleft()
    if waiting:
        raise RuntimeError(f"H.264 link lost {len(waiting)} frame(s) of {link.frames_sent if link else 0}")
