"""Code-shape check of the Rust sources under src/: file length, function length, import cycles.

Fails (exit 1) with one line per problem when
- a file under src/ is longer than MAX_FILE_LINES lines (the FMI export table is exempt),
- a function under src/ spans more than MAX_FN_LINES lines, from its `fn` line to its closing
  brace,
- the modules (files) of src/ import each other in a cycle: an edge is a `use crate::..`,
  `use super::..`, `use self::..` or a `crate::`/`super::` path in code naming an item of
  another file's module. A module naming its own submodules (declaring, re-exporting or using
  them) is composition, not a dependency back, so edges into a module's own descendants are
  not counted; a child using its parent is.

The Rust text is read with its comments, strings (raw ones included) and char literals blanked,
so braces and paths inside them count for nothing.

Usage: check_code_shape.py [ROOT]  (ROOT holds src/; default: the repository of this script)
"""

from __future__ import annotations

import re
import sys
from dataclasses import dataclass, field
from pathlib import Path

MAX_FILE_LINES = 500
MAX_FN_LINES = 60
#: Files allowed over MAX_FILE_LINES, relative to ROOT: the one table of exported C functions.
LONG_FILES_ALLOWED = {"src/fmi2/exports.rs"}

_IDENT = re.compile(r"[A-Za-z_][A-Za-z0-9_]*")


def blank_literals(text: str) -> str:
    """`text` with comments, string and char literals replaced by spaces (newlines kept)."""
    out: list[str] = []
    i, n = 0, len(text)

    def blank(chunk: str) -> str:
        return "".join(c if c == "\n" else " " for c in chunk)

    while i < n:
        c = text[i]
        if text.startswith("//", i):
            end = text.find("\n", i)
            end = n if end < 0 else end
            out.append(blank(text[i:end]))
            i = end
        elif text.startswith("/*", i):
            end = _block_comment_end(text, i)
            out.append(blank(text[i:end]))
            i = end
        elif (raw := _RAW_STRING.match(text, i)) and not _ident_before(text, i):
            hashes = raw.group(1)
            close = text.find('"' + hashes, raw.end())
            end = n if close < 0 else close + 1 + len(hashes)
            out.append(blank(text[i:end]))
            i = end
        elif c == '"' or (_PREFIXED_STRING.match(text, i) and not _ident_before(text, i)):
            start = text.index('"', i)
            end = _quoted_end(text, start + 1, '"')
            out.append(blank(text[i:end]))
            i = end
        elif c == "'" or (text.startswith("b'", i) and not _ident_before(text, i)):
            end = _char_literal_end(text, i + (1 if c == "'" else 2))
            if end is None:  # a lifetime or a label
                out.append(c)
                i += 1
            else:
                out.append(blank(text[i:end]))
                i = end
        else:
            out.append(c)
            i += 1
    return "".join(out)


_RAW_STRING = re.compile(r'(?:br|cr|r)(#*)"')
_PREFIXED_STRING = re.compile(r'[bc]"')


def _ident_before(text: str, i: int) -> bool:
    """Whether the character before `i` continues an identifier (so `i` starts no prefix)."""
    return i > 0 and (text[i - 1].isalnum() or text[i - 1] == "_")


def _block_comment_end(text: str, i: int) -> int:
    """End of the (nested) block comment starting at `i`."""
    depth, j = 0, i
    while j < len(text):
        if text.startswith("/*", j):
            depth, j = depth + 1, j + 2
        elif text.startswith("*/", j):
            depth, j = depth - 1, j + 2
            if depth == 0:
                return j
        else:
            j += 1
    return len(text)


def _quoted_end(text: str, j: int, quote: str) -> int:
    """End (one past the closing quote) of a literal whose body starts at `j`."""
    while j < len(text):
        if text[j] == "\\":
            j += 2
        elif text[j] == quote:
            return j + 1
        else:
            j += 1
    return len(text)


def _char_literal_end(text: str, j: int) -> int | None:
    """End of a char literal whose body starts at `j`, or None for a lifetime or label."""
    if j < len(text) and text[j] == "\\":
        return _quoted_end(text, j, "'")
    if j + 1 < len(text) and text[j + 1] == "'" and text[j] != "\n":
        return j + 2
    return None


def matching_brace(code: str, open_at: int) -> int:
    """Index of the `}` closing the `{` at `open_at` in blanked code (or the end)."""
    depth = 0
    for j in range(open_at, len(code)):
        if code[j] == "{":
            depth += 1
        elif code[j] == "}":
            depth -= 1
            if depth == 0:
                return j
    return len(code) - 1


def _line_of(code: str, index: int) -> int:
    return code.count("\n", 0, index) + 1


def long_functions(code: str, limit: int = MAX_FN_LINES) -> list[tuple[str, int, int]]:
    """`(name, first line, line count)` of every function with a body over `limit` lines."""
    found = []
    for m in re.finditer(r"\bfn\s+(\$?[A-Za-z_][A-Za-z0-9_]*)", code):
        body = _body_start(code, m.end())
        if body is None:
            continue
        first, last = _line_of(code, m.start()), _line_of(code, matching_brace(code, body))
        if last - first + 1 > limit:
            found.append((m.group(1), first, last - first + 1))
    return found


def _body_start(code: str, j: int) -> int | None:
    """Where the body `{` of a signature starting at `j` is; None for a declaration (`;`)."""
    depth = 0
    while j < len(code):
        c = code[j]
        if c in "([":
            depth += 1
        elif c in ")]":
            depth -= 1
        elif depth == 0 and c == "{":
            return j
        elif depth == 0 and c == ";":
            return None
        j += 1
    return None


@dataclass
class SourceFile:
    """One Rust file of src/ and what the import graph needs of it."""

    path: Path
    module: tuple[str, ...]
    code: str
    #: (inline module path, Rust path segments) of every crate/super/self path it names.
    paths: list[tuple[tuple[str, ...], list[str]]] = field(default_factory=list)


def module_of(relative: Path) -> tuple[str, ...] | None:
    """The module path of a file below src/ by the standard layout; None for a binary."""
    parts = list(relative.with_suffix("").parts)
    if parts[0] == "bin" or parts in (["main"],):
        return None
    if parts[-1] in ("lib", "mod"):
        parts = parts[:-1]
    return tuple(parts)


def read_sources(src: Path) -> list[SourceFile]:
    """Every library file under `src`, with its module path (`#[path]` declarations honoured)."""
    files = {}
    for path in sorted(src.rglob("*.rs")):
        module = module_of(path.relative_to(src))
        if module is not None:
            code = blank_literals(path.read_text(encoding="utf-8"))
            files[path.resolve()] = SourceFile(path, module, code)
    declared = re.compile(r'#\[path\s*=\s*"([^"]+)"\]\s*(?:pub(?:\([^)]*\))?\s+)?mod\s+(\w+)\s*;')
    for source in list(files.values()):
        raw = source.path.read_text(encoding="utf-8")
        for m in declared.finditer(raw):
            target = (source.path.parent / m.group(1)).resolve()
            if target in files:
                files[target].module = source.module + (m.group(2),)
    return list(files.values())


def inline_modules(code: str) -> list[tuple[int, int, str]]:
    """`(start, end, name)` of every inline `mod name { .. }` block."""
    return [
        (m.end() - 1, matching_brace(code, m.end() - 1), m.group(1))
        for m in re.finditer(r"\bmod\s+(\w+)\s*\{", code)
    ]


def _scope_at(blocks: list[tuple[int, int, str]], index: int) -> tuple[str, ...]:
    return tuple(name for start, end, name in blocks if start < index < end)


def use_trees(code: str) -> list[tuple[int, list[str]]]:
    """`(position, path segments)` of every path a `use` declaration imports."""
    found = []
    for m in re.finditer(r"\buse\s+([^;]*);", code):
        tree = re.sub(r"\s+", "", re.sub(r"\s+as\s+\w+", "", m.group(1)))
        for path in _expand(tree):
            found.append((m.start(), path))
    return found


def _expand(tree: str) -> list[list[str]]:
    """The paths of a use tree such as `a::{b, c::{d, e as f}}` (aliases dropped)."""
    if "{" not in tree:
        return [[s for s in tree.split("::") if s and s != "*"]]
    prefix, _, rest = tree.partition("{")
    inner = rest[: rest.rfind("}")]
    items, depth, start = [], 0, 0
    for k, c in enumerate(inner):
        depth += c == "{"
        depth -= c == "}"
        if c == "," and depth == 0:
            items.append(inner[start:k])
            start = k + 1
    items.append(inner[start:])
    head = [s for s in prefix.split("::") if s]
    paths = []
    for item in filter(None, items):
        for tail in _expand(item):
            paths.append(head + [s for s in tail if s != "self"])
    return paths


def code_paths(code: str) -> list[tuple[int, list[str]]]:
    """`(position, segments)` of every `crate::..`, `super::..` and `self::..` path in code."""
    pattern = r"(?<![\w:])((?:crate|super|self)(?:::[A-Za-z_]\w*)+)"
    return [(m.start(), m.group(1).split("::")) for m in re.finditer(pattern, code)]


def resolve(scope: tuple[str, ...], segments: list[str], children: set[str]) -> tuple[str, ...]:
    """The absolute path a Rust path names, seen from module `scope`; () for another crate."""
    if not segments:
        return ()
    head, rest = segments[0], segments[1:]
    if head == "crate":
        return tuple(rest)
    if head in ("super", "self"):
        base = scope
        while segments and segments[0] in ("super", "self"):
            if segments[0] == "super":
                base = base[:-1]
            segments = segments[1:]
        return base + tuple(segments)
    if head in children:
        return scope + tuple(segments)
    return ()


def import_edges(sources: list[SourceFile]) -> dict[str, set[str]]:
    """File -> files it depends on (its own descendants left out)."""
    by_module = {s.module: s for s in sources}
    modules = set(by_module)
    graph: dict[str, set[str]] = {str(s.path): set() for s in sources}
    for s in sources:
        blocks = inline_modules(s.code)
        children = {m[-1] for m in modules if m and m[:-1] == s.module}
        for position, segments in use_trees(s.code) + code_paths(s.code):
            scope = s.module + _scope_at(blocks, position)
            named = resolve(scope, segments, children | {b[2] for b in blocks})
            target = _owning_module(named, modules)
            if target is None or target[: len(s.module)] == s.module:
                continue
            graph[str(s.path)].add(str(by_module[target].path))
    return graph


def _owning_module(path: tuple[str, ...], modules: set[tuple[str, ...]]) -> tuple | None:
    """The longest file module that `path` starts with."""
    if not path:
        return None
    for k in range(len(path), -1, -1):
        if path[:k] in modules:
            return path[:k]
    return None


def cycles(graph: dict[str, set[str]]) -> list[tuple[list[str], list[str]]]:
    """Each strongly connected component of more than one file, with one cycle through it."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on_stack: set[str] = set()
    components: list[list[str]] = []

    def visit(v: str) -> None:
        index[v] = low[v] = len(index)
        stack.append(v)
        on_stack.add(v)
        for w in sorted(graph[v]):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on_stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            component = []
            while True:
                w = stack.pop()
                on_stack.discard(w)
                component.append(w)
                if w == v:
                    break
            if len(component) > 1:
                components.append(component)

    limit = sys.getrecursionlimit()
    sys.setrecursionlimit(max(limit, 10 * len(graph) + 100))
    try:
        for v in sorted(graph):
            if v not in index:
                visit(v)
    finally:
        sys.setrecursionlimit(limit)
    return [(sorted(c), _cycle_within(graph, set(c))) for c in components]


def _cycle_within(graph: dict[str, set[str]], component: set[str]) -> list[str]:
    """A shortest cycle through the smallest file of a strongly connected component."""
    start = min(component)
    previous = {start: None}
    frontier = [start]
    while frontier:
        following = []
        for v in frontier:
            for w in sorted(graph[v] & component):
                if w == start:
                    path = [v]
                    while previous[path[-1]] is not None:
                        path.append(previous[path[-1]])
                    return list(reversed(path))
                if w not in previous:
                    previous[w] = v
                    following.append(w)
        frontier = following
    return sorted(component)


def problems(root: Path) -> list[str]:
    """Every code-shape problem of the tree at `root`, one sentence each."""
    root = root.resolve()
    src = root / "src"
    found = []
    for path in sorted(src.rglob("*.rs")):
        relative = path.relative_to(root).as_posix()
        text = path.read_text(encoding="utf-8")
        lines = text.count("\n") + (0 if text.endswith("\n") or not text else 1)
        if lines > MAX_FILE_LINES and relative not in LONG_FILES_ALLOWED:
            found.append(f"{relative}: {lines} lines, more than {MAX_FILE_LINES}")
        for name, line, count in long_functions(blank_literals(text)):
            found.append(
                f"{relative}:{line}: fn {name} spans {count} lines, more than {MAX_FN_LINES}"
            )
    for component, cycle in cycles(import_edges(read_sources(src))):
        names = [Path(p).relative_to(root).as_posix() for p in cycle]
        line = "import cycle: " + " -> ".join(names + names[:1])
        if len(component) > len(cycle):
            others = sorted(Path(p).relative_to(root).as_posix() for p in component)
            line += f" (one of the cycles among {', '.join(others)})"
        found.append(line)
    return found


def main(argv: list[str]) -> int:
    root = Path(argv[1]) if len(argv) > 1 else Path(__file__).resolve().parent.parent
    found = problems(root)
    for line in found:
        print(line)
    if found:
        print(f"code shape: {len(found)} problem(s)", file=sys.stderr)
        return 1
    print("code shape: files, functions and module imports within the limits")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
