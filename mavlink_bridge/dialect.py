"""The ``saa`` MAVLink dialect: ``saa.xml`` (includes common.xml) generated with mavgen at first use.

mavgen resolves ``<include>`` relative to the XML, so the XML is copied next to pymavlink's own
``common.xml``, ``standard.xml`` and ``minimal.xml`` in a cache folder and generated there; the result is
keyed by a hash of the XML and the pymavlink version, so an edit regenerates it. The cache lives in
``$SAA_MAVLINK_CACHE`` or ``$XDG_CACHE_HOME/below-horizon-saa/mavlink`` (``~/.cache/...``), never in
site-packages, which may be read-only.
"""

from __future__ import annotations

import contextlib
import hashlib
import importlib.util
import io
import os
import shutil
import tempfile
import threading
from pathlib import Path
from types import ModuleType

from mavlink_bridge.errors import DialectError

__all__ = [
    "DIALECT_NAME",
    "XML_PATH",
    "SAA_DETECTION_ID",
    "cache_dir",
    "definitions_dir",
    "load_dialect",
]

DIALECT_NAME = "saa"
XML_PATH = Path(__file__).with_name("saa.xml")
SAA_DETECTION_ID = 59800
_INCLUDES = ("common.xml", "standard.xml", "minimal.xml")
_lock = threading.Lock()
_loaded: dict[Path, ModuleType] = {}


def cache_dir() -> Path:
    """The writable folder generated dialects are cached in."""
    env = os.environ.get("SAA_MAVLINK_CACHE")
    if env:
        return Path(env)
    base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    return Path(base) / "below-horizon-saa" / "mavlink"


def _pymavlink_xml_dir() -> Path:
    import pymavlink.dialects.v20 as v20

    return Path(v20.__file__).parent


def _key(xml: Path) -> str:
    import pymavlink

    h = hashlib.sha256(xml.read_bytes())
    h.update(getattr(pymavlink, "__version__", "unknown").encode())
    return h.hexdigest()[:16]


def definitions_dir(xml: Path = XML_PATH) -> Path:
    """A folder ``<cache>/<hash>/v1.0`` holding the dialect XML and its includes, generated if missing.

    Point pymavlink tools at it with ``MDEF=<cache>/<hash>`` (they look in ``$MDEF/v1.0``).
    """
    return _generate(xml).parent


def _generate(xml: Path) -> Path:
    if not xml.is_file():
        raise DialectError(f"{xml}: dialect XML not found")
    target = cache_dir() / _key(xml) / "v1.0"
    py = target / f"{xml.stem}.py"
    if py.is_file():
        return py
    from pymavlink.generator import mavgen

    try:
        target.parent.mkdir(parents=True, exist_ok=True)
        tmp = Path(tempfile.mkdtemp(prefix=".gen-", dir=target.parent))
    except OSError as e:
        raise DialectError(f"{cache_dir()}: cannot create the dialect cache ({e.strerror})") from None
    try:
        src = _pymavlink_xml_dir()
        for name in _INCLUDES:
            shutil.copy(src / name, tmp / name)
        shutil.copy(xml, tmp / xml.name)
        opts = mavgen.Opts(str(tmp / py.name), wire_protocol="2.0", language="Python3", validate=True)
        out = io.StringIO()
        with contextlib.redirect_stdout(out), contextlib.redirect_stderr(out):
            ok = mavgen.mavgen(opts, [str(tmp / xml.name)])
        if not ok or not (tmp / py.name).is_file():
            raise DialectError(f"{xml}: mavgen failed: {out.getvalue().strip()[-400:]}")
        try:
            os.replace(tmp, target)
        except OSError:
            # Another process won the race; its result is the same file.
            if not py.is_file():
                raise
    except OSError as e:
        raise DialectError(f"{target}: cannot write the generated dialect ({e})") from None
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    return py


def load_dialect(xml: Path = XML_PATH) -> ModuleType:
    """The generated pymavlink module for ``xml`` (default: the ``saa`` dialect), generated at first use."""
    with _lock:
        py = _generate(Path(xml))
        if py in _loaded:
            return _loaded[py]
        spec = importlib.util.spec_from_file_location(f"_saa_dialect_{py.parent.parent.name}", py)
        if spec is None or spec.loader is None:
            raise DialectError(f"{py}: cannot import the generated dialect")
        mod = importlib.util.module_from_spec(spec)
        try:
            spec.loader.exec_module(mod)
        except Exception as e:  # a corrupt cache file: say where it is
            raise DialectError(f"{py}: cannot import the generated dialect ({e})") from None
        _loaded[py] = mod
        return mod
