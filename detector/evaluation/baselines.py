"""The baselines the paper compares against, producing candidates for the same tracker and metrics.

- :class:`FrameDifferencing`: consecutive frames registered to remove own-ship motion (a ground-plane
  homography from ORB features and RANSAC), absolute difference, morphological opening to remove
  registration edges and noise, a threshold at k robust standard deviations, connected components.
  Appearance plays no part: a stationary aircraft (no motion against the background) leaves no
  difference, and a moving car does; these are the failures the paper's appearance approach fixes.
- :class:`CloseMinusOpen`: the morphological small-target filter of the above-horizon literature
  (close minus open with a small structuring element, responding to dark and bright blobs smaller than
  it), thresholded the same way.

Both keep the strongest ``max_candidates`` per frame, like the detector.
"""

from __future__ import annotations

import cv2
import numpy as np

from detector.candidates import Candidate, candidates_from_mask

__all__ = ["FrameDifferencing", "CloseMinusOpen", "register_homography"]


def _robust_sigma(x: np.ndarray) -> float:
    med = float(np.median(x))
    return 1.4826 * float(np.median(np.abs(x - med))) + 1e-6


def _candidates(score: np.ndarray, k: float, min_abs: float, min_pixels: int, max_candidates: int) -> list[Candidate]:
    sub = score[::4, ::4]
    thr = max(float(np.median(sub)) + k * _robust_sigma(sub), min_abs)
    mask = score > thr
    # Peak "probability" is the score relative to the threshold, so candidates order by strength.
    strength = np.clip(score / (2 * thr), 0, 1).astype(np.float32)
    return candidates_from_mask(mask, strength, min_pixels=min_pixels, max_candidates=max_candidates)


def register_homography(prev: np.ndarray, curr: np.ndarray, orb: cv2.ORB | None = None) -> np.ndarray | None:
    """The homography mapping ``prev`` onto ``curr`` (ORB features, RANSAC), or None when it fails."""
    orb = orb or cv2.ORB_create(nfeatures=1500, fastThreshold=10)
    k1, d1 = orb.detectAndCompute(prev, None)
    k2, d2 = orb.detectAndCompute(curr, None)
    if d1 is None or d2 is None or len(k1) < 12 or len(k2) < 12:
        return None
    matcher = cv2.BFMatcher(cv2.NORM_HAMMING, crossCheck=True)
    matches = matcher.match(d1, d2)
    if len(matches) < 12:
        return None
    src = np.float32([k1[m.queryIdx].pt for m in matches])
    dst = np.float32([k2[m.trainIdx].pt for m in matches])
    h, inliers = cv2.findHomography(src, dst, cv2.RANSAC, 2.0)
    if h is None or inliers is None or int(inliers.sum()) < 10:
        return None
    return h


class FrameDifferencing:
    """Registered frame differencing with morphological filtering (the prior state of the art)."""

    name = "framediff"

    def __init__(self, k_sigma: float = 8.0, min_abs: float = 12.0, min_pixels: int = 2, max_candidates: int = 64):
        self.k_sigma = k_sigma
        self.min_abs = min_abs
        self.min_pixels = min_pixels
        self.max_candidates = max_candidates
        self._orb = cv2.ORB_create(nfeatures=1500, fastThreshold=10)
        self._kernel = cv2.getStructuringElement(cv2.MORPH_ELLIPSE, (3, 3))
        self.reset()

    def reset(self) -> None:
        """Forget the previous frame (a new encounter starts)."""
        self._prev: np.ndarray | None = None
        self.registration_failures = 0

    def __call__(self, frame: np.ndarray) -> list[Candidate]:
        """Candidates where the frame differs from the registered previous frame."""
        prev, self._prev = self._prev, frame
        if prev is None:
            return []
        h = register_homography(prev, frame, self._orb)
        if h is None:
            self.registration_failures += 1
            h = np.eye(3)
        hh, ww = frame.shape
        warped = cv2.warpPerspective(prev, h, (ww, hh), flags=cv2.INTER_LINEAR, borderMode=cv2.BORDER_REPLICATE)
        valid = cv2.warpPerspective(np.full_like(prev, 255), h, (ww, hh), flags=cv2.INTER_NEAREST) > 0
        valid = cv2.erode(valid.astype(np.uint8), np.ones((5, 5), np.uint8)) > 0
        diff = cv2.absdiff(frame, warped)
        diff = cv2.morphologyEx(diff, cv2.MORPH_OPEN, self._kernel).astype(np.float32)
        diff[~valid] = 0
        return _candidates(diff, self.k_sigma, self.min_abs, self.min_pixels, self.max_candidates)


class CloseMinusOpen:
    """Close-minus-open morphological small-target filter (single frame, dark and bright targets)."""

    name = "cmo"

    def __init__(self, size: int = 5, k_sigma: float = 10.0, min_abs: float = 15.0, min_pixels: int = 2,
                 max_candidates: int = 64):  # fmt: skip
        self.kernel = cv2.getStructuringElement(cv2.MORPH_RECT, (size, size))
        self.k_sigma = k_sigma
        self.min_abs = min_abs
        self.min_pixels = min_pixels
        self.max_candidates = max_candidates

    def reset(self) -> None:
        """Nothing to forget: the filter works frame by frame."""

    def __call__(self, frame: np.ndarray) -> list[Candidate]:
        """Candidates where CMO responds strongly."""
        cmo = cv2.subtract(
            cv2.morphologyEx(frame, cv2.MORPH_CLOSE, self.kernel), cv2.morphologyEx(frame, cv2.MORPH_OPEN, self.kernel)
        ).astype(np.float32)
        return _candidates(cmo, self.k_sigma, self.min_abs, self.min_pixels, self.max_candidates)
