"""User-written text as it may be shown on a terminal or written into a log: every control character as an escape.

A scenario's comment, a file or object name, a report's field can hold
anything, including terminal controls: ``ESC]0;…`` retitles the window,
``ESC[2J`` clears the screen, a carriage return overwrites the line, a
bidirectional override reverses what follows, a newline splits a one-line log
record in two. :func:`printable` shows each such character as a visible escape
(``\\x1b``, ``\\r``, ``\\u202e``), the way Python writes it in a string, and
keeps everything else, so the text reads as written and controls nothing.

The CLI applies it to everything it prints (``physplan.cli._terminal``), the
benchmark log to every line it writes.
"""

from __future__ import annotations

import unicodedata

__all__ = ["printable"]

_BIDI = frozenset("\u061c\u200e\u200f\u202a\u202b\u202c\u202d\u202e\u2066\u2067\u2068\u2069")
"""Bidirectional marks, embeddings, overrides and isolates: they reorder the text around them."""

_NAMED = {"\n": "\\n", "\r": "\\r", "\t": "\\t"}


def _escape(char: str) -> str:
    code = ord(char)
    if char in _NAMED:
        return _NAMED[char]
    if 0xDC80 <= code <= 0xDCFF:  # an undecodable byte of a file name (surrogateescape): show the byte
        return f"\\x{code - 0xDC00:02x}"
    if code <= 0xFF:
        return f"\\x{code:02x}"
    return f"\\u{code:04x}"


def _unsafe(char: str) -> bool:
    return unicodedata.category(char) in ("Cc", "Cs", "Zl", "Zp") or char in _BIDI


def printable(text: str, *, newlines: bool = False) -> str:
    """``text`` with every control character shown as its escape.

    Escaped: the C0 and C1 control characters (ESC, CR, BEL, backspace, tab...)
    and DEL, the line and paragraph separators, bidirectional controls, and
    lone surrogates (an undecodable byte of a file name is shown as ``\\xff``).

    :param newlines: keep line feeds (for text of several lines, such as a
        table cell of several lines); otherwise they are shown as ``\\n``.
    """
    if text.isprintable():  # the usual case, checked in C
        return text
    return "".join(_escape(char) if _unsafe(char) and not (newlines and char == "\n") else char for char in text)
