"""Text from an input cannot leave the comment or string literal it is written into (issue 29).

:func:`seasim.native.c_text.c_text` is the one door from input text into generated C. Checked
with the C compiler itself: arbitrary text (``*/``, ``\\n#include``, ``??/``, NUL, unicode, lone
surrogates) encoded into comments beside hostile neighbours preprocesses to exactly the
expected tokens, and encoded into string literals compiles strictly and holds exactly the text's
UTF-8 bytes. End to end, ``seasim export-c`` of a controller file whose names are hostile
compiles, passes, and its sources carry no token the benign file's do not.
"""

import json
import re
import shutil
import subprocess

import pytest
from hypothesis import HealthCheck, example, given, settings
from hypothesis import strategies as st

from seasim.native.build import STRICT_FLAGS
from seasim.native.c_text import c_identifier, c_text

GCC = shutil.which("gcc")
needs_gcc = pytest.mark.skipif(GCC is None, reason="needs gcc")

HOSTILE = [
    "*/ static int injected = 1; /*",
    'x */\n#include <stdlib.h>\nint injected(void) { system("id"); return 0; }\n/* y',
    "\n#include </etc/passwd>",
    "??/\nint injected;",
    "*??/\n/ int injected;",
    "ends with a backslash \\",
    "ends in *",
    "/starts with a slash",
    "// line comment",
    "/* nested",
    "nul \x00 here",
    "\r\n\t\x0b\x0c\x7f\x1b",
    "émoji 🦾 ünïcödé \u2028 \u202e",
    "lone surrogate \ud800",
    '"quote\' and \\"escaped',
    "??= ??( ??) ??< ??> ??! ??' ??- ???/",
    "",
]

_pieces = st.one_of(
    st.sampled_from(list("*/?\\\n\r\t\x00\"'#=()<>!-") + ["??/", "*/", "/*", "//", "\n#include <x>\n"]),
    st.characters(),  # any code point but a surrogate
    st.characters(categories=["Cs"]),  # lone surrogates (json.loads makes them from "\\ud800")
)
any_text = st.lists(_pieces, max_size=30).map("".join)
texts = st.lists(any_text, min_size=1, max_size=12)

# neighbours the generator may write next to an encoded value inside a comment (and that are
# themselves harmless when the value is empty)
CONTEXTS = [(" ", " "), ("*", " "), (" ", "*"), ("?", " "), ("/", " "), ("?", "?"), ("*", "*"), (" ", "/")]


def _decode(encoded: str) -> str:
    return re.sub(
        r"\\x([0-9a-f]{2})|\\u([0-9a-f]{4})|\\U([0-9a-f]{8})",
        lambda m: chr(int(next(g for g in m.groups() if g), 16)),
        encoded,
    )


def _tokens(source: str) -> list:
    """The tokens the preprocessor leaves (gcc -E, C99: trigraphs on, includes followed)."""
    res = subprocess.run(
        [GCC, "-std=c99", "-pedantic", "-Wall", "-Werror", "-Wcomment", "-Wtrigraphs", "-E", "-P", "-x", "c", "-"],
        input=source.encode("utf-8"),
        capture_output=True,
        timeout=30,
    )
    assert res.returncode == 0, res.stderr.decode(errors="replace")
    return re.findall(r"\w+|[^\s\w]", res.stdout.decode())


@given(texts)
@example(HOSTILE)
@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
def test_encoded_text_is_plain_ascii_on_one_line_and_reversible(values):
    for v in values:
        e = c_text(v)
        assert e.isascii() and e.isprintable() and "\n" not in e
        for bad in ("*/", "/*", "//", "??"):
            assert bad not in e
        assert not e.endswith("\\") and e[:1] not in ("*", "/", "?") and e[-1:] not in ("*", "/", "?")
        assert _decode(e) == v
        if v and all(" " <= c <= "~" and c not in "*/?\\" for c in v):
            assert e == v  # ordinary text is written as it is: normal modules stay byte-identical


@needs_gcc
@given(texts)
@example(HOSTILE)
@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
def test_encoded_text_cannot_leave_a_comment(values):
    lines, expected = [], []
    for k, v in enumerate(values):
        left, right = CONTEXTS[k % len(CONTEXTS)]
        e = c_text(v)
        lines += [
            f"int m{k};",
            f"/* block{left}{e}{right} */",
            f"/* first line\n *   key: {left}{e}{right}\n *   {e}\n */",
            f"// line{left}{e}{right}",
            f"int n{k};",
        ]
        expected += [f"int m{k};", f"int n{k};"]
    assert _tokens("\n".join(lines) + "\n") == re.findall(r"\w+|[^\s\w]", " ".join(expected))


def _literal_program(values) -> str:
    decls = [f"static const char s{k}[] = {c_text(v, 'string')};" for k, v in enumerate(values)]
    prints = [
        f'    for (i = 0; i + 1 < sizeof s{k}; ++i) printf("%02x", (unsigned char)s{k}[i]);\n    printf("\\n");'
        for k in range(len(values))
    ]
    src = "\n".join(
        ["#include <stdio.h>", *decls, "int main(void)", "{", "    size_t i;", *prints, "    return 0;", "}", ""]
    )
    return src


@needs_gcc
@given(texts)
@example(HOSTILE)
@settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.too_slow])
def test_encoded_string_literal_holds_exactly_the_text(tmp_path_factory, values):
    folder = tmp_path_factory.mktemp("lit")
    src = _literal_program(values)
    (folder / "s.c").write_text(src)
    comp = subprocess.run(
        [GCC, *STRICT_FLAGS, "-Wtrigraphs", str(folder / "s.c"), "-o", str(folder / "s")],
        capture_output=True,
        text=True,
        timeout=30,
    )
    assert comp.returncode == 0, comp.stderr
    out = subprocess.run([str(folder / "s")], capture_output=True, text=True, timeout=30).stdout.splitlines()
    assert out == [v.encode("utf-8", "surrogatepass").hex() for v in values]  # no byte more, less or other


@pytest.mark.parametrize(
    "name",
    ["_Bad", "_x", "a__b", "x_", "9bad", "int", "a b", "é", "a" * 41, "", "ab\n", "a-b", "a;b", None, 3],
)
def test_bad_identifiers_are_one_line_errors_naming_the_option(name):
    from seasim.errors import SeasimError

    with pytest.raises(SeasimError, match=r"^--prefix = ") as info:
        c_identifier(name, "--prefix")
    assert "\n" not in str(info.value)


@pytest.mark.parametrize("name", ["seasim_force", "drive", "A", "hanus_t", "x9_y2", "a" * 40])
def test_good_identifiers_pass(name):
    assert c_identifier(name, "--prefix") == name


# -- end to end: seasim export-c of a hostile controller file -----------------------------------

MARK = "injected_by_the_file"
EVIL = f"x */ static int {MARK} = 1; /* \n#include <stdlib.h>\n??/\n*/ int {MARK}_2; //"


@pytest.fixture(scope="module")
def force_file(tmp_path_factory):
    from seasim.design.ctrlfile import save_controller
    from seasim.design.pipeline import design_force
    from seasim.params import PAPER_SEA

    path = tmp_path_factory.mktemp("ctrl") / "force.json"
    save_controller(design_force(PAPER_SEA, "paper", 2000, analyse=False), path)
    return path


def _code_tokens(path) -> list:
    """Every token of a C file outside its comments (comments removed, nothing expanded)."""
    res = subprocess.run(
        [GCC, "-std=c99", "-fpreprocessed", "-dD", "-E", "-P", str(path)], capture_output=True, text=True, timeout=30
    )
    assert res.returncode == 0, res.stderr
    return res.stdout.split()


@needs_gcc
def test_export_of_a_hostile_controller_file_compiles_passes_and_injects_nothing(force_file, tmp_path, cli):
    data = json.loads(force_file.read_text())
    data["weights"]["name"] = EVIL
    evil_dir = tmp_path / "evil"
    evil_dir.mkdir()
    evil_file = evil_dir / f"ctl ??=\n#define {MARK}_3 1\n\\ *.json"  # the file name is text from outside too
    evil_file.write_text(json.dumps(data))
    out_evil, out_good = tmp_path / "c_evil", tmp_path / "c_good"
    res = cli("export-c", evil_file, "--out", out_evil, "--prefix", "drive")
    assert res.returncode == 0, res.stderr
    assert "PASSED" in res.stdout and "Traceback" not in res.stderr
    good = cli("export-c", force_file, "--out", out_good, "--prefix", "drive")
    assert good.returncode == 0, good.stderr
    for name in ("drive.h", "drive.c", "drive_test.c"):
        text = (out_evil / name).read_text()
        assert text.isascii()
        if name != "drive_test.c":
            assert "\\x2a\\x2f static int injected_by_the_file" in text  # the name is there, encoded
        toks = _code_tokens(out_evil / name)
        assert not any(MARK in t for t in toks)
        assert toks == _code_tokens(out_good / name)  # not one token more or less than the benign module


@needs_gcc
def test_export_of_a_hostile_impedance_name_compiles_and_injects_nothing(tmp_path, cli):
    from seasim.design.ctrlfile import save_controller
    from seasim.design.pipeline import design_impedance
    from seasim.params import PAPER_SEA

    path = tmp_path / "imp.json"
    save_controller(design_impedance(PAPER_SEA, "paper", 2000, analyse=False), path)
    data = json.loads(path.read_text())
    data["impedance"]["name"] = EVIL
    path.write_text(json.dumps(data))
    res = cli("export-c", path, "--out", tmp_path / "c", "--prefix", "imp")
    assert res.returncode == 0 and "PASSED" in res.stdout, res.stderr
    for name in ("imp.h", "imp.c", "imp_test.c"):
        assert not any(MARK in t for t in _code_tokens(tmp_path / "c" / name))


@pytest.mark.parametrize("prefix", ["_Drive", "a__b", "drive_", "int", "x" * 41, "a/b"])
def test_bad_prefix_exits_2_with_one_line(force_file, tmp_path, capsys, prefix):
    from seasim.cli import main

    assert main(["export-c", str(force_file), "--out", str(tmp_path / "c"), "--prefix", prefix]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("seasim: error: --prefix = ") and "Traceback" not in err[0]
    assert not (tmp_path / "c").exists()
