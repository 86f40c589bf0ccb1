"""Where sweep results live: a directory of Parquet files, written whole, read as one table.

A results directory holds ``part-*.parquet`` files (each written whole: to a hidden
temporary file first, then renamed, so a killed sweep leaves complete parts and nothing a
reader sees half-written), ``_sweep.yaml`` (the spec that ran) and ``_lock`` (one sweep at a
time). Readers skip names starting with ``_`` or ``.``: ``pyarrow.parquet.read_table(DIR)``,
``pandas.read_parquet(DIR)`` and ``polars.read_parquet(DIR / "*.parquet")`` read the rows.

Example::

    table = read_results("out/sweeps/table2")
    table.num_rows, table.column("success").to_pylist()[:3]
"""

from __future__ import annotations

import fcntl
import os
import uuid
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import pyarrow as pa
import pyarrow.parquet as pq

from motiontree.sweep.results import SweepResultsError, rows_table, source_of

SPEC_FILE = "_sweep.yaml"
LOCK_FILE = "_lock"


class ResultStore:
    """A results directory being written (module docstring): :meth:`write` adds one part
    atomically; :meth:`stored_sources` says which trials are done, and by which code. Holds
    ``_lock`` while open, so two sweeps cannot write one directory (the lock goes with the
    process that held it)."""

    def __init__(
        self, path: str | Path, schema: pa.Schema, *, spec_text: str | None = None
    ) -> None:
        self.path = Path(path)
        self.schema = schema
        self.path.mkdir(parents=True, exist_ok=True)
        self._lock = open(self.path / LOCK_FILE, "a+")  # noqa: SIM115 (held until close)
        try:
            fcntl.flock(self._lock, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            self._lock.close()
            raise SweepResultsError("another sweep is writing here", path=str(self.path)) from None
        for tmp in self.path.glob(".part-*.tmp"):  # a write killed before its rename
            tmp.unlink()
        self._check_schema()
        if spec_text is not None:
            _atomic_write(self.path / SPEC_FILE, spec_text.encode("utf-8"))

    def parts(self) -> list[Path]:
        return sorted(self.path.glob("part-*.parquet"))

    def _check_schema(self) -> None:
        parts = self.parts()
        if not parts:
            return
        old = pq.read_schema(parts[0])
        if not old.remove_metadata().equals(self.schema):
            added = sorted(set(self.schema.names) - set(old.names))
            gone = sorted(set(old.names) - set(self.schema.names))
            retyped = sorted(
                n for n in set(old.names) & set(self.schema.names)
                if old.field(n).type != self.schema.field(n).type
            )  # fmt: skip
            raise SweepResultsError(
                "holds results with other columns (another sweep, task or version?): "
                f"new {added}, missing {gone}, retyped {retyped}; write to another directory",
                path=str(self.path),
            )

    def stored_sources(self) -> dict[str, str]:
        """:func:`stored_sources` of this directory."""
        return stored_sources(self.path)

    def write(self, rows: Sequence[Mapping[str, Any]]) -> Path | None:
        """Add ``rows`` as one part (none for no rows); returns its path."""
        if not rows:
            return None
        table = rows_table(rows, self.schema)
        name = f"part-{len(self.parts()):05d}-{uuid.uuid4().hex[:8]}.parquet"
        tmp = self.path / f".{name}.tmp"
        pq.write_table(table, tmp)
        with open(tmp, "rb") as fh:
            os.fsync(fh.fileno())
        os.replace(tmp, self.path / name)
        _fsync_dir(self.path)
        return self.path / name

    def close(self) -> None:
        if not self._lock.closed:
            fcntl.flock(self._lock, fcntl.LOCK_UN)
            self._lock.close()

    def __enter__(self) -> ResultStore:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


def _fsync_dir(path: Path) -> None:
    fd = os.open(path, os.O_RDONLY)
    try:
        os.fsync(fd)
    finally:
        os.close(fd)


def _atomic_write(path: Path, data: bytes) -> None:
    tmp = path.with_name(f".{path.name}.{uuid.uuid4().hex[:8]}.tmp")
    tmp.write_bytes(data)
    os.replace(tmp, path)


def read_results(path: str | Path, *, columns: Sequence[str] | None = None) -> pa.Table:
    """Every row of a results directory (in sweep order); a trial stored twice is an error
    (a sweep never writes one twice: see :class:`ResultStore`)."""
    p = Path(path)
    parts = sorted(p.glob("part-*.parquet")) if p.is_dir() else [p]
    if not parts or not all(x.is_file() for x in parts):
        raise SweepResultsError("no sweep results (part-*.parquet) here", path=str(p))
    want = list(columns) if columns is not None else None
    if want is not None and "index" not in want:
        want = [*want, "index"]
    table = pa.concat_tables(pq.read_table(x, columns=want) for x in parts)
    keys = table.column("trial_key").to_pylist() if "trial_key" in table.column_names else []
    if len(set(keys)) != len(keys):
        raise SweepResultsError(f"{len(keys) - len(set(keys))} trial(s) stored twice", path=str(p))
    table = table.sort_by("index")
    if columns is not None and "index" not in columns:
        table = table.drop(["index"])
    return table


def stored_sources(path: str | Path) -> dict[str, str]:
    """The trials a results directory holds: trial key -> the source that ran it
    (:func:`~motiontree.sweep.results.source_of` its ``code_version``); empty for a
    directory without results."""
    p = Path(path)
    if not any(p.glob("part-*.parquet")):
        return {}
    t = read_results(p, columns=["trial_key", "code_version"])
    keys, versions = t.column("trial_key").to_pylist(), t.column("code_version").to_pylist()
    return {k: source_of(str(v)) for k, v in zip(keys, versions, strict=True)}
