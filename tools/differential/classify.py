"""Group the failures of a differential run (OUT_DIR/conformance.txt).

Usage: classify.py OUT_DIR [FLEXNAV]

Refusals (flexnav does not load a model pyfuzzylite ran) are grouped by
their first error with numbers and quoted names blanked; mismatches are
listed with their first mismatching row. Writes OUT_DIR/refused.txt and
OUT_DIR/mismatches.txt and prints the counts.
"""

import collections
import pathlib
import re
import subprocess
import sys

from minimize import blank


def main(out, flexnav=None):
    out = pathlib.Path(out)
    flexnav = flexnav or str(pathlib.Path(__file__).resolve().parents[2] / "target/release/flexnav")
    refused = collections.defaultdict(list)
    mismatches = []
    for line in (out / "conformance.txt").read_text().splitlines():
        if not line.startswith("FAIL "):
            continue
        name = line[5:].split(":", 1)[0]
        if "rows match" in line:
            mismatches.append(line)
            continue
        check = subprocess.run([flexnav, "check", str(out / f"{name}.fll")], capture_output=True, text=True)
        first = next((l for l in check.stderr.splitlines() if ": error: " in l), line)
        refused[blank(first.split(": error: ", 1)[-1])].append(name)
    with open(out / "refused.txt", "w") as f:
        for key, names in sorted(refused.items(), key=lambda kv: -len(kv[1])):
            f.write(f"{len(names):5} {key}\n      e.g. {' '.join(names[:5])}\n")
    (out / "mismatches.txt").write_text("\n".join(mismatches) + ("\n" if mismatches else ""))
    total = sum(len(v) for v in refused.values())
    print(f"{len(mismatches)} mismatches ({out / 'mismatches.txt'}), {total} refused in {len(refused)} kinds ({out / 'refused.txt'})")
    for key, names in sorted(refused.items(), key=lambda kv: -len(kv[1])):
        print(f"  refused {len(names):4}: {key}")


if __name__ == "__main__":
    main(*sys.argv[1:])
