"""Survey analysis (RO-MAN Tables III/IV): known answers, parsing, bad inputs."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from berenson.errors import BerensonError
from berenson.experiments import survey as sv


def test_shipped_table3_reproduces_published_q1_p_value():
    ans = sv.read_answers(sv.EXAMPLE)
    assert ans.groups == ("informed", "naive")
    res = sv.analyse_survey(ans)
    q1 = res["questions"]["Q1"]
    assert round(q1["p_value"], 4) == 0.3301  # Table IV, Q1
    assert q1["n"] == {"informed": 17, "naive": 20}
    # Table IV prints 3.7/3.4, 1.0/1.1, 0.2/0.2: the seed truncates to one decimal
    assert q1["mean"]["informed"] == pytest.approx(64 / 17)
    assert q1["mean"]["naive"] == pytest.approx(3.4)
    assert int(q1["sd"]["informed"] * 10) / 10 == 1.0 and int(q1["sd"]["naive"] * 10) / 10 == 1.1
    assert int(q1["sem"]["informed"] * 10) / 10 == 0.2 and int(q1["sem"]["naive"] * 10) / 10 == 0.2


def test_table3_frequencies_match_the_seed():
    ans = sv.read_answers(sv.EXAMPLE)
    q1 = ans.questions["Q1"]
    assert np.bincount(q1["informed"].astype(int), minlength=6)[1:].tolist() == [1, 1, 3, 8, 4]
    assert np.bincount(q1["naive"].astype(int), minlength=6)[1:].tolist() == [2, 0, 10, 4, 4]


@pytest.mark.parametrize(
    ("text", "value"),
    [("1", 1), ("5", 5), ("Never", 1), ("always", 5), (" Sometimes ", 3), ("", None), ("4.0", 4)],
)
def test_parse_answer(text, value):
    assert sv.parse_answer(text) == value


@pytest.mark.parametrize("text", ["0", "6", "2.5", "maybe"])
def test_parse_answer_rejects(text):
    with pytest.raises(ValueError, match="not 1-5"):
        sv.parse_answer(text)


def _write(tmp_path: Path, text: str) -> Path:
    p = tmp_path / "answers.csv"
    p.write_text(text, encoding="utf-8")
    return p


def test_missing_answers_and_question_order(tmp_path):
    p = _write(
        tmp_path,
        "group,question,answer\n"
        + "".join(f"a,Q10,{i % 5 + 1}\nb,Q10,{(i + 2) % 5 + 1}\n" for i in range(5))
        + "".join(f"a,Q2,{i % 5 + 1}\nb,Q2,\n" for i in range(4))
        + "b,Q2,3\nb,Q2,4\n",
    )
    res = sv.analyse_survey(sv.read_answers(p))
    assert list(res["questions"]) == ["Q2", "Q10"]
    assert res["questions"]["Q2"]["n"] == {"a": 4, "b": 2}


def test_student_and_welch_give_the_textbook_numbers():
    # By hand: a = 1 2 2 3 5 (mean 2.6, var 2.3), b = 3 4 4 5 5 5 (mean 4.333, var 0.667).
    # Student: pooled var 1.3956, t = -2.423 on 9 df; Welch: t = -2.309 on 5.89 df.
    a, b = np.array([1, 2, 2, 3, 5.0]), np.array([3, 4, 4, 5, 5, 5.0])
    assert sv.two_group_p(a, b, "student") == pytest.approx(0.0382523394142955, rel=1e-9)
    assert sv.two_group_p(b, a, "student") == pytest.approx(0.0382523394142955, rel=1e-9)
    assert sv.two_group_p(a, b, "welch") == pytest.approx(0.062437925694049906, rel=1e-9)
    assert sv.two_group_p(np.array([2, 2.0]), np.array([4, 4.0]), "welch") == 0.0


def test_tests_agree_with_scipy(tmp_path):
    from scipy import stats

    a, b = np.array([1, 2, 2, 3, 5.0]), np.array([3, 4, 4, 5, 5, 5.0])
    assert sv.two_group_p(a, b, "welch") == pytest.approx(
        stats.ttest_ind(a, b, equal_var=False).pvalue
    )
    assert sv.two_group_p(a, b, "mannwhitney") == pytest.approx(stats.mannwhitneyu(a, b).pvalue)
    assert sv.two_group_p(a[:1], b) is None
    assert sv.two_group_p(np.array([3, 3.0]), np.array([3, 3.0])) == 1.0
    with pytest.raises(ValueError, match="test"):
        sv.SurveyParams(test="chi2")


@pytest.mark.parametrize(
    ("text", "match"),
    [
        ("group,question\na,Q1\n", "missing column"),
        ("group,question,answer\na,Q1,7\nb,Q1,3\n", "line 2: answer '7'"),
        ("group,question,answer\na,Q1,3\n", "exactly two groups"),
        ("group,question,answer\na,Q1,3\nb,Q1,3\nc,Q1,2\n", "exactly two groups"),
        ("group,question,answer\n,Q1,3\n", "line 2: empty group"),
        ("group,question,answer\n", "no answers"),
    ],
)
def test_bad_files_are_one_line_errors(tmp_path, text, match):
    with pytest.raises(BerensonError, match=match):
        sv.read_answers(_write(tmp_path, text))


def test_choose_two_groups(tmp_path):
    p = _write(tmp_path, "group,question,answer\na,Q1,3\nb,Q1,3\nc,Q1,2\na,Q1,1\nc,Q1,4\n")
    ans = sv.read_answers(p, groups=["c", "a"])
    assert ans.groups == ("c", "a")
    with pytest.raises(BerensonError, match="not in the file"):
        sv.read_answers(p, groups=["a", "z"])


@settings(max_examples=40, deadline=None)
@given(
    st.lists(st.integers(1, 5), min_size=2, max_size=30),
    st.lists(st.integers(1, 5), min_size=2, max_size=30),
)
def test_summary_invariants(a, b):
    ans = sv.Answers(("a", "b"), {"Q1": {"a": np.array(a, float), "b": np.array(b, float)}})
    q = sv.analyse_survey(ans)["questions"]["Q1"]
    assert 1 <= q["mean"]["a"] <= 5 and q["n"]["b"] == len(b)
    assert q["p_value"] is None or 0.0 <= q["p_value"] <= 1.0
    swapped = sv.analyse_survey(sv.Answers(("b", "a"), ans.questions))["questions"]["Q1"]
    assert swapped["p_value"] == pytest.approx(q["p_value"]) or q["p_value"] is None
