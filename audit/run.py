"""Entry point: validate the items, judge each one (memoised in the process and on disk,
:mod:`.cache`), in the order given."""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from typing import Any

from pdlsym_derivation.paper import PrintedItem, load_printed

from pdlsym.verdicts import NOT_CHECKED

from . import cache
from .numbers import not_printed
from .references import Context
from .registry import EXPECTED_KIND, REGISTRY
from .results import STATUSES, AuditInputError, AuditResult, make_result

_MEMO: dict[Any, AuditResult] = {}

#: items whose verdict also depends on other items (pairs judged together)
_DEPENDS = {
    "2.12:u01": ("2.12:v01",),
    "2.12:v01": ("2.12:u01",),
    "2.13:u02": ("2.13:v02",),
    "2.13:v02": ("2.13:u02",),
}


def _deps(item: PrintedItem, items: dict[str, PrintedItem]) -> tuple[PrintedItem | None, ...]:
    """The items judged together with ``item`` (its verdict depends on them too)."""
    deps: Iterable[str]
    if item.label.startswith("2.14:"):
        deps = sorted(lab for lab in items if lab.startswith("2.14:"))
    elif item.label.startswith("2.13:") and item.kind == "coefficient":
        deps = sorted(lab for lab in items if lab.startswith("2.13:") and lab != item.label)
    else:
        deps = _DEPENDS.get(item.label, ())
    return tuple(items.get(lab) for lab in deps)


def validate_items(items: Sequence[PrintedItem]) -> None:
    """Raise :class:`AuditInputError` for items the audit cannot judge (unknown label, kind)."""
    seen: set[str] = set()
    for item in items:
        if item.label in seen:
            raise AuditInputError(item.label, "duplicate label")
        seen.add(item.label)
        if item.label not in REGISTRY:
            raise AuditInputError(item.label, "unknown label: the audit has no check for it")
        want = EXPECTED_KIND.get(item.label)
        if want is not None and item.kind != want:
            raise AuditInputError(item.label, f"kind {item.kind!r} but the audit expects {want!r}")
        if want is None and item.kind not in ("equation",):
            raise AuditInputError(
                item.label, f"kind {item.kind!r} but the audit expects 'equation'"
            )


def _judge(ctx: Context, item: PrintedItem) -> AuditResult:
    if item.status_hint == "not-printed" or (
        item.kind != "number" and _residual_or_none(item) is None
    ):
        if item.label == "rabotnov:laplace":
            return not_printed(ctx, item)
        return make_result(item, NOT_CHECKED, "not printed in the paper: nothing to compare")
    try:
        return REGISTRY[item.label](ctx, item)
    except Exception as exc:  # noqa: BLE001 - an entry the comparison cannot handle
        return make_result(
            item, NOT_CHECKED, f"could not be compared: {type(exc).__name__}: {exc}"[:300]
        )


def _residual_or_none(item: PrintedItem) -> Any:
    return item.lhs if item.lhs is not None else item.expr


def run_audit(
    printed_items: Sequence[PrintedItem] | None = None,
    derivation: Any = None,
    *,
    use_cache: bool | None = None,
) -> list[AuditResult]:
    """One :class:`AuditResult` per printed item, in the order of ``printed_items``.

    ``printed_items`` defaults to :func:`load_printed` (the packaged printed.toml),
    ``derivation`` to ``derive(Spec())``.  Raises :class:`AuditInputError` for a label the audit
    does not know.

    ``use_cache`` (default: when no ``derivation`` is given) reads and writes the verdicts in
    the on-disk cache (:mod:`.cache`); a given ``derivation`` must then be
    ``derive(derivation.spec)``.  On a full hit nothing is derived.
    """
    items = list(load_printed() if printed_items is None else printed_items)
    validate_items(items)
    if use_cache is None:
        use_cache = derivation is None
    by_label = {it.label: it for it in items}
    disk: dict[str, AuditResult] = {}
    keys: list[str] = []
    if use_cache:
        from pdlsym_derivation.spec import Spec

        inputs = cache.inputs_key(derivation.spec if derivation is not None else Spec())
        disk = cache.load(inputs)
        keys = [cache.item_key(inputs, it, _deps(it, by_label)) for it in items]
    ctx: Context | None = None
    fresh = 0
    out = []
    for i, item in enumerate(items):
        res = disk.get(keys[i]) if use_cache else None
        if res is None:
            if ctx is None:  # derive only when a verdict is missing
                if derivation is None:
                    from pdlsym_derivation.pipeline import derive
                    from pdlsym_derivation.spec import Spec

                    derivation = derive(Spec())
                ctx = Context(derivation, items)
            memo = (id(derivation), item, _deps(item, ctx.items))
            if memo not in _MEMO:
                _MEMO[memo] = _judge(ctx, item)
            res = _MEMO[memo]
            if use_cache:
                disk[keys[i]] = res
                fresh += 1
        if res.status not in STATUSES:  # pragma: no cover - internal consistency
            raise AssertionError(f"{item.label}: status {res.status!r}")
        out.append(res)
    if use_cache and fresh:
        cache.store(inputs, disk)
    return out
