# Sourced (from the repository root) by the scripts that drive the mirage CLI: sets MIRAGE to
# the binary. MIRAGE_BIN=path/to/mirage uses one already built (a ci or release build);
# otherwise this installs what is missing and builds the release preset's.
if [ -n "${MIRAGE_BIN:-}" ]; then
  MIRAGE="$(realpath "$MIRAGE_BIN")"
else
  scripts/install_deps.sh
  cmake --preset release >/dev/null
  cmake --build --preset release --target mirage
  MIRAGE="$PWD/build/release/client/mirage"
fi
