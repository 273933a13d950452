#!/usr/bin/env bash
# Install GSL's development files (Debian: libgsl-dev) and pkg-config if they are missing.
set -euo pipefail
if pkg-config --exists gsl 2>/dev/null; then exit 0; fi
if command -v apt-get >/dev/null 2>&1; then
    if [ "$(id -u)" = 0 ]; then SUDO=""; else SUDO="sudo"; fi
    export DEBIAN_FRONTEND=noninteractive
    $SUDO apt-get update -qq
    $SUDO apt-get install -y -qq libgsl-dev pkg-config >/dev/null
else
    echo "error: GSL not found; install it (Debian/Ubuntu: libgsl-dev, Fedora: gsl-devel, macOS: brew install gsl)" >&2
    exit 1
fi
