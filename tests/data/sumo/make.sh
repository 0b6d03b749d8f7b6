#!/bin/bash
# Regenerates the SUMO test data in this folder (see README.md): the network from the plain
# node and edge files, random trips for cars, bicycles and pedestrians, and a 15 s simulation
# at 0.1 s steps with its floating-car data and traffic-light switches.
#
#   python3 -m venv /work/sumo-venv && /work/sumo-venv/bin/pip install eclipse-sumo==1.29.0
#   SUMO_PYTHON=/work/sumo-venv/bin/python tests/data/sumo/make.sh
set -euo pipefail
cd "$(dirname "$0")"
PY=${SUMO_PYTHON:-python3}
SUMO_HOME=$("$PY" -c "import sumo; print(sumo.SUMO_HOME)")
export SUMO_HOME
BIN=$SUMO_HOME/bin
"$BIN/sumo" --version | head -1

"$BIN/netconvert" --node-files jam.nod.xml --edge-files jam.edg.xml \
    --crossings.guess --no-turnarounds --tls.green.time 8 --tls.crossing-min.time 4 \
    -o jam.net.xml

trips() { "$PY" "$SUMO_HOME/tools/randomTrips.py" -n jam.net.xml --begin 0 --end 15 \
    --fringe-factor 100 "$@"; }
trips -o cars.trips.xml --seed 7 --period 3 --prefix car \
    --trip-attributes 'departLane="best" type="car"'
trips -o bikes.trips.xml --seed 8 --period 7 --vehicle-class bicycle --prefix bike
trips -o peds.trips.xml --seed 9 --period 7 --pedestrians --prefix ped

"$BIN/sumo" -n jam.net.xml -a types.add.xml,tls.add.xml \
    -r cars.trips.xml,bikes.trips.xml,peds.trips.xml \
    --step-length 0.1 --end 15 --seed 42 --no-step-log \
    --fcd-output fcd.xml --fcd-output.attributes x,y,angle,type,speed
