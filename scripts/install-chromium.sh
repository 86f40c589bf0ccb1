#!/usr/bin/env bash
# Debian's chromium and chromium-driver drive the monitor's page in a real headless browser
# (tests/monitor/test_browser.py). They are Debian packages, not PyPI ones; install them when
# we are root and apt is there, else say so (the browser test then skips, saying why).
set -u
have() { command -v chromium >/dev/null 2>&1 && command -v chromedriver >/dev/null 2>&1; }
have && exit 0
if [ "$(id -u)" = "0" ] && command -v apt-get >/dev/null 2>&1; then
  (apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq chromium chromium-driver) >/dev/null 2>&1
fi
have
