#!/usr/bin/env bash
# Builds the SUMO training corpus: varied road networks x varied demand, simulated with SUMO at
# 10 Hz, converted into interaction-rich 5 s windows with ground-truth labels (lane changes,
# junction passages, leader/follower pairs, SSM conflicts), written as shards to
# OUTDIR/{train,val,test}/. SUMO TRAFFIC IS SIMULATED, NOT RECORDED.
#
#   scripts/make-sumo-corpus.sh [--scale small|full] [--jobs N] [--keep-work] OUTDIR
#
#   small: 4 networks x 2 runs of 150 s (tests, CI; about a minute on 2 cores)
#   full:  20 networks x 3 runs of 400 s (>= 30,000 train and >= 2,000 val / test windows)
#
# Splits are by run, i.e. by (network, seed): run 0 of every network goes to test (even network
# index) or val (odd), the other runs to train, so no network-and-seed of val/test is in train.
# Every parameter is recorded in OUTDIR/corpus.json (per run: network, seed, demand, vehicle
# mix, lane-change duration, timings per stage, windows and label counts) and the networks'
# build commands in OUTDIR/work/networks.txt. Needs: sumo, netgenerate, netconvert, python3
# (Debian sumo + sumo-tools) and build/bin/sumo-corpus (or SUMO_CORPUS=/path/to/sumo-corpus).
# The shipped real-geometry networks of sumo-tools are read in place, never copied.
set -euo pipefail

scale=small
jobs=2
keep=0
outdir=""
while [ $# -gt 0 ]; do
  case "$1" in
    --scale) scale=$2; shift 2 ;;
    --scale=*) scale=${1#*=}; shift ;;
    --jobs) jobs=$2; shift 2 ;;
    --keep-work) keep=1; shift ;;
    -h|--help) sed -n '2,17p' "$0"; exit 0 ;;
    -*) echo "make-sumo-corpus: unknown option $1 (see --help)" >&2; exit 1 ;;
    *) outdir=$1; shift ;;
  esac
done
[ -n "$outdir" ] || { echo "make-sumo-corpus: OUTDIR is required (see --help)" >&2; exit 1; }
case "$scale" in small|full) ;; *) echo "make-sumo-corpus: --scale must be small or full, found '$scale'" >&2; exit 1 ;; esac

repo=$(cd "$(dirname "$0")/.." && pwd)
export SUMO_HOME=${SUMO_HOME:-/usr/share/sumo}
[ -d "$SUMO_HOME/tools" ] || export SUMO_HOME=/usr/share/sumo
for tool in sumo netgenerate netconvert python3; do
  command -v "$tool" >/dev/null || { echo "make-sumo-corpus: '$tool' not found (apt-get install sumo sumo-tools)" >&2; exit 1; }
done
export SUMO_CORPUS=${SUMO_CORPUS:-$repo/build/bin/sumo-corpus}
[ -x "$SUMO_CORPUS" ] || { echo "make-sumo-corpus: $SUMO_CORPUS not found: build it first (cmake --build build --target sumo-corpus) or set SUMO_CORPUS" >&2; exit 1; }
export KEEP_WORK=$keep

mkdir -p "$outdir"
outdir=$(cd "$outdir" && pwd)
if [ -e "$outdir/corpus.json" ] || [ -n "$(ls -A "$outdir/train" 2>/dev/null)" ]; then
  echo "make-sumo-corpus: $outdir already holds a corpus; remove it first" >&2; exit 1
fi
work="$outdir/work"
nets="$work/nets"
mkdir -p "$nets" "$outdir/train" "$outdir/val" "$outdir/test"
tools=$SUMO_HOME/tools
start_all=$(date +%s.%N)

# ---- the networks ---------------------------------------------------------------------------
# name | description | 4 insertion densities (veh/h/km of lane), free flow -> jammed | build command
NG="netgenerate --no-turnarounds true --seed 11"
declare -a NETS
add_net() { NETS+=("$1|$2|$3|$4"); }
add_net grid3_tls_2l   "signalised 3x3 grid, 2 lanes"        "120 200 300 420" "$NG --grid --grid.number=3 --grid.length=150 --grid.attach-length=100 --default.lanenumber=2 --default-junction-type=traffic_light -o @NET"
add_net highway_3l     "motorway 3 lanes, on-ramp, 2 lane drops, off-ramp" "200 300 450 600" "python3 $repo/scripts/sumo/plain_networks.py highway 3 @PRE && netconvert -n @PRE.nod.xml -e @PRE.edg.xml -o @NET"
add_net roundabout_1l  "4-arm roundabout, 1 lane"            "700 1000 1300 1600" "python3 $repo/scripts/sumo/plain_networks.py roundabout 1 @PRE && netconvert -n @PRE.nod.xml -e @PRE.edg.xml -o @NET"
add_net tjunctions_1l  "T-junctions: priority, signal, all-way stop, right-before-left" "300 450 600 750" "python3 $repo/scripts/sumo/plain_networks.py tjunctions 1 @PRE && netconvert -n @PRE.nod.xml -e @PRE.edg.xml -o @NET"
if [ "$scale" = full ]; then
  add_net grid3_prio_1l  "priority 3x3 grid, 1 lane"          "250 400 550 700" "$NG --grid --grid.number=3 --grid.length=120 --grid.attach-length=80 --default.lanenumber=1 --default-junction-type=priority -o @NET"
  add_net grid3_rbl_1l   "right-before-left 3x3 grid, 1 lane" "250 400 550 700" "$NG --grid --grid.number=3 --grid.length=100 --grid.attach-length=80 --default.lanenumber=1 --default.speed=11.11 --default-junction-type=right_before_left -o @NET"
  add_net grid2_tls_3l   "signalised 2x2 grid, 3 lanes + left-turn lane" "100 170 250 330" "$NG --grid --grid.number=2 --grid.length=220 --grid.attach-length=120 --default.lanenumber=3 --turn-lanes=1 --turn-lanes.length=40 --default-junction-type=traffic_light -o @NET"
  add_net grid2_tls_4l   "signalised 2x2 grid, 4 lanes"       "100 150 220 300" "$NG --grid --grid.number=2 --grid.length=250 --grid.attach-length=120 --default.lanenumber=4 --default.speed=16.67 --default-junction-type=traffic_light -o @NET"
  add_net rand_prio_2l   "random net (many T-junctions), priority, 1-2 lanes" "40 60 90 120" "$NG --rand --rand.iterations=40 --rand.min-distance=120 --rand.max-distance=260 --rand.neighbor-dist3=6 --rand.neighbor-dist4=3 --default.lanenumber=2 --random-lanenumber --default-junction-type=priority -o @NET"
  add_net rand_tls_2l    "random net, signalised, 2 lanes"    "40 60 90 120" "netgenerate --no-turnarounds true --seed 23 --rand --rand.iterations=30 --rand.min-distance=150 --rand.max-distance=300 --default.lanenumber=2 --default-junction-type=traffic_light -o @NET"
  add_net spider_prio_2l "5-arm spider net, priority, 2 lanes" "80 130 180 240" "$NG --spider --spider.arm-number=5 --spider.circle-number=2 --spider.space-radius=120 --default.lanenumber=2 --default-junction-type=priority -o @NET"
  add_net highway_2l     "motorway 2 lanes, on-ramp, lane drop, off-ramp" "200 300 450 600" "python3 $repo/scripts/sumo/plain_networks.py highway 2 @PRE && netconvert -n @PRE.nod.xml -e @PRE.edg.xml -o @NET"
  add_net highway_4l     "motorway 4 lanes, on-ramp, 2 lane drops, off-ramp" "200 300 450 600" "python3 $repo/scripts/sumo/plain_networks.py highway 4 @PRE && netconvert -n @PRE.nod.xml -e @PRE.edg.xml -o @NET"
  add_net roundabout_2l  "4-arm roundabout, 2 lanes"          "700 1000 1300 1600" "python3 $repo/scripts/sumo/plain_networks.py roundabout 2 @PRE && netconvert -n @PRE.nod.xml -e @PRE.edg.xml -o @NET"
  add_net tjunctions_2l  "T-junctions, 2-lane main road"      "300 450 600 750" "python3 $repo/scripts/sumo/plain_networks.py tjunctions 2 @PRE && netconvert -n @PRE.nod.xml -e @PRE.edg.xml -o @NET"
  add_net a10kw          "real geometry: A10 motorway junction (OSM, sumo-tools)" "150 250 350 500" "SHIPPED $tools/game/A10KW/osm.net.xml"
  add_net bremen_hw      "real geometry: Bremen motorway with ramps (sumo-tools)" "300 500 700 900" "SHIPPED $tools/game/highway/highway.net.xml"
  add_net ramp           "motorway on-ramp (sumo-tools game)" "500 800 1100 1400" "SHIPPED $tools/game/ramp/ramp.net.xml"
  add_net cross          "signalised crossing (sumo-tools game)" "600 900 1200 1500" "SHIPPED $tools/game/cross/cross.net.xml"
  add_net rilsa1         "RiLSA signalised junction (sumolib scenario)" "150 250 350 450" "SHIPPED $tools/sumolib/scenario/scenarios/RiLSA1/rilsa1.net.xml"
fi
if [ "$scale" = full ]; then runs_per_net=3; end_s=400; else runs_per_net=2; end_s=150; fi

echo "make-sumo-corpus: scale $scale, ${#NETS[@]} networks x $runs_per_net runs of $end_s s, $jobs jobs -> $outdir"
: > "$work/networks.txt"
: > "$work/net_jobs.txt"
for spec in "${NETS[@]}"; do
  IFS='|' read -r name desc dens cmd <<<"$spec"
  if [[ "$cmd" == SHIPPED* ]]; then
    echo "$name|${cmd#SHIPPED }|$desc|shipped" >> "$work/networks.txt"
  else
    net="$nets/$name.net.xml"
    full_cmd=${cmd//@NET/$net}
    full_cmd=${full_cmd//@PRE/$nets/$name}
    echo "$name|$net|$desc|$full_cmd" >> "$work/networks.txt"
    printf '%s\n' "$full_cmd" > "$nets/$name.cmd"
    echo "$name" >> "$work/net_jobs.txt"
  fi
done

# ---- stage 1: networks (parallel) --------------------------------------------------------
t_net0=$(date +%s.%N)
build_net() {
  local name=$1 t0 t1
  t0=$(date +%s.%N)
  if ! bash "$NETS_DIR/$name.cmd" > "$NETS_DIR/$name.log" 2>&1; then
    echo "make-sumo-corpus: building network $name failed:" >&2; tail -5 "$NETS_DIR/$name.log" >&2; return 1
  fi
  t1=$(date +%s.%N)
  awk -v n="$name" -v a="$t0" -v b="$t1" 'BEGIN { printf "{\"network\": \"%s\", \"seconds\": %.3f}\n", n, b - a }' > "$NETS_DIR/$name.timing.json"
}
export -f build_net
export NETS_DIR=$nets
if [ -s "$work/net_jobs.txt" ]; then
  xargs -P "$jobs" -n 1 bash -c 'build_net "$0"' < "$work/net_jobs.txt"
fi
t_net1=$(date +%s.%N)

# ---- stage 2: runs (routes, simulation, conversion; parallel) ------------------------------
: > "$work/run_jobs.txt"
i=0
while IFS='|' read -r name net desc how; do
  dens_line=""
  for spec in "${NETS[@]}"; do
    IFS='|' read -r n2 _ d2 _ <<<"$spec"
    [ "$n2" = "$name" ] && dens_line=$d2
  done
  read -r -a dens <<<"$dens_line"
  for ((r = 0; r < runs_per_net; r++)); do
    seed=$((1000 + 17 * i + r))
    if [ $r -eq 0 ]; then
      if [ $((i % 2)) -eq 0 ]; then split=test; else split=val; fi
    else
      split=train
    fi
    # Density: runs cycle through the network's four levels (free flow -> jammed) so that every
    # level appears in every split; in small scale runs 0/1 take the 2nd and 3rd levels.
    if [ "$scale" = full ]; then level=${dens[$(( (r + i) % 4 ))]}; else level=${dens[$((1 + r))]}; fi
    lcdur=$(( 2 + (i + r) % 3 ))                     # 2, 3 or 4 s continuous lane changes
    trucks=$(awk -v k=$(( (i * 3 + r) % 4 )) 'BEGIN { printf "%.2f", 0.05 + 0.05 * k }')  # 5-20 % trucks
    fringe=$(( r % 2 == 0 ? 10 : 3 ))
    echo "$name-s$seed $net $split $seed $level $end_s $lcdur $trucks $fringe" >> "$work/run_jobs.txt"
  done
  i=$((i + 1))
done < "$work/networks.txt"
nruns=$(wc -l < "$work/run_jobs.txt")
echo "make-sumo-corpus: networks built in $(awk -v a="$t_net0" -v b="$t_net1" 'BEGIN{printf "%.1f", b-a}') s; $nruns runs"
t_run0=$(date +%s.%N)
xargs -P "$jobs" -L 1 "$repo/scripts/sumo/run_one.sh" < <(sed "s|\$| $outdir $work|" "$work/run_jobs.txt")
t_run1=$(date +%s.%N)

# ---- stage 3: corpus.json ------------------------------------------------------------------
python3 "$repo/scripts/sumo/summarize.py" "$outdir" "$scale" "$jobs" "$start_all" "$t_net0" "$t_net1" "$t_run0" "$t_run1"
