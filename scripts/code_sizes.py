#!/usr/bin/env python3
"""Sizes of the production code: files over a line limit and functions over a line limit.

Heuristic C++ reader (comments and strings stripped, braces matched): a function is a brace
block opened at namespace or class scope after a parameter list. Lambdas count towards the
function that holds them. Used for the issue-10 size targets; not part of the build.
"""
import argparse
import pathlib
import re
import subprocess
import sys

CONTROL = re.compile(r"\b(if|for|while|switch|catch)\s*\($")


def strip(text):
    """Blanks comments, string and character literals, keeping line breaks."""
    out, i, n = [], 0, len(text)
    while i < n:
        c = text[i]
        if text.startswith("//", i):
            j = text.find("\n", i)
            j = n if j < 0 else j
            i = j
        elif text.startswith("/*", i):
            j = text.find("*/", i + 2)
            j = n if j < 0 else j + 2
            out.append("\n" * text.count("\n", i, j))
            i = j
        elif text.startswith('R"', i) and (i == 0 or not (text[i - 1].isalnum() or text[i - 1] == "_")):
            k = text.find("(", i)
            delim = ")" + text[i + 2:k] + '"'
            j = text.find(delim, k)
            j = n if j < 0 else j + len(delim)
            out.append('""' + "\n" * text.count("\n", i, j))
            i = j
        elif c in "\"'":
            if c == "'" and i > 0 and text[i - 1].isalnum():  # digit separator 1'000
                i += 1
                continue
            j = i + 1
            while j < n and text[j] != c:
                j += 2 if text[j] == "\\" else 1
            out.append(c + c)
            i = j + 1
        else:
            out.append(c)
            i += 1
    return "".join(out)


def functions(path):
    """Yields (name, first line, line count) for each function defined in the file."""
    text = re.sub(r"(?m)^[ \t]*#.*$", "", strip(path.read_text()))
    stack = []  # entries: 'scope' (namespace/class/enum/init) or ('fn', name, start)
    head_start, head = 0, ""
    line = 1
    for c in text:
        if c == "\n":
            line += 1
        if c == "{":
            h = head.strip()
            in_fn = any(isinstance(s, tuple) for s in stack)
            is_fn = (not in_fn and ")" in h and not CONTROL.search(h.split("{")[-1])
                     and not h.startswith(("namespace", "class", "struct", "enum", "union"))
                     and "=" not in h.split("(")[0])
            if is_fn:
                name = re.findall(r"([~\w:]+)\s*\(", h)
                stack.append(("fn", name[0] if name else "?", head_start))
            else:
                stack.append("scope")
            head = ""
        elif c == "}":
            if stack:
                top = stack.pop()
                if isinstance(top, tuple):
                    yield top[1], top[2], line - top[2] + 1
            head = ""
        elif c == ";":
            head = ""
        else:
            if not head.strip() and not c.isspace():
                head_start = line
            head += c


def production_files(root):
    listed = subprocess.run(["git", "ls-files", "*.cpp", "*.hpp"], cwd=root, check=True,
                            capture_output=True, text=True).stdout.split()
    return [root / f for f in listed
            if not f.startswith(("tests/", "bench/")) and (root / f).exists()]


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--file-lines", type=int, default=500, help="file limit (default 500)")
    parser.add_argument("--function-lines", type=int, default=80, help="function limit (default 80)")
    parser.add_argument("--root", default=".", help="checkout to read (default .)")
    args = parser.parse_args()
    root = pathlib.Path(args.root).resolve()
    files = production_files(root)
    big_files, big_functions, longest = [], [], 0
    for f in files:
        lines = f.read_text().count("\n")
        if lines > args.file_lines:
            big_files.append((lines, f.relative_to(root)))
        for name, start, count in functions(f):
            longest = max(longest, count)
            if count > args.function_lines:
                big_functions.append((count, f"{f.relative_to(root)}:{start}", name))
    print(f"{len(files)} production files; longest function {longest} lines")
    print(f"files over {args.file_lines} lines: {len(big_files)}")
    for lines, f in sorted(big_files, reverse=True):
        print(f"  {lines:5d} {f}")
    print(f"functions over {args.function_lines} lines: {len(big_functions)}")
    for count, where, name in sorted(big_functions, reverse=True):
        print(f"  {count:5d} {where} {name}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
