#!/usr/bin/env bash
# One run of the SUMO corpus: routes -> simulation -> conversion to shards.
# Called by scripts/make-sumo-corpus.sh (several in parallel); not meant to be run by hand.
#
#   run_one.sh RUN_ID NET SPLIT SEED DENSITY END_S LC_DURATION_S TRUCK_SHARE FRINGE OUTDIR WORKDIR
#
# DENSITY: randomTrips --insertion-density (vehicles per hour and km of lane); vehicles are
# inserted until END_S - 60. Writes WORKDIR/RUN_ID/{timing.json,summary.json,log.txt} and the
# shards OUTDIR/SPLIT/RUN_ID-NNNNN.h5. The FCD is deleted after conversion unless KEEP_WORK=1.
set -euo pipefail
run=$1 net=$2 split=$3 seed=$4 density=$5 end_s=$6 lcdur=$7 trucks=$8 fringe=$9 out=${10} work=${11}
here=$(cd "$(dirname "$0")" && pwd)
d="$work/$run"
mkdir -p "$d" "$out/$split"
log="$d/log.txt"
: > "$log"
now() { date +%s.%N; }
sub() { awk "BEGIN { printf \"%.3f\", $1 - $2 }"; }
fail() { echo "run $run: $1 failed (see $log)" >&2; tail -5 "$log" >&2; exit 1; }

t0=$(now)
python3 "$here/vtypes.py" "$seed" "$trucks" "$d/mix.add.xml"
python3 "$SUMO_HOME/tools/randomTrips.py" -n "$net" -b 0 -e $((end_s - 60)) --insertion-density "$density" \
  --seed "$seed" --fringe-factor "$fringe" --min-distance 150 --random-depart \
  --trip-attributes 'type="mix" departLane="best" departSpeed="max"' -a "$d/mix.add.xml" \
  --validate -o "$d/trips.xml" -r "$d/routes.rou.xml" >>"$log" 2>&1 || fail routes
t1=$(now)
ntls=$(python3 "$here/tls_add.py" "$net" "$d/tls.add.xml" "$d/tls.xml")
add=()
tls=()
if [ "$ntls" -gt 0 ]; then add=(-a "$d/tls.add.xml"); tls=(--tls-states "$d/tls.xml"); fi
sumo -n "$net" -r "$d/routes.rou.xml" "${add[@]}" --step-length 0.1 --end "$end_s" --seed "$seed" \
  --lanechange.duration "$lcdur" --time-to-teleport 120 \
  --fcd-output "$d/fcd.xml" --fcd-output.attributes x,y,angle,type,speed,lane,leaderID \
  --fcd-output.max-leader-distance 50 --lanechange-output "$d/lc.xml" \
  --device.ssm.probability 1 --device.ssm.measures "TTC DRAC PET" --device.ssm.range 30 \
  --device.ssm.extratime 1 --device.ssm.file "$d/ssm.xml" \
  --no-step-log true --no-warnings true --duration-log.disable true >>"$log" 2>&1 || fail simulation
t2=$(now)
ITRAJ_PROGRESS=0 "$SUMO_CORPUS" --net "$net" --fcd "$d/fcd.xml" --lanechanges "$d/lc.xml" \
  --ssm "$d/ssm.xml" --vtypes "$d/routes.rou.xml" "${tls[@]}" --output "$out/$split" --run-id "$run" \
  --seed "$seed" --summary "$d/summary.json" >>"$log" 2>&1 || fail conversion
t3=$(now)
fcd_bytes=$(stat -c %s "$d/fcd.xml")
if [ "${KEEP_WORK:-0}" != 1 ]; then rm -f "$d/fcd.xml" "$d/tls.xml" "$d/trips.xml"; fi
cat > "$d/timing.json" <<JSON
{"run": "$run", "split": "$split", "net": "$net", "seed": $seed, "insertion_density": $density,
 "end_s": $end_s, "lanechange_duration_s": $lcdur, "truck_share": $trucks, "fringe_factor": $fringe,
 "traffic_lights": $ntls, "fcd_bytes": $fcd_bytes,
 "seconds": {"routes": $(sub "$t1" "$t0"), "simulation": $(sub "$t2" "$t1"),
             "conversion": $(sub "$t3" "$t2")}}
JSON
echo "run $run ($split): $(grep -m1 ' windows (' "$log" | sed 's/^sumo-corpus [^:]*: //')"
