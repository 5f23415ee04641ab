#!/usr/bin/env bash
# imud under load, measured from outside: latency from a sample entering the tracker to its ATT line
# arriving at a TCP client (p50/p99/max, from imud_probe), imud's CPU (utime+stime from
# /proc/PID/stat over the measured window) and resident memory, and the throughput of a replay at
# speed=max with one client reading everything.
#
#   bench/daemon_load.sh [-c "1 8 32"] [-t SECONDS] [-r RATE_HZ] [-B BURST_MS] [-b BUILD_DIR] [--no-build]
#                        [--no-replay]
#
# Builds imud, imuctl and imud_probe in Release (default build/bench-daemon), then for each client
# count starts a fresh imud on sim:turntable?rate=RATE (delivered in the simulator's bursts, -B,
# see drivers/include/imud/drivers/sim_source.hpp). Prints numbers; passes or fails nothing. The
# machine's load average is printed with them: on a shared machine, compare runs at similar load.
set -euo pipefail

here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
source "$here/bench/imud_port.sh"
source "$here/bench/release_build.sh"
clients_list="1 8 32"
seconds=20
rate=1000
burst_ms=""  # empty: the simulator's default delivery interval
build_dir="$here/build/bench-daemon"
build=1
replay=1
while (($#)); do
  case $1 in
    -c) clients_list=$2; shift 2 ;;
    -t) seconds=$2; shift 2 ;;
    -r) rate=$2; shift 2 ;;
    -B) burst_ms=$2; shift 2 ;;
    -b) build_dir=$2; shift 2 ;;
    --no-build) build=0; shift ;;
    --no-replay) replay=0; shift ;;
    -h|--help) sed -n '2,13p' "$0"; exit 0 ;;
    *) echo "unknown argument $1" >&2; exit 2 ;;
  esac
done

if ((build)); then
  targets=(daemon/imud daemon/imud_probe)
  ((replay)) && targets+=(daemon/imuctl)  # writes the replayed file
  imud_release_build "$build_dir" "${targets[@]}"
fi
imud="$build_dir/daemon/imud"
probe="$build_dir/daemon/imud_probe"
imuctl="$build_dir/daemon/imuctl"
work=$(mktemp -d /tmp/imud_bench.XXXXXX)
imud_pid=""
cleanup() {
  if [[ -n $imud_pid ]]; then kill "$imud_pid" 2>/dev/null || true; wait "$imud_pid" 2>/dev/null || true; fi
  rm -rf "$work"
}
trap cleanup EXIT

clk_tck=$(getconf CLK_TCK)
cpu_ticks() { awk '{print $14 + $15}' "/proc/$1/stat"; }  # utime + stime, in clock ticks
rss_kib() { awk '/^VmRSS:/ {print $2}' "/proc/$1/status"; }
hwm_kib() { awk '/^VmHWM:/ {print $2}' "/proc/$1/status"; }

start_imud() {  # DEVICE_URI LOG; sets imud_pid and port
  "$imud" --device "$1" --listen 127.0.0.1:0 --log-level info >"$2" 2>&1 &
  imud_pid=$!
  port=$(imud_port "$2")
}

stop_imud() {
  kill -TERM "$imud_pid"
  wait "$imud_pid" || true
  imud_pid=""
}

# Runs the probe for `seconds` (+1 s of warm-up it skips) and measures imud's CPU over the same
# window. Prints "PROBE_LINE | cpu X% rss Y MiB".
measure() {  # PORT CLIENTS
  "$probe" "$1" "$2" "$seconds" >"$work/probe.out" &
  local probe_pid=$!
  sleep 1
  local t0 c0 t1 c1
  t0=$(date +%s.%N); c0=$(cpu_ticks "$imud_pid")
  sleep "$seconds"
  t1=$(date +%s.%N); c1=$(cpu_ticks "$imud_pid")
  local rss hwm
  rss=$(rss_kib "$imud_pid"); hwm=$(hwm_kib "$imud_pid")
  wait "$probe_pid"
  awk -v c0="$c0" -v c1="$c1" -v t0="$t0" -v t1="$t1" -v hz="$clk_tck" -v rss="$rss" -v hwm="$hwm" \
    -v probe="$(cat "$work/probe.out")" \
    'BEGIN { printf "%s\n    imud cpu %.2f%% of a core, rss %.1f MiB (peak %.1f MiB)\n", probe,
             100 * (c1 - c0) / hz / (t1 - t0), rss / 1024, hwm / 1024 }'
}

echo "imud load benchmark: sim at $rate Hz (burst_ms ${burst_ms:-default}), $seconds s per run, $(nproc) cores"
echo "load average before: $(cut -d' ' -f1-3 /proc/loadavg)"
for n in $clients_list; do
  start_imud "sim:turntable?rate=$rate${burst_ms:+&burst_ms=$burst_ms}" "$work/imud.log"
  echo "-- $n client(s), full rate"
  measure "$port" "$n"
  stop_imud
done

if ((replay)); then
  echo "-- replay:…?speed=max&loop=1, one client reading every ATT (ATT/s is the throughput)"
  "$imuctl" sim turntable --duration 60 --rate 1000 --imu "$work/turntable.csv" >/dev/null
  start_imud "replay:$work/turntable.csv?speed=max&loop=1" "$work/imud_replay.log"
  measure "$port" 1
  stop_imud
fi
echo "load average after: $(cut -d' ' -f1-3 /proc/loadavg)"
