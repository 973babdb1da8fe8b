#!/usr/bin/env bash
# Frame times of the window at 1280x720 with the UI, per gallery scene, under Xvfb (llvmpipe):
# a measurement, not a test (CTest's window.timing.* runs three scenes without asserting
# times). Prints a Markdown table, per scene:
#   idle      a session left alone after its first renders: the frames the window itself marks
#             idle (nothing edited, nothing rendering behind the UI), their mean and worst time;
#   dragging  light 0 dragged a step every frame, so GL and the reference re-render behind the
#             UI (off its thread): the UI's frame time, mean / 99th percentile / worst, the
#             first frame (window creation, font atlas) left out and given apart;
#   renders   how long each renderer took per picture while dragging, and how many it made.
#   tests/window/measure_frame_times.sh [LIGHTLAB] [FRAMES]   (default build/app/lightlab, 240)
set -euo pipefail
lightlab=${1:-build/app/lightlab}
frames=${2:-240}
command -v xvfb-run >/dev/null || { echo "needs xvfb-run (apt-get install xvfb xauth)" >&2; exit 77; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
echo "Load average at start: $(cut -d' ' -f1-3 /proc/loadavg); $(nproc) cores; $frames frames a run"
echo
echo "| scene | first frame ms | idle frames: n, ms mean / max | dragging: ms mean / p99 / max | GL picture ms (n) | reference picture ms (n) |"
echo "|---|---|---|---|---|---|"
for scene in $("$lightlab" gallery --list | awk '{print $1}'); do
  run() {
    xvfb-run -a -s "-screen 0 1920x1080x24" "$lightlab" window "$scene" --size 1280x720 \
      --frames "$frames" --stats --timing "$work/$1.csv" "${@:2}" 2>/dev/null | tail -1 >"$work/$1.json"
  }
  if ! run idle || ! run drag --drag; then
    echo "| $scene | failed | | | | |"
    continue
  fi
  python3 - "$scene" "$work" <<'PY'
import csv, json, sys
scene, work = sys.argv[1], sys.argv[2]
def rows(name):
    with open(f"{work}/{name}.csv") as f:
        return list(csv.DictReader(f))
idle, drag = rows("idle"), rows("drag")
stats = json.load(open(f"{work}/drag.json"))
quiet = [float(r["frame_ms"]) for r in idle[1:] if r["idle"] == "1"]
busy = sorted(float(r["frame_ms"]) for r in drag[1:])
p99 = busy[min(len(busy) - 1, int(0.99 * len(busy)))]
def mean(v): return sum(v) / len(v) if v else float("nan")
q = f"{len(quiet)}, {mean(quiet):.1f} / {max(quiet):.1f}" if quiet else "0"
gl, ref = stats["gl"], stats["reference"]
print(f"| {scene} | {float(drag[0]['frame_ms']):.0f} | {q} | {mean(busy):.1f} / {p99:.1f} / {busy[-1]:.1f} "
      f"| {gl['mean_ms']:.0f} ({gl['renders']}) | {ref['mean_ms']:.0f} ({ref['renders']}) |")
PY
done
