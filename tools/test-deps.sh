#!/usr/bin/env bash
# What the whole test suite needs beyond Rust, installed only when missing (the first part of
# the README's test command, and of CI's).
set -euo pipefail
cd "$(dirname "$0")/.."
# What the test command needs from Debian, installed only when missing (one apt-get run):
# headless Chromium, which report/tests/chromium.rs renders every report figure in (about 130
# packages, a minute or two), and a real single-node Slurm with munge, which
# tests/tests/slurm_cluster.rs starts and stops itself on loopback (docs/CLUSTER.md).
have_sbin() { command -v "$1" >/dev/null || [ -x "/usr/sbin/$1" ]; }
debs=()
command -v chromium >/dev/null || debs+=(chromium)
{ have_sbin slurmctld && have_sbin munged; } || debs+=(slurm-wlm munge)
if [ "${#debs[@]}" -gt 0 ]; then
  command -v apt-get >/dev/null || { echo "CI: the tests need ${debs[*]}, and there is no apt-get to install them" >&2; exit 1; }
  sudo=""; [ "$(id -u)" -eq 0 ] || sudo=sudo
  { $sudo apt-get update -q && DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -q "${debs[@]}"; } >/dev/null \
    || { echo "CI: apt-get install -y ${debs[*]} failed" >&2; exit 1; }
fi
# The published Kubernetes schemas with their validator, for tests/tests/kubernetes_job.rs
# (the PyPI package kubernetes-validate, pinned; the venv is reused between runs).
K8S_VALIDATE_VERSION=1.37.0
k8s_venv=target/k8s-venv
if [ "$("$k8s_venv/bin/kubernetes-validate" --version 2>/dev/null)" != "$K8S_VALIDATE_VERSION" ]; then
  python3 -m venv "$k8s_venv" || { echo "CI: cannot create a Python venv in $k8s_venv" >&2; exit 1; }
  "$k8s_venv/bin/pip" install --quiet --disable-pip-version-check "kubernetes-validate==$K8S_VALIDATE_VERSION" \
    || { echo "CI: pip install kubernetes-validate==$K8S_VALIDATE_VERSION failed" >&2; exit 1; }
fi
