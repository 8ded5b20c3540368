"""The end-of-campaign summary: per-metric quantiles over the runs that succeeded (undefined values,
null or NaN such as std_ss of a run shorter than 5 s, left out), and the failures with their messages
(grouped, most frequent first)."""

from __future__ import annotations

from collections import Counter

import numpy as np
import pyarrow as pa

QUANTILES = (0.0, 0.05, 0.5, 0.95, 1.0)


def summarize(table: pa.Table, metrics: list[str], undefined: list[str] = ()) -> dict:
    """{"runs", "failed", "quantiles": {metric: {q: value}}, "undefined": [metrics no run defines],
    "failures": [(message, count, first ids)]}."""
    errors = table.column("error").to_pylist()
    runs = table.column("run").to_pylist()
    ok = [e is None for e in errors]
    quantiles = {}
    for m in metrics:
        values = np.array([v for v, good in zip(table.column(m).to_pylist(), ok) if good and v is not None and v == v], float)
        quantiles[m] = {q: float(np.quantile(values, q)) for q in QUANTILES} if values.size else {}
    by_message = Counter(e for e in errors if e is not None)
    failures = [(msg, n, [r for r, e in zip(runs, errors) if e == msg][:5]) for msg, n in by_message.most_common()]
    return {"runs": len(runs), "failed": sum(not g for g in ok), "quantiles": quantiles, "failures": failures,
            "undefined": list(undefined)}


def format_summary(s: dict) -> str:
    head = f"{'metric':<16}" + "".join(f"{'q' + format(q, 'g'):>12}" for q in QUANTILES)
    lines = [f"{s['runs']} runs, {s['failed']} failed", head, "-" * len(head)]
    for m, qs in s["quantiles"].items():
        if qs:
            cells = "".join(f"{qs[q]:>12.5g}" for q in QUANTILES)
        elif m in s.get("undefined", ()):
            cells = "   (undefined for runs this short)"
        elif s["failed"] < s["runs"]:
            cells = "   (undefined in every successful run)"
        else:
            cells = "   (no successful run)"
        lines.append(f"{m:<16}{cells}")
    for msg, n, ids in s["failures"]:
        lines.append(f"failed {n}x (runs {', '.join(map(str, ids))}{', ...' if n > len(ids) else ''}): {msg}")
    return "\n".join(lines)
