# Sourced by scripts/run and scripts/test: installs the Debian packages imud builds with, once, and
# the live display's front-end libraries from the npm registry (package-lock.json pins them).
# Everything else comes from Debian's archive; the build itself never downloads anything.

IMUD_DEB_PACKAGES=(
  build-essential cmake ninja-build pkg-config
  clang-14 libclang-rt-14-dev  # the sanitizer pass and the libFuzzer harnesses (scripts/test, scripts/fuzz)
  libeigen3-dev        # linear algebra, quaternions
  libspdlog-dev        # logging with named loggers
  libcli11-dev         # command-line parsing
  libtomlplusplus-dev  # TOML scenario and config files
  nlohmann-json3-dev   # JSON for the client protocol
  libasio-dev          # event loop and sockets (standalone Asio)
  libserialport-dev    # serial ports
  libhidapi-dev        # USB HID devices
  libgtest-dev libgmock-dev  # tests
  libbenchmark-dev     # benchmarks
  tmux                 # end-to-end test of imuctl watch's screen
  libboost-dev         # Boost.Beast: the live display's HTTP and WebSocket server
  chromium             # headless browser for the live display's end-to-end test
  systemd              # systemd-analyze: the service unit's check (tests/packaging)
  libmosquitto-dev     # MQTT client library: publishing to a broker (--mqtt)
  mosquitto            # MQTT broker the MQTT tests start on a loopback port of their own
  openssl              # the MQTT TLS test makes its certificates
)

imud_install_deps() {
  local missing=()
  local pkg
  for pkg in "${IMUD_DEB_PACKAGES[@]}"; do
    dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null | grep -q "install ok installed" || missing+=("$pkg")
  done
  # Node.js and npm install the page's libraries and run the browser test; a machine that has them
  # from elsewhere (NodeSource) keeps its own.
  command -v node > /dev/null && command -v npm > /dev/null || missing+=(nodejs npm)
  if ((${#missing[@]} > 0)); then
    echo "imud: installing Debian packages: ${missing[*]}"
    local sudo=()
    [[ $(id -u) -ne 0 ]] && sudo=(sudo)
    "${sudo[@]}" apt-get update -qq
    DEBIAN_FRONTEND=noninteractive "${sudo[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
  fi
  imud_install_web_deps
}

# three.js, uPlot (served to the page) and playwright-core (drives Chromium in the test), at the
# versions package-lock.json pins; again only when the lock file changed since the last install.
imud_install_web_deps() {
  local root
  root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
  local stamp="$root/node_modules/.package-lock.json"
  [[ -f "$stamp" && ! "$root/package-lock.json" -nt "$stamp" ]] && return 0
  echo "imud: installing the live display's npm packages (npm ci)"
  (cd "$root" && npm ci --no-audit --no-fund --loglevel=error)
}

# Number of parallel build jobs: all cores, but leave memory headroom for Eigen-heavy files.
imud_jobs() { nproc 2>/dev/null || echo 2; }
