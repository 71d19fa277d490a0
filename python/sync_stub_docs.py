"""Copies the docstrings of the compiled extension ``hypersnake._core`` (written once, in the
Rust bindings) into its hand-written stub ``hypersnake/_core.pyi``, so that editors and the
API reference show them. Run after changing a docstring in ``crates/hypersnake-py``:

    python3 python/sync_stub_docs.py          # rewrites python/hypersnake/_core.pyi

The test suite checks that the stub is in sync (``test_stubs_carry_the_docstrings``).
"""

from __future__ import annotations

import ast
import inspect
import pathlib
import sys
from typing import Any, List, Optional, Tuple

STUB = pathlib.Path(__file__).resolve().parent / "hypersnake" / "_core.pyi"


def _runtime_doc(owner: Any, name: str) -> Optional[str]:
    if owner is None:
        return None
    member = getattr(owner, name, None)
    if member is None:
        return None
    doc = getattr(member, "__doc__", None)
    if not isinstance(doc, str) or not doc.strip():
        return None
    # Classes without a docstring of their own inherit none, but builtins say what they are.
    if inspect.isclass(member) and doc == getattr(type, "__doc__", None):
        return None
    return inspect.cleandoc(doc)


def _docstring_lines(doc: str, indent: int) -> List[str]:
    pad = " " * indent
    quote = 'r"""' if "\\" in doc else '"""'
    lines = doc.splitlines()
    if len(lines) == 1:
        return [f"{pad}{quote}{lines[0]}\"\"\""]
    out = [f"{pad}{quote}{lines[0]}"]
    out += [f"{pad}{line}" if line else "" for line in lines[1:]]
    out.append(f'{pad}"""')
    return out


def _is_docstring(node: ast.stmt) -> bool:
    return isinstance(node, ast.Expr) and isinstance(node.value, ast.Constant) and isinstance(node.value.value, str)


def _is_ellipsis(node: ast.stmt) -> bool:
    return isinstance(node, ast.Expr) and isinstance(node.value, ast.Constant) and node.value.value is Ellipsis


def synced(text: str) -> str:
    """The stub ``text`` with every class, function, method and property that has a runtime
    docstring carrying exactly that docstring."""
    import hypersnake._core as core

    tree = ast.parse(text)
    edits: List[Tuple[int, int, List[str], Optional[Tuple[int, str]]]] = []
    seen = set()

    def visit(nodes: List[ast.stmt], owner: Any, prefix: str) -> None:
        for node in nodes:
            if not isinstance(node, (ast.ClassDef, ast.FunctionDef)):
                continue
            name = node.name
            if name.startswith("__") or (prefix + name) in seen:
                continue
            seen.add(prefix + name)
            doc = _runtime_doc(owner, name)
            if isinstance(node, ast.ClassDef):
                visit(node.body, getattr(owner, name, None), f"{prefix}{name}.")
            if doc is None:
                continue
            indent = node.col_offset + 4
            body = node.body
            new = _docstring_lines(doc, indent)
            if _is_docstring(body[0]):
                edits.append((body[0].lineno, body[0].end_lineno or body[0].lineno, new, None))
            elif _is_ellipsis(body[0]) and len(body) == 1:
                # `def f(...) -> T: ...` on one line: drop the `...`, the docstring is the body.
                line = body[0].lineno
                edits.append((line + 1, line, new, (line, "...")))
            else:
                first = min([body[0].lineno] + [d.lineno for d in getattr(body[0], "decorator_list", [])])
                edits.append((first, first - 1, new, None))

    visit(tree.body, core, "")
    lines = text.splitlines()
    for start, end, new, strip in sorted(edits, key=lambda e: e[0], reverse=True):
        if strip is not None:
            row = strip[0] - 1
            stripped = lines[row].rstrip()
            assert stripped.endswith(": ..."), lines[row]
            lines[row] = stripped[: -len(" ...")]
        lines[start - 1 : end] = new
    return "\n".join(lines) + "\n"


def main() -> int:
    text = STUB.read_text()
    new = synced(text)
    if new != text:
        STUB.write_text(new)
        print(f"updated {STUB}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
