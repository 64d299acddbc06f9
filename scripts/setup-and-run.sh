#!/usr/bin/env bash
# Fresh machine to the main job: installs the Debian packages, builds, and runs the default job.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/build.sh
./build/oilc simulate --set disturbance.force_lateral=30
