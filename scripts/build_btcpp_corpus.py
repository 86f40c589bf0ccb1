#!/usr/bin/env python3
"""Build the BehaviorTree.CPP corpus of tests/interop/btcpp_corpus from two git repositories.

    scripts/build_btcpp_corpus.py --btcpp BT_CPP_GIT_DIR --nav2 NAV2_GIT_DIR

The trees are test data, read from the repositories' own files (never their code):

* BehaviorTree.CPP (MIT): every ``.xml`` file under ``examples/`` and ``tests/`` (kept in
  their folders, so ``<include path=...>`` resolves as in BT.CPP) and every C++ raw string
  literal holding ``<root`` in ``examples/*.cpp`` and ``tests/*.cpp`` (the trees written
  inline), one file per literal named after its source file and line;
* Nav2 (Apache-2.0): ``nav2_bt_navigator/behavior_trees/*.xml``.

``SOURCES.tsv`` records, per corpus file, the repository, the commit, the source path and
line and the license; the repositories' commits are the ones checked out (HEAD unless
``--btcpp-rev`` / ``--nav2-rev``). Running it again with the same commits writes the same
files.
"""

from __future__ import annotations

import argparse
import re
import shutil
import subprocess
import sys
from pathlib import Path

RAW = re.compile(r'R"([^()\\\s]{0,16})\((.*?)\)\1"', re.S)
BTCPP = "BehaviorTree/BehaviorTree.CPP"
NAV2 = "ros-navigation/navigation2"
LICENSES = {BTCPP: "MIT", NAV2: "Apache-2.0"}


def git(repo: Path, *args: str) -> str:
    exe = shutil.which("git")
    if exe is None:
        sys.exit("build_btcpp_corpus: git is not on PATH")
    out = subprocess.run(  # noqa: S603 - git's own path; arguments are ours and the user's dirs
        [exe, "--git-dir", str(repo), *args], check=True, capture_output=True, text=True
    )
    return out.stdout


def files(repo: Path, rev: str) -> list[str]:
    return git(repo, "ls-tree", "-r", "--name-only", rev).splitlines()


def btcpp_entries(repo: Path, rev: str) -> list[tuple[str, str, int, str]]:
    """(corpus name, source path, line, text) of BT.CPP's trees."""
    out = []
    for path in files(repo, rev):
        top = path.split("/", 1)[0]
        if top not in ("examples", "tests"):
            continue
        if path.endswith(".xml"):
            out.append((f"btcpp/{path}", path, 1, git(repo, "show", f"{rev}:{path}")))
        elif path.endswith(".cpp") and path.count("/") == 1:
            source = git(repo, "show", f"{rev}:{path}")
            for m in RAW.finditer(source):
                body = m.group(2)
                if "<root" not in body:
                    continue
                line = source.count("\n", 0, m.start(2)) + 1
                stem = path.replace("/", "__").removesuffix(".cpp")
                out.append((f"btcpp/inline/{stem}__L{line}.xml", path, line, body))
    return out


def nav2_entries(repo: Path, rev: str) -> list[tuple[str, str, int, str]]:
    prefix = "nav2_bt_navigator/behavior_trees/"
    return [
        (f"nav2/{p.removeprefix(prefix)}", p, 1, git(repo, "show", f"{rev}:{p}"))
        for p in files(repo, rev)
        if p.startswith(prefix) and p.endswith(".xml")
    ]


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--btcpp", type=Path, required=True, help="BehaviorTree.CPP git directory")
    ap.add_argument("--nav2", type=Path, required=True, help="navigation2 git directory")
    ap.add_argument("--btcpp-rev", default="HEAD")
    ap.add_argument("--nav2-rev", default="HEAD")
    default_out = Path(__file__).parents[1] / "tests/interop/btcpp_corpus"
    ap.add_argument("--out", type=Path, default=default_out)
    args = ap.parse_args(argv)
    rows = ["file\trepository\tcommit\tpath\tline\tlicense"]
    for repo_name, repo, rev, entries in (
        (BTCPP, args.btcpp, args.btcpp_rev, btcpp_entries),
        (NAV2, args.nav2, args.nav2_rev, nav2_entries),
    ):
        commit = git(repo, "rev-parse", rev).strip()
        for name, path, line, text in entries(repo, commit):
            target = args.out / name
            target.parent.mkdir(parents=True, exist_ok=True)
            target.write_text(text, encoding="utf-8")
            rows.append(f"{name}\t{repo_name}\t{commit}\t{path}\t{line}\t{LICENSES[repo_name]}")
    (args.out / "SOURCES.tsv").write_text("\n".join(rows) + "\n", encoding="utf-8")
    print(f"{len(rows) - 1} files in {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
