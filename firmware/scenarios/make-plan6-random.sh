#!/usr/bin/env bash
# Writes plan6-random-{1..6}.scn (six 400-cycle worlds for the R5 robot's
# Plan6, one per style) and diaplan3.scn with tools/make_scenarios.py.
# The rests: MotorCurrent 17 low, EmergAvoidDist 27 far, HumanAhead 23 and
# ConfHuman 25 none, Sleeping 8 awake; they leave their rest now and then.
# The other senses (MinRangeAhead 20, HScanReady 21, MovingHScanInterval 18)
# wander around the plan's thresholds.
#   firmware/scenarios/make-plan6-random.sh [PLANS_DIR]
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
plans=${1:-$here/../../../shared/plans}
gen="python3 $here/../tools/make_scenarios.py"
rests=(--rest 17=300 --rest 27=1500 --rest 23=0 --rest 25=0 --rest 8=0)
i=1
for style in calm busy thresholds failing long-actions storm; do
  $gen "$plans/r5/Plan6.inst" --style $style --seed $((2016 + i)) "${rests[@]}" \
    --title "Plan6 benchmark world $i of 6 ($style)" > "$here/plan6-random-$i.scn"
  i=$((i + 1))
done
$gen "$plans/robotworld/DiaPlan3.inst" --style busy --seed 3 --cycles 200 \
  --title "A Robot World robot's world, for the firmware benches" > "$here/diaplan3.scn"
