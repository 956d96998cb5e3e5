# Sourced by scripts/test and scripts/demo: installs the Debian packages jamscope
# builds with (and the Python packages the example notebook runs on), only those
# that are missing, without prompts.
JAMSCOPE_PACKAGES=(
  build-essential cmake pkg-config time
  libeigen3-dev libhdf5-dev zlib1g-dev libtomlplusplus-dev libcli11-dev nlohmann-json3-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libopencv-dev libcgal-dev libboost-dev libplplot-dev plplot-driver-cairo fonts-dejavu-core
  lammps openmpi-bin
  libjs-vega chromium-headless-shell python3-mdanalysis
  python3-h5py python3-matplotlib python3-nbformat jupyter-nbconvert python3-ipykernel
)

jamscope_install_deps() {
  local missing=()
  for p in "${JAMSCOPE_PACKAGES[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  if [ ${#missing[@]} -eq 0 ]; then return 0; fi
  echo "jamscope: installing missing Debian packages: ${missing[*]}"
  local sudo=""
  if [ "$(id -u)" -ne 0 ]; then sudo="sudo"; fi
  export DEBIAN_FRONTEND=noninteractive
  $sudo apt-get update -qq
  $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
}

jamscope_build() {
  local build_dir="$1"
  cmake -S . -B "$build_dir" -DCMAKE_BUILD_TYPE=Release >/dev/null
  cmake --build "$build_dir" -j "$(nproc)"
}

# The sanitizer and fuzz build (CI's second stage, scripts/test-sanitize --subset; scripts/fuzz): clang 14 with
# libFuzzer and the sanitizer runtimes, and LLVM's OpenMP for clang.
JAMSCOPE_SANITIZER_PACKAGES=(clang libclang-rt-14-dev libomp-dev)

jamscope_install_sanitizer_deps() {
  local saved=("${JAMSCOPE_PACKAGES[@]}")
  JAMSCOPE_PACKAGES=("${JAMSCOPE_SANITIZER_PACKAGES[@]}")
  jamscope_install_deps
  JAMSCOPE_PACKAGES=("${saved[@]}")
}

# A clang build with ASan + UBSan + libFuzzer coverage in DIR; extra arguments go to cmake
# (e.g. -DJAMSCOPE_TESTS=...). Warnings are not errors there: -Werror is the g++ build's job.
# Line tables only: enough for the sanitizers' stack traces, and ~20 % less compile time than -g.
jamscope_configure_clang_sanitize() {
  local build_dir="$1"; shift
  cmake -S . -B "$build_dir" -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
    -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O2 -gline-tables-only -DNDEBUG" \
    -DJAMSCOPE_FUZZ=ON -DJAMSCOPE_WERROR=OFF "$@" >/dev/null
}
