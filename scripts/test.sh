#!/usr/bin/env bash
# Installs, builds and runs every test (ctest). Tests on ../shared/data skip when it is absent.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
ctest --test-dir build --output-on-failure --parallel "$(nproc)"
