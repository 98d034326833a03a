"""Design studies on a dask.distributed cluster.

The study crosses to the workers once as its portable text (the study file
with the text of the vehicle and course files it names), so workers need
no shared files, only this package. Each task evaluates one chunk of
variants with the engine's study loop; chunks stream back as they finish.
A variant's values depend only on its coordinates, so the variants, and
the DataFrame made from them, are those of the serial study.
"""

from __future__ import annotations

import hashlib
import threading
from typing import Any, Callable, Dict, List, Optional, Sequence, Tuple

from . import _trackride

# Per worker process: the parsed study of each portable text seen, so a
# worker parses a study once however many chunks it evaluates.
_PARSED: Dict[str, "_trackride._Study"] = {}
_LOCK = threading.Lock()
# Most studies a worker keeps parsed.
_MAX_PARSED = 8


def _parsed(portable: str) -> "_trackride._Study":
    key = hashlib.sha256(portable.encode()).hexdigest()
    with _LOCK:
        s = _PARSED.get(key)
    if s is None:
        s = _trackride._Study.from_portable(portable)
        with _LOCK:
            if len(_PARSED) >= _MAX_PARSED:
                _PARSED.clear()
            _PARSED[key] = s
    return s


def evaluate_chunk(portable: str, pairs: Sequence[Tuple[int, List[float]]]) -> List[tuple]:
    """The task: evaluate `(id, x)` pairs of the study on one thread (the
    worker's threads run tasks side by side; the GIL is released)."""
    return _parsed(portable).evaluate([(int(i), list(x)) for i, x in pairs], 1)


def _workers(client: Any) -> int:
    """Worker threads of the cluster (at least 1)."""
    try:
        info = client.scheduler_info()
        n = sum(w.get("nthreads", 1) for w in info.get("workers", {}).values())
    except Exception:  # an unusual client: fall back to one
        n = 1
    return max(1, n)


def _chunks(pairs: List[Tuple[int, List[float]]], size: int) -> List[List[Tuple[int, List[float]]]]:
    return [pairs[k : k + size] for k in range(0, len(pairs), size)]


def _chunk_size(n: int, threads: int, given: Optional[int]) -> int:
    if given is not None:
        if given < 1:
            raise _trackride.InputError(f"chunk_size {given}: must be at least 1")
        return given
    # About four chunks a worker thread: small enough to balance the load,
    # large enough that a task's overhead (milliseconds) is small beside
    # its variants (tens of milliseconds each).
    return max(1, min(256, -(-n // (4 * threads))))


def _evaluate(
    client: Any,
    portable: Any,
    pairs: List[Tuple[int, List[float]]],
    size: int,
    done_before: int,
    total: int,
    on_chunk: Optional[Callable[[int, int], None]],
) -> List[tuple]:
    from dask.distributed import as_completed

    futures = [client.submit(evaluate_chunk, portable, c, pure=False) for c in _chunks(pairs, size)]
    out: List[tuple] = []
    for fut in as_completed(futures):
        out.extend(fut.result())
        if on_chunk is not None:
            on_chunk(done_before + len(out), total)
    return out


def run_on_dask(
    s: "_trackride._Study",
    client: Any,
    chunk_size: Optional[int] = None,
    on_chunk: Optional[Callable[[int, int], None]] = None,
) -> List[tuple]:
    """Every variant of study `s`, evaluated on the cluster of `client`."""
    text = s.portable()
    # One copy of the study text on every worker rather than one per task.
    portable = client.scatter(text, broadcast=True, hash=False)
    threads = _workers(client)
    plan = s.plan()
    if plan is not None:
        size = _chunk_size(len(plan), threads, chunk_size)
        return _evaluate(client, portable, plan, size, 0, len(plan), on_chunk)
    # A search: one generation at a time, each in chunks.
    search = s.generations()
    variants: List[tuple] = []
    total = s.variant_count
    while True:
        batch = search.ask(s)
        if batch is None:
            return variants
        size = _chunk_size(len(batch), threads, chunk_size)
        done = _evaluate(client, portable, batch, size, len(variants), total, on_chunk)
        search.tell(s, done)
        variants.extend(done)
