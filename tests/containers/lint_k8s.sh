#!/usr/bin/env bash
# Lints the deployment files offline:
#   yamllint (Debian)         docker/compose.yaml and deploy/k8s/**.yaml (tests/containers/yamllint.yaml)
#   kubernetes-models (npm)   every Kubernetes object against the API's schemas
#   kubernetes-types + tsc    every object as a typed literal: unknown fields are errors
#   kubectl kustomize         deploy/k8s/kustomization.yaml builds (when kubectl is installed)
# Installs what is missing: yamllint by apt-get, the npm packages (pinned) into a cache folder
# ($MIRAGE_CONTAINERS_CACHE/k8s-lint, default /var/cache/mirage-containers/k8s-lint).
# Prints "lint_k8s: N passed, N failed" and exits non-zero on any failure.
set -euo pipefail
cd "$(dirname "$0")/../.."
CACHE="${MIRAGE_CONTAINERS_CACHE:-/var/cache/mirage-containers}/k8s-lint"
NPM_PACKAGES=(kubernetes-models@5.1.0 kubernetes-types@1.30.0 js-yaml@4.3.3 typescript@5.9.3)
MANIFESTS=(deploy/k8s/configmap.yaml deploy/k8s/deployment.yaml deploy/k8s/service.yaml
           deploy/k8s/hpa.yaml deploy/k8s/pdb.yaml deploy/k8s/examples/bridge-sim-job.yaml)
passed=0
failed=0
check() {  # NAME COMMAND...: runs one check, counts it
  local name="$1"; shift
  if "$@"; then echo "lint_k8s: ok   $name"; passed=$((passed + 1))
  else echo "lint_k8s: FAIL $name" >&2; failed=$((failed + 1)); fi
}

if ! command -v yamllint >/dev/null; then
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends yamllint >/dev/null ||
    { apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq yamllint >/dev/null; }
fi
check "yamllint $(yamllint --version | awk '{print $2}')" \
  yamllint --strict -c tests/containers/yamllint.yaml docker/compose.yaml deploy/k8s

if ! command -v node >/dev/null || ! command -v npm >/dev/null; then
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends nodejs npm >/dev/null
fi
want="${NPM_PACKAGES[*]}"
if [ "$(cat "$CACHE/.packages" 2>/dev/null)" != "$want" ]; then
  mkdir -p "$CACHE"
  [ -f "$CACHE/package.json" ] || echo '{"private": true}' >"$CACHE/package.json"
  (cd "$CACHE" && npm install --no-audit --no-fund --loglevel=error "${NPM_PACKAGES[@]}" >/dev/null)
  echo "$want" >"$CACHE/.packages"
fi
# The checker runs inside the cache folder so that its imports resolve to those packages.
WORK="$(mktemp -d "$CACHE/run.XXXXXX")"
trap 'rm -rf "$WORK"' EXIT
cp tests/containers/lint_k8s.mjs "$CACHE/lint_k8s.mjs"
check "kubernetes-models 5.1.0 schemas" node "$CACHE/lint_k8s.mjs" "$WORK" "${MANIFESTS[@]}"
check "kubernetes-types 1.30.0 via tsc $("$CACHE/node_modules/.bin/tsc" --version | awk '{print $2}')" \
  "$CACHE/node_modules/.bin/tsc" -p "$WORK"

if command -v kubectl >/dev/null; then
  check "kubectl kustomize deploy/k8s" sh -c 'kubectl kustomize deploy/k8s >/dev/null'
else
  echo "lint_k8s: skip kubectl kustomize (no kubectl)"
fi
echo "lint_k8s: $passed passed, $failed failed"
[ "$failed" -eq 0 ]
