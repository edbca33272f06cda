#!/usr/bin/env bash
# Export every model of a fuzzylite conformance suite (.fll, .fcl, .fis) to
# FLL, FCL and FIS, and run `flexnav conformance` on the originals and on
# each export (with the FLD table copied beside it). The tables are
# fuzzylite's, so .fis files are read, and FIS exports written, for
# fuzzylite's reading. Usage: tools/roundtrip/run.sh [SUITE_DIR] [FLEXNAV]
set -uo pipefail
suite="${1:-../shared/conformance/fuzzylite}"
flexnav="${2:-target/release/flexnav}"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
targets=(fll fcl fis)
declare -A refused=([fll]=0 [fcl]=0 [fis]=0)
total=0
for to in "${targets[@]}"; do mkdir -p "$work/$to"; done
while IFS= read -r model; do
  fld="${model%.*}.fld"
  [ -f "$fld" ] || continue
  total=$((total + 1))
  name="$(echo "${model#"$suite"/}" | tr / _)"
  name="${name%.*}"
  for to in "${targets[@]}"; do
    if "$flexnav" export "$model" --to "$to" --fis-reading fuzzylite -o "$work/$to/$name.$to" 2>"$work/$to/$name.err"; then
      cp "$fld" "$work/$to/$name.fld"
    else
      echo "export --to $to refused: $model: $(grep -m1 error "$work/$to/$name.err")"
      refused[$to]=$((refused[$to] + 1))
    fi
  done
done < <(find "$suite" \( -name '*.fll' -o -name '*.fcl' -o -name '*.fis' \) -not -name '*.twin.fll' | sort)
echo "models with a table: $total; refused: fll ${refused[fll]}, fcl ${refused[fcl]}, fis ${refused[fis]}"
echo "== originals"; "$flexnav" conformance "$suite" | tail -n 3
for to in "${targets[@]}"; do
  echo "== exported to ${to^^}"
  if ls "$work/$to"/*."$to" >/dev/null 2>&1; then "$flexnav" conformance "$work/$to" | tail -n 3; fi
done
