#!/usr/bin/env bash
# Interrupted and concurrent work (issue 11, item 3): SIGKILL rpr synth, pairs, train, eval and
# reloc at random moments, rerun them (rpr train: --resume), and check that
#   - the work completes (exit 0) and equals an uninterrupted run: synth's scene and pairs'
#     pair file byte for byte, eval's predictions.npy / metrics.csv and reloc's queries.csv /
#     poses.txt byte for byte, and the deterministic training run killed and resumed N times
#     ends with every parameter and buffer (model, loss weights, optimiser state, RNG) equal to
#     the uninterrupted run's;
#   - after every kill, no file under a final name is partial (the rule below), and every
#     checkpoint loads (torch.jit.load of /usr/bin/python3's torch);
#   - a second command on a busy --out is refused naming the holder, a killed holder's lock is
#     taken over, and a full (tmpfs) or read-only disk gives a clear error and keeps the
#     previous results (an injected write failure, RPR_FAIL_WRITES_AFTER_BYTES, where no tmpfs
#     can be mounted).
#
# The "final name" rule: every file in an output directory other than the lock (.rpr.lock,
# <out>.lock) and the writers' temporaries (*.tmp.<pid>.<n>, never results) is complete:
# .npy loads with numpy, .json parses, .csv has a header and rows of its width ending in a
# newline, .png has its signature and ends with the IEND chunk, .pt is a zip whose members pass
# their CRC and that torch.jit.load reads, and text files (.yaml .md .txt .gp .dat .html) are
# non-empty and end with a newline. rpr synth's staging directory <out>.incomplete is not a
# result; <out> itself must be complete whenever it exists.
#
# Usage: scripts/soak_kill.sh [KILLS per command, default 10]
# Environment: RPR (default build/tools/rpr), SOAK_DIR (work directory, default a new one under
# /tmp, removed on success unless SOAK_KEEP=1), SOAK_SEED (the kill delays' seed, default 11).
# About 5-10 minutes on 2 cores with the default 10 kills.
set -uo pipefail

KILLS=${1:-10}
ROOT=$(cd "$(dirname "$0")/.." && pwd)
RPR=${RPR:-$ROOT/build/tools/rpr}
PY=${PYTHON:-/usr/bin/python3}
SEED=${SOAK_SEED:-11}
WORK=${SOAK_DIR:-$(mktemp -d "${TMPDIR:-/tmp}/rpr_soak.XXXXXX")}
mkdir -p "$WORK"
RANDOM=$SEED
[ -x "$RPR" ] || { echo "soak: $RPR not built (cmake --build build --target rpr)" >&2; exit 2; }
"$PY" -c 'import numpy, torch' 2>/dev/null ||
  { echo "soak: $PY needs numpy and torch (python3-numpy, python3-torch)" >&2; exit 2; }
cd "$ROOT"

log() { printf '[soak %s] %s\n' "$(date +%H:%M:%S)" "$*"; }
now_ms() { echo $(( $(date +%s%N) / 1000000 )); }

# ---- the checker of the final-name rule and the comparisons ----
CHECK=$WORK/check_outputs.py
cat > "$CHECK" <<'PYEOF'
import csv, io, json, os, re, sys, zipfile
TEMP = re.compile(r"\.tmp\.\d+\.\d+$")
TEXT = (".yaml", ".md", ".txt", ".gp", ".dat", ".html")
_torch = None
def torch():
    global _torch
    if _torch is None:
        import torch as t
        _torch = t
    return _torch
def check_file(path):
    name = os.path.basename(path)
    if name == ".rpr.lock" or name.endswith(".lock") or TEMP.search(name) or name == ".rpr_synth_incomplete":
        return None  # not a result
    data = open(path, "rb").read()
    ext = os.path.splitext(name)[1]
    if ext == ".npy":
        import numpy
        numpy.load(io.BytesIO(data), allow_pickle=False)
    elif ext == ".json":
        json.loads(data.decode())
    elif ext == ".csv":
        text = data.decode()
        assert text.endswith("\n"), "no final newline"
        rows = list(csv.reader(io.StringIO(text)))
        assert rows and rows[0], "no header"
        bad = [i for i, r in enumerate(rows) if len(r) != len(rows[0])]
        assert not bad, "rows %s have another width than the header" % bad[:5]
    elif ext == ".png":
        assert data[:8] == b"\x89PNG\r\n\x1a\n", "no PNG signature"
        assert data[-12:] == b"\x00\x00\x00\x00IEND\xaeB`\x82", "no IEND chunk at the end"
    elif ext == ".pt":
        bad = zipfile.ZipFile(io.BytesIO(data)).testzip()
        assert bad is None, "member %s fails its CRC" % bad
        torch().jit.load(path)
    elif ext in TEXT:
        assert data and data.endswith(b"\n"), "empty or no final newline"
    else:
        return "unchecked"
    return ext
def check_dir(root):
    counts, failures, temps = {}, [], 0
    for d, _, files in os.walk(root):
        for f in files:
            p = os.path.join(d, f)
            if TEMP.search(f):
                temps += 1
            try:
                kind = check_file(p)
            except Exception as e:  # a partial or unreadable file under a final name
                failures.append("%s: %s" % (p, e))
                continue
            if kind:
                counts[kind] = counts.get(kind, 0) + 1
    return counts, failures, temps
def params(path):
    m = torch().jit.load(path)
    out = {"p." + k: v for k, v in m.named_parameters()}
    out.update({"b." + k: v for k, v in m.named_buffers()})
    return out
cmd = sys.argv[1]
if cmd == "dir":
    counts, failures, temps = check_dir(sys.argv[2])
    for f in failures:
        print("PARTIAL " + f)
    print("checked %s, temporaries %d" % (" ".join("%s:%d" % kv for kv in sorted(counts.items())), temps))
    sys.exit(1 if failures else 0)
if cmd == "same_weights":
    a, b = params(sys.argv[2]), params(sys.argv[3])
    assert a.keys() == b.keys(), "different keys"
    diff = [k for k in a if not torch().equal(a[k], b[k])]
    print("%d tensors compared, %d differ%s" % (len(a), len(diff), (": " + ", ".join(diff[:5])) if diff else ""))
    sys.exit(1 if diff else 0)
if cmd == "frames":  # the number of complete frames of a 7-Scenes layout scene
    n = sum(1 for d, _, fs in os.walk(sys.argv[2]) for f in fs if f.endswith(".color.png"))
    print(n)
PYEOF

check_dir() { "$PY" "$CHECK" dir "$1" > "$WORK/check.log" 2>&1; }
same_files() {  # same_files DIR_A DIR_B FILE...: the files are byte-identical
  local a=$1 b=$2; shift 2
  for f in "$@"; do cmp -s "$a/$f" "$b/$f" || { echo "differs: $f"; return 1; }; done
}
same_tree() {  # every file (but synth.yaml and previews) byte-identical
  (cd "$1" && find . -type f ! -path './preview/*' | sort | xargs sha256sum) > "$WORK/tree_a"
  (cd "$2" && find . -type f ! -path './preview/*' | sort | xargs sha256sum) > "$WORK/tree_b"
  cmp -s "$WORK/tree_a" "$WORK/tree_b"
}

# ---- the workload: a small scene and a tiny deterministic training run ----
SYNTH_ARGS=(--config configs/synth.yaml --set synth.sequences=6 --set synth.frames_per_sequence=40
            --set synth.width=80 --set synth.height=60 -q)
SCENE=$WORK/scene
TRAIN_ARGS=(--config configs/quick.yaml --set "dataset.root=$SCENE" --set train.epochs=4
            --set train.steps_per_epoch=40 --set train.deterministic=true
            --set train.checkpoint_every_steps=4 --set train.warmup_steps=0 --set train.log_every=2
            --set loader.batch_size=4 --set validation.max_pairs=40
            --set images.train.width=48 --set images.train.height=36 --set images.train.resize=36
            --set images.eval.width=48 --set images.eval.height=36 --set images.eval.resize=36
            --set model.backbone.width=8 --set "model.decoder_hidden=[64]" -q)

# The commands exec rpr, so a background call's $! is rpr's own PID (the one that is killed);
# call them in a subshell, ( cmd_x OUT ), in the foreground.
cmd_synth() { exec "$RPR" synth "${SYNTH_ARGS[@]}" -j 2 --force --out "$1"; }
cmd_pairs() { exec "$RPR" pairs --set "dataset.root=$SCENE" --csv --out "$1" -q; }
cmd_train() {
  if [ -f "$1/checkpoints/last.pt" ]; then exec "$RPR" train --resume "$1" -q
  else exec "$RPR" train "${TRAIN_ARGS[@]}" --out "$1"; fi
}
cmd_eval() {
  exec "$RPR" eval --config "$WORK/ref/train/config.yaml" \
    --checkpoint "$WORK/ref/train/checkpoints/last.pt" --out "$1" -q
}
cmd_reloc() {
  exec "$RPR" reloc --config "$WORK/ref/train/config.yaml" \
    --checkpoint "$WORK/ref/train/checkpoints/last.pt" --out "$1" -q
}

# The outputs an uninterrupted run must match.
verify_synth() { same_tree "$WORK/ref/synth" "$1"; }
verify_pairs() { same_files "$WORK/ref/pairs" "$1" pairs_train_train.npy pairs_train_train.csv; }
verify_train() {
  "$PY" "$CHECK" same_weights "$WORK/ref/train/checkpoints/last.pt" "$1/checkpoints/last.pt" \
    > "$WORK/weights.log" 2>&1
}
verify_eval() { same_files "$WORK/ref/eval" "$1" predictions.npy metrics.csv auc.csv; }
verify_reloc() { same_files "$WORK/ref/reloc" "$1" queries.csv poses.txt reloc_summary.csv; }

# What a kill may leave, checked after every kill: synth's <out> when it exists, else the --out.
invariant() {
  local cmd=$1 out=$2
  if [ "$cmd" = synth ]; then
    [ -e "$out" ] || return 0
    check_dir "$out" || return 1
    [ "$("$PY" "$CHECK" frames "$out")" = 240 ]  # 6 x 40: a scene is complete or absent
  else
    [ -e "$out" ] || return 0
    check_dir "$out"
  fi
}

log "work directory $WORK, $KILLS kills per command, seed $SEED"

# ---- reference (uninterrupted) runs, timed ----
declare -A SECONDS_REF
mkdir -p "$WORK/ref"
"$RPR" synth "${SYNTH_ARGS[@]}" -j 2 --out "$SCENE" > "$WORK/ref_scene.log" 2>&1 ||
  { cat "$WORK/ref_scene.log"; exit 1; }
for cmd in synth pairs train eval reloc; do
  t0=$(now_ms)
  if ! ( "cmd_$cmd" "$WORK/ref/$cmd" ) > "$WORK/ref_$cmd.log" 2>&1; then
    echo "soak: the uninterrupted rpr $cmd failed:"; cat "$WORK/ref_$cmd.log"; exit 1
  fi
  SECONDS_REF[$cmd]=$(( $(now_ms) - t0 ))
  if ! invariant "$cmd" "$WORK/ref/$cmd"; then
    echo "soak: the final-name rule fails on an uninterrupted rpr $cmd:"; cat "$WORK/check.log"
    exit 1
  fi
  log "reference rpr $cmd: ${SECONDS_REF[$cmd]} ms ($(tail -1 "$WORK/check.log"))"
done

# ---- the kill loop ----
declare -A KILLED RERUNS COMPLETED SESSIONS CHECKS_OK CHECKS_ALL
soak_command() {
  local cmd=$1 ms=${SECONDS_REF[$1]} session=0 out
  KILLED[$cmd]=0; RERUNS[$cmd]=0; COMPLETED[$cmd]=0; CHECKS_OK[$cmd]=0; CHECKS_ALL[$cmd]=0
  # Kill delays: uniform over the run (train: over its first 40%, as each resume continues
  # from the last checkpoint and would otherwise finish before all kills land).
  local span=$(( ms * 19 / 20 ))
  [ "$cmd" = train ] && span=$(( ms * 2 / 5 ))
  out=$WORK/soak/$cmd.$session
  mkdir -p "$WORK/soak"
  local attempts=0
  while [ "${KILLED[$cmd]}" -lt "$KILLS" ] && [ "$attempts" -lt $(( KILLS * 4 )) ]; do
    attempts=$(( attempts + 1 ))
    local delay=$(( 30 + (RANDOM * 32768 + RANDOM) % (span > 30 ? span - 30 : 1) ))
    "cmd_$cmd" "$out" > "$WORK/soak_$cmd.log" 2>&1 &
    local pid=$!
    sleep "$(printf '%d.%03d' $(( delay / 1000 )) $(( delay % 1000 )))"
    if kill -9 "$pid" 2>/dev/null; then
      wait "$pid" 2>/dev/null
      KILLED[$cmd]=$(( KILLED[$cmd] + 1 ))
    else
      wait "$pid"; local rc=$?
      # Finished before the kill: a complete run (train: start another session to kill).
      CHECKS_ALL[$cmd]=$(( CHECKS_ALL[$cmd] + 1 ))
      if [ "$rc" = 0 ] && "verify_$cmd" "$out" > /dev/null 2>&1; then
        CHECKS_OK[$cmd]=$(( CHECKS_OK[$cmd] + 1 ))
      else
        log "rpr $cmd: a run that finished early failed (exit $rc) or differs"
        cat "$WORK/soak_$cmd.log"
      fi
      if [ "$cmd" = train ]; then session=$(( session + 1 )); out=$WORK/soak/$cmd.$session; fi
    fi
    RERUNS[$cmd]=$(( RERUNS[$cmd] + 1 ))
    CHECKS_ALL[$cmd]=$(( CHECKS_ALL[$cmd] + 1 ))
    if invariant "$cmd" "$out"; then
      CHECKS_OK[$cmd]=$(( CHECKS_OK[$cmd] + 1 ))
    else
      log "rpr $cmd killed after $delay ms: the final-name rule fails:"; cat "$WORK/check.log"
    fi
  done
  # Let every session finish, then compare with the uninterrupted run.
  SESSIONS[$cmd]=$(( session + 1 ))
  for s in $(seq 0 "$session"); do
    out=$WORK/soak/$cmd.$s
    local rc=0
    ( "cmd_$cmd" "$out" ) > "$WORK/soak_$cmd.log" 2>&1 || rc=$?
    CHECKS_ALL[$cmd]=$(( CHECKS_ALL[$cmd] + 3 ))
    if [ "$rc" = 0 ]; then
      COMPLETED[$cmd]=$(( COMPLETED[$cmd] + 1 )); CHECKS_OK[$cmd]=$(( CHECKS_OK[$cmd] + 1 ))
    else
      log "rpr $cmd: the final run failed (exit $rc):"; cat "$WORK/soak_$cmd.log"
    fi
    if invariant "$cmd" "$out" && [ -z "$(find "$out" -name '*.tmp.*' -o -name .rpr.lock)" ] &&
       [ ! -e "$out.incomplete" ] && [ ! -e "$out.lock" ]; then
      CHECKS_OK[$cmd]=$(( CHECKS_OK[$cmd] + 1 ))
    else
      log "rpr $cmd: leftovers or partial files after the final run:"; cat "$WORK/check.log"
      find "$out" -name '*.tmp.*' -o -name .rpr.lock
    fi
    if "verify_$cmd" "$out"; then
      CHECKS_OK[$cmd]=$(( CHECKS_OK[$cmd] + 1 ))
    else
      log "rpr $cmd: the interrupted run's result differs from the uninterrupted one"
      [ "$cmd" = train ] && cat "$WORK/weights.log"
    fi
  done
  [ "$cmd" = train ] && log "train weights: $(cat "$WORK/weights.log")"
  log "rpr $cmd: ${KILLED[$cmd]} kills, ${RERUNS[$cmd]} reruns, ${CHECKS_OK[$cmd]}/${CHECKS_ALL[$cmd]} checks"
}
for cmd in synth pairs train eval reloc; do soak_command "$cmd"; done

# ---- concurrent commands on one --out ----
CONC_OK=0; CONC_ALL=0
expect() {  # expect NAME CONDITION...: counts and reports one check
  local name=$1; shift
  CONC_ALL=$(( CONC_ALL + 1 ))
  if "$@"; then CONC_OK=$(( CONC_OK + 1 )); log "ok: $name"; else log "FAILED: $name"; fi
}
has() { grep -qF -- "$2" "$1"; }
busy=$WORK/busy
"$RPR" train "${TRAIN_ARGS[@]}" --set train.epochs=50 --out "$busy" > "$WORK/busy.log" 2>&1 &
holder=$!
for _ in $(seq 100); do [ -s "$busy/.rpr.lock" ] && break; sleep 0.1; done
"$RPR" train "${TRAIN_ARGS[@]}" --out "$busy" > "$WORK/second.log" 2>&1; rc=$?
log "second rpr train on a busy --out: exit $rc: $(cat "$WORK/second.log")"
expect "second train refused, naming the holder's PID" \
  test "$rc" = 1 -a -n "$(grep -F "is in use by \`rpr train\` (PID $holder on" "$WORK/second.log")"
"$RPR" pairs --set "dataset.root=$SCENE" --out "$busy" > "$WORK/second.log" 2>&1; rc=$?
expect "rpr pairs on the busy train dir refused" test "$rc" = 1
"$RPR" eval --config "$WORK/ref/train/config.yaml" \
  --checkpoint "$WORK/ref/train/checkpoints/last.pt" --out "$busy" > "$WORK/second.log" 2>&1
expect "rpr eval on the busy train dir refused" has "$WORK/second.log" "is in use by"
kill -9 "$holder"; wait "$holder" 2>/dev/null
expect "a killed holder leaves its lock file" test -s "$busy/.rpr.lock"
"$RPR" train --resume "$busy" --stop-after 8 > "$WORK/takeover.log" 2>&1; rc=$?
log "resume after the kill: exit $rc: $(grep -F 'took over' "$WORK/takeover.log")"
expect "the next run takes the stale lock over, naming the dead PID" \
  test "$rc" = 0 -a -n "$(grep -F "took over the lock left by \`rpr train\` (PID $holder" \
    "$WORK/takeover.log")"
expect "no lock file after a normal exit" test ! -e "$busy/.rpr.lock"
# rpr synth renders into <out>.incomplete and renames it: its lock is <out>.lock beside it.
big=$WORK/big_scene
"$RPR" synth "${SYNTH_ARGS[@]}" --set synth.width=320 --set synth.height=240 -j 1 --out "$big" \
  > "$WORK/big.log" 2>&1 &
holder=$!
for _ in $(seq 100); do [ -s "$big.lock" ] && break; sleep 0.1; done
"$RPR" synth "${SYNTH_ARGS[@]}" --out "$big" > "$WORK/second.log" 2>&1; rc=$?
log "second rpr synth on the same --out: exit $rc: $(cat "$WORK/second.log")"
expect "second synth refused while the first renders" \
  test "$rc" = 1 -a -n "$(grep -F "is in use by \`rpr synth\` (PID $holder" "$WORK/second.log")"
kill -9 "$holder"; wait "$holder" 2>/dev/null

# ---- a full or read-only disk ----
DISK_OK=0; DISK_ALL=0
disk_expect() {
  local name=$1; shift
  DISK_ALL=$(( DISK_ALL + 1 ))
  if "$@"; then DISK_OK=$(( DISK_OK + 1 )); log "ok: $name"; else log "FAILED: $name"; fi
}
disk=$WORK/disk
mkdir -p "$disk"
if mount -t tmpfs -o size=12m tmpfs "$disk" 2>/dev/null; then
  DISK_MODE="tmpfs (12 MiB)"
  ( cmd_eval "$disk/eval" ) > "$WORK/disk.log" 2>&1
  (cd "$disk/eval" && find . -type f | sort | xargs sha256sum) > "$WORK/disk_before"
  # Fill the disk but 300 KiB (the small files fit, predictions.npy does not), then evaluate
  # again into the same directory.
  free_kb=$(df -k --output=avail "$disk" | tail -1)
  dd if=/dev/zero of="$disk/filler" bs=1k count=$(( free_kb - 300 )) 2>/dev/null
  ( cmd_eval "$disk/eval" ) > "$WORK/disk.log" 2>&1; rc=$?
  log "eval on a full disk: exit $rc: $(grep error "$WORK/disk.log")"
  disk_expect "full disk: exit 1 and 'No space left on device' naming the file" \
    test "$rc" = 1 -a -n "$(grep -F 'No space left on device' "$WORK/disk.log")"
  # The file that failed is the previous one; files rewritten before it are complete new ones
  # (pairs_train_test.json records the mining time, so it differs).
  disk_expect "full disk: the failed predictions.npy is the previous one" \
    cmp -s "$WORK/ref/eval/predictions.npy" "$disk/eval/predictions.npy"
  disk_expect "full disk: every file complete, no temporaries left" \
    test "$(check_dir "$disk/eval" && find "$disk/eval" -name '*.tmp.*' | wc -l)" = 0
  rm -f "$disk/filler"
  # A checkpoint that does not fit: the previous last.pt stays and loads.
  "$RPR" train "${TRAIN_ARGS[@]}" --stop-after 4 --out "$disk/train" > "$WORK/disk.log" 2>&1
  cp "$disk/train/checkpoints/last.pt" "$WORK/last_before.pt"
  free_kb=$(df -k --output=avail "$disk" | tail -1)
  dd if=/dev/zero of="$disk/filler" bs=1k count=$(( free_kb - 1024 )) 2>/dev/null
  "$RPR" train --resume "$disk/train" -q > "$WORK/disk.log" 2>&1; rc=$?
  log "train on a full disk: exit $rc: $(grep error "$WORK/disk.log")"
  disk_expect "full disk during training: exit 1 and 'No space left on device'" \
    test "$rc" = 1 -a -n "$(grep -F 'No space left on device' "$WORK/disk.log")"
  disk_expect "full disk during training: last.pt intact and loadable" \
    check_dir "$disk/train/checkpoints"
  rm -f "$disk/filler"
  (cd "$disk/eval" && find . -type f | sort | xargs sha256sum) > "$WORK/disk_before"
  mount -o remount,ro "$disk"
  ( cmd_eval "$disk/eval" ) > "$WORK/disk.log" 2>&1; rc=$?
  log "eval on a read-only disk: exit $rc: $(grep error "$WORK/disk.log")"
  disk_expect "read-only disk: exit 1 and 'Read-only file system'" \
    test "$rc" = 1 -a -n "$(grep -F 'Read-only file system' "$WORK/disk.log")"
  (cd "$disk/eval" && find . -type f | sort | xargs sha256sum) > "$WORK/disk_after"
  disk_expect "read-only disk: the previous results unchanged" \
    cmp -s "$WORK/disk_before" "$WORK/disk_after"
  umount "$disk"
else
  DISK_MODE="injected (RPR_FAIL_WRITES_AFTER_BYTES; no tmpfs mount allowed)"
  ( cmd_eval "$disk/eval" ) > "$WORK/disk.log" 2>&1
  (cd "$disk/eval" && find . -type f | sort | xargs sha256sum) > "$WORK/disk_before"
  ( export RPR_FAIL_WRITES_AFTER_BYTES=300000; cmd_eval "$disk/eval" ) > "$WORK/disk.log" 2>&1
  rc=$?
  log "eval with failing writes: exit $rc: $(grep error "$WORK/disk.log")"
  disk_expect "injected full disk: exit 1 and 'No space left on device'" \
    test "$rc" = 1 -a -n "$(grep -F 'No space left on device' "$WORK/disk.log")"
  (cd "$disk/eval" && find . -type f | sort | xargs sha256sum) > "$WORK/disk_after"
  disk_expect "injected full disk: previous results unchanged" \
    cmp -s "$WORK/disk_before" "$WORK/disk_after"
fi
# The hook itself, on a checkpoint: the write fails part-way through the archive (the budget
# covers the files a resume writes before it: the pair file, config.yaml, naive.pt, the logs).
"$RPR" train "${TRAIN_ARGS[@]}" --stop-after 4 --out "$WORK/hook" > "$WORK/hook.log" 2>&1
budget=$(( $(stat -c %s "$WORK/hook/pairs_train_train.npy") + 1000000 ))
RPR_FAIL_WRITES_AFTER_BYTES=$budget "$RPR" train --resume "$WORK/hook" -q > "$WORK/hook.log" 2>&1
rc=$?
log "train with RPR_FAIL_WRITES_AFTER_BYTES=$budget: exit $rc: $(grep error "$WORK/hook.log")"
disk_expect "injected failure on a checkpoint: exit 1, ENOSPC named, last.pt loads" \
  test "$rc" = 1 -a -n "$(grep -F 'No space left on device' "$WORK/hook.log")"
disk_expect "injected failure on a checkpoint: no partial file under a final name" \
  check_dir "$WORK/hook"

# ---- the table ----
echo
echo "soak_kill: $KILLS kills per command (seed $SEED)"
printf '| %-8s | %5s | %16s | %9s | %13s |\n' command kills "reruns/resumes" completed "checks passed"
printf '|%s|%s|%s|%s|%s|\n' ---------- -------: ------------------: ----------: ---------------:
fail=0
for cmd in synth pairs train eval reloc; do
  printf '| %-8s | %5d | %16d | %9s | %13s |\n' "rpr $cmd" "${KILLED[$cmd]}" "${RERUNS[$cmd]}" \
    "${COMPLETED[$cmd]}/${SESSIONS[$cmd]}" "${CHECKS_OK[$cmd]}/${CHECKS_ALL[$cmd]}"
  [ "${CHECKS_OK[$cmd]}" = "${CHECKS_ALL[$cmd]}" ] && [ "${KILLED[$cmd]}" -ge "$KILLS" ] || fail=1
done
echo "concurrent --out: $CONC_OK/$CONC_ALL checks; disk ($DISK_MODE): $DISK_OK/$DISK_ALL checks"
[ "$CONC_OK" = "$CONC_ALL" ] && [ "$DISK_OK" = "$DISK_ALL" ] || fail=1
if [ "$fail" = 0 ]; then
  echo "soak_kill: PASSED"
  [ "${SOAK_KEEP:-0}" = 1 ] || [ -n "${SOAK_DIR:-}" ] || rm -rf "$WORK"
else
  echo "soak_kill: FAILED (logs in $WORK)"
fi
exit "$fail"
