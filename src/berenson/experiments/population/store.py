"""The population run folder: one atomic JSON record per finished robot, the manifest, and
what makes a record resumable (this run, this robot, untouched)."""

from __future__ import annotations

import hashlib
import json
import logging
import math
from collections.abc import Iterator, Sequence
from dataclasses import asdict
from pathlib import Path
from typing import Any

from berenson.errors import BerensonError
from berenson.experiments.population.study import (
    RESULT_VERSION,
    RobotPlan,
    Study,
)
from berenson.io import write_json

_log = logging.getLogger(__name__)


def robot_path(out_dir: Path, index: int) -> Path:
    """Where robot ``index``'s result is written."""
    return out_dir / "robots" / f"robot_{index:06d}.json"


def _load_finished(
    out_dir: Path, study: Study, plans: Sequence[RobotPlan], *, keep: bool = True
) -> dict[int, dict | None]:
    """The valid finished robots of this run in ``out_dir`` (their records, or None each
    when not ``keep``); a folder of another run is refused."""
    manifest = out_dir / "manifest.json"
    if manifest.exists():
        try:
            old = json.loads(manifest.read_text(encoding="utf-8"))
        except (OSError, ValueError):  # JSONDecodeError and UnicodeDecodeError
            raise BerensonError("unreadable manifest (not JSON)", path=manifest) from None
        if not isinstance(old, dict):
            raise BerensonError("unreadable manifest (not a JSON object)", path=manifest)
        if old.get("fingerprint") != study.fingerprint:
            raise BerensonError(
                "holds a different run (other data, options or seed): use another --out or --fresh",
                path=out_dir,
            )
    done: dict[int, dict | None] = {}
    for plan in plans:
        f = robot_path(out_dir, plan.index)
        if not f.exists():
            continue
        rec, problem = read_record(out_dir, study, plan)
        if problem is None:
            done[plan.index] = rec if keep else None
        else:
            _log.warning("%s: %s; this robot is recomputed", f, problem)
    return done


def read_record(out_dir: Path, study: Study, plan: RobotPlan) -> tuple[dict | None, str | None]:
    """``(record, None)`` for robot ``plan``'s valid result in ``out_dir`` (without its
    digest), else ``(None, why not)``."""
    f = robot_path(out_dir, plan.index)
    try:
        rec = json.loads(f.read_text(encoding="utf-8"))
    except FileNotFoundError:
        return None, "no result yet"
    except (OSError, ValueError):  # JSONDecodeError and UnicodeDecodeError
        rec = None
    problem = record_problem(rec, study, plan)
    if problem is not None:
        return None, problem
    return {k: v for k, v in rec.items() if k != "digest"}, None


def iter_records(out_dir: Path, study: Study, plans: Sequence[RobotPlan]) -> Iterator[dict]:
    """Every robot's result in ``out_dir``, in robot order, read one at a time (the
    statistics of a run of any size never hold all of them); a missing or invalid one is a
    one-line error."""
    for plan in plans:
        rec, problem = read_record(out_dir, study, plan)
        if rec is None:
            raise BerensonError(
                f"robot {plan.index} has no valid result ({problem}): rerun to complete it",
                path=robot_path(out_dir, plan.index),
            )
        yield rec


def _record_digest(rec: dict[str, Any]) -> str:
    body = {k: v for k, v in rec.items() if k != "digest"}
    return hashlib.sha256(json.dumps(body, sort_keys=True).encode("utf-8")).hexdigest()


def _stored_record(rec: dict[str, Any]) -> dict[str, Any]:
    """The record as it is written: JSON-normalised, with its digest."""
    clean = json.loads(json.dumps(rec, default=float))
    clean["digest"] = _record_digest(clean)
    return clean


def record_problem(rec: Any, study: Study, plan: RobotPlan) -> str | None:
    """Why a robot result file cannot be resumed from (None if it can).

    It must be a JSON object of this version and run (fingerprint), for this robot (index,
    role, day, database sizes), its iteration lists one integer per test image (-1 or
    1..n_points), every number
    finite, and its digest must match its content (a tampered file is recomputed).
    """
    if not isinstance(rec, dict):
        return "not a robot result (unreadable or not a JSON object)"
    if rec.get("version") != RESULT_VERSION:
        return f"result version {rec.get('version')!r} is not {RESULT_VERSION}"
    if rec.get("fingerprint") != study.fingerprint:
        return "result of another run (fingerprint differs)"
    want = {"robot": plan.index, "role": plan.role, "day": plan.day,
            "n_t1": len(plan.t1), "n_t2": len(plan.t2)}  # fmt: skip
    for key, value in want.items():
        if rec.get(key) != value:
            return f"{key} is {rec.get(key)!r}, expected {value!r}"
    n = len(study.data.tests)
    for key in ("iterations_t1", "iterations_t2"):
        it = rec.get(key)
        if not (isinstance(it, list) and len(it) == n
                and all(isinstance(v, int) and not isinstance(v, bool) for v in it)):  # fmt: skip
            return f"{key} is not a list of {n} integers"
        if any(v < -1 or v == 0 or v > study.params.n_points for v in it):
            return f"{key} has values other than -1 or 1..{study.params.n_points}"
    for key in ("lab_before", "t2_after", "lab_after", "seconds"):
        v = rec.get(key)
        if v is not None and not (isinstance(v, int | float) and math.isfinite(v)):
            return f"{key} is not a finite number"
    if rec.get("digest") != _record_digest(rec):
        return "content does not match its digest (edited or corrupt)"
    return None


def _write_manifest(out_dir: Path, study: Study, plans: Sequence[RobotPlan]) -> None:
    write_json(
        out_dir / "manifest.json",
        {
            "version": RESULT_VERSION,
            "fingerprint": study.fingerprint,
            "n_robots": len(plans),
            "params": asdict(study.params),
            "robot": study.spec.describe(),
            "study": study.data.name,
        },
    )
