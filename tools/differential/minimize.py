"""Shrink a failing random engine to a small FLL that still fails the same way.

Usage: minimize.py MODEL.fll FLEXNAV [OUT.fll]

MODEL.fll has its table MODEL.fld beside it (as random_engines.py writes
them). A candidate fails "the same way" when flexnav still refuses it with
the same first error (the message with its numbers and names blanked), or,
for a mismatch, when pyfuzzylite still loads and evaluates it and
`flexnav conformance` still reports a mismatch. Greedy passes, repeated
until none shrinks it: rows of the table, lines and whole sections of the
FLL, parts of rules (conditions, hedges, weights, conclusions), and
settings replaced by plainer ones. Writes OUT.fll (default MODEL.min.fll)
and its .fld, and prints the result.
"""

import math
import pathlib
import re
import subprocess
import sys
import tempfile

from random_engines import fld_for


def read_rows(fld_path):
    lines = fld_path.read_text().splitlines()
    header = lines[0].split()
    return [dict(zip(header, map(float, l.split()))) for l in lines[1:]]


def input_names(text):
    return re.findall(r"^InputVariable:\s*(\S+)", text, re.M)


def rows_for(text, rows):
    names = input_names(text)
    return [tuple(r.get(n, 0.0) for n in names) for r in rows]


def blank(message):
    """A refusal's message with its numbers, quoted names and positions blanked."""
    message = re.sub(r"`[^`]*`", "`_`", message)
    message = re.sub(r"\d+(\.\d+)?(e-?\d+)?", "N", message)
    return message


class Oracle:
    def __init__(self, flexnav):
        self.flexnav = flexnav
        self.tmp = pathlib.Path(tempfile.mkdtemp(prefix="flexnav-min-"))

    def outcome(self, text, rows):
        """None (passes or pyfuzzylite cannot run it), ("refused", msg) or ("mismatch", line)."""
        try:
            fld = fld_for(text, rows_for(text, rows))
        except Exception:  # noqa: BLE001 - a candidate pyfuzzylite refuses is no witness
            return None
        for p in self.tmp.iterdir():
            p.unlink()
        (self.tmp / "m.fll").write_text(text)
        (self.tmp / "m.fld").write_text(fld)
        out = subprocess.run(
            [self.flexnav, "conformance", str(self.tmp)], capture_output=True, text=True
        ).stdout
        line = next((l for l in out.splitlines() if l.startswith("FAIL")), None)
        if line is None:
            return None
        if "rows match" in line:
            return ("mismatch", line)
        check = subprocess.run(
            [self.flexnav, "check", str(self.tmp / "m.fll")], capture_output=True, text=True
        ).stderr
        first = next((l for l in check.splitlines() if ": error: " in l), line)
        return ("refused", blank(first.split(": error: ", 1)[-1]))


def same(a, b):
    return a is not None and b is not None and a[0] == b[0] and (a[0] == "mismatch" or a[1] == b[1])


def shrink_rows(oracle, text, rows, want):
    # The shortest prefix that still fails, then each remaining row dropped.
    lo, hi = 1, len(rows)
    while lo < hi:
        mid = (lo + hi) // 2
        if same(oracle.outcome(text, rows[:mid]), want):
            hi = mid
        else:
            lo = mid + 1
    rows = rows[:hi]
    i = 0
    while i < len(rows) and len(rows) > 1:
        cand = rows[:i] + rows[i + 1 :]
        if same(oracle.outcome(text, cand), want):
            rows = cand
        else:
            i += 1
    return rows


def sections(lines):
    """(start, end) of each section: a line without indentation and the indented ones after it."""
    starts = [i for i, l in enumerate(lines) if l and not l.startswith(" ") and not l.startswith("Engine")]
    return [(s, (starts + [len(lines)])[k + 1]) for k, s in enumerate(starts)]


def rule_variants(rule):
    """Simpler versions of one `rule:` line."""
    m = re.match(r"(\s*rule: if )(.*) then (.*?)( with \S+)?$", rule)
    if not m:
        return []
    head, ante, cons, weight = m.group(1), m.group(2), m.group(3), m.group(4) or ""
    out = []
    if weight:
        out.append(f"{head}{ante} then {cons}")
    props = re.findall(r"\w+ is(?: \w+)*? \w+(?=\)| and | or |$)", ante)
    for p in props:
        out.append(f"{head}{p} then {cons}{weight}")
    for h in ["not", "very", "somewhat", "seldom", "extremely"]:
        if f" {h} " in ante:
            out.append(f"{head}{ante.replace(f' {h} ', ' ', 1)} then {cons}{weight}")
        if f" {h} " in cons:
            out.append(f"{head}{ante} then {cons.replace(f' {h} ', ' ', 1)}{weight}")
    parts = cons.split(" and ")
    for i in range(len(parts)):
        if len(parts) > 1:
            out.append(f"{head}{ante} then {' and '.join(parts[:i] + parts[i + 1:])}{weight}")
    # Drop one operand of an `and`/`or` anywhere, parentheses included.
    for m2 in re.finditer(r" (and|or) ", ante):
        left, right = ante[: m2.start()], ante[m2.end() :]
        out.append(f"{head}{left} then {cons}{weight}")
        out.append(f"{head}{right} then {cons}{weight}")
    return out


# Lines a smaller model keeps: without them pyfuzzylite and flexnav fall
# back on defaults of their own, and the mismatch drifts to another one.
KEEP = re.compile(r"\s*(range|aggregation|defuzzifier|conjunction|disjunction|implication|activation):")

PLAIN = [
    (r"(conjunction|implication): \w+", r"\1: Minimum"),
    (r"disjunction: \w+", "disjunction: Maximum"),
    (r"activation: .*", "activation: General"),
    (r"aggregation: \w+", "aggregation: Maximum"),
    (r"default: .*", "default: nan"),
    (r"lock-previous: true", "lock-previous: false"),
    (r"lock-range: true", "lock-range: false"),
    (r"(defuzzifier: \w+) \d+", r"\1 10"),
    (r"(term: \w+ \w+ .*) (0\.\d+|1\.5|-0\.5|1)$", r"\1"),
]


def shrink_text(oracle, text, rows, want):
    changed = True
    while changed:
        changed = False
        lines = text.splitlines()
        candidates = []
        for s, e in reversed(sections(lines)):
            candidates.append(lines[:s] + lines[e:])
        for i in reversed(range(len(lines))):
            if lines[i].startswith("  ") and not KEEP.match(lines[i]):
                candidates.append(lines[:i] + lines[i + 1 :])
        for i, l in enumerate(lines):
            for v in rule_variants(l):
                candidates.append(lines[:i] + [v] + lines[i + 1 :])
            for pat, rep in PLAIN:
                v = re.sub(pat, rep, l)
                if v != l and l.startswith("  ") and (("term:" in l) == ("term:" in pat)):
                    candidates.append(lines[:i] + [v] + lines[i + 1 :])
        for cand in candidates:
            t = "\n".join(cand) + "\n"
            if len(t) < len(text) or t != text and len(t) == len(text):
                if same(oracle.outcome(t, rows), want):
                    text = t
                    changed = True
                    break
    return text


def main(model, flexnav, out=None):
    model = pathlib.Path(model)
    text = model.read_text()
    rows = read_rows(model.with_suffix(".fld"))
    oracle = Oracle(flexnav)
    want = oracle.outcome(text, rows)
    if want is None:
        sys.exit(f"{model}: passes, nothing to minimise")
    if want[0] == "mismatch":
        rows = shrink_rows(oracle, text, rows, want)
    for _ in range(3):
        before = (text, len(rows))
        text = shrink_text(oracle, text, rows, want)
        if want[0] == "mismatch":
            rows = shrink_rows(oracle, text, rows, want)
        if (text, len(rows)) == before:
            break
    out = pathlib.Path(out) if out else model.with_suffix(".min.fll")
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(text)
    out.with_suffix(".fld").write_text(fld_for(text, rows_for(text, rows)))
    print(text, end="")
    print(out.with_suffix(".fld").read_text(), end="")
    print(oracle.outcome(text, rows))


if __name__ == "__main__":
    main(*sys.argv[1:])
