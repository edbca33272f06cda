#!/usr/bin/env bash
# The pictures under docs/, regenerated from the shipped rulesets and a
# simulated log (README.md shows them beside the commands that draw them).
#
#   tools/pictures/run.sh
set -euo pipefail
cd "$(dirname "$0")/../.."
cargo build -q -p flexnav-cli
flexnav=${CARGO_TARGET_DIR:-target}/debug/flexnav
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
mkdir -p docs

$flexnav plot mf rulesets/flexnav.fuzz -o docs/plot-mf.svg
$flexnav surface rulesets/flexnav.fuzz --x omega_t --y ae --output phi_tau \
  --svg docs/surface.svg >/dev/null
$flexnav plot rules rulesets/flexnav.fuzz --set omega_t=3 --set dax=0.08 \
  --set day=0.2 --set ae=0.1 -o docs/plot-rules.svg
$flexnav simulate --scenario carpet --seed 3 -o "$tmp/log.csv"
$flexnav run "$tmp/log.csv" -o "$tmp/traj.csv" >/dev/null
$flexnav plot run "$tmp/traj.csv" --log "$tmp/log.csv" -o docs/plot-run.svg
# An edit of Table II: ae's HIGH starts later, and omega_t's SLOW reaches further.
sed -e 's/HIGH = ramp(0.2, 0.5)/HIGH = ramp(0.3, 0.6)/' \
    -e 's/SLOW = trapezoid(0, 0, 2, 5)/SLOW = trapezoid(0, 0, 4, 8)/' \
    rulesets/flexnav.fuzz >"$tmp/edited.fuzz"
$flexnav diff rulesets/flexnav.fuzz "$tmp/edited.fuzz" --svg docs/diff.svg >/dev/null || true
ls -l docs/*.svg
