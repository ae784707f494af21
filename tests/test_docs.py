"""docs/api.md and docs/cli.md: their examples hold, and they cover every public name and every option.

The examples run as doctests in a child process each (they seed OMPL, and
the CLI examples start child processes of their own). The coverage tests
read the package and the argument parser, so a name added to
``ptr_ompl.__all__``, a post-processor registered in ``POST_PROCESSORS`` or an
option added to ``ptr-ompl`` fails here until the docs describe it.
"""

import argparse
import importlib
import inspect
import pkgutil
import re
import subprocess
import sys
from pathlib import Path

import pytest

import ptr_ompl
from ptr_ompl.cli import build_parser

ROOT = Path(__file__).resolve().parent.parent
DOCS = ROOT / "docs"
API = (DOCS / "api.md").read_text(encoding="utf-8")
CLI = (DOCS / "cli.md").read_text(encoding="utf-8")
TIMEOUT = 300  # seconds; the CLI examples start a dozen interpreters on a shared machine


def registered_post_processors():
    """``POST_PROCESSORS`` after importing every ptr_ompl module, so that every one has registered."""
    for info in pkgutil.walk_packages(ptr_ompl.__path__, "ptr_ompl."):
        if not info.name.endswith("__main__"):
            importlib.import_module(info.name)
    return dict(ptr_ompl.POST_PROCESSORS)


def plain_signature(obj):
    """``inspect.signature(obj)`` as the docs write it: without annotations."""
    signature = inspect.signature(obj)
    parameters = [p.replace(annotation=inspect.Parameter.empty) for p in signature.parameters.values()]
    return str(signature.replace(parameters=parameters, return_annotation=inspect.Signature.empty))


def documented_names(text):
    """Names that head a section (a heading's first backticked word) or a table row (its first cell)."""
    headings = re.findall(r"^#{2,6} `([A-Za-z_][A-Za-z0-9_.]*)", text, flags=re.M)
    rows = re.findall(r"^\| `([A-Za-z_][A-Za-z0-9_.]*)` \|", text, flags=re.M)
    return set(headings) | set(rows)


def github_anchor(heading):
    """The anchor GitHub gives a heading: lower case, punctuation dropped, spaces as hyphens."""
    text = heading.strip().lower()
    text = re.sub(r"[^\w\- ]", "", text)
    return text.replace(" ", "-")


def anchors(text):
    return {github_anchor(h) for h in re.findall(r"^#{1,6} (.+)$", text, flags=re.M)}


def run_doctest(doc):
    result = subprocess.run([sys.executable, "-m", "doctest", str(doc)], capture_output=True, text=True,
                            timeout=TIMEOUT, cwd=ROOT)
    assert result.returncode == 0, result.stdout + result.stderr
    assert result.stdout == "" and result.stderr == "", result.stdout + result.stderr


@pytest.mark.parametrize("doc", ["api.md", "cli.md"])
def test_doc_examples_hold(doc):
    run_doctest(DOCS / doc)


def test_docs_have_examples():
    # A doc whose examples were all turned into plain text would pass the doctest run vacuously.
    assert API.count(">>> ") >= len(ptr_ompl.__all__)
    assert CLI.count(">>> ptr_ompl_cli(") >= 5


@pytest.mark.parametrize("name", ptr_ompl.__all__)
def test_every_public_name_is_in_the_api_doc(name):
    assert name in documented_names(API), f"ptr_ompl.{name} has no section (or table row) in docs/api.md"
    obj = getattr(ptr_ompl, name)
    if callable(obj) and not (isinstance(obj, type) and issubclass(obj, BaseException)):
        signature = name + plain_signature(obj)
        assert signature in API, f"docs/api.md does not give the signature {signature}"


def test_every_registered_post_processor_is_in_the_api_doc():
    # One test, not one per name: importing every module at collection time would let one broken
    # module stop the whole test run.
    registered = registered_post_processors()
    assert "PTR" in registered
    missing = [name for name in registered if name not in documented_names(API)]
    assert not missing, f"POST_PROCESSORS entries without a section in docs/api.md: {missing}"
    signatures = [cls.__name__ + plain_signature(cls) for cls in registered.values()]
    wrong = [s for s in signatures if s not in API]
    assert not wrong, f"docs/api.md does not give the signatures {wrong}"


def public_members():
    """``(class, member)`` for the public methods, properties and attributes the classes of __all__ define."""
    for name in ptr_ompl.__all__:
        cls = getattr(ptr_ompl, name)
        if not isinstance(cls, type) or issubclass(cls, BaseException):
            continue
        for member in vars(cls):
            if not member.startswith("_"):
                yield cls.__name__, member


@pytest.mark.parametrize("cls_name, member", sorted(set(public_members())))
def test_every_public_member_is_in_the_api_doc(cls_name, member):
    cls = getattr(ptr_ompl, cls_name)
    raw = inspect.getattr_static(cls, member)
    if isinstance(raw, (classmethod, staticmethod)) or inspect.isfunction(raw):
        signature = member + plain_signature(getattr(cls, member) if isinstance(raw, classmethod)
                                             else raw.__func__ if isinstance(raw, staticmethod) else raw)
        signature = signature.replace("(self, ", "(").replace("(self)", "()")
        assert signature in API, f"docs/api.md does not give {cls_name}.{signature}"
    else:
        assert f"`{member}`" in API, f"docs/api.md does not mention {cls_name}.{member}"


@pytest.mark.parametrize("module", ["ptr_ompl.plotting", "ptr_ompl.cli"])
def test_submodule_functions_are_in_the_api_doc(module):
    mod = importlib.import_module(module)
    for name in mod.__all__:
        obj = getattr(mod, name)
        if inspect.isfunction(obj):
            assert name + plain_signature(obj) in API, f"docs/api.md does not give {module}.{name}{plain_signature(obj)}"
        else:
            assert f"`{name}`" in API, f"docs/api.md does not mention {module}.{name}"


def parser_options():
    """``(subcommand, option string)`` for every option of ``ptr-ompl`` and of its subcommands."""
    parser = build_parser()
    options = [("", s) for action in parser._actions for s in action.option_strings]
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            for command, sub in action.choices.items():
                options += [(command, s) for a in sub._actions for s in a.option_strings]
    return options


def subcommands():
    parser = build_parser()
    return [command for action in parser._actions if isinstance(action, argparse._SubParsersAction)
            for command in action.choices]


def test_the_parser_has_the_expected_shape():
    # The coverage tests below are vacuous if the parser walk finds nothing.
    assert "demo" in subcommands()
    assert ("demo", "--seed") in parser_options()


@pytest.mark.parametrize("command, option", parser_options())
def test_every_option_is_in_the_cli_doc(command, option):
    assert re.search(rf"`{re.escape(option)}[` ]", CLI) or option in ("-h", "--help") and "`-h` / `--help`" in CLI, \
        f"docs/cli.md does not describe {option} of ptr-ompl {command}".rstrip()


@pytest.mark.parametrize("command", subcommands())
def test_every_subcommand_has_a_section_in_the_cli_doc(command):
    assert re.search(rf"^## `ptr-ompl {command}`$", CLI, flags=re.M), f"docs/cli.md has no section for {command}"


MARKDOWN = sorted(DOCS.glob("*.md")) + [DOCS.parent / "README.md"]
LINK = re.compile(r"\]\((?!https?:|mailto:)([\w./-]*?)(?:#([\w-]+))?\)")


@pytest.mark.parametrize("doc", MARKDOWN, ids=lambda p: p.name)
def test_links_within_the_docs_resolve(doc):
    # every relative link of every page (hyphenated names and folders too) names a file there, and a heading
    # in it where it names one
    text = re.sub(r"```.*?```", "", doc.read_text(encoding="utf-8"), flags=re.S)    # code is not prose
    for target, anchor in LINK.findall(text):
        linked = doc if target in ("", doc.name) else (doc.parent / target)
        assert linked.exists(), f"{doc.name}: link to missing {target}"
        if anchor and linked.suffix == ".md":
            assert anchor in anchors(linked.read_text(encoding="utf-8")), \
                f"{doc.name}: link to {target}#{anchor} has no such heading"
