#!/usr/bin/env bash
# Runs pdtrack-sandbox in a real window under Xvfb (Mesa's software GL) and
# then the given checks on what it wrote. Fails if the run or a check fails.
#   run_sandbox.sh SANDBOX WORK_DIR NAME [SANDBOX ARGS...]
#       [--expect-status "CHECK ... @LOG@ ..."]   @LOG@: the run's stdout (repeatable)
#       [--expect-exr "CHECK ... @EXR@ ..."]      @EXR@: the file F12 wrote
#       [--alongside "COMMAND ..."]              run (eval) in the same X display while the sandbox runs
#                                                (e.g. pdtrack-xdnd-drop); it must succeed too
set -euo pipefail
# llvmpipe rasterizes in the sandbox's own thread, with no rasterizer
# threads: Mesa 22.3's llvmpipe (Debian bookworm) can free a fence while its
# last rasterizer thread, preempted on a loaded machine, is still signalling
# it, and the late unlock corrupts the heap (an intermittent SIGSEGV in
# malloc; preempted_fence_signal.cpp says how, test
# sandbox_preempted_fence_signal shows it). The pictures are bit-identical
# either way (measured).
export LP_NUM_THREADS=0
sandbox=$1 work=$2 name=$3
shift 3
mkdir -p "$work"
args=() expect_status=() expect_exr="" capture_dir="" screenshot="" alongside=""
while [ $# -gt 0 ]; do
  case "$1" in
    --expect-status) expect_status+=("$2"); shift 2 ;;
    --expect-exr) expect_exr=$2; shift 2 ;;
    --alongside) alongside=$2; shift 2 ;;
    *)
      [ "$1" = --capture-dir ] && capture_dir=$2
      [ "$1" = --screenshot ] && screenshot=$2
      args+=("$1"); shift ;;
  esac
done
# No stale output from an earlier run may pass a check.
log="$work/$name.log"
rm -f "$log" ${screenshot:+"$screenshot"}
[ -n "$capture_dir" ] && rm -rf "$capture_dir"

status=0
if [ -z "$alongside" ]; then
  xvfb-run -a -s "-screen 0 1280x720x24" "$sandbox" "${args[@]}" >"$log" 2>"$work/$name.err" || status=$?
else
  # Both in one X server: the sandbox in the background, the command beside it.
  xvfb-run -a -s "-screen 0 1280x720x24" bash -c '
    log=$1 err=$2 alongside=$3; shift 3
    "$@" >"$log" 2>"$err" & pid=$!
    eval "$alongside"; beside=$?
    wait $pid; ran=$?
    [ $beside -eq 0 ] || { echo "FAIL: \"$alongside\" exited with $beside" >&2; exit 1; }
    exit $ran' bash "$log" "$work/$name.err" "$alongside" "$sandbox" "${args[@]}" || status=$?
fi
cat "$log"
cat "$work/$name.err" >&2
if [ $status -ne 0 ]; then
  echo "FAIL: pdtrack-sandbox exited with $status" >&2
  exit 1
fi
for check in ${expect_status[@]+"${expect_status[@]}"}; do
  ${check//@LOG@/$log}
done
if [ -n "$expect_exr" ]; then
  exr=$(sed -n 's/^capture \([^ ]*\) .*/\1/p' "$log" | head -n 1)
  if [ -z "$exr" ]; then
    echo "FAIL: no 'capture FILE' line: F12 wrote nothing" >&2
    exit 1
  fi
  ${expect_exr//@EXR@/$exr}
fi
