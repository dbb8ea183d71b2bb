"""The camera's own motion between two frames, measured from the background in the images themselves.

The companion stabilises its tracker with the autopilot's attitude. When attitude stops arriving (a link
drop, an autopilot reboot) the airframe goes on turning: a degree of yaw is 56 px at 3200 px focal
length, and a target that moves more than its 10 px region between frames loses its track. The background
moves with the camera, so its motion between frames, measured here, stands in for the attitude's until
attitude is back.

The measurement: corners of the previous frame (at a quarter of the resolution) followed into this frame by
pyramidal Lucas-Kanade optical flow, kept where the flow back lands within half a pixel of where it
started, and a similarity transform (rotation, scale, translation) fitted to them by RANSAC. Aircraft,
vehicles and other things moving on their own are the outliers. A frame without enough texture (sky, fog,
a lens cap), or whose best fit explains too few corners, gives no measurement rather than a wrong one.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import cv2
import numpy as np

__all__ = ["BackgroundMotion", "apply_affine", "compose_affine", "invert_affine"]

# Corners per frame and the fewest a fit must explain. A textured ground gives hundreds of corners at a
# quarter resolution; 20 agreeing ones leave the fit's error well under a full-resolution pixel.
MAX_CORNERS = 150
MIN_INLIERS = 20
MIN_INLIER_SHARE = 0.5  # of the corners followed both ways: fewer means the fit found no dominant motion
# Between two processed frames a camera turns a few degrees at most and does not zoom: a fit outside
# these is a wrong one (repeated texture, a flash).
MAX_ROTATION_DEG = 5.0
MAX_SCALE_CHANGE = 0.03
# Reduced pixels kept clear of an ignored region: the flow's 15 px window's half and the corner's 5 px block's.
IGNORE_MARGIN = 10


def apply_affine(m: np.ndarray, x: float, y: float) -> tuple[float, float]:
    """The point (x, y) moved by the 2x3 affine transform ``m``."""
    return (float(m[0, 0] * x + m[0, 1] * y + m[0, 2]), float(m[1, 0] * x + m[1, 1] * y + m[1, 2]))


def invert_affine(m: np.ndarray) -> np.ndarray:
    """The inverse of a 2x3 affine transform."""
    return cv2.invertAffineTransform(np.asarray(m, dtype=np.float64))


def compose_affine(outer: np.ndarray, inner: np.ndarray) -> np.ndarray:
    """``outer`` after ``inner``, as a 2x3 affine transform."""
    a = np.vstack([outer, (0.0, 0.0, 1.0)]) @ np.vstack([inner, (0.0, 0.0, 1.0)])
    return a[:2]


class BackgroundMotion:
    """Feed it every processed frame; ask for the motion since the previous one when it is needed.

    contract: :meth:`update` with a (H, W) uint8 frame (or (H, W, 3) BGR) keeps the frame for the
    next call and, with ``measure``, returns the 2x3 affine transform that takes a background pixel of the
    previous frame (full-resolution pixels, (0, 0) the centre of the top-left pixel) to where it is in this
    one, or None: no previous frame, a frame of another size, or no reliable measurement.
    ``last_inliers`` is the number of corners the last fit explained (0 without one).
    ``ignore_regions``: (x, y, width, height) of the frame's pixels that hold fixed parts of the view
    (``detector.ignore_regions``: a wheel, burnt-in overlay text): no corner is taken in them or within
    :data:`IGNORE_MARGIN` reduced pixels of them (a corner there is followed with the part's pixels in its
    window). Fixed parts move with the camera, so where they hold most of the corners the fit explains them
    with no motion at all, a wrong measurement that passes every check.
    """

    def __init__(self, scale: int = 4, ignore_regions: Sequence[Sequence[int]] = ()) -> None:
        if scale < 1:
            raise ValueError(f"scale must be >= 1, got {scale}")
        self.scale = scale
        self.ignore_regions = tuple(tuple(int(v) for v in r) for r in ignore_regions)
        self._corner_mask: tuple[tuple[int, int], np.ndarray] | None = None  # (shape, mask) last built
        self._prev: np.ndarray | None = None  # the previous frame, reduced
        self._prev_full: np.ndarray | None = None  # or as it came, when it was not measured
        self.last_inliers = 0

    def reset(self) -> None:
        """Forget the previous frame (a new source, or a gap the motion cannot be followed across)."""
        self._prev = self._prev_full = None

    def _reduce(self, image: np.ndarray) -> np.ndarray:
        if image.ndim == 3:
            image = cv2.cvtColor(image, cv2.COLOR_BGR2GRAY)
        if image.dtype != np.uint8:
            raise ValueError(f"frames must be uint8, got {image.dtype}")
        s = self.scale
        h, w = image.shape
        if s == 1:
            return np.ascontiguousarray(image)
        return cv2.resize(image[: h - h % s, : w - w % s], (w // s, h // s), interpolation=cv2.INTER_AREA)

    def update(self, image: np.ndarray, measure: bool = True) -> np.ndarray | None:
        """Keep this frame; with ``measure``, the motion from the previous frame to this one (see above).

        A frame not measured is kept as it is (no copy: sources hand out a new array per frame) and reduced
        only if the next one is measured, so following attitude costs nothing per frame."""
        self.last_inliers = 0
        if not measure:
            self._prev, self._prev_full = None, image
            return None
        prev = self._prev
        if prev is None and self._prev_full is not None:
            prev = self._reduce(self._prev_full)
        small = self._reduce(image)
        self._prev, self._prev_full = small, None
        if prev is None or prev.shape != small.shape:
            return None
        m = self._fit(prev, small)
        if m is None:
            return None
        # From the reduced frame's pixels to the full frame's: x_full = s * x_small + c, c the offset of a
        # block's centre from its first pixel's.
        s = float(self.scale)
        c = (s - 1.0) / 2.0
        a = m[:, :2]
        t = s * m[:, 2] + c - a @ np.array([c, c])
        return np.hstack([a, t[:, None]])

    def corner_mask(self, shape: tuple[int, int]) -> np.ndarray | None:
        """Where corners may be taken in a reduced frame of ``shape`` (uint8, 255 = allowed), None: anywhere."""
        if not self.ignore_regions:
            return None
        if self._corner_mask is None or self._corner_mask[0] != shape:
            mask = np.full(shape, 255, np.uint8)
            s, g = self.scale, IGNORE_MARGIN
            for x, y, w, h in self.ignore_regions:
                x0, y0 = max(x // s - g, 0), max(y // s - g, 0)
                mask[y0 : (y + h + s - 1) // s + g, x0 : (x + w + s - 1) // s + g] = 0
            self._corner_mask = (shape, mask)
        return self._corner_mask[1]

    def _fit(self, prev: np.ndarray, cur: np.ndarray) -> np.ndarray | None:
        pts = cv2.goodFeaturesToTrack(prev, MAX_CORNERS, 0.01, 6, mask=self.corner_mask(prev.shape), blockSize=5)
        if pts is None or len(pts) < MIN_INLIERS:
            return None
        lk = {"winSize": (15, 15), "maxLevel": 3,
              "criteria": (cv2.TERM_CRITERIA_EPS | cv2.TERM_CRITERIA_COUNT, 30, 0.01)}  # fmt: skip
        nxt, st, _ = cv2.calcOpticalFlowPyrLK(prev, cur, pts, None, **lk)
        back, st_back, _ = cv2.calcOpticalFlowPyrLK(cur, prev, nxt, None, **lk)
        ok = (st.ravel() == 1) & (st_back.ravel() == 1) & (np.linalg.norm((back - pts).reshape(-1, 2), axis=1) < 0.5)
        if int(ok.sum()) < MIN_INLIERS:
            return None
        src, dst = pts[ok].reshape(-1, 2), nxt[ok].reshape(-1, 2)
        m, inliers = cv2.estimateAffinePartial2D(src, dst, method=cv2.RANSAC, ransacReprojThreshold=0.5,
                                                 maxIters=500, confidence=0.995, refineIters=10)  # fmt: skip
        if m is None or inliers is None:
            return None
        n = int(inliers.sum())
        if n < MIN_INLIERS or n < MIN_INLIER_SHARE * len(src):
            return None
        scale = math.hypot(m[0, 0], m[1, 0])
        if abs(scale - 1.0) > MAX_SCALE_CHANGE or abs(math.degrees(math.atan2(m[1, 0], m[0, 0]))) > MAX_ROTATION_DEG:
            return None
        self.last_inliers = n
        return m
