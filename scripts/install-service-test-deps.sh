#!/usr/bin/env bash
# The system tools the service tests use (tests/test_service_*.py): Debian's MQTT broker,
# openssl (the TLS test makes its certificate with it)
# and the browser with its WebDriver for the dashboard test. The README's test command
# calls this; in CI (CI=true) a test whose tool is missing fails instead of skipping.
set -euo pipefail
if command -v mosquitto >/dev/null && command -v openssl >/dev/null && command -v chromium >/dev/null && command -v chromedriver >/dev/null; then
  echo "install-service-test-deps: mosquitto, openssl, chromium and chromedriver are installed"
  exit 0
fi
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
$SUDO apt-get update
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y mosquitto openssl chromium chromium-driver
