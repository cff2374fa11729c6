"""scripts/readme_blocks.py, the CI check that runs README.md's python blocks: it fails on a
failing block, runs blocks in order in one namespace, honours the skip marker, and refuses a
file without python blocks. For its C++ mode (--cpp PREFIX, which needs an installed package):
the rule that turns a block into a program; scripts/test.sh runs its --self-test (broken
blocks reported with their lines) against the package it installs."""

import pathlib
import subprocess
import sys

SCRIPT = pathlib.Path(__file__).resolve().parents[2] / "scripts" / "readme_blocks.py"


def run(tmp_path, text):
    md = tmp_path / "doc.md"
    md.write_text(text, encoding="utf-8")
    return subprocess.run([sys.executable, str(SCRIPT), str(md)], capture_output=True, text=True, timeout=60)


def test_blocks_run_in_order_in_one_namespace(tmp_path):
    out = run(tmp_path, "# t\n\n```python\nx = 2\n```\n\ntext\n\n```python\nassert x == 2\n```\n\n```bash\nexit 1\n```\n")
    assert out.returncode == 0, out.stderr
    assert "2 python blocks ran" in out.stdout


def test_a_failing_block_fails_the_check(tmp_path):
    out = run(tmp_path, "```python\nx = 1\n```\n\n```python\nraise RuntimeError('boom')\n```\n")
    assert out.returncode == 1
    assert "block 2 (line 6) failed" in out.stderr and "boom" in out.stderr


def test_skip_marker(tmp_path):
    out = run(tmp_path, "<!-- readme-blocks: skip (needs a robot) -->\n```python\nraise RuntimeError\n```\n"
                        "```python\nok = True\n```\n")
    assert out.returncode == 0, out.stderr
    assert "block 1 (line 3) skipped by marker" in out.stdout and "1 python blocks ran, 1 skipped" in out.stdout


def test_no_python_blocks_is_a_failure(tmp_path):
    out = run(tmp_path, "# nothing\n\n```bash\necho hi\n```\n")
    assert out.returncode == 1
    assert "no python blocks found" in out.stderr


def script_module():
    sys.path.insert(0, str(SCRIPT.parent))
    try:
        import readme_blocks
    finally:
        sys.path.pop(0)
    return readme_blocks


def test_readme_has_runnable_blocks():
    readme = SCRIPT.parent.parent / "README.md"
    text = readme.read_text(encoding="utf-8")
    blocks = script_module().python_blocks(text)
    assert len([b for b in blocks if not b[2]]) >= 4
    cpp = script_module().cpp_blocks(text)
    assert len([b for b in cpp if not b[2]]) >= 2


def test_cpp_blocks_and_their_lines():
    text = "# t\n\n```cpp\nint a;\n```\n\n<!-- readme-blocks: skip (shape) -->\n```c++\n...\n```\n```python\nx=1\n```\n"
    assert script_module().cpp_blocks(text) == [(4, "int a;", False), (9, "...", True)]


def test_cpp_fragment_becomes_main_after_its_leading_includes():
    code = "#include <directik/robot.hpp>\n// a comment\n\nint n = 2;\n#ifdef X\nn = 3;\n#endif"
    program = script_module().cpp_program(code, 10, "README.md")
    assert program.split("\n") == [
        '#line 10 "README.md"', "#include <directik/robot.hpp>", "// a comment", "",
        "int main() {",
        '#line 13 "README.md"', "int n = 2;", "#ifdef X", "n = 3;", "#endif",
        '#line 17 "README.md"', "return 0; }", ""]


def test_cpp_block_with_main_is_built_as_written():
    code = "#include <cstdio>\nint main(int argc, char**) { return argc - 1; }"
    program = script_module().cpp_program(code, 5, "doc.md")
    assert program == '#line 5 "doc.md"\n' + code + "\n"


def test_cpp_mode_refuses_a_file_without_cpp_blocks(tmp_path):
    md = tmp_path / "doc.md"
    md.write_text("```python\nx = 1\n```\n", encoding="utf-8")
    out = subprocess.run([sys.executable, str(SCRIPT), "--cpp", str(tmp_path / "no_prefix"), "--build",
                          str(tmp_path / "b"), str(md)], capture_output=True, text=True, timeout=60)
    assert out.returncode == 1
    assert "no cpp blocks found" in out.stderr
