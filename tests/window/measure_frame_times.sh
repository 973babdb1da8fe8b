#!/usr/bin/env bash
# Frame times of the window at 1280x720 with the UI, per gallery scene, under Xvfb (llvmpipe):
# a measurement, not a test (CTest's window.timing.* only runs three scenes without asserting
# times). Prints a Markdown table: per scene, idle (nothing edited: the scene is not
# re-rendered) and dragging light 0 a step every frame (GL and the reference re-render behind
# the UI, off its thread), the UI's frame time mean and worst, and each renderer's time.
#   tests/window/measure_frame_times.sh [LIGHTLAB] [FRAMES]   (default build/app/lightlab, 240)
set -euo pipefail
lightlab=${1:-build/app/lightlab}
frames=${2:-240}
command -v xvfb-run >/dev/null || { echo "needs xvfb-run (apt-get install xvfb xauth)" >&2; exit 77; }
echo "Load average at start: $(cut -d' ' -f1-3 /proc/loadavg); $(nproc) cores; $frames frames a run"
echo
echo "| scene | idle: frame ms mean / max | idle fps | dragging: frame ms mean / max | GL render ms mean | reference render ms mean | renders GL / ref |"
echo "|---|---|---|---|---|---|---|"
for scene in $("$lightlab" gallery --list | awk '{print $1}'); do
  stats() {
    xvfb-run -a -s "-screen 0 1920x1080x24" "$lightlab" window "$scene" --size 1280x720 \
      --frames "$frames" --stats "$@" 2>/dev/null | tail -1
  }
  idle=$(stats) || { echo "| $scene | failed | | | | | |"; continue; }
  drag=$(stats --drag) || { echo "| $scene | failed | | | | | |"; continue; }
  python3 - "$scene" "$idle" "$drag" <<'PY'
import json, sys
scene, idle, drag = sys.argv[1], json.loads(sys.argv[2]), json.loads(sys.argv[3])
# Idle frames: those where nothing was edited or re-rendered (the window's own classification).
i = idle.get("idle_frame_ms", {}) or {}
d = drag["frame_ms"]
fps = 1000.0 / i["mean"] if i.get("mean") else float("nan")
print(f"| {scene} | {i.get('mean', float('nan')):.1f} / {i.get('max', float('nan')):.1f} | {fps:.0f} "
      f"| {d['mean']:.1f} / {d['max']:.1f} | {drag['gl']['mean_ms']:.0f} "
      f"| {drag['reference']['mean_ms']:.0f} | {drag['gl']['renders']} / {drag['reference']['renders']} |")
PY
done
