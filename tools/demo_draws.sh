#!/bin/bash
# Runs `ellitrack demo` on the three synthetic motions at several sensor-noise
# levels (each level is another noise image: another draw of the same
# conditions) and prints the refined joint-centre RMS / max (mm) per run and
# the mean RMS per motion. One run says little: the figures move by tens of
# percent between draws (docs/track.md, session 5), so judge a change here.
#
# usage: tools/demo_draws.sh OUT_DIR [BIN [NOISE...]]
#   BIN    the ellitrack binary (default build/ellitrack)
#   NOISE  sigmas in grey levels of 255 (default 2.0 1.9 2.1)
#   DEMO_ARGS (environment) extra `ellitrack demo` options, e.g. "--scale 0.5 --passes 2"
# The three motions of a draw run in parallel (about 6 minutes a draw on 2 cores).
set -euo pipefail
out=${1:?usage: tools/demo_draws.sh OUT_DIR [BIN [NOISE...]]}
bin=${2:-build/ellitrack}
shift $(( $# >= 2 ? 2 : 1 ))
noises=("$@")
[ ${#noises[@]} -gt 0 ] || noises=(2.0 1.9 2.1)
motions=(half_twisting_somersault star_jump piked_somersault)
read -r -a extra <<< "${DEMO_ARGS:-}"
[ -x "$bin" ] || { echo "demo_draws: $bin: not an executable (build first)" >&2; exit 1; }
for n in "${noises[@]}"; do
  pids=()
  for m in "${motions[@]}"; do
    mkdir -p "$out/noise_$n"
    "$bin" demo --motion "$m" --noise "$n" --out "$out/noise_$n/$m" --quiet "${extra[@]}" &
    pids+=($!)
  done
  for p in "${pids[@]}"; do wait "$p"; done
done
printf '%-8s' noise; printf ' %26s' "${motions[@]}"; echo
declare -A sum
for n in "${noises[@]}"; do
  printf '%-8s' "$n"
  for m in "${motions[@]}"; do
    d="$out/noise_$n/$m"
    line=$("$bin" compare "$d/track/refined/joints.csv" "$d/synth/joints.csv" | tail -n 1)  # "all  RMS mm  MAX mm"
    rms=$(echo "$line" | awk '{print $2}'); max=$(echo "$line" | awk '{print $4}')
    sum[$m]=$(awk -v a="${sum[$m]:-0}" -v b="$rms" 'BEGIN{print a+b}')
    printf ' %26s' "$rms / $max"
  done
  echo
done
printf '%-8s' "mean RMS"
for m in "${motions[@]}"; do printf ' %26s' "$(awk -v a="${sum[$m]}" -v k="${#noises[@]}" 'BEGIN{printf "%.1f", a/k}')"; done
echo
