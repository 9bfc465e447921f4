"""Every command prints its help (argparse formats each help string with ``%``)."""

from __future__ import annotations

import pytest

from berenson.cli import COMMANDS, main


@pytest.mark.parametrize("name", [None, *COMMANDS])
def test_help_prints(name: str | None, capsys: pytest.CaptureFixture[str]) -> None:
    argv = ["--help"] if name is None else [name, "--help"]
    with pytest.raises(SystemExit) as e:
        main(argv)
    assert e.value.code == 0
    out = capsys.readouterr().out
    assert out.startswith("usage: berenson")
