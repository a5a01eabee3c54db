#!/usr/bin/env bash
# all_uscs.sh: every .usc of examples/ and runtime/blocks/ (deploy files
# paired with the systems beside them) through `ubx-launch -validate` and a
# run of one second (`-t 1`, exit 0), microblx's usc syntax among them
# (examples/microblx). all_uscs.txt names the files that run alone, only
# validate (hardware, a guest: their own tests run them) or elsewhere; a
# deploy.usc no system uses, or an entry for a file that is gone, fails.
set -euo pipefail
. "$(dirname "$0")/lib.sh"
cd "$UBX_ROOT"
manifest="runtime/tests/launcher/all_uscs.txt"

declare -A mode why
while read -r file m rest; do
  case $file in '' | '#'*) continue ;; esac
  [ -f "$file" ] || fail "$manifest: $file does not exist"
  case $m in alone | validate | elsewhere) ;; *) fail "$manifest: $file: mode '$m' (expected alone, validate or elsewhere)" ;; esac
  [ -n "$rest" ] || fail "$manifest: $file: say why"
  mode[$file]=$m why[$file]=$rest
done <"$manifest"

mapfile -t files < <(find examples runtime/blocks -name '*.usc' | sort)
[ "${#files[@]}" -gt 20 ] || fail "found only ${#files[@]} usc files"
declare -A deploy_used
runs=0 validated=0

for f in "${files[@]}"; do
  dir=$(dirname "$f") base=$(basename "$f")
  [ "$base" = deploy.usc ] && continue
  m=${mode[$f]:-}
  if [ "$m" = elsewhere ]; then
    echo "--   $f: ${why[$f]}"
    continue
  fi
  arg=$base
  if [ -f "$dir/deploy.usc" ] && [ "$m" != alone ]; then
    arg="$base,deploy.usc"
    deploy_used[$dir/deploy.usc]=1
  fi
  # each run from the file's folder (relative model paths, as a user runs it)
  (cd "$dir" && timeout -k 5 120 "$LAUNCH" -validate -c "$arg") >"$TMP/out" 2>"$TMP/err" ||
    fail "$dir: ubx-launch -validate -c $arg: exit $?: $(cat "$TMP/err")"
  validated=$((validated + 1))
  if [ "$m" = validate ]; then
    echo "ok   $dir/$arg: valid (not run here: ${why[$f]})"
    continue
  fi
  (cd "$dir" && timeout -k 5 120 "$LAUNCH" -c "$arg" -t 1) >"$TMP/out" 2>"$TMP/err" ||
    fail "$dir: ubx-launch -c $arg -t 1: exit $?: $(cat "$TMP/err")"
  runs=$((runs + 1))
  echo "ok   $dir/$arg: valid, ran 1 s"
done

for f in "${files[@]}"; do
  if [ "$(basename "$f")" = deploy.usc ] && [ -z "${deploy_used[$f]:-}" ] && [ "${mode[$(dirname "$f")/system.usc]:-}" != elsewhere ]; then
    fail "$f: no system beside it was run with it"
  fi
done
# the microblx-style systems the issue asks for are among them
for f in examples/microblx/threshold.usc examples/microblx/cconst_fill.usc examples/microblx/ramps.usc; do
  [ -f "$f" ] || fail "$f is missing"
done
# the cconst test built with utils.fill writes what fill made
has_queue() { "$MQ" list 2>/dev/null | grep -q "^$1 "; }
(cd examples/microblx && exec "$LAUNCH" -c cconst_fill.usc -t 60) >"$TMP/out" 2>"$TMP/err" &
bg=$!
wait_until 60 has_queue fill.int || fail "cconst_fill.usc: no queue fill.int: $(cat "$TMP/err")"
got_int=$(timeout 30 "$MQ" read fill.int -n 1) got_double=$(timeout 30 "$MQ" read fill.double -n 1)
kill -TERM "$bg"
wait "$bg" || fail "cconst_fill.usc: exit $? after SIGTERM: $(cat "$TMP/err")"
[ "$got_int" = "[10,20,30,40]" ] || fail "cconst_fill.usc: fill.int is '$got_int', expected [10,20,30,40]"
[ "$got_double" = "[0.5,0.5,0.5,0.5,0.5,0.5,0.5,0.5]" ] || fail "cconst_fill.usc: fill.double is '$got_double'"
echo "ok   cconst_fill.usc: fill.int $got_int, fill.double $got_double"
echo "ok   ${validated} validated, ${runs} ran"
