#!/usr/bin/env bash
# Graphviz's `dot` renders tree pictures (motiontree render / make demo). It is a Debian
# package, not a PyPI one; install it when we are root and apt is there, else say so.
set -u
command -v dot >/dev/null 2>&1 && exit 0
if [ "$(id -u)" = "0" ] && command -v apt-get >/dev/null 2>&1; then
  (apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq graphviz) >/dev/null 2>&1
fi
command -v dot >/dev/null 2>&1
