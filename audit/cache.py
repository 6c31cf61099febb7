"""On-disk cache of audit verdicts, keyed like the render cache (``codegen.cache_key``).

A verdict is a function of the printed item (and of the items it is judged with), the spec
of the derivation, the sources of the derivation, the audit and the runtime they call
(:data:`SOURCE_PACKAGES`, hashed whole: nothing is listed by hand), the printed data and the
versions of the libraries doing the algebra and the arithmetic.  :func:`inputs_key` hashes all
of them except the items; :func:`item_key` adds the item and its dependencies.  Entries live
in ``audit/<inputs_key>.pickle`` in the user cache directory
(:func:`pdlsym.solution.cache_dir`), one file per set of inputs, rewritten atomically; an
unreadable or unwritable cache only costs the run its speed.
"""

from __future__ import annotations

import functools
import hashlib
import importlib
import importlib.metadata
import os
import pickle
import tempfile
from collections.abc import Iterable, Mapping
from dataclasses import fields
from pathlib import Path
from typing import Any

import sympy as sp
from pdlsym_derivation.paper import PrintedItem

#: packages whose sources (``*.py`` and data files, recursively) determine a verdict: the
#: audit itself, the derivation it reads the derived forms from, and the runtime whose
#: constants, tolerances and relaxation times the number checks use
SOURCE_PACKAGES = ("pdlsym_audit", "pdlsym_derivation", "pdlsym")
#: file types hashed in those packages
SOURCE_SUFFIXES = (".py", ".toml", ".jinja", ".json")
#: libraries whose versions are part of the key
LIBRARIES = ("sympy", "mpmath", "numpy", "scipy", "pymittagleffler")
#: bump to invalidate every entry when the entry format changes
FORMAT = "1"


def cache_dir() -> Path:
    """``audit/`` in the user cache directory (``$PDLSYM_CACHE_DIR``, else the XDG cache)."""
    from pdlsym.solution import cache_dir as user_cache

    return user_cache() / "audit"


def _version(name: str) -> str:
    try:
        return importlib.metadata.version(name)
    except importlib.metadata.PackageNotFoundError:
        return "absent"


def package_dirs(packages: Iterable[str] = SOURCE_PACKAGES) -> list[Path]:
    """The directories of ``packages`` (imported to find them)."""
    out = []
    for name in packages:
        module = importlib.import_module(name)
        out.append(Path(module.__file__).resolve().parent)  # type: ignore[arg-type]
    return out


def sources_digest(dirs: Iterable[Path]) -> str:
    """sha256 over the relative paths and bytes of every source file under ``dirs``."""
    h = hashlib.sha256()
    for root in dirs:
        h.update(root.name.encode() + b"\0")
        files = sorted(
            p
            for p in root.rglob("*")
            if p.suffix in SOURCE_SUFFIXES and p.is_file() and "__pycache__" not in p.parts
        )
        for path in files:
            h.update(path.relative_to(root).as_posix().encode() + b"\0")
            h.update(path.read_bytes())
            h.update(b"\0")
    return h.hexdigest()


@functools.lru_cache(maxsize=1)
def _default_sources_digest() -> str:
    return sources_digest(package_dirs())


def inputs_key(spec: Any, *, sources: str | None = None) -> str:
    """sha256 of everything but the items: spec, sources, library versions, entry format."""
    h = hashlib.sha256()
    for part in (
        FORMAT,
        spec.to_toml(),
        _default_sources_digest() if sources is None else sources,
        *(f"{lib}=={_version(lib)}" for lib in LIBRARIES),
        f"sympy.__version__={sp.__version__}",
    ):
        h.update(part.encode() + b"\0")
    return h.hexdigest()


def _field_text(value: Any) -> str:
    if isinstance(value, sp.Basic):
        return sp.srepr(value)  # structure and assumptions, independent of the hash seed
    if isinstance(value, Mapping):
        return repr(sorted((str(k), _field_text(v)) for k, v in value.items()))
    return repr(value)


def item_text(item: PrintedItem | None) -> str:
    """Every field of ``item`` (including the raw TOML table) as deterministic text."""
    if item is None:
        return "None"
    return repr([(f.name, _field_text(getattr(item, f.name))) for f in fields(item)])


def item_key(inputs: str, item: PrintedItem, deps: Iterable[PrintedItem | None]) -> str:
    """sha256 keying one verdict: the inputs, the item and the items it is judged with."""
    h = hashlib.sha256(inputs.encode() + b"\0")
    for it in (item, *deps):
        h.update(item_text(it).encode() + b"\0")
    return h.hexdigest()


def load(inputs: str) -> dict[str, Any]:
    """The cached verdicts of ``inputs`` ({item key: AuditResult}); {} when there are none."""
    path = cache_dir() / f"{inputs}.pickle"
    try:
        with open(path, "rb") as fh:
            entries = pickle.load(fh)
    except Exception:  # noqa: BLE001 - missing, truncated or from another version: recompute
        return {}
    return entries if isinstance(entries, dict) else {}


def store(inputs: str, entries: Mapping[str, Any]) -> None:
    """Write the verdicts of ``inputs`` atomically (temporary file, then rename)."""
    path = cache_dir() / f"{inputs}.pickle"
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
        try:
            with os.fdopen(fd, "wb") as fh:
                pickle.dump(dict(entries), fh, protocol=pickle.HIGHEST_PROTOCOL)
            os.replace(tmp, path)
        except BaseException:
            Path(tmp).unlink(missing_ok=True)
            raise
    except OSError:  # an unwritable cache only costs the next run its speed
        pass
