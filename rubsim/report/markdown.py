"""Text from a results file made safe to put into Markdown: it reads as the text it is.

A rig name, a station label or an option value comes from a file that anyone may have written;
put verbatim into ``report.md`` it could open a link, an image, raw HTML or break a table.
"""

from __future__ import annotations

import html
import re
import unicodedata

#: Characters with a meaning inside a Markdown line or table cell (GitHub flavour, with math).
_SPECIAL = re.compile(r"([\\`*_\[\]|~#$])")


def md_text(value: object) -> str:
    """``value`` as literal Markdown text on one line.

    Control characters (newlines included) become spaces, ``& < >`` HTML entities, and the
    Markdown specials ``\\ ` * _ [ ] | ~ # $`` are backslash-escaped.

    Parameters
    ----------
    value : object
        Anything; it is converted with ``str``.

    Returns
    -------
    str
    """
    text = "".join(" " if unicodedata.category(c).startswith("C") else c for c in str(value))
    return _SPECIAL.sub(r"\\\1", html.escape(text, quote=False))
