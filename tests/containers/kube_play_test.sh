#!/usr/bin/env bash
# The Kubernetes manifests run, not only lint: deploy/k8s and deploy/k8s/examples/bridge-sim-job.yaml
# started with `podman kube play` (podman 4.3.1 here) on one host, then torn down.
#  1. renders deploy/k8s (`kubectl kustomize`; without kubectl, the files kustomization.yaml
#     lists, which is all it does) and the example Job, with the images under test;
#  2. plays the ConfigMap and the Deployment: one pod per replica, on a podman network where
#     every Service selecting the pods is a network alias of each pod (the mapping below);
#  3. checks what the Deployment declares: the replicas, the user, the read-only root, the
#     dropped capabilities, no-new-privileges, seccomp, the CPU and memory limits and the
#     memory request as podman applied them, the ConfigMap's file at /etc/mirage, and the
#     probes, run by this script as the kubelet would (below): startup within its budget, then
#     readiness and liveness on every pod, and /healthz and the scrape annotations' /metrics
#     from the host;
#  4. plays the example Job's pod template as a Pod: the bridge drives the simulated robot
#     through BARN world 1 against dns:///mirage-server-headless:50051 and must reach the goal
#     (exit 0), with every replica answering Plan requests (round robin over the DNS answer);
#  5. tears everything down (`podman kube down`, the ConfigMap's volume, the network), also on
#     failure (EXIT trap), and checks that nothing is left.
# Ends with "kube_play_test: N passed, N failed"; exits non-zero on any failure. Logs, the
# rendered YAML and every pod's log go to out/containers/kube/. Idempotent: what an earlier run
# left (its pods, the ConfigMap's volume, the network) is removed first. 26-44 s here.
#
# What podman 4.3.1's kube play does with each kind and field of the manifests (checked here):
#   ConfigMap      not an object of its own: a configMap volume becomes a named volume of that
#                  name holding the keys as files (it outlives `kube down`: the test removes it).
#   Deployment     `replicas` pods named DEPLOYMENT-pod-0..N-1 (hostname = pod name), each with an
#                  infra container and the container DEPLOYMENT-pod-I-CONTAINER; restartPolicy
#                  Always. No ReplicaSet, no rolling update, no self-healing beyond restarts.
#   Service, HorizontalPodAutoscaler, PodDisruptionBudget
#                  skipped ("Kube kind ... not supported", at log level info). Stand-in for the
#                  Services: network aliases (below). HPA and PDB cannot run on one host
#                  without a control plane; the test does not stand in for them (lint_k8s.sh
#                  checks them).
#   Job            skipped as well: the test plays its pod template as a Pod named after the
#                  Job (restartPolicy Never, so it runs once: backoffLimit 0). The exit code is
#                  the container's; ttlSecondsAfterFinished has no equivalent (the test removes it).
#   probes         only livenessProbe exists in 4.3.1, and only exec, httpGet (as `curl` in the
#                  container) and tcpSocket (as `nc`) handlers, turned into a podman
#                  healthcheck. `grpc:` probes (ours) are dropped: 4.3.1's API types have no
#                  gRPC action. startupProbe and readinessProbe are ignored. Stand-in: this
#                  script runs each declared gRPC probe with the CLI in the server image
#                  (`mirage health -s POD_IP:PORT [-p SERVICE]`, the same grpc.health.v1 Check
#                  the kubelet sends, to the pod's IP as the kubelet does), startup until it
#                  answers within periodSeconds x failureThreshold, then readiness and liveness.
#   ports          a containerPort without hostPort is published on the host's 0.0.0.0 at the
#                  same number, so the second replica fails ("address already in use"), and
#                  Kubernetes never does that. The test removes `ports` from the played copy:
#                  the pods are reached by their IPs on the network, as in a cluster.
#   resources      limits.cpu -> CPU quota, limits.memory -> memory limit, requests.memory ->
#                  memory reservation; requests.cpu is not applied. Checked.
#   securityContext  runAsUser/runAsGroup, readOnlyRootFilesystem, capabilities.drop ALL,
#                  allowPrivilegeEscalation false (no-new-privileges) are applied. Checked.
#                  runAsNonRoot and seccompProfile RuntimeDefault are not read; podman's default
#                  seccomp profile is in force anyway (checked: Seccomp mode 2).
#   workingDir     kube play sets the image's WORKDIR explicitly and refuses to start when it
#                  is not in the image (the server image's WORKDIR /nonexistent), where
#                  `podman run` and Kubernetes runtimes create it. The played copy sets
#                  workingDir: / for a container whose image lacks its WORKDIR (logged).
#   lifecycle.preStop, terminationGracePeriodSeconds, topologySpreadConstraints,
#   automountServiceAccountToken, imagePullPolicy's registry side
#                  not applied (the stop timeout stays podman's 10 s, which still covers the
#                  server's 5 s drain on `kube down`).
# Services as DNS names: every pod joins the network (default mirage-kube, aardvark-dns) with
# one alias per Service whose selector matches its labels (mirage-server-headless,
# mirage-server); aardvark answers a name shared by several containers with all their
# addresses, which is what the headless Service's DNS does: dns:///mirage-server-headless:50051
# resolves to the three pods, and the bridge's round_robin channel spreads over them. The
# ClusterIP Service gets the same DNS answer here, not one virtual IP (there is no kube-proxy).
# Pod names resolve too (mirage-server-pod-0, ...).
#
# Usage: tests/containers/kube_play_test.sh [--keep] [SERVER_IMAGE [BRIDGE_BARN_IMAGE]]
#   SERVER_IMAGE       the server image (default $MIRAGE_SERVER_IMAGE, else the tag that
#                      containers_test.sh builds: localhost/mirage-server:latest)
#   BRIDGE_BARN_IMAGE  the bridge with the BARN worlds baked in (docker/bridge-barn.Dockerfile;
#                      default $MIRAGE_BRIDGE_BARN_IMAGE, else localhost/mirage-bridge-barn:latest)
#   --keep             leave the pods running (it prints how to remove them; the next run does)
# Environment: MIRAGE_KUBE_NETWORK (default mirage-kube), MIRAGE_KUBECTL (default kubectl; empty:
# play the files kustomization.yaml lists, as without kubectl), CONTAINERS_CONF (default
# tests/containers/containers.conf, as containers_test.sh). Needs root (rootful podman, like
# containers_test.sh: the host reaches the pods' IPs), podman, python3 with PyYAML, curl.
set -euo pipefail
cd "$(dirname "$0")/../.."
ROOT="$PWD"

KEEP=0
POS=()
while [ $# -gt 0 ]; do
  case "$1" in
    --keep) KEEP=1 ;;
    -h|--help) awk 'NR > 1 && /^#/ { sub(/^# ?/, ""); print; next } NR > 1 { exit }' "$0"; exit 0 ;;
    -*) echo "kube_play_test: unknown option '$1'" >&2; exit 2 ;;
    *) POS+=("$1") ;;
  esac
  shift
done
[ ${#POS[@]} -le 2 ] || { echo "kube_play_test: at most two images" >&2; exit 2; }
SERVER_IMAGE="${POS[0]:-${MIRAGE_SERVER_IMAGE:-localhost/mirage-server:latest}}"
BARN_IMAGE="${POS[1]:-${MIRAGE_BRIDGE_BARN_IMAGE:-localhost/mirage-bridge-barn:latest}}"
NET="${MIRAGE_KUBE_NETWORK:-mirage-kube}"
OUT="$ROOT/out/containers/kube"
export CONTAINERS_CONF="${CONTAINERS_CONF:-$ROOT/tests/containers/containers.conf}"

passed=0
failed=0
T0=$(date +%s)
ok() { echo "kube_play_test: ok   $*"; passed=$((passed + 1)); }
fail() { echo "kube_play_test: FAIL $*" >&2; failed=$((failed + 1)); }
die() { fail "$*"; exit 1; }
step() { echo "== $* ($(( $(date +%s) - T0 )) s)"; }

# --- teardown (also of an earlier run's leftovers) ----------------------------------------
UP=0
PODS=()
JOB=""
teardown() {
  podman kube down "$OUT/bridge.yaml" >>"$OUT/down.log" 2>&1 || true
  podman kube down "$OUT/server.yaml" >>"$OUT/down.log" 2>&1 || true
  for p in "${PODS[@]}" "$JOB"; do
    podman pod exists "$p" 2>/dev/null && podman pod rm -f -t 10 "$p" >>"$OUT/down.log" 2>&1
  done
  [ -n "${CONFIGMAP:-}" ] && podman volume rm -f "$CONFIGMAP" >>"$OUT/down.log" 2>&1
  podman network exists "$NET" 2>/dev/null && podman network rm -f "$NET" >>"$OUT/down.log" 2>&1
  return 0
}
finish() {
  local status=$?
  set +e
  if [ "$UP" -eq 1 ]; then
    for p in "${PODS[@]}"; do podman logs "$(ctr_of "$p")" >"$OUT/$p.log" 2>&1; done
    podman container exists "$BRIDGE_CTR" && podman logs "$BRIDGE_CTR" >"$OUT/bridge.log" 2>&1
    if [ "$KEEP" -eq 0 ]; then
      step "teardown"
      teardown
      left=""
      for p in "${PODS[@]}" "$JOB"; do podman pod exists "$p" 2>/dev/null && left+=" pod $p"; done
      [ -n "${CONFIGMAP:-}" ] && podman volume exists "$CONFIGMAP" 2>/dev/null && left+=" volume $CONFIGMAP"
      podman network exists "$NET" 2>/dev/null && left+=" network $NET"
      [ -z "$left" ] && ok "torn down: podman kube down, the ConfigMap's volume, network $NET" || fail "left behind:$left"
    else
      echo "kube_play_test: --keep: the pods stay; to remove them: podman kube down $OUT/bridge.yaml; podman kube down $OUT/server.yaml; podman volume rm $CONFIGMAP; podman network rm $NET (or run this test again)"
    fi
  fi
  [ "$status" -ne 0 ] && [ "$failed" -eq 0 ] && failed=1
  echo "kube_play_test: $passed passed, $failed failed ($(( $(date +%s) - T0 )) s; logs in $OUT)"
  [ "$failed" -eq 0 ] || exit 1
  exit "$status"
}
trap finish EXIT

# --- prerequisites -------------------------------------------------------------------------
command -v podman >/dev/null || die "podman is not installed (tests/containers/containers_test.sh installs it)"
[ "$(id -u)" = 0 ] || die "run as root: rootful podman, so that the host reaches the pods' IPs"
command -v curl >/dev/null || die "curl is not installed"
python3 -c 'import yaml' 2>/dev/null || {
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq python3-yaml >/dev/null 2>&1 ||
    die "python3 with PyYAML is needed (apt-get install python3-yaml)"; }
for img in "$SERVER_IMAGE" "$BARN_IMAGE"; do
  podman image exists "$img" || die "image $img is missing: build it with tests/containers/containers_test.sh, or name the images (--help)"
done
echo "kube_play_test: $(podman --version), server $SERVER_IMAGE, bridge $BARN_IMAGE, network $NET"
mkdir -p "$OUT"
rm -f "$OUT"/*.log "$OUT"/*.yaml "$OUT"/facts.sh "$OUT"/*.textproto

# --- 1. render -----------------------------------------------------------------------------
step "render"
KUBECTL="${MIRAGE_KUBECTL-kubectl}"
if [ -n "$KUBECTL" ] && command -v "$KUBECTL" >/dev/null; then
  "$KUBECTL" kustomize deploy/k8s >"$OUT/kustomize.yaml" 2>"$OUT/kustomize.log" ||
    { cat "$OUT/kustomize.log" >&2; die "kubectl kustomize deploy/k8s"; }
  RENDER="kubectl kustomize deploy/k8s"
else
  RENDER="the files deploy/k8s/kustomization.yaml lists (no kubectl)"
  : >"$OUT/kustomize.yaml"
fi
# The image's WORKDIR, and whether the image has it (kube play does not create it).
image_workdir() {  # IMAGE -> "DIR yes|no" (empty when the image sets none)
  local wd
  wd="$(podman image inspect --format '{{.Config.WorkingDir}}' "$1")"
  [ -n "$wd" ] || return 0
  if podman run --rm --no-healthcheck --network none --workdir / --entrypoint /bin/sh "$1" \
       -c 'test -d "$1"' sh "$wd" >/dev/null 2>&1; then echo "$wd yes"; else echo "$wd no"; fi
}
SERVER_WD="$(image_workdir "$SERVER_IMAGE")"
BARN_WD="$(image_workdir "$BARN_IMAGE")"

# Writes server.yaml (the kustomization's objects, images set, with the two changes podman
# needs), bridge.yaml (the Job's pod template as a Pod) and facts.sh (what the checks expect).
python3 - "$OUT" "$SERVER_IMAGE" "$BARN_IMAGE" "$SERVER_WD" "$BARN_WD" <<'PY' || die "rendering the manifests"
import os, shlex, sys, yaml
out, server_image, barn_image, server_wd, barn_wd = sys.argv[1:6]
images = {"mirage-server": (server_image, server_wd), "mirage-bridge-barn": (barn_image, barn_wd)}

rendered = open(os.path.join(out, "kustomize.yaml")).read()
if rendered.strip():
    docs = [d for d in yaml.safe_load_all(rendered) if d]
else:
    k = yaml.safe_load(open("deploy/k8s/kustomization.yaml"))
    extra = set(k) - {"apiVersion", "kind", "resources"}
    if extra:
        sys.exit("kustomization.yaml has %s: install kubectl to render it" % sorted(extra))
    docs = [d for r in k["resources"] for d in yaml.safe_load_all(open("deploy/k8s/" + r)) if d]
job_docs = [d for d in yaml.safe_load_all(open("deploy/k8s/examples/bridge-sim-job.yaml")) if d]

facts, notes = {}, []
def fact(k, v): facts[k] = str(v)

def quantity(q, cpu):
    q = str(q)
    if cpu:
        return int(float(q[:-1]) * 1e6) if q.endswith("m") else int(float(q) * 1e9)  # nano CPUs
    units = {"Ki": 2**10, "Mi": 2**20, "Gi": 2**30, "K": 10**3, "M": 10**6, "G": 10**9}
    for u, m in units.items():
        if q.endswith(u): return int(float(q[: -len(u)]) * m)
    return int(q)

def adapt(pod_spec, who):
    for c in pod_spec["containers"]:
        name = c["image"].rsplit("/", 1)[-1].split(":")[0]
        if name not in images: sys.exit("%s: image %s is neither mirage-server nor mirage-bridge-barn" % (who, c["image"]))
        c["image"], wd = images[name]
        if "ports" in c:
            c.pop("ports")
            notes.append("%s/%s: ports removed (kube play 4.3.1 would publish each containerPort on the host)" % (who, c["name"]))
        if wd.endswith(" no") and "workingDir" not in c:
            c["workingDir"] = "/"
            notes.append("%s/%s: workingDir / (the image's WORKDIR %s is not in the image; kube play does not create it)" % (who, c["name"], wd.split()[0]))

server, skipped, aliases = [], [], []
deploy = None
for d in docs:
    kind = d["kind"]
    if kind == "ConfigMap": server.append(d)
    elif kind == "Deployment":
        if deploy is not None: sys.exit("more than one Deployment")
        deploy = d; server.append(d)
    else:
        skipped.append(kind); server.append(d)  # played as they are: podman skips them
        if kind == "Service": aliases.append(d)
if deploy is None: sys.exit("no Deployment in deploy/k8s")
tmpl = deploy["spec"]["template"]
labels = tmpl["metadata"].get("labels", {})
alias_names = [s["metadata"]["name"] for s in aliases
               if s["spec"].get("selector") and all(labels.get(k) == v for k, v in s["spec"]["selector"].items())]
spec = tmpl["spec"]
if len(spec["containers"]) != 1: sys.exit("the test expects one container in the server pod")
ctr = spec["containers"][0]
fact("DEPLOYMENT", deploy["metadata"]["name"]); fact("REPLICAS", deploy["spec"].get("replicas", 1))
fact("SERVER_CONTAINER", ctr["name"]); fact("SKIPPED_KINDS", " ".join(skipped))
fact("ALIASES", " ".join(alias_names))
for probe in ("startupProbe", "readinessProbe", "livenessProbe"):
    p = ctr.get(probe)
    if not p: continue
    if "grpc" not in p: sys.exit("%s is not a grpc probe: the stand-in runs grpc probes only" % probe)
    P = probe.upper()[:-5]
    fact(P + "_PORT", p["grpc"]["port"]); fact(P + "_SERVICE", p["grpc"].get("service", ""))
    fact(P + "_PERIOD", p.get("periodSeconds", 10)); fact(P + "_FAILURES", p.get("failureThreshold", 3))
    fact(P + "_TIMEOUT", p.get("timeoutSeconds", 1))
ports = {x["name"]: x["containerPort"] for x in ctr.get("ports", [])}
ann = tmpl["metadata"].get("annotations", {})
fact("METRICS_PORT", ann.get("prometheus.io/port", ports.get("metrics", "")))
fact("METRICS_PATH", ann.get("prometheus.io/path", "/metrics"))
res = ctr.get("resources", {})
fact("LIMIT_CPU", quantity(res.get("limits", {}).get("cpu", 0), True))
fact("LIMIT_MEMORY", quantity(res.get("limits", {}).get("memory", 0), False))
fact("REQUEST_MEMORY", quantity(res.get("requests", {}).get("memory", 0), False))
psc, csc = spec.get("securityContext", {}), ctr.get("securityContext", {})
fact("RUN_AS", "%s:%s" % (csc.get("runAsUser", psc.get("runAsUser", "")), csc.get("runAsGroup", psc.get("runAsGroup", ""))))
fact("READ_ONLY", str(bool(csc.get("readOnlyRootFilesystem"))).lower())
fact("DROP_ALL", "ALL" in csc.get("capabilities", {}).get("drop", []))
fact("NO_NEW_PRIVS", csc.get("allowPrivilegeEscalation", True) is False)
# The ConfigMap volume: its mount path and the file the server reads.
mounts = {m["name"]: m["mountPath"] for m in ctr.get("volumeMounts", [])}
cms = {d["metadata"]["name"]: d for d in docs if d["kind"] == "ConfigMap"}
for v in spec.get("volumes", []):
    if "configMap" in v and v["name"] in mounts:
        cm = cms[v["configMap"]["name"]]
        key = sorted(cm["data"])[0]
        fact("CONFIGMAP", cm["metadata"]["name"]); fact("CONFIG_FILE", mounts[v["name"]] + "/" + key)
        open(os.path.join(out, "configmap-" + key), "w").write(cm["data"][key])
        fact("CONFIG_COPY", os.path.join(out, "configmap-" + key))
adapt(spec, "Deployment/" + deploy["metadata"]["name"])

jobs = [d for d in job_docs if d["kind"] == "Job"]
if len(jobs) != 1: sys.exit("bridge-sim-job.yaml: expected one Job")
job = jobs[0]
jt = job["spec"]["template"]
pod = {"apiVersion": "v1", "kind": "Pod",
       "metadata": {"name": job["metadata"]["name"], "labels": jt["metadata"].get("labels", {})},
       "spec": jt["spec"]}
if pod["spec"].get("restartPolicy") != "Never": sys.exit("the Job's pod template should have restartPolicy Never")
adapt(pod["spec"], "Job/" + job["metadata"]["name"])
fact("JOB", job["metadata"]["name"]); fact("BRIDGE_CONTAINER", pod["spec"]["containers"][0]["name"])
args = pod["spec"]["containers"][0].get("args", [])
fact("BRIDGE_ARGS", " ".join(args))
fact("BRIDGE_SERVER", next((a.split("=", 1)[1] for a in args if a.startswith("--server=")), "?"))

head = "# Rendered by tests/containers/kube_play_test.sh for podman kube play; not for kubectl.\n"
open(os.path.join(out, "server.yaml"), "w").write(head + yaml.safe_dump_all(server, sort_keys=False))
open(os.path.join(out, "bridge.yaml"), "w").write(head + yaml.safe_dump(pod, sort_keys=False))
with open(os.path.join(out, "facts.sh"), "w") as f:
    for k, v in facts.items(): f.write("%s=%s\n" % (k, shlex.quote(v)))
    f.write("NOTES=%s\n" % shlex.quote("\n".join(notes)))
PY
# shellcheck disable=SC1091
. "$OUT/facts.sh"
ok "rendered ($RENDER): ConfigMap, Deployment $DEPLOYMENT ($REPLICAS replicas), $SKIPPED_KINDS; Job $JOB as a Pod"
[ -n "$NOTES" ] && echo "$NOTES" | sed 's/^/  changed for podman: /'
PODS=()
for i in $(seq 0 $((REPLICAS - 1))); do PODS+=("$DEPLOYMENT-pod-$i"); done
ctr_of() { echo "$1-$SERVER_CONTAINER"; }
BRIDGE_CTR="$JOB-$BRIDGE_CONTAINER"

: >"$OUT/down.log"
teardown  # an earlier run's leftovers

# --- 2. the server replicas ----------------------------------------------------------------
step "play the ConfigMap and the Deployment"
podman network create "$NET" >"$OUT/network.log" 2>&1 || { cat "$OUT/network.log" >&2; die "podman network create $NET"; }
UP=1
netopt="$NET"; sep=":"  # NET:alias=A,alias=B
for a in $ALIASES; do netopt+="${sep}alias=$a"; sep=","; done
timeout 120 podman kube play --log-level=info --network "$netopt" "$OUT/server.yaml" >"$OUT/play-server.log" 2>&1 ||
  { grep -vE 'level=(info|debug)' "$OUT/play-server.log" | tail -20 >&2; die "podman kube play server.yaml"; }
notsup="$(sed -n 's/.*Kube kind \([A-Za-z]*\) not supported.*/\1/p' "$OUT/play-server.log" | sort | tr '\n' ' ')"
want="$(echo "$SKIPPED_KINDS" | tr ' ' '\n' | sort | tr '\n' ' ')"
[ "$notsup" = "$want" ] && ok "podman skipped as unsupported: ${notsup% }" ||
  fail "podman's unsupported kinds: '$notsup', expected '$want'"
made="$(podman pod ps --filter "label=app.kubernetes.io/name=$DEPLOYMENT" --format '{{.Name}}' | sort | tr '\n' ' ')"
[ "$made" = "$(printf '%s\n' "${PODS[@]}" | sort | tr '\n' ' ')" ] &&
  ok "replicas: $REPLICAS -> pods ${made% }" || fail "pods made: '$made', expected ${PODS[*]}"

declare -A IP
for p in "${PODS[@]}"; do
  IP[$p]="$(podman inspect --format "{{(index .NetworkSettings.Networks \"$NET\").IPAddress}}" "$(ctr_of "$p")" 2>/dev/null || true)"
  [ -n "${IP[$p]}" ] || die "$p has no address on $NET"
done
echo "  pods: $(for p in "${PODS[@]}"; do printf '%s=%s ' "$p" "${IP[$p]}"; done)"

# What podman applied from resources and securityContext, per replica.
for p in "${PODS[@]}"; do
  c="$(ctr_of "$p")"
  got="$(podman inspect --format '{{.Config.User}} {{.HostConfig.ReadonlyRootfs}} {{.HostConfig.NanoCpus}} {{.HostConfig.Memory}} {{.HostConfig.MemoryReservation}} {{.HostConfig.SecurityOpt}}' "$c")"
  read -r user ro cpus mem memres secopt <<<"$got"
  procstat="$(podman exec "$c" grep -E '^(CapEff|Seccomp):' /proc/1/status | awk '{printf "%s%s ", $1, $2}')"
  bad=""
  [ "$user" = "$RUN_AS" ] || bad+=" user $user (want $RUN_AS)"
  [ "$ro" = "$READ_ONLY" ] || bad+=" read-only $ro"
  [ "$cpus" = "$LIMIT_CPU" ] || bad+=" cpus $cpus (want $LIMIT_CPU)"
  [ "$mem" = "$LIMIT_MEMORY" ] || bad+=" memory $mem (want $LIMIT_MEMORY)"
  [ "$memres" = "$REQUEST_MEMORY" ] || bad+=" memory reservation $memres (want $REQUEST_MEMORY)"
  [ "$NO_NEW_PRIVS" != True ] || [[ "$secopt" == *no-new-privileges* ]] || bad+=" no no-new-privileges ($secopt)"
  [ "$DROP_ALL" != True ] || [[ "$procstat" == *"CapEff:0000000000000000"* ]] || bad+=" capabilities ($procstat)"
  [[ "$procstat" == *"Seccomp:2"* ]] || bad+=" seccomp ($procstat)"
  [ -z "$bad" ] && ok "$p: uid:gid $user, read-only root, no capabilities, no-new-privileges, seccomp filter, $((cpus / 1000000))m CPU, $((mem >> 20)) Mi (request $((memres >> 20)) Mi)" ||
    fail "$p:$bad"
done

# --- 3. the probes (the kubelet's part: kube play 4.3.1 runs no grpc probe) ---------------
step "probes"
health() {  # POD PORT SERVICE TIMEOUT: one grpc.health.v1 Check, as a grpc probe sends it
  local args=(-s "${IP[$1]}:$2" --timeout "$4")
  [ -n "$3" ] && args+=(-p "$3")
  podman exec "$(ctr_of "$1")" mirage health "${args[@]}" 2>&1
}
budget=$(( STARTUP_PERIOD * STARTUP_FAILURES ))
for p in "${PODS[@]}"; do
  t0=$(date +%s); started=0
  for _ in $(seq "$STARTUP_FAILURES"); do
    if health "$p" "$STARTUP_PORT" "$STARTUP_SERVICE" "$STARTUP_TIMEOUT" >/dev/null; then started=1; break; fi
    podman container exists "$(ctr_of "$p")" || break
    sleep "$STARTUP_PERIOD"
  done
  [ "$started" -eq 1 ] && ok "$p startup probe (grpc :$STARTUP_PORT '${STARTUP_SERVICE}') SERVING after $(( $(date +%s) - t0 )) s (budget ${budget} s)" ||
    die "$p: startup probe failed for ${budget} s: $(podman logs --tail 5 "$(ctr_of "$p")" 2>&1)"
done
for p in "${PODS[@]}"; do
  r="$(health "$p" "$READINESS_PORT" "$READINESS_SERVICE" "$READINESS_TIMEOUT")" &&
    ok "$p readiness probe (grpc :$READINESS_PORT '$READINESS_SERVICE'): $r" || fail "$p readiness probe: $r"
  r="$(health "$p" "$LIVENESS_PORT" "$LIVENESS_SERVICE" "$LIVENESS_TIMEOUT")" &&
    ok "$p liveness probe (grpc :$LIVENESS_PORT '$LIVENESS_SERVICE'): $r" || fail "$p liveness probe: $r"
  code="$(curl -s -o /dev/null -w '%{http_code}' --max-time 2 "http://${IP[$p]}:$METRICS_PORT/healthz" || true)"
  n="$(curl -sf --max-time 2 "http://${IP[$p]}:$METRICS_PORT$METRICS_PATH" | grep -c '^mirage_' || true)"
  [ "$code" = 200 ] && [ "$n" -gt 0 ] && ok "$p from the host: /healthz 200, $METRICS_PATH $n mirage_ samples (:$METRICS_PORT, the scrape annotations)" ||
    fail "$p from the host: /healthz $code, $METRICS_PATH $n mirage_ samples"
done
# The ConfigMap as the server reads it.
c0="$(ctr_of "${PODS[0]}")"
if podman exec "$c0" cat "$CONFIG_FILE" | cmp -s - "$CONFIG_COPY"; then
  ok "ConfigMap $CONFIGMAP mounted at $CONFIG_FILE (podman volume $CONFIGMAP)"
else
  fail "$CONFIG_FILE in ${PODS[0]} differs from ConfigMap $CONFIGMAP"
fi
# The image's own config logs text; the ConfigMap's logs JSON (log { format: FORMAT_JSON }).
serving="$(podman logs "$c0" 2>&1 | grep -m1 '^{.*"msg":"serving"' || true)"
[ -n "$serving" ] && ok "the server runs the ConfigMap's config (JSON logs): ${serving:0:100}..." ||
  fail "no JSON 'serving' line in ${PODS[0]}'s log: the server did not read the ConfigMap's config"

# --- 4. Services as DNS names, then the example Job ---------------------------------------
step "the example Job (bridge) through $BRIDGE_SERVER"
want_ips="$(for p in "${PODS[@]}"; do echo "${IP[$p]}"; done | sort | tr '\n' ' ')"
for a in $ALIASES; do
  got_ips="$(podman run --rm --no-healthcheck --network "$NET" --entrypoint getent "$BARN_IMAGE" ahostsv4 "$a" |
    awk '{print $1}' | sort -u | tr '\n' ' ')"
  [ "$got_ips" = "$want_ips" ] && ok "Service $a -> network alias of every pod: DNS answers ${got_ips% }" ||
    fail "Service $a resolves to '$got_ips', want '$want_ips'"
done
plan_count() {  # POD: Plan requests answered OK, from its /metrics
  curl -sf --max-time 2 "http://${IP[$1]}:$METRICS_PORT$METRICS_PATH" |
    awk '/^mirage_requests_total\{method="\/mirage.v1.Planner\/Plan".*code="OK"/ { n += $2 } END { print n + 0 }'
}
declare -A BEFORE
for p in "${PODS[@]}"; do BEFORE[$p]="$(plan_count "$p")"; done
echo "  bridge: $BRIDGE_ARGS"
timeout 60 podman kube play --network "$NET" "$OUT/bridge.yaml" >"$OUT/play-bridge.log" 2>&1 ||
  { tail -20 "$OUT/play-bridge.log" >&2; die "podman kube play bridge.yaml"; }
t0=$(date +%s)
rc="$(timeout 120 podman wait "$BRIDGE_CTR" 2>/dev/null || echo timeout)"
podman logs "$BRIDGE_CTR" >"$OUT/bridge.log" 2>&1 || true
outcome="$(grep -m1 -E "reached the goal|collided|timed out" "$OUT/bridge.log" || true)"
sed -n '/BARN time/,/round trip/p' "$OUT/bridge.log" | sed 's/^/  /'
[ "$rc" = 0 ] && [[ "$outcome" == *"reached the goal"* ]] &&
  ok "Job $JOB (as a Pod): exit 0 after $(( $(date +%s) - t0 )) s: $outcome" ||
  fail "Job $JOB: exit $rc: ${outcome:-no outcome: $(tail -1 "$OUT/bridge.log")} (see $OUT/bridge.log)"
counts=""; all=1
for p in "${PODS[@]}"; do
  n=$(( $(plan_count "$p") - BEFORE[$p] )); counts+="$p $n, "
  [ "$n" -gt 0 ] || all=0
done
[ "$all" -eq 1 ] && ok "round robin over the DNS answer: Plan requests per replica: ${counts%, }" ||
  fail "not every replica answered the bridge: ${counts%, }"
restarts=""
for p in "${PODS[@]}"; do
  n="$(podman inspect --format '{{.RestartCount}}' "$(ctr_of "$p")")"
  [ "$n" = 0 ] || restarts+=" $p $n"
done
[ -z "$restarts" ] && ok "no server container restarted" || fail "restarts:$restarts"
