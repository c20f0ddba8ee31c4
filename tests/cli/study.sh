#!/usr/bin/env bash
# liftvib study: a small grid gives the rows of the individual liftvib runs of
# its cases; jobs 1 and 2, MPI with 2 ranks, a killed-and-resumed run and
# shard + merge all give the same files; a failing case is recorded and the
# study goes on; bad variables are refused with exit 2 before any case runs.
# Usage: study.sh LIFTVIB_BINARY SOURCE_DIR SCRATCH_DIR
set -u
bin=$1 src=$2 scratch=$3
rm -rf "$scratch" && mkdir -p "$scratch"
fails=0
fail() { echo "FAIL: $*" >&2; fails=$((fails + 1)); }
cd "$scratch" || exit 1
cp "$src/examples/lab-1to1.yaml" lab.yaml
cat >grid.yaml <<'Y'
name: test grid
installation: lab.yaml
vary:
  car.mass: [58.0, 70.5]
  travel.speed: {from: 0.3, to: 0.4, steps: 2}
compute: [modes, resonance, simulate]
modes: {car_rope: [2.1, 6.6], count: 4}
resonance: {closest_modes: 2}
simulate: {model: lpm, lpm_masses: 1, rate: 512}
figures:
  - {x: car.mass, y: simulate.car_acceleration_rms}
  - {x: car.mass, y: travel.speed, z: resonance.min_separation, file: map.png}
worst: {metric: simulate.car_acceleration_rms, count: 2}
Y
"$bin" study grid.yaml --out j1 --jobs 1 --quiet 2>err || fail "study --jobs 1: $(cat err)"
for f in results.csv results.jsonl worst.csv figure-1.png map.png; do
  [ -s "j1/$f" ] || fail "no j1/$f"
done
[ "$(wc -l <j1/results.csv)" -eq 5 ] || fail "results.csv: expected a header and 4 rows"
head -1 j1/results.csv | grep -q '^case,car.mass,travel.speed,status,modes.2.1.f1,' ||
  fail "results.csv header: $(head -c 200 j1/results.csv)"

# the rows are those of the individual runs of each case
if command -v python3 >/dev/null; then
  for c in 0 1 2 3; do
    "$bin" study grid.yaml --case $c >case$c.yaml || fail "--case $c"
    "$bin" modes case$c.yaml --car-rope 2.1 --count 4 --json >m21.$c.json || fail "modes case $c"
    "$bin" modes case$c.yaml --car-rope 6.6 --count 4 --json >m66.$c.json || fail "modes case $c"
    "$bin" resonance case$c.yaml --json --closest 2 >r.$c.json || fail "resonance case $c"
    "$bin" simulate case$c.yaml --rate 512 --json s.$c.json >/dev/null 2>&1 || fail "simulate case $c"
  done
  python3 - <<'PY' || fail "study rows differ from the individual runs"
import csv, json
rows = list(csv.DictReader(open("j1/results.csv")))
lines = [json.loads(l) for l in open("j1/results.jsonl")]
masses, speeds = [58.0, 70.5], [0.3, 0.4]
def flat(o, p=""):
    out = {}
    for k, v in o.items():
        key = p + k
        if isinstance(v, dict): out.update(flat(v, key + "."))
        elif isinstance(v, list): pass
        else: out[key] = v
    return out
for c in range(4):
    L = lines[c]
    assert L["case"] == c and L["status"] == "ok", L["status"]
    # design order: the first variable varies slowest
    assert L["car.mass"] == masses[c // 2] and L["travel.speed"] == speeds[c % 2], c
    # each command's object is what that command prints with --json
    assert L["simulate"] == json.load(open(f"s.{c}.json")), f"simulate, case {c}"
    assert L["resonance"] == json.load(open(f"r.{c}.json")), f"resonance, case {c}"
    for pos, f in (("2.1", f"m21.{c}.json"), ("6.6", f"m66.{c}.json")):
        m = json.load(open(f))["modes"]
        assert [L["modes"][pos][f"f{i+1}"] for i in range(4)] == [x["frequency_hz"] for x in m], (c, pos)
    # the CSV row is the line flattened, values exactly as printed (same doubles)
    F = flat(L)
    R = rows[c]
    assert set(R) == set(F) | set(R) and len(R) >= len(F)
    for k, v in F.items():
        if isinstance(v, bool): assert R[k] == ("true" if v else "false"), k
        elif v is None: assert R[k] == "", k
        elif isinstance(v, (int, float)): assert float(R[k]) == float(v), (k, R[k], v)
        else: assert R[k] == v, k
# worst.csv: the two largest car accelerations, largest first
w = list(csv.DictReader(open("j1/worst.csv")))
a = sorted((float(r["simulate.car_acceleration_rms"]), int(r["case"])) for r in rows)[::-1]
assert [int(r["case"]) for r in w] == [c for _, c in a[:2]], w
PY
fi

# jobs 2: the same files
"$bin" study grid.yaml --out j2 --jobs 2 --quiet || fail "study --jobs 2"
for f in results.csv results.jsonl worst.csv; do cmp -s j1/$f j2/$f || fail "jobs 1 and 2 differ: $f"; done

# shards into separate directories, then merge
"$bin" study grid.yaml --out sh0 --shard 0/3 --quiet || fail "shard 0/3"
"$bin" study grid.yaml --out sh1 --shard 1/3 --quiet || fail "shard 1/3"
"$bin" study grid.yaml --out merged --merge sh0 sh1 >/dev/null 2>err
[ $? -eq 2 ] || fail "merge with a shard missing: expected exit 2"
grep -q "have no result yet" err || fail "merge message: $(cat err)"
"$bin" study grid.yaml --out sh2 --shard 2/3 --quiet || fail "shard 2/3"
"$bin" study grid.yaml --out merged --merge sh0 sh1 sh2 || fail "merge"
for f in results.csv results.jsonl; do cmp -s j1/$f merged/$f || fail "shard + merge differs: $f"; done

# killed half-way (cases 1 and 3 not finished, a temporary file left), then resumed
cp -r j1 res && rm -f res/results.* res/cases/case-000001.json res/cases/case-000003.json
echo '{"case":' >res/cases/.case-000003.json.tmp.1
"$bin" study grid.yaml --out res --resume 2>err || fail "resume: $(cat err)"
grep -q "2/2 cases (2 done before)" err || fail "resume did not skip the finished cases: $(cat err)"
for f in results.csv results.jsonl; do cmp -s j1/$f res/$f || fail "resumed run differs: $f"; done
[ ! -e res/cases/.case-000003.json.tmp.1 ] || fail "resume left the temporary file of the killed run"
# a real kill: a bigger study stopped by SIGKILL after its first case, then resumed
sed 's/steps: 2}/steps: 4}/' grid.yaml >grid8.yaml
"$bin" study grid8.yaml --out full8 --jobs 1 --quiet || fail "grid8"
"$bin" study grid8.yaml --out kill8 --jobs 1 --quiet &
pid=$!
for _ in $(seq 1 600); do
  [ -e kill8/cases/case-000000.json ] && break
  sleep 0.05
done
exec 3>&2 2>/dev/null # bash reports the killed job on stderr
kill -9 $pid
wait $pid
exec 2>&3 3>&-
"$bin" study grid8.yaml --out kill8 --resume --quiet || fail "resume after kill"
for f in results.csv results.jsonl; do cmp -s full8/$f kill8/$f || fail "killed and resumed differs: $f"; done
# --resume refuses the cases of another study
"$bin" study grid8.yaml --out j1 --resume --quiet 2>err
[ $? -eq 2 ] && grep -q "another study" err || fail "resume into another study's results: $(cat err)"

# MPI, 2 ranks (when built with MPI and mpirun is there; not under the sanitizers,
# whose leak checker reports Open MPI's own allocations at exit)
if [ -n "${ASAN_OPTIONS:-}" ]; then
  echo "study: sanitizer build, MPI run skipped"
elif command -v mpirun >/dev/null; then
  # containers (CI) often forbid the cross-memory attach of Open MPI's shared-memory transport
  OMPI_MCA_btl_vader_single_copy_mechanism=none \
    mpirun --oversubscribe --allow-run-as-root -n 2 "$bin" study grid.yaml --out mpi >mpi.log 2>&1
  rc=$?
  if grep -q "built without MPI" mpi.log; then
    echo "study: liftvib built without MPI, MPI run skipped"
  elif [ $rc -ne 0 ]; then
    fail "mpirun -n 2: $(cat mpi.log)"
  else
    for f in results.csv results.jsonl; do cmp -s j1/$f mpi/$f || fail "MPI run differs: $f"; done
    # rank 1 asks for its first case as soon as it has read the study: it runs some
    grep -q "4/4 cases ([1-4] by other ranks)" mpi.log || fail "rank 1 ran no case: $(cat mpi.log)"
  fi
fi

# a case that fails is recorded, the others run (exit 0, warning)
cat >fail.yaml <<'Y'
installation: lab.yaml
vary:
  rope.length: [8.6, 7.0]
compute: [modes]
modes: {car_rope: [7.5]}
Y
"$bin" study fail.yaml --out failed --quiet 2>err || fail "study with a failing case: exit $?"
grep -q "1 case(s) failed" err || fail "no warning of the failed case: $(cat err)"
sed -n 2p failed/results.csv | grep -q ',ok,' || fail "case 0 should be ok: $(sed -n 2p failed/results.csv)"
sed -n 3p failed/results.csv | grep -q 'car_rope' || fail "case 1 should say why: $(sed -n 3p failed/results.csv)"

# bad variables: exit 2, one message, no case run
bad() { # name, study body, expected message part
  printf '%s\n' "$2" >bad.yaml
  rm -rf badout
  "$bin" study bad.yaml --out badout >/dev/null 2>err
  rc=$?
  [ $rc -eq 2 ] || fail "$1: exit $rc, expected 2"
  grep -q -- "$3" err || fail "$1: message '$(cat err)' lacks '$3'"
  [ ! -e badout/cases ] || [ -z "$(ls badout/cases)" ] || fail "$1: cases were run"
}
bad "unknown key" $'installation: lab.yaml\nvary: {car.mas: [70]}\ncompute: [modes]\nmodes: {car_rope: [2]}' \
  "vary.car.mas: case 0 (car.mas = 70): lab.yaml: car.mas: unknown key"
bad "bad value" $'installation: lab.yaml\nvary: {car.mass: [70, -5]}\ncompute: [modes]\nmodes: {car_rope: [2]}' \
  "bad.yaml:2: vary.car.mass: case 1 (car.mass = -5): lab.yaml: car.mass: .*> 0"
bad "whole number" $'vary: {motor.pole_pairs: {from: 4, to: 5, steps: 3}}\ncompute: [resonance]' \
  "vary.motor.pole_pairs: case 1 (motor.pole_pairs = 4.5)"
bad "lhs with a list" $'vary: {car.mass: [70]}\ndesign: lhs\nsamples: 4\ncompute: [modes]\nmodes: {car_rope: [2]}' \
  "needs a distribution"
bad "unknown compute" $'vary: {car.mass: [70]}\ncompute: [mode]' "unknown 'mode'"
bad "study key" $'vary: {car.mass: [70]}\ncompute: [resonance]\nsample: 3' "sample"
"$bin" study grid.yaml --shard 3/3 >/dev/null 2>&1
[ $? -eq 2 ] || fail "--shard 3/3: expected exit 2"

# Latin hypercube: one sample in each of the n strata of every variable
cat >lhs.yaml <<'Y'
vary:
  rope.axial_stiffness: {normal: {mean: 1.0e6, sd: 1.0e5}}
  car.mass: {uniform: {low: 40, high: 80}}
design: lhs
samples: 10
seed: 7
compute: [modes]
modes: {car_rope: [4.0], count: 3}
figures:
  - {histogram: modes.4.0.f2}
Y
"$bin" study lhs.yaml --out lhs --quiet || fail "lhs study"
[ -s lhs/figure-1.png ] || fail "no histogram"
if command -v python3 >/dev/null; then
  python3 - <<'PY' || fail "lhs strata"
import csv
rows = list(csv.DictReader(open("lhs/results.csv")))
m = sorted(float(r["car.mass"]) for r in rows)
assert len(m) == 10
for i, x in enumerate(m): assert 40 + 4 * i <= x < 40 + 4 * (i + 1), (i, x)
assert all(r["status"] == "ok" for r in rows)
PY
fi
# the example studies stay valid (every case loads)
for f in "$src"/examples/studies/*.yaml; do
  case $f in *lab-machine.yaml) continue ;; esac # an installation file, not a study
  "$bin" study "$f" --case 0 >/dev/null 2>err || fail "example $(basename "$f"): $(cat err)"
done
[ "$fails" -eq 0 ] && echo "study: all checks passed"
