"""A griffe extension for the API reference: meshloom's docstrings are prose written for ``help()``,
read by static analysis (no compiled module needed). This makes them read well as Markdown without
changing them in the code.

- Parameter and attribute lists (``periodic_i: O-grid, ...`` or ``points    float64 (n, 2)``, one
  entry per line, continued on indented lines) become Markdown lists, one item per entry, where
  Markdown would run them together into one paragraph; only lines that start with the names of the
  function's parameters or the class's attributes count.
- ``<`` outside code is escaped (``"periodic_<label>"`` is text, not an HTML tag), and so is the
  ``[`` of ``data[k][j]`` (indexing, not a cross-reference); Sphinx roles (``:func:`x```) and the
  ``::`` of literal blocks are dropped.
- An attribute without a docstring takes its trailing comment as one, or else the comment right
  above it: dataclass fields and constants are documented that way here
  (``iterations: int  # outer (Picard) iterations``).
- A name bound to an object of the compiled module (``Polyline = _s.Polyline`` with
  ``from .._core import structured as _s``) says so and gets the label "compiled", since static
  analysis cannot read the compiled docstring; ``help()`` on the object shows it.
"""
from __future__ import annotations

import io
import re
import tokenize

import griffe

_NAME = r"[A-Za-z_][A-Za-z0-9_]*"
_ENTRY = re.compile(rf"^(?P<names>{_NAME}(?:\s*(?:,|/|\band\b)\s*{_NAME})*)(?::\s+|\s{{2,}})(?P<text>\S.*)$")
_CODE_SPAN = re.compile(r"(``.+?``|`[^`]+`)", re.S)


def _escape(text: str) -> str:
    """``text`` with < and ][ outside code spans escaped and Sphinx roles dropped."""
    text = re.sub(r":(?:func|class|meth|mod|attr|data|obj):(?=`)", "", text)
    parts = _CODE_SPAN.split(text)
    for k in range(0, len(parts), 2):  # the even parts are outside code spans
        # data[k][j] is indexing, not a cross-reference
        parts[k] = parts[k].replace("<", "&lt;").replace("][", "]\\[")
    return "".join(parts)


def markdown(text: str, names: set[str]) -> str:
    """A docstring as Markdown (see the module documentation)."""
    lines = text.split("\n")
    out: list[tuple[str, bool]] = []  # (line, whether it is text to escape: not a code block)
    in_code = False   # an indented block after a blank line: kept as it is (a code block)
    in_list = False   # inside a list made from entries
    for k, line in enumerate(lines):
        if not line.strip():
            out.append((line, not in_code))
            in_list = False
            continue
        previous_blank = k == 0 or not lines[k - 1].strip()
        if line.startswith("    ") and (previous_blank or in_code) and not in_list:
            in_code = True
            out.append((line, False))
            continue
        in_code = False
        entry = _ENTRY.match(line)
        if entry and names and all(n in names for n in re.findall(_NAME, entry["names"]) if n != "and"):
            if out and out[-1][0].strip() and not in_list:
                out.append(("", True))  # a list needs a blank line before it
            out.append((f"- `{entry['names']}`: {entry['text']}", True))
            in_list = True
        elif in_list:
            out.append(("    " + line.strip(), True))
        else:
            out.append((line, True))
    # Escape runs of text lines together: a code span may continue on the next line.
    chunks, run = [], []
    for line, is_text in out + [("", False)]:
        if is_text:
            run.append(line)
            continue
        if run:
            chunks.append(_escape("\n".join(run)))
            run = []
        chunks.append(line)
    return re.sub(r"(?<=\S)::$", ":", "\n".join(chunks[:-1]), flags=re.M)


def _trailing_comment(lines: list[str]) -> str:
    """The comment ending the first line of ``lines`` (the last line of an assignment), with the
    comment-only lines right below it that start in the same column."""
    try:
        tokens = list(tokenize.generate_tokens(io.StringIO(lines[0] + "\n").readline))
    except (tokenize.TokenError, IndentationError, SyntaxError):
        return ""
    comments = [t for t in tokens if t.type == tokenize.COMMENT]
    if not comments:
        return ""
    column = comments[0].start[1]
    parts = [comments[0].string[1:].strip()]
    for line in lines[1:]:
        if len(line) > column and line[:column].strip() == "" and line[column] == "#":
            parts.append(line[column + 1:].strip())
        else:
            break
    return " ".join(p for p in parts if p)


def _comment_above(lines: list[str], lineno: int) -> str:
    """The comment lines right above line ``lineno`` (1-based), at its indentation."""
    line = lines[lineno - 1]
    indent = line[:len(line) - len(line.lstrip())]
    parts = []
    for above in reversed(lines[:lineno - 1]):
        if not above.startswith(indent + "#") or above[len(indent) + 1:].strip("-= ") == "":
            break
        parts.insert(0, above[len(indent) + 1:].strip())
    return " ".join(parts)


class MeshloomDocs(griffe.Extension):
    def on_attribute_instance(self, *, node, attr: griffe.Attribute, agent, **kwargs) -> None:
        if attr.docstring is not None:
            attr.docstring.value = markdown(attr.docstring.value, set())
            return
        if attr.lineno is None:
            return
        module = attr.module
        value = str(attr.value) if attr.value is not None else ""
        head = value.split(".", 1)[0]
        target = module.imports.get(head, "")
        if target.startswith("meshloom._core") and "(" not in value:
            compiled = target + value[len(head):]
            attr.docstring = griffe.Docstring(
                f"Compiled from C++: `{compiled}` (its own documentation: `help({module.path}.{attr.name})`).",
                parent=attr)
            attr.labels.add("compiled")
            return
        end = attr.endlineno or attr.lineno
        comment = _trailing_comment(module.lines[end - 1:end + 3]) or _comment_above(module.lines, attr.lineno)
        if comment:
            attr.docstring = griffe.Docstring(_escape(comment), parent=attr)

    def on_function_instance(self, *, node, func: griffe.Function, agent, **kwargs) -> None:
        if func.docstring is not None:
            names = {p.name for p in func.parameters} - {"self", "cls"}
            func.docstring.value = markdown(func.docstring.value, names)

    def on_class_members(self, *, node, cls: griffe.Class, agent, **kwargs) -> None:
        if cls.docstring is not None:
            names = {name for name, member in cls.members.items() if not member.is_alias and member.is_attribute}
            cls.docstring.value = markdown(cls.docstring.value, names)

    def on_module_members(self, *, node, mod: griffe.Module, agent, **kwargs) -> None:
        if mod.docstring is not None:
            mod.docstring.value = markdown(mod.docstring.value, set())
