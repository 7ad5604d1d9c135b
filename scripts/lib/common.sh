# Shared by scripts/test, scripts/demo and scripts/bench: install what is
# missing (one apt-get update, then only the missing packages; silent when
# nothing is), then configure and build into build/.

project=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
build_dir=${BUILD_DIR:-$project/build}

# Build and run-time needs, including the vcan VM harness (qemu, busybox,
# can-utils, cpio), the tools the tests drive (iproute2, systemd-analyze, and
# util-linux's setpriv and prlimit), `file`, which CPack's shlibdeps step
# runs on every binary of the package, and help2man for the man pages.
brake_packages=(
  build-essential cmake pkg-config git file help2man
  libboost-dev libspdlog-dev libfmt-dev libgtest-dev libgmock-dev
  libsystemd-dev libtomlplusplus-dev libcli11-dev nlohmann-json3-dev libeigen3-dev libssl-dev
  qemu-system-x86 busybox-static can-utils cpio iproute2 systemd util-linux
)
# The sanitizer and fuzzing build (scripts/test, scripts/fuzz).
sanitize_packages=(clang libclang-rt-14-dev)
# Only the tests: Debian's package checker, groff to render the man pages,
# gdb, which makes socket calls inside the running daemon to see its sandbox,
# and python-can, an independent reader of the event recordings.
test_packages=(lintian groff-base gdb python3-can)
sanitize_dir=${SANITIZE_BUILD_DIR:-$project/build-sanitize}
tsan_dir=${TSAN_BUILD_DIR:-$project/build-tsan}

install_missing() {
  local missing=() p
  for p in "$@"; do
    dpkg-query -W -f='${Status}\n' "$p" 2>/dev/null | grep -q '^install ok installed$' || missing+=("$p")
  done
  [ ${#missing[@]} -eq 0 ] && return 0
  [ "$(id -u)" = 0 ] || { echo "missing packages: ${missing[*]} (run as root to install them)" >&2; return 1; }
  echo "installing: ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
}

build_project() {
  cmake -S "$project" -B "$build_dir" -DCMAKE_BUILD_TYPE=RelWithDebInfo "$@" >/dev/null
  cmake --build "$build_dir" -j "$(nproc)"
}

# apt-cache (used by the VM harness to find Debian's kernel) needs package lists.
ensure_apt_lists() {
  [ -n "$(ls -A /var/lib/apt/lists 2>/dev/null | grep -v -e lock -e partial)" ] || apt-get update -qq
}

# clang with AddressSanitizer + UndefinedBehaviorSanitizer (any finding is
# fatal) and libFuzzer coverage, for the unit and scenario tests and the fuzz
# targets. Only what those need is built.
build_sanitize() {
  local flags="-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer -fsanitize=fuzzer-no-link"
  CC=clang CXX=clang++ cmake -S "$project" -B "$sanitize_dir" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DBRAKE_FUZZ=ON \
    -DCMAKE_CXX_FLAGS="$flags" -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined" >/dev/null
  cmake --build "$sanitize_dir" -j "$(nproc)" --target unit_tests scenario_tests \
    brakectl frame_fuzz candump_fuzz config_fuzz scenario_fuzz uds_fuzz
}

# clang with ThreadSanitizer for the one multi-threaded code, brake-sim
# --all's matrix: only the scenario tests are built.
build_thread_sanitize() {
  CC=clang CXX=clang++ cmake -S "$project" -B "$tsan_dir" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DBRAKE_LTO=OFF \
    -DCMAKE_CXX_FLAGS="-fsanitize=thread" -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=thread" >/dev/null
  cmake --build "$tsan_dir" -j "$(nproc)" --target scenario_tests
}
