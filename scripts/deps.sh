# Sourced by scripts/run and scripts/test: installs the Debian packages imud builds with, once.
# Everything comes from Debian's archive; the build never downloads anything.

IMUD_DEB_PACKAGES=(
  build-essential cmake ninja-build pkg-config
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
)

imud_install_deps() {
  local missing=()
  local pkg
  for pkg in "${IMUD_DEB_PACKAGES[@]}"; do
    dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null | grep -q "install ok installed" || missing+=("$pkg")
  done
  ((${#missing[@]} == 0)) && return 0
  echo "imud: installing Debian packages: ${missing[*]}"
  local sudo=()
  [[ $(id -u) -ne 0 ]] && sudo=(sudo)
  "${sudo[@]}" apt-get update -qq
  DEBIAN_FRONTEND=noninteractive "${sudo[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
}

# Number of parallel build jobs: all cores, but leave memory headroom for Eigen-heavy files.
imud_jobs() { nproc 2>/dev/null || echo 2; }
