"""Render the derivation into NumPy modules under ``generated/`` (SymForce-style pipeline).

derive(spec) -> context of plain strings (printer + CSE) -> Jinja2 templates -> ruff format
-> files.  Templates never see a SymPy object.  What a module contains is its family's
business: the spec's ``outer`` selects a registered family (:mod:`.families`: the rigid wall,
:mod:`.rigidgen`; the ligament on bone, :mod:`.bonegen`), whose ``build`` yields a complete
:class:`.printing.PrintSpec` (template and context); this module adds the header and the
inputs hash, renders, formats, caches and writes, the same for every family.  Output is
byte-stable and reads as a diff:

* the spec-independent numerics (the matrix exponential and the propagation of the unit
  fields) are not template text but the sources of :mod:`.emitted`, linted and type-checked,
  whose text the templates include verbatim (context key ``numerics``);
* every logical block (boundary constants gamma_k, each order's constants q_k, each W_k, each
  S_k, ...) has its own CSE counter and prefix, so a model edit in one block leaves the
  temporaries of the others alone; blocks used twice (gamma_k, W_1/S_1) are private helper
  functions emitted once;
* the output goes through the pinned ruff formatter (``RUFF_VERSION``, line length 100), with
  long right-hand sides parenthesised so that ruff can break them at operators.  Without that
  ruff the text is left unformatted, deterministically, and the header says so;
* the header carries no timestamp but ``inputs-sha256``: a hash of what determines the output
  (spec, template sources, rendered context, SymPy version, formatter).  The render cache (the user
  cache directory, :func:`render_cache_dir`) is keyed by a wider hash that includes the
  derivation sources.

Files are rendered in memory first and written atomically, only when their content changes.
"""

from __future__ import annotations

import contextlib
import functools
import hashlib
import json
import os
import subprocess
import sys
import tempfile
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import jinja2
import sympy as sp

from .families import family
from .printing import dicts_not_sympified, die_with_parent
from .rendercache import (
    DEFAULT_OUT,
    INIT_TEMPLATES,
    LINE_LENGTH,
    MARK,
    MODEL_TEMPLATES,
    NOT_INPUTS,
    RUFF_VERSION,
    GenerateError,
    cache_key,
    describe_format,
    formatter,
    generated_modules,
    init_entry,
    read_entry,
    render_cache_dir,
    source_generated,
    spec_entry,
    stale,
    write_entry,
)
from .rendercache import is_generated as _is_generated
from .spec import Spec, builtin_specs

__all__ = [  # the cache and comparison helpers are re-exported from .rendercache
    "DEFAULT_OUT",
    "GenerateError",
    "INIT_TEMPLATES",
    "LINE_LENGTH",
    "MARK",
    "MODEL_TEMPLATES",
    "NOT_INPUTS",
    "RUFF_VERSION",
    "cache_key",
    "format_line",
    "formatter",
    "generated_modules",
    "render_cache_dir",
    "source_generated",
    "stale",
]

HERE = Path(__file__).parent
TEMPLATES = HERE / "templates"


@functools.lru_cache(maxsize=1)
def environment() -> jinja2.Environment:
    return jinja2.Environment(
        loader=jinja2.FileSystemLoader(str(TEMPLATES)),
        undefined=jinja2.StrictUndefined,
        trim_blocks=True,
        lstrip_blocks=True,
        keep_trailing_newline=True,
        autoescape=False,
    )


def format_source(text: str) -> str:
    """``text`` formatted by the pinned ruff with a fixed configuration (no config files)."""
    res = subprocess.run(
        [sys.executable, "-m", "ruff", "format", "--isolated", "--no-cache"]
        + [f"--line-length={LINE_LENGTH}", "--target-version=py311", "-"],
        input=text,
        capture_output=True,
        text=True,
        check=False,
    )
    if res.returncode != 0:  # a template or printer bug: never write unparsable code
        raise RuntimeError(f"ruff format failed on generated code: {res.stderr.strip()}")
    return res.stdout


def format_line() -> str:
    """The header's statement of how the file was formatted, by this module's
    :func:`formatter` (which a test may replace)."""
    return describe_format(formatter())


def _template_sources(names) -> list[bytes]:
    return [n.encode() + b"\0" + (TEMPLATES / n).read_bytes() for n in names]


def header_context(spec: Spec, template: str) -> dict:
    """The context every module template's header reads: the spec, versions, template name."""
    return {
        "spec": spec,
        # one key per line (exploded by the trailing comma): a changed value is a one-line diff
        "spec_items": [(k, json.dumps(v)) for k, v in spec.as_dict().items()],
        "spec_line": " ".join(f"{k}={v}" for k, v in spec.as_dict().items()),
        "sympy_version": sp.__version__,
        "format_line": format_line(),
        "template": template,
    }


def output_hash(*, templates, context: dict) -> str:
    """sha256 of what determines a file: templates, rendered context, SymPy, formatter.

    The context holds the spec and every printed expression, so edits of the derivation that
    do not change the output (comments, refactoring) do not change the hash."""
    h = hashlib.sha256()
    for part in (sp.__version__, format_line(), *_template_sources(templates)):
        h.update(part if isinstance(part, bytes) else part.encode())
        h.update(b"\0")
    h.update(repr(sorted(context.items())).encode())
    return h.hexdigest()


def _finish(text: str) -> str:
    return format_source(text) if formatter() is not None else text


def render_spec(spec: Spec, use_cache: bool = True, jobs: int = 1) -> str:
    """The module text of ``spec`` (formatted; from the render cache when ``use_cache``).

    The spec's family (:func:`.families.family`) yields the print spec; the header keys and
    the inputs hash are added here.  ``jobs``: processes for the rewriting of its blocks
    (:func:`.printing.rewrite_all`); the text is the same for any number."""
    cached = spec_entry(spec)
    text = read_entry(cached) if use_cache else None  # verified against its recorded hash
    if text is not None:
        return text
    with dicts_not_sympified():  # gcd_terms (simplify, cancel, together): printing.py
        printed = family(spec).build(spec, jobs)
    ctx = {**header_context(spec, printed.template), **printed.context}
    ctx["input_hash"] = output_hash(templates=printed.templates, context=ctx)
    text = _finish(environment().get_template(printed.template).render(**ctx))
    if use_cache:
        _cache_write(cached, text)
    return text


def render_init(names, use_cache: bool = True) -> str:
    """The package ``__init__.py`` listing the modules ``names`` (cached like the modules, so
    that ``generate --check`` can compare without rendering: :mod:`.rendercache`)."""
    cached = init_entry(names)
    text = read_entry(cached) if use_cache else None
    if text is not None:
        return text
    ctx = {
        "template": INIT_TEMPLATES[0],
        "sympy_version": sp.__version__,
        "format_line": format_line(),
        "names": sorted(set(names)),
    }
    ctx["input_hash"] = output_hash(templates=INIT_TEMPLATES, context=ctx)
    text = _finish(environment().get_template(INIT_TEMPLATES[0]).render(**ctx))
    if use_cache:
        _cache_write(cached, text)
    return text


def _render_one(args):
    spec, use_cache, jobs = args
    return spec.name + ".py", render_spec(spec, use_cache, jobs)


def render_all(
    specs: list[Spec] | None = None,
    *,
    use_cache: bool = True,
    jobs: int = 2,
    keep: tuple[str, ...] | list[str] = (),
) -> dict[str, str]:
    """{filename: text} for every spec and the package __init__, rendered in memory.

    ``keep``: names of modules already in the output directory that the __init__'s
    ``MODULES`` must list besides the rendered ones (regenerating one spec among others).
    """
    specs = specs if specs is not None else builtin_specs()
    names = [s.name for s in specs]
    if len(set(names)) != len(names):
        raise ValueError(f"spec names must be unique: {names}")
    if "__init__" in names:
        raise GenerateError("spec name '__init__' is reserved for the package file")
    if jobs > 1 and len(specs) > 1:
        with ProcessPoolExecutor(
            max_workers=jobs, initializer=die_with_parent, initargs=(os.getpid(),)
        ) as pool:
            files = dict(pool.map(_render_one, [(s, use_cache, 1) for s in specs]))
    else:  # one spec: its blocks share the workers instead
        files = dict(map(_render_one, [(s, use_cache, jobs) for s in specs]))
    files["__init__.py"] = render_init([*names, *keep], use_cache)
    return dict(sorted(files.items()))


def _cache_write(path: Path, text: str) -> None:
    write_entry(path, text)  # an unwritable cache only costs the next run its speed


def _atomic_write(path: Path, text: str) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "w", newline="\n") as fh:
            fh.write(text)
        os.chmod(tmp, 0o644)  # mkstemp creates 0600; generated files are ordinary sources
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


@contextlib.contextmanager
def _locked(out: Path):
    """An exclusive ``fcntl.flock`` on the output directory itself (no file is created, so
    the directory holds the modules and nothing else; no lock where fcntl is missing)."""
    try:
        import fcntl
    except ImportError:  # not POSIX: no concurrent-generate protection
        yield
        return
    fd = os.open(out, os.O_RDONLY)
    try:
        fcntl.flock(fd, fcntl.LOCK_EX)
        try:
            yield
        finally:
            fcntl.flock(fd, fcntl.LOCK_UN)
    finally:
        os.close(fd)


def write(files: dict[str, str], out: Path, *, prune: bool = True) -> list[str]:
    """Write changed files atomically; returns the changed names.

    Never overwrites a file that pdlsym did not generate (raises :class:`GenerateError` before
    writing anything).  With ``prune`` (a full regeneration) generated modules that no spec
    produces are removed; without it nothing is removed.

    The whole write holds an exclusive lock on the directory ``out``, and the package
    ``__init__.py`` (when ``files`` has one) is rendered from the directory's contents under
    it, after the modules are written: two generates of different specs into one directory,
    run at the same time, leave an ``__init__.py`` listing both."""
    out.mkdir(parents=True, exist_ok=True)
    with _locked(out):
        foreign = [n for n in files if (out / n).exists() and not _is_generated(out / n)]
        if foreign:
            raise GenerateError(
                f"{out / foreign[0]} exists and was not generated by pdlsym; refusing to "
                "overwrite it"
            )
        changed = []
        modules = {n: t for n, t in files.items() if n != "__init__.py"}
        for name, text in modules.items():
            target = out / name
            if not target.exists() or target.read_text() != text:
                _atomic_write(target, text)
                changed.append(name)
        if prune:
            for p in sorted(out.glob("*.py")):
                if p.name not in files and _is_generated(p):
                    p.unlink()
                    changed.append(p.name)
        if "__init__.py" in files:
            names = {Path(n).stem for n in modules} | set(generated_modules(out))
            text = files["__init__.py"] if prune else render_init(sorted(names))
            target = out / "__init__.py"
            if not target.exists() or target.read_text() != text:
                _atomic_write(target, text)
                changed.append("__init__.py")
    return changed
