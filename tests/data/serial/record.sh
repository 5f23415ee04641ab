#!/usr/bin/env bash
# Records the captures in this folder: for each protocol, the simulator speaks it on a pty
# (imuctl sim --pty) and imud reads it from there as from a USB serial device, recording
# (--record) the raw bytes it read with their receive times (raw.bin) and the samples it decoded
# (imu.csv, the golden output). The header of each raw.bin names the device URI it was read with.
#   tests/data/serial/record.sh BUILD_DIR     (a build with imud and imuctl)
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
build=${1:?usage: record.sh BUILD_DIR}
work=$(mktemp -d /tmp/imud_capture.XXXXXX)
trap 'kill $(jobs -p) 2>/dev/null || true; rm -rf "$work"' EXIT
for protocol in witmotion mavlink ximu3 ximu3-binary; do
  decoder=${protocol%-binary}  # the ximu3 decoder reads both of its encodings
  "$build/daemon/imuctl" sim turntable --pty "$protocol" --link "$work/tty-$protocol" --seed 7 >/dev/null &
  sim=$!
  while [[ ! -L $work/tty-$protocol ]]; do sleep 0.05; done
  "$build/daemon/imud" --device "serial:$work/tty-$protocol?baud=921600&protocol=$decoder" \
    --listen 127.0.0.1:0 --record "$work/rec-$protocol" --log-level warn &
  imud=$!
  sleep 2
  kill -TERM $imud; wait $imud || true
  kill -TERM $sim; wait $sim || true
  mkdir -p "$here/$protocol"
  device_dir=$(ls -d "$work/rec-$protocol"/*/)
  cp "$device_dir/raw.bin" "$device_dir/imu.csv" "$here/$protocol/"
  echo "$protocol: $(grep -vc '^#' "$here/$protocol/imu.csv") samples, $(stat -c %s "$here/$protocol/raw.bin") bytes"
done
