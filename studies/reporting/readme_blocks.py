"""Generated blocks of a markdown file, between ``<!-- report:NAME -->`` and ``<!-- /report:NAME -->``.

Everything outside the markers is prose and stays as written; everything inside belongs to the
generator named NAME and is replaced whole.
"""

from __future__ import annotations

import re

OPEN = re.compile(r"^<!-- report:([a-z0-9_]+) -->$", re.MULTILINE)


class BlockError(ValueError):
    """The markers are unbalanced, unknown or repeated."""


def _close(name: str) -> str:
    return f"<!-- /report:{name} -->"


def find_blocks(text: str) -> dict[str, tuple[int, int]]:
    """Name -> (start, end) of each block's content, in file order."""
    out: dict[str, tuple[int, int]] = {}
    for m in OPEN.finditer(text):
        name = m.group(1)
        if name in out:
            raise BlockError(f"report block {name!r} appears twice")
        end = text.find("\n" + _close(name), m.end())
        if end < 0:
            raise BlockError(f"report block {name!r} has no closing {_close(name)}")
        out[name] = (m.end() + 1, end + 1)
    return out


def block_text(text: str) -> dict[str, str]:
    """Name -> the block's current content."""
    return {name: text[a:b] for name, (a, b) in find_blocks(text).items()}


def replace_blocks(text: str, contents: dict[str, str]) -> str:
    """``text`` with each named block's content replaced (each content ends with a newline)."""
    spans = find_blocks(text)
    missing = sorted(set(contents) - set(spans))
    if missing:
        raise BlockError(f"the file has no report block {missing[0]!r}")
    out, last = [], 0
    for name, (a, b) in sorted(spans.items(), key=lambda kv: kv[1]):
        if name not in contents:
            continue
        body = contents[name] if contents[name].endswith("\n") else contents[name] + "\n"
        out += [text[last:a], body]
        last = b
    out.append(text[last:])
    return "".join(out)
