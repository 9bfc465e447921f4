"""The readability survey of the RO-MAN seed (Tables III and IV): two visitor groups answer
Likert questions; per question the mean, SD, SEM, N of each group and a two-group p-value.

Input: a CSV ``group,question,answer`` with answers 1-5 or Never, Rarely, Sometimes, Often,
Always (any case); an empty answer is a missing answer. The seed's p-values are those of the
two-tailed unpaired Student t-test (Q1 from Table III: p = 0.3301, as published).
"""

from __future__ import annotations

import math
import os
import warnings
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from berenson.errors import BerensonError
from berenson.io import read_csv_rows

SCALE = ("never", "rarely", "sometimes", "often", "always")
TESTS = ("student", "welch", "mannwhitney")
EXAMPLE = Path(__file__).resolve().parents[1] / "data" / "survey_table3_q1.csv"
# Table IV of the seed, informed / naive (P1 = 17, P2 = 20 visitors).
SEED_TABLE4 = {
    "Q1": {"p_value": 0.3301, "mean": (3.7, 3.4), "sd": (1.0, 1.1), "n": (17, 20)},
    "Q2": {"p_value": 0.722, "mean": (3.6, 3.5), "sd": (0.9, 1.1), "n": (16, 20)},
    "Q3": {"p_value": 0.8902, "mean": (3.4, 3.5), "sd": (1.0, 1.3), "n": (17, 19)},
    "Q4": {"p_value": 0.0076, "mean": (3.7, 2.4), "sd": (1.1, 1.6), "n": (17, 20)},
    "Q5": {"p_value": 0.5947, "mean": (3.2, 3.0), "sd": (1.3, 1.3), "n": (17, 20)},
}


@dataclass(frozen=True)
class SurveyParams:
    """Which two-group test gives the p-value (``student``: the seed's)."""

    test: str = "student"

    def __post_init__(self) -> None:
        if self.test not in TESTS:
            raise ValueError(f"test must be one of {', '.join(TESTS)}, got {self.test!r}")


@dataclass(frozen=True)
class Answers:
    """Per-answer Likert data: group names in order and, per question, each group's answers."""

    groups: tuple[str, ...]
    questions: dict[str, dict[str, np.ndarray]]
    source: str = ""


def parse_answer(text: str) -> int | None:
    """1-5 from ``"3"`` or ``"Sometimes"``; None for an empty (missing) answer; ValueError
    otherwise."""
    t = text.strip().lower()
    if not t:
        return None
    if t in SCALE:
        return SCALE.index(t) + 1
    try:
        v = float(t)
    except ValueError:
        raise ValueError(f"answer {text!r} is not 1-5 or Never..Always") from None
    if not math.isfinite(v) or v != int(v) or not 1 <= v <= 5:
        raise ValueError(f"answer {text!r} is not 1-5 or Never..Always")
    return int(v)


def read_answers(path: str | os.PathLike[str], *, groups: Sequence[str] | None = None) -> Answers:
    """Read ``group,question,answer`` rows; exactly two groups (or the two named)."""
    p = Path(path)
    _, rows = read_csv_rows(p, ("group", "question", "answer"), lower=True, allow_no_rows=True)
    raw: dict[str, dict[str, list[int]]] = {}
    order: list[str] = []
    for line, r in rows:
        g, q = r["group"], r["question"]
        if not g or not q:
            raise BerensonError(f"line {line}: empty group or question", path=p)
        try:
            a = parse_answer(r["answer"])
        except ValueError as exc:
            raise BerensonError(f"line {line}: {exc}", path=p) from None
        if g not in order:
            order.append(g)
        raw.setdefault(q, {}).setdefault(g, [])
        if a is not None:
            raw[q][g].append(a)
    if not raw:
        raise BerensonError("no answers", path=p)
    if groups is not None:
        groups = tuple(groups)
        if len(groups) != 2:
            raise BerensonError(f"give exactly two groups, got {len(groups)}", path=p)
        unknown = [g for g in groups if g not in order]
        if unknown:
            raise BerensonError(
                f"group {unknown[0]!r} not in the file (groups: {', '.join(order)})", path=p
            )
    else:
        if len(order) != 2:
            raise BerensonError(
                f"needs exactly two groups, found {len(order)} ({', '.join(order)}); "
                "choose two with --groups A,B",
                path=p,
            )
        groups = tuple(order)
    qs = {
        q: {g: np.asarray(per.get(g, []), dtype=float) for g in groups}
        for q, per in sorted(raw.items(), key=lambda kv: _question_key(kv[0]))
    }
    return Answers(groups, qs, str(p))


def _question_key(q: str) -> tuple[int, str]:
    digits = "".join(ch for ch in q if ch.isdigit())
    return (int(digits) if digits else 10**9, q)


def two_group_p(a: np.ndarray, b: np.ndarray, test: str = "student") -> float | None:
    """Two-tailed p-value of the difference between two groups' answers (None if a group has
    fewer than two answers). Student (pooled variance) and Welch (separate variances) are
    ``scipy.stats.ttest_ind``; when both groups are constant, 1 if equal else 0."""
    from scipy import stats

    na, nb = len(a), len(b)
    if na < 2 or nb < 2:
        return None
    if test == "mannwhitney":
        if np.ptp(np.concatenate([a, b])) == 0:
            return 1.0
        return float(stats.mannwhitneyu(a, b, alternative="two-sided").pvalue)
    if np.var(a) == 0 and np.var(b) == 0:  # no spread: scipy's t is undefined (NaN)
        return 1.0 if float(np.mean(a)) == float(np.mean(b)) else 0.0
    with warnings.catch_warnings():
        # scipy flags small integer samples such as [1, 1] vs [1, 2] as "nearly identical";
        # the moments of 1-5 answers are exact, so the warning does not apply.
        warnings.filterwarnings("ignore", "Precision loss", RuntimeWarning)
        res = stats.ttest_ind(a, b, equal_var=test == "student")
    return float(min(1.0, res.pvalue))


def analyse_survey(answers: Answers, params: SurveyParams = SurveyParams()) -> dict[str, Any]:  # noqa: B008
    """Table IV: per question, each group's mean, SD (ddof 1), SEM, N and the p-value."""
    out: dict[str, Any] = {"groups": list(answers.groups), "test": params.test, "questions": {}}
    for q, per in answers.questions.items():
        stats_: dict[str, Any] = {"mean": {}, "sd": {}, "sem": {}, "n": {}}
        for g in answers.groups:
            v = per[g]
            n = len(v)
            sd = float(v.std(ddof=1)) if n > 1 else None
            stats_["mean"][g] = float(v.mean()) if n else None
            stats_["sd"][g] = sd
            stats_["sem"][g] = sd / math.sqrt(n) if sd is not None else None
            stats_["n"][g] = n
        a, b = (per[g] for g in answers.groups)
        out["questions"][q] = {"p_value": two_group_p(a, b, params.test), **stats_}
    return out


def table4_markdown(result: dict[str, Any], *, seed: bool = False) -> str:
    """The table in the layout of the seed's Table IV (``A/B`` per cell)."""
    g = result["groups"]
    qs = list(result["questions"])
    f1 = lambda v: "-" if v is None else f"{v:.1f}"  # noqa: E731
    lines = ["| | " + " | ".join(qs) + " |", "|---|" + "---|" * len(qs)]
    lines.append(
        "| p-value | "
        + " | ".join(
            "-"
            if result["questions"][q]["p_value"] is None
            else f"{result['questions'][q]['p_value']:.4f}"
            for q in qs
        )
        + " |"
    )
    lines.append("| groups | " + " | ".join(f"{g[0]}/{g[1]}" for _ in qs) + " |")
    for key, name in (("mean", "Mean"), ("sd", "SD"), ("sem", "SEM"), ("n", "N")):
        cells = []
        for q in qs:
            d = result["questions"][q][key]
            cells.append("/".join(str(d[x]) if key == "n" else f1(d[x]) for x in g))
        lines.append(f"| {name} | " + " | ".join(cells) + " |")
    text = "\n".join(lines) + "\n"
    if seed:
        shown = [q for q in qs if q in SEED_TABLE4]
        if shown:
            text += (
                "\nSeed (RO-MAN Table IV, informed/naive): "
                + "; ".join(
                    f"{q} p = {SEED_TABLE4[q]['p_value']}, mean {SEED_TABLE4[q]['mean'][0]}/"
                    f"{SEED_TABLE4[q]['mean'][1]}, N {SEED_TABLE4[q]['n'][0]}/{SEED_TABLE4[q]['n'][1]}"
                    for q in shown
                )
                + "\n"
            )
    return text


def plot_table4(result: dict[str, Any], *, ax: Any | None = None) -> Any:
    """Bars of each group's mean answer per question with SEM error bars, the p-value above.

    Draws on ``ax`` if given (a notebook's axes, say), else on a new figure; returns the
    :class:`matplotlib.figure.Figure`.
    """
    from berenson.plotting import figure_axes

    groups, qs = result["groups"], list(result["questions"])
    fig, ax = figure_axes(ax, figsize=(max(3.5, 1.3 * len(qs) + 1.5), 3.4))
    width = 0.8 / max(len(groups), 1)
    x = np.arange(len(qs))
    for k, g in enumerate(groups):
        means = [result["questions"][q]["mean"][g] for q in qs]
        sems = [result["questions"][q]["sem"][g] for q in qs]
        ax.bar(x + (k - (len(groups) - 1) / 2) * width, [np.nan if m is None else m for m in means],
               width, yerr=[0.0 if s is None else s for s in sems], capsize=4, label=g)  # fmt: skip
    for i, q in enumerate(qs):
        pv = result["questions"][q]["p_value"]
        ax.annotate("p = -" if pv is None else f"p = {pv:.3g}", (i, 5.15), ha="center", fontsize=8)
    ax.set_xticks(x, qs)
    ax.set_ylim(0, 5.6)
    ax.set_yticks(range(1, 6))
    ax.set_ylabel("answer (1 = never .. 5 = always)")
    ax.set_title(f"Survey, mean +- SEM ({result.get('test', 'student')} test)")
    ax.legend(fontsize=8, loc="lower right")
    return fig


def table4_figure(result: dict[str, Any], path: str | os.PathLike[str]) -> Path:
    """:func:`plot_table4` as a PNG for people (the numbers are in the table); the path."""
    from berenson.plotting import save_figure

    return save_figure(plot_table4(result), Path(path))
