"""Plain-text pieces shared by the nodes and the command-line tools (ROS-free).

Docstrings use reStructuredText markup for the API documentation; a terminal shows
them without it (:func:`plain`). Every ``--help`` ends with its exit codes
(:func:`exit_codes_block`). An error message is one line under 1 kB
(:func:`one_line`), and a value quoted in it is bounded (:func:`short`): a YAML value
of shared anchors can expand to gigabytes when printed whole.
"""
from __future__ import annotations

import argparse
import re
import reprlib
import sys
from typing import Any, Mapping

MESSAGE_MAX = 900        # [characters] of one error line (the line and its prefix < 1 kB)

SHORT_MAX = 120          # [characters] of a value quoted in a message
_SHORT = reprlib.Repr()
_SHORT.maxlevel, _SHORT.maxdict, _SHORT.maxlist, _SHORT.maxtuple = 2, 4, 6, 6
_SHORT.maxstring, _SHORT.maxother, _SHORT.maxlong = 60, 60, 40


def short(value: Any) -> str:
    """``repr(value)``, bounded: 2 levels, 6 items each, at most ``SHORT_MAX`` characters."""
    text = _SHORT.repr(value)
    return text if len(text) <= SHORT_MAX else text[:SHORT_MAX - 3] + '...'


def one_line(text: str, limit: int = MESSAGE_MAX) -> str:
    """``text`` with its line breaks as ' | ', cut to ``limit`` characters (``...``)."""
    text = ' | '.join(part.strip() for part in str(text).splitlines() if part.strip())
    return text if len(text) <= limit else text[:limit - 3] + '...'


_ROLE = re.compile(r':[a-z]+:`~?([^`<]+?)(?:\s*<[^>]*>)?`')


def plain(text: str) -> str:
    """``text`` without reStructuredText markup: ``code``, :role:`x`, `x`_, **x**, ``::``."""
    text = _ROLE.sub(r'\1', text)
    text = re.sub(r'``([^`]+)``', r'\1', text)
    text = re.sub(r'`([^`]+)`_?', r'\1', text)
    text = re.sub(r'\*\*([^*]+)\*\*', r'\1', text)
    text = re.sub(r'(\S)::$', r'\1:', text, flags=re.M)
    return re.sub(r'^\s*::\s*$\n?', '', text, flags=re.M)


def exit_codes_block(codes: Mapping[int, str]) -> str:
    """``exit codes:`` and one ``  N   meaning`` line per code, in order."""
    return 'exit codes:\n' + '\n'.join(f'  {c:<4d}{t}' for c, t in sorted(codes.items()))


class OneLineParser(argparse.ArgumentParser):
    """An ``ArgumentParser`` whose errors are one line: reason, then where the usage is."""

    def error(self, message: str):
        """Print ``prog: error: <message> (usage: prog --help)`` and exit 2."""
        sys.stderr.write(f'{self.prog}: error: {one_line(message)} (usage: {self.prog} '
                         '--help)\n')
        raise SystemExit(2)
