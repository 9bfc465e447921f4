"""``berenson survey ANSWERS.csv``: the two-group Likert analysis of the RO-MAN Table IV."""

from __future__ import annotations

import argparse

HELP = "survey analysis: per-question mean, SD, SEM, N and two-group p-value (Table IV)"


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("answers", metavar="ANSWERS.csv", nargs="?",
                   help="CSV group,question,answer (1-5 or Never..Always); "
                        "default: the seed's Table III answers to Q1")  # fmt: skip
    p.add_argument("--groups", metavar="A,B", help="the two groups to compare, in this order")
    p.add_argument("--test", choices=("student", "welch", "mannwhitney"), default="student",
                   help="two-group test (student: the seed's, default)")  # fmt: skip
    p.add_argument(
        "--json", metavar="PATH", help="write the results as JSON ('-': standard output)"
    )
    p.add_argument("--out", metavar="DIR", help="write table4.csv, table4.md and table4.png here")
    p.add_argument("--force", action="store_true",
                   help="write into a non-empty --out folder (replacing only the table4 files)")  # fmt: skip


def run(args: argparse.Namespace) -> int:
    from pathlib import Path

    from berenson.commands._common import check_outputs
    from berenson.experiments.population.report import clean_json
    from berenson.experiments.survey import (
        EXAMPLE,
        SurveyParams,
        analyse_survey,
        read_answers,
        table4_figure,
        table4_markdown,
    )
    from berenson.io import check_output_dir, write_json, write_text

    path = Path(args.answers) if args.answers else EXAMPLE
    check_outputs([(args.json, "--json")], inputs=[path])
    if args.out:
        check_output_dir(args.out, "--out", force=args.force, command="survey")
    groups = [g.strip() for g in args.groups.split(",")] if args.groups else None
    answers = read_answers(path, groups=groups)
    result = analyse_survey(answers, SurveyParams(test=args.test))
    result["answers"] = str(path)
    md = table4_markdown(result, seed=args.answers is None)
    print(md, end="")
    if args.out:
        out = Path(args.out)
        write_text(out / "table4.md", md)
        g = result["groups"]
        rows = [
            "question,p_value,"
            + ",".join(f"{k}_{x}" for k in ("mean", "sd", "sem", "n") for x in g)
        ]
        for q, d in result["questions"].items():
            cells = [q, "" if d["p_value"] is None else f"{d['p_value']:.6g}"]
            cells += [
                "" if d[k][x] is None else f"{d[k][x]:.6g}"
                for k in ("mean", "sd", "sem", "n")
                for x in g
            ]
            rows.append(",".join(cells))
        write_text(out / "table4.csv", "\n".join(rows) + "\n")
        table4_figure(result, out / "table4.png")
    if args.json:
        write_json(args.json, clean_json(result))
    return 0
