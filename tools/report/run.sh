#!/usr/bin/env bash
# The numbers of the closing notes, regenerated: the simulated return errors
# (asphalt and grass, cw and ccw, three seeds, every mode), the tilt RMS on
# each BROAD trial for every mode, and the Husky track error against GPS.
#
#   tools/report/run.sh [SHARED_DIR]     (default: ../shared)
#
# Needs python3 (standard library only) to pick fields out of the JSON summaries.
set -euo pipefail
cd "$(dirname "$0")/../.."
shared=${1:-../shared}
cargo build --release -q -p flexnav-cli
flexnav=target/release/flexnav
field() { python3 -c 'import json,sys; d=json.load(sys.stdin); v=d.get(sys.argv[1]); print("-" if v is None else "%.3f" % v)' "$1"; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

echo "== simulated Segway: return error, % of distance (tilt RMS deg)"
printf '%-8s %-4s %-5s' scenario dir seed
modes="flat2d gyro3d accel complementary flexnav"
for m in $modes; do printf ' %18s' "$m"; done; echo
for scenario in asphalt grass; do
  for dir in cw ccw; do
    for seed in 1 2 3; do
      $flexnav simulate --scenario $scenario --direction $dir --seed $seed -o "$tmp/log.csv"
      printf '%-8s %-4s %-5s' $scenario $dir $seed
      for m in $modes; do
        json=$($flexnav run "$tmp/log.csv" --robot robots/segway-rmp.toml --mode $m --summary json)
        printf ' %9s%% (%5s)' "$(field error_pct_of_distance <<<"$json")" "$(field tilt_rmse_deg <<<"$json")"
      done
      echo
    done
  done
done

echo "== simulated Segway, grass ccw, seeds 11-15: mean tilt RMS, deg"
for m in gyro3d accel flexnav; do
  sum=0
  for seed in 11 12 13 14 15; do
    $flexnav simulate --scenario grass --direction ccw --seed $seed -o "$tmp/log.csv"
    v=$($flexnav run "$tmp/log.csv" --robot robots/segway-rmp.toml --mode $m --summary json | field tilt_rmse_deg)
    sum=$(python3 -c "print($sum + $v)")
  done
  printf '%-8s %6.3f\n' $m "$(python3 -c "print($sum / 5)")"
done

echo "== simulated MEMS robot, long-drive (ten minutes, no stop): final heading error, deg"
sed '/^\[bias\]/,$d' robots/rigid-mems.toml > "$tmp/no-bias.toml"
sed -i "s#^rules = .*#rules = \"$PWD/rulesets/flexnav-imu.fuzz\"#" "$tmp/no-bias.toml"
for seed in 1 2 3 4 5; do
  $flexnav simulate --scenario long-drive --platform rigid --gyro mems --seed $seed -o "$tmp/log.csv"
  printf 'seed %s' $seed
  for robot in robots/rigid-mems.toml "$tmp/no-bias.toml"; do
    $flexnav run "$tmp/log.csv" --robot "$robot" -o "$tmp/traj.csv" >/dev/null
    err=$(python3 -c 'import csv,math,sys
t=list(csv.DictReader(open(sys.argv[1])))[-1]; l=list(csv.DictReader(open(sys.argv[2])))[-1]
d=float(t["yaw"])-float(l["true_yaw"]); print("%.2f" % abs(math.degrees(math.atan2(math.sin(d), math.cos(d)))))' "$tmp/traj.csv" "$tmp/log.csv")
    name=$([ "$robot" = robots/rigid-mems.toml ] && echo "with estimator" || echo "without")
    printf '   %s %6s' "$name" "$err"
  done
  echo
done

if [ -d "$shared/data/broad" ]; then
  echo "== BROAD: tilt RMS error over the scored rows, deg (robots/broad-imu.toml, rulesets/flexnav-imu.fuzz)"
  for f in "$shared"/data/broad/*.csv; do
    printf '%-40s' "$(basename "$f" .csv)"
    for m in gyro3d accel complementary flexnav; do
      json=$($flexnav run "$f" --robot robots/broad-imu.toml --mode $m --summary json 2>/dev/null)
      printf ' %s %6s' $m "$(field tilt_rmse_deg <<<"$json")"
    done
    echo
  done
  echo "== BROAD: the gyro-only rotation-vector reference (tools/report/rotvec_reference.py)"
  python3 tools/report/rotvec_reference.py "$shared"/data/broad/*.csv
fi

husky="$shared/data/husky/outdoor-359m.csv"
if [ -f "$husky" ]; then
  echo "== Husky: track RMS error against GPS after the best 2-D rigid alignment, m"
  for m in flat2d gyro3d accel complementary flexnav wheel; do
    json=$($flexnav run "$husky" --robot robots/husky.toml --mode $m --summary json)
    printf '%-14s track %6s m   end %6s %% of distance\n' $m "$(field track_rmse_m <<<"$json")" "$(field error_pct_of_distance <<<"$json")"
  done
fi
