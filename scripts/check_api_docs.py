#!/usr/bin/env python3
"""Checks the parameter tables of docs/ros_api.md against the parameters the nodes read.

Each table follows a marker `<!-- parameters: FILE -->` (a node's source file) or
`<!-- reconfigure: FILE -->` (a dynamic_reconfigure .cfg). For a source file, every parameter the
code reads (typedParam, getParam, listParam with a literal name; "inject/" + axes_[i] + "/x" is read
as inject/<axis>/x) must have a row, every row must be read by the code, and where the code's
default is a literal (a number, a string, a bool, a list of strings) the row's default must equal
it. For a .cfg, every gen.add() must have a row with the same type and default, and no more rows.
Prints each difference and exits 1 if there is one.
    check_api_docs.py [ROOT]
"""
import re
import sys
from pathlib import Path

ROOT = Path(sys.argv[1] if len(sys.argv) > 1 else Path(__file__).resolve().parent.parent)
DOC = ROOT / "docs" / "ros_api.md"

READ = re.compile(
    r'(?:typedParam|listParam)\(\s*\w+\s*,\s*"([^"]+)"\s*,\s*(?:\w+\s*,\s*)?'
    r'|getParam\(\s*("[^"]*"(?:\s*\+\s*[\w\[\]\.]+\s*\+\s*"[^"]*")?)\s*,')
CFG = re.compile(r'gen\.add\(\s*"(\w+)"\s*,\s*(\w+)_t\s*,\s*\d+\s*,\s*"[^"]*"\s*,\s*([^,)]+)')


def code_default(text, start):
    """The default argument of the typedParam/listParam call whose name ends at `start`: the
    text up to the call's closing parenthesis, or None."""
    depth, i = 0, start
    while i < len(text):
        c = text[i]
        if c in "({[":
            depth += 1
        elif c in ")}]":
            if depth == 0:
                return text[start:i].strip()
            depth -= 1
        i += 1
    return None


def literal(value):
    """A C++/Python literal as a comparable value, or None when it is an expression."""
    v = value.strip()
    if re.fullmatch(r'"[^"]*"', v):
        return v[1:-1]
    if re.fullmatch(r"[-+]?(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?", v):
        return float(v)
    if v in ("true", "True"):
        return True
    if v in ("false", "False"):
        return False
    m = re.fullmatch(r"\{\s*((?:\"[^\"]*\"\s*,?\s*)*)\}", v)
    if m:
        return re.findall(r'"([^"]*)"', m.group(1))
    return None


def doc_value(cell, kind):
    v = cell.strip()
    m = re.match(r"`([^`]*)`", v)
    if m:
        v = m.group(1)
    if kind is list:
        return [x.strip() for x in v.strip("[]").split(",") if x.strip()]
    if kind is float:
        try:
            return float(v)
        except ValueError:
            return None
    if kind is bool:
        return v in ("true", "True")
    return "" if v == '""' else v


def params_read(path):
    text = path.read_text()
    text = re.sub(r"//[^\n]*", "", text)
    found = {}
    for m in READ.finditer(text):
        if m.group(1):
            name = m.group(1)
            # typedParam(nh, "name", var, DEFAULT) / listParam(nh, "name", DEFAULT)
            default = code_default(text, m.end())
            found.setdefault(name, literal(default) if default is not None else None)
        else:
            parts = re.findall(r'"([^"]*)"', m.group(2))
            name = "<axis>".join(parts) if "+" in m.group(2) else parts[0]
            found.setdefault(name, None)
    return found


def tables(doc):
    """{marker kind, file: {name: [cells]}} for every marked table."""
    out, lines, i = {}, doc.splitlines(), 0
    while i < len(lines):
        m = re.match(r"<!-- (parameters|reconfigure): (\S+) -->", lines[i])
        i += 1
        if not m:
            continue
        rows = {}
        while i < len(lines) and not lines[i].startswith("|"):
            i += 1
        i += 2  # header and rule
        while i < len(lines) and lines[i].startswith("|"):
            cells = [c.strip() for c in lines[i].strip("|").split("|")]
            name = re.match(r"`([^`]+)`", cells[0])
            if name:
                rows[name.group(1)] = cells[1:]
            i += 1
        out[(m.group(1), m.group(2))] = rows
    return out


def compare_default(problems, name, file, row_default, want, source):
    """One row's default against the code's or the .cfg's literal `want`."""
    got = doc_value(row_default, type(want))
    if got != want:
        problems.append(f"{name} ({file}): {DOC.name} says default {row_default}, {source}")


def main():
    problems = []
    docs = tables(DOC.read_text())
    for (kind, file), rows in docs.items():
        path = ROOT / file
        if not path.exists():
            problems.append(f"{DOC.name}: {file} does not exist")
            continue
        if kind == "parameters":
            code = params_read(path)
            for name, default in code.items():
                if name not in rows:
                    problems.append(f"{file} reads ~{name}: no row in {DOC.name}")
                    continue
                if default is not None and rows[name][1] != "required":
                    compare_default(problems, "~" + name, file, rows[name][1], default,
                                    f"the code {default!r}")
            for name in rows:
                if name not in code:
                    problems.append(f"{DOC.name}: ~{name} is not read by {file}")
        else:
            cfg = {m.group(1): (m.group(2), m.group(3).strip())
                   for m in CFG.finditer(path.read_text())}
            types = {"str": "string", "double": "double", "int": "int", "bool": "bool"}
            for name, (typ, default) in cfg.items():
                if name not in rows:
                    problems.append(f"{file} declares {name}: no row in {DOC.name}")
                    continue
                if rows[name][0] != types.get(typ, typ):
                    problems.append(f"{name} ({file}): {DOC.name} says {rows[name][0]}, "
                                    f"the .cfg {typ}")
                compare_default(problems, name, file, rows[name][1], literal(default),
                                f"the .cfg {default}")
            for name in rows:
                if name not in cfg:
                    problems.append(f"{DOC.name}: {name} is not in {file}")
    sources = {f for k, f in docs if k == "parameters"}
    for path in sorted((ROOT / "src").rglob("*.cpp")):
        rel = str(path.relative_to(ROOT))
        if rel not in sources and re.search(r"typedParam\(|getParam\(", path.read_text()):
            problems.append(f"{rel} reads parameters: no table in {DOC.name}")
    for p in problems:
        print(p)
    print(f"check_api_docs: {len(docs)} tables, "
          f"{sum(len(r) for r in docs.values())} rows, {len(problems)} differences")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
