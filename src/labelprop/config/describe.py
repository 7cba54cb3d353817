"""Every config key as one Markdown table, from the schema dataclasses and their comments.

    python -m labelprop.config.describe            # prints the table (the README embeds it)

Defaults are the composed default configuration's (config/ YAML over the dataclass defaults);
descriptions are the `# comment` after each field in src/labelprop/config/<group>.py.
"""

from __future__ import annotations

import dataclasses
import inspect
import io
import re
import tokenize
from typing import Iterator

from labelprop.config.compose import compose_config
from labelprop.config.schema import Config

SKIP = {"classes"}  # class sets are lists of classes (config/classes/*.yaml), not knobs


def field_comments(cls) -> dict[str, str]:
    """{field name: its trailing comment, else the comment lines right above it} of a dataclass."""
    comments, current, above = {}, None, []
    for token in tokenize.generate_tokens(io.StringIO(inspect.getsource(cls)).readline):
        if token.type == tokenize.NAME and token.start[1] == 4 and current is None:
            current = token.string
            if above:
                comments[current] = " ".join(above)
        elif token.type == tokenize.COMMENT:
            text = token.string.lstrip("# ").strip().lstrip("-").strip().rstrip("-").strip()
            if current is not None:
                comments[current] = text
            elif token.start[1] == 4:
                above.append(text)
        elif token.type == tokenize.NEWLINE:
            current, above = None, []
    return comments


def rows(cls=Config, prefix: str = "", values: dict | None = None) -> Iterator[tuple[str, object, str]]:
    """(dotted key, default, description) of every leaf field, nested dataclasses flattened."""
    comments = field_comments(cls)
    group = (inspect.getdoc(cls) or "").split("\n\n")[0].replace("\n", " ") if cls.__doc__ and not cls.__doc__.startswith(cls.__name__ + "(") else ""
    for f in dataclasses.fields(cls):
        key = f"{prefix}{f.name}"
        if key in SKIP:
            continue
        value = (values or {}).get(f.name)
        nested = _dataclass_of(f.type, cls)
        if nested is not None and not _is_list(f.type):
            yield from rows(nested, key + ".", value if isinstance(value, dict) else {})
            continue
        description = comments.get(f.name, "")
        if not description and nested is not None:
            description = (inspect.getdoc(nested) or "").splitlines()[0]
        yield key, value, description or (f"({group})" if group else "")


def _is_list(annotation) -> bool:
    return str(annotation).startswith(("List", "list", "typing.List"))


def _dataclass_of(annotation, owner):
    """The dataclass a field's annotation names (string annotations resolved in the owner's module)."""
    module = inspect.getmodule(owner)
    name = str(annotation)
    match = re.search(r"(?:List\[)?([A-Z]\w+)\]?$", name)
    candidate = getattr(module, match.group(1), None) if match else None
    return candidate if dataclasses.is_dataclass(candidate) else None


def _format(value) -> str:
    if isinstance(value, list) and value and isinstance(value[0], dict):
        return f"{len(value)} entries"
    text = "null" if value is None else str(value).replace("|", "\\|")
    return f"`{text}`" if len(text) < 60 else f"`{text[:57]}...`"


def markdown_table(overrides=()) -> str:
    config = compose_config(list(overrides))
    lines = ["| key | default | what it changes |", "| --- | --- | --- |"]
    for key, value, description in rows(Config, "", config):
        lines.append(f"| `{key}` | {_format(value)} | {description.replace('|', '/')} |")
    return "\n".join(lines) + "\n"


if __name__ == "__main__":
    print(markdown_table(), end="")
