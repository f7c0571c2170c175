"""The task grammar's LALR tables, built ahead and shipped with skilldsl: no parser cache at run time.

Building the tables from ``grammar/skilltask.lark`` takes about half a second, more than the rest of
``skilldsl check``. So they are generated once, into ``grammar/skilltask.tables.json`` (package data), in
Lark's own serialized form (``memo_serialize``: plain data, as JSON; loaded with ``Lark.load``: nothing is
unpickled, and nothing is read from or written to a cache folder), with the SHA-256 of the grammar and the
lark version they were built from. When either differs (the grammar was edited, another lark is installed) the
parser is built from the grammar as before: slower, never different. Regenerate after editing the grammar::

    python -m skilldsl.lang.parser_tables

(tests/lang/test_parser_tables.py fails until then.) It first writes the keywords of the core decorator-shaped
node kinds (:mod:`skilldsl.lang.kinds`) into the grammar's KIND terminal.
"""

from __future__ import annotations

import hashlib
import json
import re
from importlib import resources
from pathlib import Path

import lark
from lark import Lark

#: the parser's options: both syntaxes share it (``start`` for .task files, ``expr`` inside YAML files)
OPTIONS = {"parser": "lalr", "start": ["start", "expr"], "propagate_positions": True, "maybe_placeholders": True}
GRAMMAR = "grammar/skilltask.lark"
TABLES = "grammar/skilltask.tables.json"


def grammar_text() -> str:
    return resources.files("skilldsl").joinpath(GRAMMAR).read_text(encoding="utf-8")


def grammar_digest(text: str) -> str:
    return hashlib.sha256(text.encode("utf-8")).hexdigest()


_KIND_LINE = re.compile(r"^KIND\.2: .*$", re.M)


def kind_terminal() -> str:
    """The grammar's KIND terminal: the keywords of the core decorator-shaped kinds of skilldsl.lang.kinds."""
    from skilldsl.lang.kinds import node_kinds

    keywords = "|".join(k.keyword for k in node_kinds().values() if k.generic and k.compile is None)
    return f"KIND.2: /({keywords})(?![A-Za-z0-9_])/"


def with_kinds(text: str) -> str:
    """Grammar ``text`` with its KIND terminal written from the node-kind table."""
    line = kind_terminal()
    return _KIND_LINE.sub(lambda _: line, text, count=1)


def build_parser(text: str) -> Lark:
    """The parser built from the grammar (the slow path)."""
    return Lark(text, **OPTIONS)


def serialized(parser: Lark) -> dict:
    """``parser`` in the form ``Lark.load`` reads back."""
    from lark.grammar import Rule
    from lark.lexer import TerminalDef

    data, memo = parser.memo_serialize([TerminalDef, Rule])
    return {"data": data, "memo": memo}


def shipped_tables(text: str) -> dict | None:
    """The shipped tables if they were built from ``text`` with the installed lark, else None."""
    try:
        shipped = json.loads(resources.files("skilldsl").joinpath(TABLES).read_bytes())
    except (OSError, ValueError):
        return None
    if shipped.get("grammar_sha256") != grammar_digest(text) or shipped.get("lark_version") != lark.__version__:
        return None
    return restored(shipped["tables"])


def restored(tables: dict) -> dict:
    """The serialized parser as ``Lark.load`` wants it from its JSON form: JSON has no integer keys and no
    tuples, which the parse table (state -> token -> action) and the rules' options use."""
    table = tables["data"]["parser"]["parser"]
    table["tokens"] = {int(k): v for k, v in table["tokens"].items()}
    table["states"] = {int(state): {int(token): tuple(action) for token, action in actions.items()}
                       for state, actions in table["states"].items()}
    memo = {int(k): v for k, v in tables["memo"].items()}
    for entry in memo.values():
        options = entry.get("options")
        if isinstance(options, dict) and isinstance(options.get("empty_indices"), list):
            options["empty_indices"] = tuple(options["empty_indices"])
    tables["memo"] = memo
    return tables


def load_parser() -> Lark:
    """The task grammar's parser: from the shipped tables when they fit, else built from the grammar."""
    text = grammar_text()
    tables = shipped_tables(text)
    return Lark.load(tables) if tables is not None else build_parser(text)


def tables_json(text: str) -> str:
    """The content of ``grammar/skilltask.tables.json`` for grammar ``text`` and the installed lark."""
    return json.dumps({"grammar_sha256": grammar_digest(text), "lark_version": lark.__version__,
                       "tables": serialized(build_parser(text))}, separators=(",", ":")) + "\n"


def main() -> None:
    grammar = Path(__file__).parents[1] / GRAMMAR
    text = with_kinds(grammar_text())
    if text != grammar_text():
        grammar.write_text(text, encoding="utf-8")
        print(f"wrote the node kinds into {grammar}")
    path = Path(__file__).parents[1] / TABLES
    path.write_text(tables_json(text), encoding="utf-8")
    print(f"wrote {path} (lark {lark.__version__})")


if __name__ == "__main__":
    main()
