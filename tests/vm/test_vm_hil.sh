#!/usr/bin/env bash
# HIL catch with the sensor nodes' CAN frames crossing a real kernel's vcan0 (label vm):
#   1. reference: netrec-hil lockstep run of the paper's nominal catch, in-process CAN bus (host)
#   2. the same run inside the VM with --can socketcan://vcan0 (firmware -> SocketCAN backend ->
#      kernel -> SocketCAN backend -> tension driver)
#   3. when netrec-sim / netrec-controller exist: --realtime over vcan0 (separate processes)
# The catch must succeed over vcan0 and lose no tension sample crossing the kernel (same count as
# in-process); the outcome is compared with the reference.
# Exit 77 (skipped) only when no VM can run here.
set -uo pipefail
vm="${NETREC_VCAN_VM:?}"
cache="${NETREC_VM_CACHE:?}"
src="${NETREC_SOURCE_DIR:?}"
bin="${NETREC_BIN:?}"
py="${NETREC_PYTHON:-python3}"
[ -x "$py" ] || py=python3
scenario="$src/hil/scenarios/paper-nominal.toml"
work="$(mktemp -d "$PWD/vm-hil-test.XXXXXX")"
trap 'rm -rf "$work"' EXIT
fails=0
check() { if eval "$2"; then echo "ok   - $1"; else echo "FAIL - $1"; fails=$((fails + 1)); fi; }
rc=0
"$vm" --probe --skip-code 77 --cache "$cache" >/dev/null || rc=$?
[ $rc = 77 ] && { echo "SKIP: no VM possible here (vcan-vm --probe)"; exit 77; }
common=(run "$scenario" --no-snapshots --json -q)

t0=$SECONDS
rc=0
"$bin/netrec-hil" "${common[@]}" --out "$work/inproc" >"$work/inproc.json" 2>"$work/inproc.err" || rc=$?
echo "# in-process reference: exit $rc ($((SECONDS - t0)) s)"
check "reference run (in-process CAN) completes" '[ $rc = 0 ] || [ $rc = 1 ]'

t0=$SECONDS
rc=0
"$vm" --cache "$cache" --work "$work" --timeout "${NETREC_VM_HIL_TIMEOUT:-400}" -- \
  "$bin/netrec-hil" "${common[@]}" --out "$work/vcan" --can socketcan://vcan0 \
  >"$work/vcan.json" 2>"$work/vcan.err" || rc=$?
echo "# over vcan0 in the VM: exit $rc ($((SECONDS - t0)) s)"
[ $rc = 0 ] || tail -n 20 "$work/vcan.err"
check "lockstep run over vcan0 completes" '[ $rc = 0 ] || [ $rc = 1 ]'

# Compare the two summaries on the host (no python in the guest: it starts in ~8 s there).
cat >"$work/cmp.py" <<'EOF'
import json, sys
def load(p):
    with open(p) as f:
        return json.load(f)
a, b = load(sys.argv[1]), load(sys.argv[2])
def find(d, *keys):
    for k in keys:
        if isinstance(d, dict) and k in d:
            return d[k]
    for v in (d.values() if isinstance(d, dict) else []):
        r = find(v, *keys) if isinstance(v, dict) else None
        if r is not None:
            return r
    return None
caught_a, caught_b = find(a, "caught", "catch_success", "success"), find(b, "caught", "catch_success", "success")
ta = find(a, "tension_samples")
tb = find(b, "tension_samples")
print("caught: in-process %s, vcan0 %s; tension samples: in-process %s, vcan0 %s" % (caught_a, caught_b, ta, tb))
ok = bool(caught_b) and caught_a == caught_b and (ta is None or ta == tb)
sys.exit(0 if ok else 1)
EOF
if [ -s "$work/vcan.json" ] && [ -s "$work/inproc.json" ]; then
  check "catch succeeds over vcan0, as in-process, and no tension sample is lost crossing the kernel" \
    '"$py" "$work/cmp.py" "$work/inproc.json" "$work/vcan.json"'
  # Lockstep is deterministic whatever the bus: every CAN frame and every LCM message of the run
  # over the real kernel must equal the in-process run's, byte for byte.
  check "can.log over vcan0 byte-identical to the in-process run" 'cmp "$work/inproc/can.log" "$work/vcan/can.log"'
  check "run.lcmlog over vcan0 byte-identical to the in-process run" 'cmp "$work/inproc/run.lcmlog" "$work/vcan/run.lcmlog"'
else
  check "both runs wrote a summary" false
fi

if [ -x "$bin/netrec-sim" ] && [ -x "$bin/netrec-controller" ]; then
  t0=$SECONDS
  rc=0
  "$vm" --cache "$cache" --work "$work" --timeout "${NETREC_VM_HIL_TIMEOUT:-400}" -- \
    "$bin/netrec-hil" "${common[@]}" --out "$work/rt" --realtime --can socketcan://vcan0 --require-catch \
    >"$work/rt.json" 2>"$work/rt.err" || rc=$?
  echo "# real-time over vcan0 in the VM: exit $rc ($((SECONDS - t0)) s)"
  [ $rc = 0 ] || tail -n 20 "$work/rt.err"
  check "real-time catch over vcan0 (separate processes, LCM over lo)" '[ $rc = 0 ]'
else
  echo "# real-time run not possible: netrec-sim / netrec-controller not built"
fi
echo "$fails failure(s)"
[ $fails = 0 ]
