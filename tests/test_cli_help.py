"""Every command's help shows its option texts as written, bracketed units included.

Rich markup used to read ``[s]`` and ``[lbf]`` as style tags and drop them
(``spindown --help`` showed "e.g. 'time '"): a unit that vanishes from a help text
is a wrong instruction to the user. The check walks the whole command tree, so a new
command is covered without being listed here.
"""

from __future__ import annotations

import re

import typer
from typer.testing import CliRunner

from webline.cli import app

#: Wide enough that no help line wraps inside a bracketed unit.
WIDE = {"COLUMNS": "400"}


def _commands(group, path: tuple[str, ...] = ()):
    """(path, command) for the group and every command below it (typer vendors its
    own click, so groups are recognised by their ``commands``)."""
    yield path, group
    if hasattr(group, "commands"):
        for name, command in group.commands.items():
            yield from _commands(command, path + (name,))


def _bracketed(text: str | None) -> list[str]:
    return re.findall(r"\[[^\[\]]+\]", text or "")


def test_every_bracketed_unit_in_option_help_is_shown():
    root = typer.main.get_command(app)
    runner = CliRunner()
    checked = 0
    for path, command in _commands(root):
        shown = runner.invoke(app, [*path, "--help"], env=WIDE)
        assert shown.exit_code == 0, (path, shown.output)
        texts = [command.help] + [getattr(p, "help", None) for p in command.params]
        for text in texts:
            for unit in _bracketed(text):
                checked += 1
                assert unit in shown.output, f"'webline {' '.join(path)} --help' lost {unit!r}"
    # the spin-down command alone has '[s]' in two option texts: the walk must find them
    assert checked >= 2
