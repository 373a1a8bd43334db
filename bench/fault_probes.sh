#!/bin/sh
# Bad inputs and faults, each tried on the jamfarm given (default
# build/app/jamfarm), printed as the table of docs/faults.md: what was tried,
# the exit code, and the first line of what jamfarm said. Takes ~1 minute.
#   bench/fault_probes.sh [JAMFARM] > table.md
set -u
J=$(realpath "${1:-build/app/jamfarm}")
T=$(mktemp -d)
trap 'umount "$T/ro" 2>/dev/null; rm -rf "$T"' EXIT
cd "$T"

probe() {  # probe "what was tried" command...
  what=$1
  shift
  "$@" > out.txt 2>&1
  rc=$?
  msg=$( (grep -m1 -E 'error|refused|tasks failed' out.txt || head -1 out.txt) | cut -c1-150 | sed 's/|/\\|/g')
  echo "| $what | $rc | $msg |"
}
spec() {  # spec FILE JSON-AXES-AND-MORE: a tiny campaign with its body replaced
  printf '%s' "$2" > "$1"
}
small='"geometry": {"lx": 5, "ly": 5, "lz": 3}, "preparation": {"plates": {"kind": "lattice"}}, "phi_calibration": {"mode": "fixed", "dV": 0}, "protocols": {"creep": {"T_max": 1}}'

echo "| probe | exit | what jamfarm says |"
echo "| --- | --- | --- |"
mkdir adir
probe "a spec that is a directory" "$J" plan adir
spec typo.json "{\"name\": \"p\", $small, \"axes\": {\"phi\": [0.55], \"sigma\": [2e-3], \"mu\": [0.1], \"seeds\": 1, \"sead\": 2}}"
probe "an unknown key (\`sead\`)" "$J" plan typo.json
spec dup.json "{\"name\": \"p\", \"name\": \"q\", $small, \"axes\": {\"phi\": [0.55], \"sigma\": [2e-3], \"mu\": [0.1], \"seeds\": 1}}"
probe "a duplicate key" "$J" plan dup.json
spec big.json "{\"name\": \"p\", $small, \"axes\": {\"phi\": [1e400], \"sigma\": [2e-3], \"mu\": [0.1], \"seeds\": 1}}"
probe "phi 1e400" "$J" plan big.json
spec dense.json "{\"name\": \"p\", $small, \"axes\": {\"phi\": [0.9], \"sigma\": [2e-3], \"mu\": [0.1], \"seeds\": 1}}"
probe "phi 0.9 (denser than any packing)" "$J" plan dense.json
spec huge.json "{\"name\": \"p\", $small, \"axes\": {\"phi\": {\"from\": 0.5, \"to\": 0.6, \"step\": 1e-4}, \"sigma\": {\"from\": 1e-4, \"to\": 1e-1, \"step\": 1e-4}, \"mu\": [0.1], \"seeds\": 10}}"
probe "an axes product of 1e8 tasks" "$J" plan huge.json
spec long.json "{\"name\": \"p\", \"geometry\": {\"lx\": 5, \"ly\": 5, \"lz\": 3}, \"protocols\": {\"creep\": {\"T_max\": 1e300}}, \"axes\": {\"phi\": [0.55], \"sigma\": [2e-3], \"mu\": [0.1], \"seeds\": 1}}"
probe "T_max 1e300" "$J" plan long.json
spec diam.json "{\"name\": \"p\", \"geometry\": {\"lx\": 5, \"ly\": 5, \"lz\": 3}, \"preparation\": {\"initial_diameter\": 1}, \"axes\": {\"phi\": [0.55], \"sigma\": [2e-3], \"mu\": [0.1], \"seeds\": 1}}"
probe "initial_diameter 1 (an open interval)" "$J" plan diam.json
probe "run-one --lz -1" "$J" run-one --lx 5 --ly 5 --lz -1 --nominal --T 2
probe "run-one --lx 1e5 --ly 1e5" "$J" run-one --lx 1e5 --ly 1e5 --nominal
probe "run-one --lx nan" "$J" run-one --lx nan --nominal
probe "run-one --dv 1e9" "$J" run-one --dv 1e9
probe "run-one --seed -1" "$J" run-one --seed -1 --nominal
probe "run-one --sigma 2" "$J" run-one --sigma 2 --nominal
probe "an unknown option" "$J" run ok.json --db x.db --bogus
echo "not a database" > text.db
probe "a text file as --db" "$J" status --db text.db
spec ok.json "{\"name\": \"p\", $small, \"axes\": {\"phi\": [0.55, 0.56], \"sigma\": [2e-3], \"mu\": [0.1], \"seeds\": 1}}"
"$J" run ok.json --db ok.db --threads 1 --quiet > /dev/null 2>&1
"$J" run ok.json --db busy.db --threads 1 --quiet > /dev/null 2>&1 &
sleep 0.5
probe "a second writer on a catalog being written" "$J" run ok.json --db busy.db --threads 1
wait
spec other.json "{\"name\": \"p\", \"geometry\": {\"lx\": 5, \"ly\": 5, \"lz\": 4}, \"preparation\": {\"plates\": {\"kind\": \"lattice\"}}, \"phi_calibration\": {\"mode\": \"fixed\", \"dV\": 0}, \"protocols\": {\"creep\": {\"T_max\": 1}}, \"axes\": {\"phi\": [0.55], \"sigma\": [2e-3], \"mu\": [0.1], \"seeds\": 1}}"
probe "the same campaign with another lz" "$J" run other.json --db ok.db --threads 1
spec q.json "{\"name\": \"q\", $small, \"axes\": {\"phi\": [0.55], \"sigma\": [2e-3], \"mu\": [0.1], \"seeds\": 1}}"
probe "another campaign into the catalog" "$J" run q.json --db ok.db --threads 1
"$J" run q.json --db q.db --threads 1 --quiet > /dev/null 2>&1
probe "merging two campaigns into a new file" "$J" merge --into new.db ok.db q.db
echo "| (and new.db exists afterwards: $(test -e new.db && echo yes || echo no)) | | |"
probe "query --where \"1=1; DROP TABLE tasks\"" "$J" query --db ok.db --where "1=1; DROP TABLE tasks"
probe "query --where \"0 UNION SELECT sql FROM sqlite_master\"" "$J" query --db ok.db --where "0 UNION SELECT sql FROM sqlite_master"
probe "query --where with a recursive CTE" "$J" query --db ok.db --where "phi IN (WITH RECURSIVE c(x) AS (SELECT 1 UNION ALL SELECT x + 1 FROM c) SELECT x FROM c)"
probe "query, a wrong column" "$J" query --db ok.db --where "tjam > 1"
spec fail.json "{\"name\": \"f\", \"geometry\": {\"lx\": 5, \"ly\": 5, \"lz\": 3}, \"preparation\": {\"plates\": {\"kind\": \"lattice\"}}, \"phi_calibration\": {\"mode\": \"fixed\", \"dV\": -20}, \"protocols\": {\"creep\": {\"T_max\": 1}}, \"axes\": {\"phi\": [0.7], \"sigma\": [2e-3], \"mu\": [0.1], \"seeds\": 1}}"
probe "a phi that cannot be packed (the farm goes on; exit 4)" "$J" run fail.json --db fail.db --threads 1
mkdir src ro
cp ok.db src/
if mount --bind src ro 2>/dev/null && mount -o remount,bind,ro ro 2>/dev/null; then
  probe "status on a read-only mount" "$J" status --db ro/ok.db
  probe "run on a read-only mount" "$J" run ok.json --db ro/ok.db --threads 1
else
  echo "| status on a read-only mount | - | (not tried: no bind mount here) |"
fi
