#!/usr/bin/env bash
# A soak: an hour of 1 kHz IMU data (3.6 M samples, from the simulator) replayed at speed=max with
# clients attached, sampling imud's resident memory and the clients' latency all along. The
# replay is paced by the clients (a non-real-time source waits while a client queue is half full),
# so this is imud at full throughput for as long as the hour takes. Prints numbers; passes nothing.
#
#   bench/soak.sh [-s SECONDS_OF_DATA] [-c CLIENTS] [-w WINDOW_S] [-b BUILD_DIR] [--no-build]
#
# Every WINDOW_S seconds: imud's VmRSS, and imud_probe's latency (sample entering the tracker to its
# ATT line arriving at a client) p50/p99/max for CLIENTS clients. A steady daemon shows flat RSS
# after the first window and no drift in the percentiles.
set -euo pipefail

here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
source "$here/bench/imud_port.sh"
source "$here/bench/release_build.sh"
seconds_of_data=3600
clients=4
window=10
build_dir="$here/build/bench-daemon"
build=1
while (($#)); do
  case $1 in
    -s) seconds_of_data=$2; shift 2 ;;
    -c) clients=$2; shift 2 ;;
    -w) window=$2; shift 2 ;;
    -b) build_dir=$2; shift 2 ;;
    --no-build) build=0; shift ;;
    -h|--help) sed -n '2,11p' "$0"; exit 0 ;;
    *) echo "unknown argument $1" >&2; exit 2 ;;
  esac
done

if ((build)); then imud_release_build "$build_dir" daemon/imud daemon/imud_probe daemon/imuctl; fi
work=$(mktemp -d /tmp/imud_soak.XXXXXX)
imud_pid=""
dump_pid=""
cleanup() {
  [[ -n $dump_pid ]] && kill "$dump_pid" 2> /dev/null || true
  [[ -n $imud_pid ]] && kill "$imud_pid" 2> /dev/null || true
  wait 2> /dev/null || true
  rm -rf "$work"
}
trap cleanup EXIT

echo "soak: writing ${seconds_of_data} s of 1 kHz samples"
"$build_dir/daemon/imuctl" sim turntable --duration "$seconds_of_data" --rate 1000 --imu "$work/soak.csv.part" > /dev/null
samples=$(($(wc -l < "$work/soak.csv.part") - 1))

"$build_dir/daemon/imud" --device "replay:$work/soak.csv?speed=max" --listen 127.0.0.1:0 > "$work/imud.log" 2>&1 &
imud_pid=$!
port=$(imud_port "$work/imud.log")
# One client reading everything for the whole run keeps the pace between the probe's windows.
"$build_dir/daemon/imuctl" dump "127.0.0.1:$port" > /dev/null 2>&1 &
dump_pid=$!
# The file appears only now: a replay at speed=max with nobody attached would be over in a second.
# imud retries a missing device (0.5 s, doubling), so it starts on the next try.
sleep 1
mv "$work/soak.csv.part" "$work/soak.csv"
for _ in $(seq 400); do
  grep -q "soak.csv?speed=max: started" "$work/imud.log" && break
  sleep 0.05
done

echo "soak: $samples samples, $clients probe clients, a line every ${window} s (load $(cut -d' ' -f1-3 /proc/loadavg))"
printf "%8s %10s %10s  %s\n" "elapsed" "rss_MiB" "hwm_MiB" "probe (latency tracker -> client)"
start=$(date +%s)
while kill -0 "$imud_pid" 2> /dev/null && ! grep -q "end of data" "$work/imud.log"; do
  probe=$("$build_dir/daemon/imud_probe" "$port" "$clients" "$window" 2>&1 | tail -1 || true)
  kill -0 "$imud_pid" 2> /dev/null || break
  rss=$(awk '/^VmRSS:/ {printf "%.1f", $2 / 1024}' "/proc/$imud_pid/status")
  hwm=$(awk '/^VmHWM:/ {printf "%.1f", $2 / 1024}' "/proc/$imud_pid/status")
  printf "%8s %10s %10s  %s\n" "$(($(date +%s) - start))s" "$rss" "$hwm" "$probe"
done
elapsed=$(($(date +%s) - start))
echo "soak: replayed in ${elapsed} s ($((samples / (elapsed > 0 ? elapsed : 1))) samples/s)"
grep -E "samples in|dropped|error|warn" "$work/imud.log" | tail -5 || true
