#!/usr/bin/env bash
# Runs the page test of `beliefnav serve` in real headless Chromium (tests/it/serve_browser.rs),
# installing Chromium and chromedriver from Debian's packages first when they are missing.
# Screenshots are kept in target/tmp/browser/.
set -euo pipefail
cd "$(dirname "$0")/.."
if ! command -v chromium >/dev/null || ! command -v chromedriver >/dev/null; then
  echo "installing chromium and chromium-driver (Debian packages)"
  apt-get update
  DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends chromium chromium-driver fonts-dejavu-core
fi
nice -n 10 cargo test -p beliefnav --test it serve_browser:: -- --nocapture
ls -l target/tmp/browser/*.png
