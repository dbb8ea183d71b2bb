"""The camera's sensor: optics blur, vignetting, auto-exposure, photon/read noise, fixed-pattern noise,
8-bit Bayer capture and demosaic to grey.

Every per-pixel step is local (blur and demosaic reach a few pixels), and the random parts come from
per-pixel maps (fixed-pattern noise) and one standard-normal field per frame, so any window of the
frame can be re-processed on its own and gives the same pixels as the full frame away from its border.
The simulator uses that to draw aircraft into a small window only and to know exactly which pixels
they changed.
"""

from __future__ import annotations

import math

import cv2
import numpy as np

from detector.sim.params import CameraParams

__all__ = ["Sensor", "check_jpeg_quality", "jpeg_round_trip"]

# Relative response of the red, green and blue photosites to the grey scene (a typical CMOS behind an
# IR-cut filter in daylight); the demosaic's grey conversion weights them 0.299 / 0.587 / 0.114.
_CFA_RESPONSE = {"R": 0.78, "G": 1.0, "B": 0.62}


class Sensor:
    """Turns linear scene radiance (H, W) into an 8-bit grey frame the way the paper's camera would."""

    def __init__(self, cam: CameraParams):
        self.cam = cam
        h, w = cam.height_px, cam.width_px
        cx, cy = cam.principal_point
        yy, xx = np.mgrid[0:h, 0:w].astype(np.float32)
        r2 = ((xx - cx) ** 2 + (yy - cy) ** 2) / np.float32(cx**2 + cy**2)
        vig = np.float32(1.0) - np.float32(cam.vignetting) * r2 * (np.float32(1.3) - np.float32(0.3) * r2)
        rng = np.random.default_rng([cam.fpn_seed, w, h])
        prnu = np.float32(1.0) + np.float32(cam.prnu) * rng.standard_normal((h, w), dtype=np.float32)
        self.gain_map = (vig * prnu).astype(np.float32)
        self._meter = np.ascontiguousarray(vig[4::8, 4::8])  # the exposure meter sees the vignetting too
        col = rng.standard_normal(w, dtype=np.float32)[None, :] * np.float32(0.5 * cam.dsnu_dn)
        self.offset_map = (
            rng.standard_normal((h, w), dtype=np.float32) * np.float32(cam.dsnu_dn) + col
        ).astype(np.float32)
        if cam.bayer:  # BG pattern: row 0 = B G B G..., row 1 = G R G R...
            cfa = np.empty((h, w), np.float32)
            cfa[0::2, 0::2] = _CFA_RESPONSE["B"]
            cfa[0::2, 1::2] = _CFA_RESPONSE["G"]
            cfa[1::2, 0::2] = _CFA_RESPONSE["G"]
            cfa[1::2, 1::2] = _CFA_RESPONSE["R"]
            self.gain_map *= cfa
            self.response = (
                0.299 * _CFA_RESPONSE["R"] + 0.587 * _CFA_RESPONSE["G"] + 0.114 * _CFA_RESPONSE["B"]
            )
        else:
            self.response = 1.0
        self.ksize = 0 if cam.psf_sigma_px <= 0 else 2 * int(math.ceil(3.5 * cam.psf_sigma_px)) + 1
        self.reach = self.ksize // 2 + (2 if cam.bayer else 0)  # how far one scene pixel spreads
        self.gain: float | None = None

    def expose(self, scene: np.ndarray, dt_s: float) -> float:
        """Auto-exposure: gain that brings the scene mean to ``target_mean_dn``, with a first-order lag."""
        mean = float((scene[4::8, 4::8] * self._meter).mean()) * self.response
        want = self.cam.target_mean_dn / max(mean, 1e-6)
        if self.gain is None or self.cam.ae_time_constant_s <= 0:
            self.gain = want
        else:
            a = 1.0 - math.exp(-dt_s / self.cam.ae_time_constant_s)
            self.gain = math.exp(math.log(self.gain) + a * (math.log(want) - math.log(self.gain)))
        return self.gain

    def process(self, scene: np.ndarray, z: np.ndarray, gain: float, y0: int = 0, x0: int = 0) -> np.ndarray:
        """Scene radiance (a window at row y0, column x0; y0 and x0 even) -> uint8 grey.

        ``z`` is the frame's standard-normal noise field for the same window.
        """
        cam = self.cam
        h, w = scene.shape
        sl = np.s_[y0 : y0 + h, x0 : x0 + w]
        img = scene
        if self.ksize:
            img = cv2.GaussianBlur(
                scene, (self.ksize, self.ksize), cam.psf_sigma_px, borderType=cv2.BORDER_REFLECT
            )
        dn = img * (np.float32(gain) * self.gain_map[sl])
        # Auto-exposure acts on exposure time, so the shot noise in DN follows the signal: var = k * DN.
        var = np.maximum(dn, 0.0) * np.float32(cam.conversion_dn_per_e)
        var += np.float32(cam.read_noise_dn**2)
        dn += np.sqrt(var) * z + self.offset_map[sl]
        raw = np.clip(dn + np.float32(0.5), 0, 255).astype(np.uint8)  # 8-bit capture (round half up)
        if cam.bayer:
            return cv2.cvtColor(raw, cv2.COLOR_BayerBG2GRAY)
        return raw


def check_jpeg_quality(quality: int) -> None:
    """Raise ValueError unless ``quality`` is a JPEG quality (1-100)."""
    if not 1 <= quality <= 100:
        raise ValueError(f"JPEG quality must be in [1, 100], not {quality}")


def jpeg_round_trip(image: np.ndarray, quality: int) -> np.ndarray:
    """``image`` (uint8 grey) as a camera that sends it as JPEG at ``quality`` (1-100) delivers it: the
    codec's 8x8 block edges and ringing, decoded. Raises ValueError for a quality outside 1-100."""
    check_jpeg_quality(quality)
    ok, buf = cv2.imencode(".jpg", np.ascontiguousarray(image), [cv2.IMWRITE_JPEG_QUALITY, int(quality)])
    if not ok:
        raise ValueError(f"JPEG encoding of a {image.shape} {image.dtype} image failed")
    return cv2.imdecode(buf, cv2.IMREAD_UNCHANGED)
