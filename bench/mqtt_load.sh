#!/usr/bin/env bash
# imud publishing to a loopback MQTT broker, measured from a subscriber: messages per second that
# arrive with N simulated devices at RATE Hz each, and the latency from a sample entering the
# tracker to its ATT message reaching the subscriber (p50/p99/max, from imud_mqtt_probe), plus
# imud's own count of what it published and dropped (its exit line) and its CPU time. For
# comparison, one TCP client (imud_probe) measures the same latency on the same imud meanwhile.
#
#   bench/mqtt_load.sh [-n DEVICES] [-r RATE_HZ] [-t SECONDS] [-q QOS] [-b BUILD_DIR] [--no-build]
#
# Starts Debian's mosquitto on a free loopback port of its own (never the system's 1883). Builds
# imud and imud_mqtt_probe in Release (default build/bench-daemon) unless --no-build. Prints
# numbers; passes or fails nothing (shared machines are noisy: the load average is printed too).
set -euo pipefail

here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
source "$here/bench/release_build.sh"
devices=16
rate=1000
seconds=10
qos=0
build_dir="$here/build/bench-daemon"
build=1
while (($#)); do
  case $1 in
    -n) devices=$2; shift 2 ;;
    -r) rate=$2; shift 2 ;;
    -t) seconds=$2; shift 2 ;;
    -q) qos=$2; shift 2 ;;
    -b) build_dir=$2; shift 2 ;;
    --no-build) build=0; shift ;;
    -h|--help) sed -n '2,10p' "$0"; exit 0 ;;
    *) echo "unknown argument $1" >&2; exit 2 ;;
  esac
done

if ((build)); then imud_release_build "$build_dir" daemon/imud daemon/imud_mqtt_probe daemon/imud_probe; fi
imud="$build_dir/daemon/imud"
probe="$build_dir/daemon/imud_mqtt_probe"
tcp_probe="$build_dir/daemon/imud_probe"
work=$(mktemp -d /tmp/imud_mqtt_bench.XXXXXX)
pids=()
cleanup() {
  for pid in "${pids[@]}"; do kill "$pid" 2>/dev/null || true; wait "$pid" 2>/dev/null || true; done
  rm -rf "$work"
}
trap cleanup EXIT

port=$(python3 -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1",0)); print(s.getsockname()[1])')
printf 'listener %s 127.0.0.1\nallow_anonymous true\npersistence false\nset_tcp_nodelay true\n' "$port" > "$work/mosquitto.conf"
mosquitto -c "$work/mosquitto.conf" 2> "$work/mosquitto.log" &
pids+=($!)
for _ in $(seq 100); do (exec 3<>"/dev/tcp/127.0.0.1/$port") 2>/dev/null && break; sleep 0.05; done

{
  echo 'listen = "127.0.0.1:0"'
  echo '[mqtt]'
  echo "broker = \"mqtt://127.0.0.1:$port/bench\""
  echo 'hostname = "bench"'
  echo 'timing = true'
  echo "qos = $qos"
  for i in $(seq "$devices"); do
    printf '[[device]]\nuri = "sim:turntable?rate=%s&seed=%s"\nname = "dev%02d"\n' "$rate" "$i" "$i"
  done
} > "$work/imud.toml"
"$imud" --config "$work/imud.toml" 2> "$work/imud.log" &
imud_pid=$!
pids+=("$imud_pid")

clk_tck=$(getconf CLK_TCK)
cpu_ticks() { awk '{print $14 + $15}' "/proc/$1/stat"; }
echo "imud: $devices devices x $rate Hz (offered $((devices * rate)) ATT/s), QoS $qos, broker 127.0.0.1:$port"
echo "load average: $(cut -d' ' -f1-3 /proc/loadavg)"
sleep 1
tcp_port=$(sed -n 's/.*listening on .*:\([0-9][0-9]*\)$/\1/p' "$work/imud.log" | head -1)
ticks0=$(cpu_ticks "$imud_pid")
if [[ -x $tcp_probe && -n $tcp_port ]]; then
  (sleep 1; echo "TCP, one client: $("$tcp_probe" "$tcp_port" 1 "$seconds")") &
  pids+=($!)
fi
echo "MQTT: $("$probe" "$port" 'bench/bench/+/att' "$seconds" 1 | paste -sd ' ')"
wait "${pids[-1]}" 2>/dev/null || true
ticks1=$(cpu_ticks "$imud_pid")
awk -v t="$((ticks1 - ticks0))" -v hz="$clk_tck" -v s="$((seconds + 1))" \
  'BEGIN { printf "imud CPU: %.0f %% of one core\n", 100 * t / hz / s }'
kill -TERM "$imud_pid"
wait "$imud_pid" || true
pids=("${pids[0]}")
grep -E '\[mqtt\].*(published|dropped)' "$work/imud.log" | tail -2 || true
