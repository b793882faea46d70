"""The README's first lines are the two commands a new user runs; CI runs the second one."""

import re
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def readme_commands() -> list[str]:
    text = (ROOT / "README.md").read_text()
    return re.findall(r"```sh\n(.*?)\n```", text, re.S)[:2]


def test_readme_opens_with_install_and_test_commands():
    lines = (ROOT / "README.md").read_text().splitlines()
    assert lines[0].startswith("# ")
    install, test = readme_commands()
    assert "pip install" in install and "freeform render" in install
    assert "pip install" in test and "pytest" in test
    # the first fenced block is right under the title
    assert lines[2] == "```sh" and lines[3] == install


def test_ci_runs_the_readme_test_command():
    _, test = readme_commands()
    ci = (ROOT / ".ci" / "run").read_text()
    assert test in ci.splitlines()


def test_readme_picture_exists():
    text = (ROOT / "README.md").read_text()
    pics = re.findall(r"!\[[^\]]*\]\(([^)]+)\)", text)
    assert pics and all((ROOT / p).is_file() for p in pics)
