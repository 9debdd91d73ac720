"""The code-shape check (scripts/check_code_shape.py): on the repository, and on small trees
written here that each break one rule, so the checker itself is tested."""

from __future__ import annotations

import importlib.util
import subprocess
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
SCRIPT = REPO / "scripts" / "check_code_shape.py"


def _load_checker():
    spec = importlib.util.spec_from_file_location("check_code_shape", SCRIPT)
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module
    spec.loader.exec_module(module)
    return module


shape = _load_checker()


def write_tree(root: Path, files: dict[str, str]) -> Path:
    """A crate at `root` holding `files` (path below root -> text)."""
    for name, text in files.items():
        path = root / name
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(text, encoding="utf-8")
    return root


def function(name: str, lines: int, body_line: str = "    let x = 1;") -> str:
    """A function spanning exactly `lines` lines from `fn` to its closing brace."""
    return f"fn {name}() {{\n" + (body_line + "\n") * (lines - 2) + "}\n"


def test_the_repository_has_its_code_shape():
    result = subprocess.run(
        [sys.executable, str(SCRIPT), str(REPO)], capture_output=True, text=True, check=False
    )
    assert result.returncode == 0, result.stdout + result.stderr


def test_a_clean_tree_passes(tmp_path):
    root = write_tree(
        tmp_path,
        {
            "src/lib.rs": "mod a;\nmod b;\n",
            "src/a.rs": "use crate::b::helper;\n" + function("short", 60),
            "src/b.rs": "pub fn helper() {}\n" + "// filler\n" * 497,
        },
    )
    assert shape.problems(root) == []
    assert shape.main(["check_code_shape.py", str(root)]) == 0


def test_a_file_over_500_lines_fails_and_the_export_table_is_exempt(tmp_path):
    root = write_tree(
        tmp_path,
        {
            "src/lib.rs": "mod long;\nmod fmi2;\n",
            "src/long.rs": "// line\n" * 501,
            "src/fmi2/mod.rs": "mod exports;\n",
            "src/fmi2/exports.rs": "// line\n" * 900,
        },
    )
    assert shape.problems(root) == ["src/long.rs: 501 lines, more than 500"]
    assert shape.main(["check_code_shape.py", str(root)]) == 1


def test_a_function_over_60_lines_fails(tmp_path):
    root = write_tree(
        tmp_path,
        {"src/lib.rs": function("fits", 60) + "\n" + function("too_long", 61)},
    )
    assert shape.problems(root) == ["src/lib.rs:62: fn too_long spans 61 lines, more than 60"]


@pytest.mark.parametrize(
    "tricky",
    [
        '    let s = "}}}";',
        '    let s = "escaped \\" }";',
        '    let s = r#"raw " } "#;',
        '    let s = br##"}"#}"##;',
        "    let c = '}';",
        "    let c = '\\'';",
        "    let c = b'{';",
        "    // }",
        "    /* { /* nested } */ } */",
        '    let l: &\'static str = "}";',
    ],
)
def test_braces_in_literals_and_comments_do_not_end_a_function(tmp_path, tricky):
    # Each line would close the function early (or never) if its brace counted.
    text = function("first", 30, tricky) + function("second", 61)
    root = write_tree(tmp_path, {"src/lib.rs": text})
    assert shape.problems(root) == ["src/lib.rs:31: fn second spans 61 lines, more than 60"]


def test_a_declaration_without_a_body_is_not_a_function_body(tmp_path):
    text = "trait T {\n    fn declared(&self) -> [u8; 2];\n}\n" + function("short", 10)
    root = write_tree(tmp_path, {"src/lib.rs": text})
    assert shape.problems(root) == []


#: Import graphs: (files, the problems they have).
IMPORT_GRAPHS = {
    "a two-file cycle through use and a path in code": (
        {
            "src/lib.rs": "mod a;\nmod b;\n",
            "src/a.rs": "use crate::b::Thing;\npub fn f(_: Thing) {}\n",
            "src/b.rs": "pub struct Thing;\npub fn g() {\n    crate::a::f(Thing);\n}\n",
        },
        ["import cycle: src/a.rs -> src/b.rs -> src/a.rs"],
    ),
    "a cycle through super paths and a grouped, renamed use": (
        {
            "src/lib.rs": "mod m;\n",
            "src/m/mod.rs": "mod x;\nmod y;\n",
            "src/m/x.rs": "use super::{y::{Y as Why}, other};\n",
            "src/m/y.rs": "pub struct Y;\nfn g() {\n    let _ = super::x::X;\n}\n",
        },
        ["import cycle: src/m/x.rs -> src/m/y.rs -> src/m/x.rs"],
    ),
    "a parent declaring, re-exporting and using its children": (
        {
            "src/lib.rs": "pub mod p;\nuse p::Thing;\n",
            "src/p/mod.rs": "mod child;\npub use child::Thing;\nuse self::child::helper;\n",
            "src/p/child.rs": "use super::Shared;\npub struct Thing;\npub fn helper() {}\n",
        },
        [],
    ),
    "paths in doc comments, strings, comments and a tests module": (
        {
            "src/lib.rs": "mod a;\nmod b;\n",
            "src/a.rs": "use crate::b::g;\n",
            "src/b.rs": (
                "/// See [`crate::a::f`].\npub fn g() {\n"
                '    let _ = "crate::a::f";\n    // crate::a::f();\n}\n'
                "#[cfg(test)]\nmod tests {\n    use super::*;\n}\n"
            ),
        },
        [],
    ),
    "a #[path] tests file, a child of the module declaring it": (
        {
            "src/lib.rs": "mod a;\n",
            "src/a.rs": '#[cfg(test)]\n#[path = "a_tests.rs"]\nmod tests;\n',
            "src/a_tests.rs": "use super::*;\nuse crate::a::thing;\n",
        },
        [],
    ),
}


@pytest.mark.parametrize("case", IMPORT_GRAPHS)
def test_import_cycles_between_files_are_found(tmp_path, case):
    files, expected = IMPORT_GRAPHS[case]
    assert shape.problems(write_tree(tmp_path, files)) == expected
