#!/bin/sh
# Whole-run cost of frames and the time-step check of the rollover (part of `make bench`).
# Measured, never asserted. Writes out/bench/frames.csv, out/bench/make_run.csv and
# out/bench/timestep.csv.
# usage: sh tests/bench_frames.sh path/to/crashbox
bin=${1:-build/rel/crashbox}
mkdir -p out/bench
val() { sed -n "s/^  \"$2\": \([-0-9.e+]*\),*$/\1/p" "$1" | head -1; }
echo "case,camera,width_px,height_px,frames,wall_s,wall_no_frames_s,frame_ms,real_time_factor_no_frames,peak_rss_KiB" > out/bench/frames.csv.tmp
printf '%-28s %-11s %9s %7s %8s %12s %9s %9s\n' case size frames wall_s no_frames_s ms/frame RTF peak_MB
for c in sled_halfsine_3pt_aware rig_pure_roll_aware rollover_48kmh_aware; do
  "$bin" run cases/$c.yaml --quiet --no-frames --out out/bench/run_nf >/dev/null || continue
  wn=$(val out/bench/run_nf/summary.json wall_clock_s)
  rtf=$(val out/bench/run_nf/summary.json real_time_factor)
  for size in "1280 720" "640 480"; do
    set -- $size
    # every camera of the case at this size (--set cameras[N] on a missing camera would add one)
    ncam=$(awk '/^cameras:/ { on = 1; next } on && /^  - / { n++; next } on && /^[^ ]/ { on = 0 } END { print n + 0 }' cases/$c.yaml)
    sets=""
    k=0
    while [ "$k" -lt "$ncam" ] || [ "$k" -eq 0 ]; do
      sets="$sets --set cameras[$k].width_px=$1 --set cameras[$k].height_px=$2"
      k=$((k + 1))
    done
    /usr/bin/time -f "%M" -o out/bench/rss.txt "$bin" run cases/$c.yaml --quiet --out out/bench/run_f $sets >/dev/null || continue
    rss=$(tail -1 out/bench/rss.txt)
    w=$(val out/bench/run_f/summary.json wall_clock_s)
    n=$(val out/bench/run_f/summary.json frames)
    ms=$(awk -v w="$w" -v wn="$wn" -v n="$n" 'BEGIN { printf "%.2f", (n > 0) ? 1000 * (w - wn) / n : 0 }')
    printf '%-28s %-11s %9s %7.2f %8.2f %12s %9.2f %9.0f\n' "$c" "${1}x$2" "$n" "$w" "$wn" "$ms" "$rtf" "$(awk -v k="$rss" 'BEGIN { print k * 1024 / 1e6 }')"
    echo "$c,all,$1,$2,$n,$w,$wn,$ms,$rtf,$rss" >> out/bench/frames.csv.tmp
  done
done
mv out/bench/frames.csv.tmp out/bench/frames.csv
# make run's case as shipped (5 s rollover, two cameras at 1280x720): wall time, and the CPU
# time by part from summary.json's cpu_s (which depends much less on the machine's load)
cpu() { sed -n "/\"cpu_s\": {/,/}/s/^ *\"$2\": \([-0-9.e+]*\),*$/\1/p" "$1" | head -1; }
load=$(cut -d' ' -f1 /proc/loadavg)
/usr/bin/time -f "%e %M" -o out/bench/rss.txt "$bin" run cases/rollover_48kmh_aware.yaml --quiet --out out/bench/run_make >/dev/null &&
  { set -- $(tail -1 out/bench/rss.txt); s=out/bench/run_make/summary.json
    loop=$(val $s wall_clock_s)
    outside=$(awk -v w="$1" -v l="$loop" 'BEGIN { printf "%.2f", w - l }')
    echo "wall_s,step_loop_wall_s,outside_loop_wall_s,frames,peak_rss_KiB,load_average,cpu_process_s,cpu_main_thread_s,cpu_frames_draw_s,cpu_frames_submit_s,cpu_frames_encode_s,cpu_rasteriser_s" > out/bench/make_run.csv
    echo "$1,$loop,$outside,$(val $s frames),$2,$load,$(cpu $s process),$(cpu $s main_thread),$(cpu $s frames_draw),$(cpu $s frames_submit),$(cpu $s frames_encode),$(cpu $s rasteriser_threads)" >> out/bench/make_run.csv
    printf 'make run (rollover_48kmh_aware as shipped): %s frames, wall %s s (step loop %.2f s, start-up and closing %s s), peak %.0f MB, load average %s\n' "$(val $s frames)" "$1" "$loop" "$outside" "$(awk -v k="$2" 'BEGIN { print k * 1024 / 1e6 }')" "$load"
    printf '  CPU s: process %s = simulation thread %s + render thread (drawing %s, read-back and PNG rows %s) + PNG writers %s + rasteriser threads %s\n' \
      "$(cpu $s process)" "$(cpu $s main_thread)" "$(cpu $s frames_draw)" "$(cpu $s frames_submit)" "$(cpu $s frames_encode)" "$(cpu $s rasteriser_threads)"; }
# Time step: the first major head contact of the rollover at h and h/2.
echo "dt_s,first_major_time_s,first_major_peak_N,real_time_factor" > out/bench/timestep.csv.tmp
for dt in 0.0005 0.00025; do
  "$bin" run cases/rollover_48kmh_aware.yaml --quiet --no-frames --set sim.dt_s=$dt --set sim.duration_s=2 --out out/bench/run_dt >/dev/null || continue
  t=$(sed -n '/"first_major": {/,/}/s/^ *"time_s": \([-0-9.e+]*\),*$/\1/p' out/bench/run_dt/summary.json | head -1)
  p=$(sed -n '/"first_major": {/,/}/s/^ *"peak_N": \([-0-9.e+]*\),*$/\1/p' out/bench/run_dt/summary.json | head -1)
  r=$(val out/bench/run_dt/summary.json real_time_factor)
  echo "$dt,$t,$p,$r" >> out/bench/timestep.csv.tmp
  printf 'rollover_48kmh_aware dt %-8s first major head contact at %s s, peak %s N\n' "$dt" "$t" "$p"
done
mv out/bench/timestep.csv.tmp out/bench/timestep.csv
rm -rf out/bench/run_nf out/bench/run_f out/bench/run_dt out/bench/run_make out/bench/rss.txt
echo "written: out/bench/frames.csv, out/bench/make_run.csv, out/bench/timestep.csv"
