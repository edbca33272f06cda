#!/usr/bin/env bash
# Export every model of a fuzzylite conformance suite to FLL and FCL, and run
# `flexnav conformance` on the originals and on each export (with the FLD
# table copied beside it). Usage: tools/roundtrip/run.sh [SUITE_DIR] [FLEXNAV]
set -uo pipefail
suite="${1:-../shared/conformance/fuzzylite}"
flexnav="${2:-target/release/flexnav}"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
mkdir -p "$work/fll" "$work/fcl"
refused_fll=0 refused_fcl=0 total=0
while IFS= read -r model; do
  fld="${model%.*}.fld"
  [ -f "$fld" ] || continue
  total=$((total + 1))
  name="$(echo "${model#"$suite"/}" | tr / _)"
  name="${name%.*}"
  for to in fll fcl; do
    if "$flexnav" export "$model" --to "$to" -o "$work/$to/$name.$to" 2>"$work/$to/$name.err"; then
      cp "$fld" "$work/$to/$name.fld"
    else
      echo "export --to $to refused: $model: $(grep -m1 error "$work/$to/$name.err")"
      if [ "$to" = fll ]; then refused_fll=$((refused_fll + 1)); else refused_fcl=$((refused_fcl + 1)); fi
    fi
  done
done < <(find "$suite" -name '*.fll' -o -name '*.fcl' | sort)
echo "models with a table: $total; refused: fll $refused_fll, fcl $refused_fcl"
echo "== originals"; "$flexnav" conformance "$suite" | tail -n 3
echo "== exported to FLL"; "$flexnav" conformance "$work/fll" | tail -n 3
echo "== exported to FCL"; "$flexnav" conformance "$work/fcl" | tail -n 3
