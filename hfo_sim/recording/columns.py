"""Columns of finished episodes waiting to be sent to the file (one ``send_columns`` per entity per flush)."""

from __future__ import annotations

import numpy as np

from .layout import EPISODE_CYCLE_TIMELINE, EPISODE_TIMELINE, TIMELINE, _rr


def _close_stream(rec, out) -> None:
    out.flush(rec)
    rec.flush()
    rec.disconnect()


_ARROW_TYPES = {int: "int64", float: "float64", str: "string"}


def _arrow(values: list):
    """Label values (all of one type: int, float or str) as an explicitly typed pyarrow array.

    ``rr.AnyValues`` otherwise infers a component's type once per *process* (its type
    registry is global), so a label logged as an int by one recorder could not be a str
    in another file written later by the same process.
    """
    import pyarrow as pa

    return pa.array(values, type=getattr(pa, _ARROW_TYPES[type(values[0])])())


class _ColumnBuffer:
    """Columns of finished episodes waiting to be sent: one ``send_columns`` per entity per flush.

    rerun's per-call cost (about 0.3-0.5 ms) dominates for episodes of tens of cycles, so
    episodes are batched until ``FLUSH_CYCLES`` cycles are pending (and at ``close()``).
    """

    def __init__(self):
        self.entities: dict = {}
        self.rows: list = []
        self.cycles = 0

    def add(self, entity: str, archetype, start: int, cycles: np.ndarray, idx: int, fields: dict,
            lengths: np.ndarray | None = None) -> None:
        e = self.entities.get(entity)
        if e is None:
            e = self.entities[entity] = (archetype, [], [], {k: [] for k in fields}, [])
        e[1].append(start + cycles)
        e[2].append(np.full(len(cycles), idx, dtype=np.int64))
        e[4].append(cycles)
        for k, v in fields.items():
            e[3][k].append(v)
        if lengths is not None:
            e[3].setdefault("__lengths", []).append(lengths)

    def add_row(self, start: int, row: dict) -> None:
        self.rows.append((start, row))

    def flush(self, rec) -> None:
        rr = _rr()
        for entity, (arch, glob, idx, fields, ecyc) in self.entities.items():
            lengths = fields.pop("__lengths", None)
            cols = {}
            for k, parts in fields.items():
                if isinstance(parts[0], list):
                    cols[k] = [x for p in parts for x in p]
                else:
                    cols[k] = np.concatenate(parts)
            columns = arch.columns(**cols)
            if lengths is not None:
                columns = columns.partition(np.concatenate(lengths))
            rec.send_columns(entity, indexes=[rr.TimeColumn(TIMELINE, sequence=np.concatenate(glob)),
                                              rr.TimeColumn(EPISODE_CYCLE_TIMELINE, sequence=np.concatenate(ecyc)),
                                              rr.TimeColumn(EPISODE_TIMELINE, sequence=np.concatenate(idx))],
                             columns=columns)
        # /episodes: only the cycle timeline ('episode' is also a label: the runner's episode number);
        # rows with the same label names go in one call (a label's type never changes)
        groups: dict = {}
        for start, row in self.rows:
            groups.setdefault(tuple(row), []).append((start, row))
        for keys, items in groups.items():
            rec.send_columns("episodes", indexes=[rr.TimeColumn(TIMELINE, sequence=[s for s, _ in items])],
                             columns=rr.AnyValues.columns(**{k: _arrow([r[k] for _, r in items]) for k in keys}))
        self.entities = {}
        self.rows = []
        self.cycles = 0
