# Sourced by the scripts: installs the Debian packages imud needs, once, and the live display's
# front-end libraries from the npm registry (package-lock.json pins them). Two lists:
#   imud_install_deps       what building and running imud needs (scripts/run, scripts/broad-table)
#   imud_install_test_deps  that and what the test suite, the sanitizer pass and the fuzzers need
#                           (scripts/test, scripts/fuzz)
# Everything else comes from Debian's archive; the build itself never downloads anything.

IMUD_RUN_PACKAGES=(
  build-essential cmake ninja-build pkg-config  # the build
  libeigen3-dev        # linear algebra, quaternions
  libspdlog-dev        # logging with named loggers
  libcli11-dev         # command-line parsing
  libtomlplusplus-dev  # TOML scenario and config files
  nlohmann-json3-dev   # JSON for the client protocol
  libserialport-dev    # serial ports
  libhidapi-dev        # USB HID devices
  libboost-dev         # Boost.Asio (event loops, sockets) and Boost.Beast (the live display's HTTP and WebSocket server)
  libmosquitto-dev     # MQTT client library: publishing to a broker (--mqtt)
)

IMUD_TEST_PACKAGES=(
  clang-14 libclang-rt-14-dev  # the sanitizer pass and the libFuzzer harnesses (scripts/test, scripts/fuzz)
  libgtest-dev libgmock-dev    # the test suites
  libbenchmark-dev     # benchmarks (bench/, built by the test pass)
  tmux                 # end-to-end test of imuctl watch's screen
  chromium             # headless browser for the live display's end-to-end test
  systemd              # systemd-analyze: the service unit's check (tests/packaging)
  mosquitto            # MQTT broker the MQTT tests start on a loopback port of their own
  openssl              # the MQTT TLS test makes its certificates
  man-db groff-base    # man -l: the man pages' check (tests/man)
  pybind11-dev python3-dev python3-numpy  # the Python package imud (python/, IMUD_PYTHON)
  python3-pytest python3-scipy            # its tests (scipy's Rotation checks the rotation library)
)

# imud_install_packages PKG...: apt-get installs those of them that are missing.
imud_install_packages() {
  local missing=()
  local pkg
  for pkg in "$@"; do
    dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null | grep -q "install ok installed" || missing+=("$pkg")
  done
  # Node.js and npm install the page's libraries (and run the browser test); a machine that has
  # them from elsewhere (NodeSource) keeps its own.
  command -v node > /dev/null && command -v npm > /dev/null || missing+=(nodejs npm)
  if ((${#missing[@]} > 0)); then
    echo "imud: installing Debian packages: ${missing[*]}"
    local sudo=()
    [[ $(id -u) -ne 0 ]] && sudo=(sudo)
    "${sudo[@]}" apt-get update -qq
    DEBIAN_FRONTEND=noninteractive "${sudo[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
  fi
}

imud_install_deps() {
  imud_install_packages "${IMUD_RUN_PACKAGES[@]}"
  imud_install_web_deps run
}

imud_install_test_deps() {
  imud_install_packages "${IMUD_RUN_PACKAGES[@]}" "${IMUD_TEST_PACKAGES[@]}"
  imud_install_web_deps test
}

# three.js and uPlot (served to the page), and for the tests playwright-core (drives Chromium), at
# the versions package-lock.json pins; again only when the lock file changed since the last install
# (or, for the tests, when the test tool is not there yet).
imud_install_web_deps() {
  local root
  root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
  local stamp="$root/node_modules/.package-lock.json"
  local omit=(--omit=dev)
  [[ $1 == test ]] && omit=()
  if [[ -f "$stamp" && ! "$root/package-lock.json" -nt "$stamp" ]]; then
    [[ $1 == run || -d "$root/node_modules/playwright-core" ]] && return 0
  fi
  echo "imud: installing the live display's npm packages (npm ci${omit:+ ${omit[*]}})"
  (cd "$root" && npm ci "${omit[@]}" --no-audit --no-fund --loglevel=error)
}

# Number of parallel build jobs: all cores, but leave memory headroom for Eigen-heavy files.
imud_jobs() { nproc 2>/dev/null || echo 2; }
