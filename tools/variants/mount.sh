#!/usr/bin/env bash
# Tilt and heading RMS error of each log in DIR as recorded and as if its
# IMU had been mounted turned (rotate_mount.py): on its side, upside down,
# turned about z, and askew. The errors are those of the error rotation,
# which a mounting leaves alone, so an estimator that assumes nothing of
# its mounting scores every row of a log alike:
#   tools/variants/mount.sh DIR ROBOT.toml [MODE]
# e.g. tools/variants/mount.sh ../shared/data/broad robots/broad-imu.toml
set -euo pipefail
dir=${1:?usage: mount.sh DIR ROBOT.toml [MODE]}
robot=${2:?usage: mount.sh DIR ROBOT.toml [MODE]}
mode=${3:-flexnav}
here=$(cd "$(dirname "$0")" && pwd)
flexnav=${FLEXNAV:-$here/../../target/release/flexnav}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
printf '%-44s %-14s %9s %9s\n' log mounting tilt_deg head_deg
for log in "$dir"/*.csv; do
  for mounting in "x 0" "z 90" "x 90" "y 180" "1,1,0 45" "1,2,3 130"; do
    read -r axis deg <<<"$mounting"
    variant=$work/$(basename "$log")
    python3 "$here/rotate_mount.py" "$log" "$variant" "$axis" "$deg"
    "$flexnav" run "$variant" --robot "$robot" --mode "$mode" --summary json | python3 -c "
import json, sys
d = json.load(sys.stdin)
print('%-44s %-14s %9.3f %9.3f' % ('$(basename "$log")', '$axis $deg', d['tilt_rmse_deg'], d['heading_rmse_deg']))"
  done
done
