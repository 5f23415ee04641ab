# Sourced by the bench scripts. imud_port LOG [TRIES]: waits for imud's "listening on HOST:PORT"
# line in LOG (every 50 ms, 30 s by default) and prints the port; fails with the log if none.
imud_port() {
  local log=$1 tries=${2:-600} port=""
  for _ in $(seq "$tries"); do
    port=$(sed -n 's/.*listening on .*:\([0-9][0-9]*\)$/\1/p' "$log" | head -1)
    [[ -n $port ]] && { echo "$port"; return 0; }
    sleep 0.05
  done
  echo "imud did not start listening:" >&2
  cat "$log" >&2
  return 1
}
