#!/usr/bin/env bash
# Randomized differential test against pyfuzzylite 8.0.6: N random FLL
# engines (seeded), each with the table pyfuzzylite computes for it, then
# `flexnav conformance` over them; every mismatch and every model flexnav
# refuses is listed, grouped by kind (classify.py).
# Usage: tools/differential/run.sh [N] [SEED] [FLEXNAV_BINARY] [OUT_DIR]
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
n="${1:-200}"
seed="${2:-1}"
flexnav="${3:-$here/../../target/release/flexnav}"
out="${4:-${TMPDIR:-/tmp}/flexnav-differential/seed-$seed}"
venv="$here/.venv"
if [ ! -x "$venv/bin/python" ]; then
  python3 -m venv "$venv"
  "$venv/bin/pip" install --quiet pyfuzzylite==8.0.6
fi
rm -rf "$out"
mkdir -p "$out"
"$venv/bin/python" "$here/random_engines.py" "$n" "$seed" "$out"
set +e
"$flexnav" conformance "$out" >"$out/conformance.txt" 2>&1
status=$?
set -e
tail -n 1 "$out/conformance.txt"
"$venv/bin/python" "$here/classify.py" "$out"
exit "$status"
