#!/usr/bin/env bash
# Tilt and heading RMS error of each log in DIR as recorded and with a gyro
# turn-on bias of 0.5, 1.5 and 3 deg/s added (add_gyro_bias.py):
#   tools/variants/run.sh DIR ROBOT.toml
# e.g. tools/variants/run.sh ../shared/data/broad robots/broad-imu.toml
set -euo pipefail
dir=${1:?usage: run.sh DIR ROBOT.toml}
robot=${2:?usage: run.sh DIR ROBOT.toml}
here=$(cd "$(dirname "$0")" && pwd)
flexnav=${FLEXNAV:-$here/../../target/release/flexnav}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
printf '%-44s %6s %9s %9s  %s\n' log bias tilt_deg head_deg calibration
for log in "$dir"/*.csv; do
  for bias in 0 0.5 1.5 3; do
    variant=$log
    if [ "$bias" != 0 ]; then
      variant=$work/$(basename "$log")
      python3 "$here/add_gyro_bias.py" "$log" "$variant" "$bias"
    fi
    "$flexnav" run "$variant" --robot "$robot" --summary json | python3 -c "
import json, sys
d = json.load(sys.stdin)
print('%-44s %6s %9.3f %9.3f  %s' % ('$(basename "$log")', '$bias', d['tilt_rmse_deg'], d['heading_rmse_deg'], d['calibration']))"
  done
done
