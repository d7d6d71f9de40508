#!/usr/bin/env bash
# Training throughput (samples/s) of the planner MLP (722-256-256-2, LeakyReLU, MSE, Adam
# lr 3e-4, float32) in PyTorch on the CPU and in Mirage's C++ trainer, batch 32 and 256, both on
# the machine's two cores; prints the ratio Mirage/PyTorch against the goals (>= 2.0 at batch
# 32, >= 1.5 at batch 256). Exits 0 when goals are missed: it is a measurement.
#
# PyTorch is Debian's python3-torch run by /usr/bin/python3 with the OpenMP build of OpenBLAS,
# the fastest PyTorch on this machine (BENCHMARKS.md, "Anchors"). OpenBLAS is selected for the
# benchmark process alone with LD_LIBRARY_PATH; installing libopenblas0-openmp switches the
# system-wide libblas.so.3 / liblapack.so.3 alternatives, so this script records them before
# installing and puts them back afterwards.
#
# PyTorch also runs with glibc malloc tuned (MALLOC_TUNABLES below: no mmap and no trimming for
# blocks under 32 MB). Stock glibc keeps giving the ~1 MB gradient and Adam buffers back to the
# kernel and faulting them in again, which makes PyTorch flip between two speeds ~3x apart
# from one second to the next; tuned, it runs at the fast one steadily. --stock-malloc turns it
# off. Mirage's nn_bench always runs as built.
#
# Usage: bench/train_throughput.sh [options]
#   --pytorch-only     PyTorch side only (no build, no nn_bench)
#   --also-reference   also time PyTorch with Debian's reference BLAS (slow; for scale)
#   --stock-malloc     PyTorch with glibc malloc's default settings (slower, erratic)
#   --rounds N         alternate PyTorch and Mirage N times and report the median of the
#                      per-round medians (default 1; the machine changes speed ~1.6x at times)
#   --min-time S       seconds per repetition on both sides (default 3)
#   --repetitions N    repetitions per round on both sides (default 5)
# For testing the report: --mirage-json FILE uses FILE (Google Benchmark JSON) instead of
# building and running nn_bench.
set -euo pipefail
cd "$(dirname "$0")/.."

PY=/usr/bin/python3  # Debian's Python: the pyenv python3 on PATH cannot see python3-torch
NN_BENCH=build/release/bench/nn_bench
PACKAGES=(python3-torch libopenblas0-openmp)
BLAS_ALTERNATIVES=(
  libblas.so.3-x86_64-linux-gnu liblapack.so.3-x86_64-linux-gnu
  libblas.so-x86_64-linux-gnu liblapack.so-x86_64-linux-gnu
)
REFERENCE_DIRS=/usr/lib/x86_64-linux-gnu/blas:/usr/lib/x86_64-linux-gnu/lapack
MALLOC_TUNABLES=glibc.malloc.mmap_threshold=33554432:glibc.malloc.trim_threshold=1073741824

pytorch_only=0
also_reference=0
stock_malloc=0
rounds=1
min_time=3
repetitions=5
mirage_json=""

usage() { sed -n '2,/^set -euo/p' "$0" | sed '$d; s/^# \{0,1\}//'; }

while [ $# -gt 0 ]; do
  case "$1" in
    --pytorch-only) pytorch_only=1 ;;
    --also-reference) also_reference=1 ;;
    --stock-malloc) stock_malloc=1 ;;
    --rounds) rounds="$2"; shift ;;
    --min-time) min_time="$2"; shift ;;
    --repetitions) repetitions="$2"; shift ;;
    --mirage-json) mirage_json="$2"; shift ;;
    -h|--help) usage; exit 0 ;;
    *) echo "train_throughput: unknown option $1 (see --help)" >&2; exit 2 ;;
  esac
  shift
done
for n in "$rounds" "$repetitions"; do
  [[ "$n" =~ ^[1-9][0-9]*$ ]] ||
    { echo "train_throughput: not a positive integer: $n" >&2; exit 2; }
done
[[ "$min_time" =~ ^[0-9]*\.?[0-9]+$ ]] ||
  { echo "train_throughput: --min-time wants seconds, got $min_time" >&2; exit 2; }
if [ -n "$mirage_json" ] && [ ! -r "$mirage_json" ]; then
  echo "train_throughput: cannot read $mirage_json" >&2
  exit 2
fi

work="$(mktemp -d /tmp/train_throughput.XXXXXX)"
declare -A saved_alt=()
restore_pending=0

# "MODE TARGET" of an alternative (e.g. "auto /usr/lib/.../blas/libblas.so.3"); empty if none.
alt_state() {
  update-alternatives --query "$1" 2>/dev/null |
    awk '/^Status:/ {s = $2} /^Value:/ {v = $2} END {if (s != "") print s, v}'
}
alt_best() {
  update-alternatives --query "$1" 2>/dev/null | awk '/^Best:/ {print $2}'
}

record_alternatives() {
  local a
  for a in "${BLAS_ALTERNATIVES[@]}"; do
    saved_alt[$a]="$(alt_state "$a")"
  done
  restore_pending=1
}

# Puts back each alternative's link target as recorded. An alternative that was in auto mode
# stays in auto mode if auto mode still picks the old target; otherwise it is set manually to
# the old target (manual mode also survives later upgrades of the OpenBLAS package).
restore_alternatives() {
  [ "$restore_pending" -eq 1 ] || return 0
  restore_pending=0
  local a before now mode target
  for a in "${BLAS_ALTERNATIVES[@]}"; do
    before="${saved_alt[$a]}"
    now="$(alt_state "$a")"
    [ "$before" = "$now" ] && continue
    if [ -z "$before" ]; then
      echo "train_throughput: $a did not exist before the install; now: $now (left as is)"
      continue
    fi
    read -r mode target <<<"$before"
    if [ "$mode" = auto ] && [ "$(alt_best "$a")" = "$target" ]; then
      update-alternatives --auto "$a" >/dev/null
    else
      update-alternatives --set "$a" "$target" >/dev/null
    fi
    echo "train_throughput: restored $a -> $target (was switched to: ${now#* })"
  done
}

cleanup() {
  restore_alternatives
  rm -rf "$work"
}
trap cleanup EXIT
trap 'exit 130' INT TERM

is_installed() {
  dpkg-query -W -f='${Status}' "$1" 2>/dev/null | grep "install ok installed" >/dev/null
}

install_pytorch() {
  local missing=() p
  for p in "${PACKAGES[@]}"; do
    is_installed "$p" || missing+=("$p")
  done
  [ ${#missing[@]} -eq 0 ] && return 0
  echo "train_throughput: installing ${missing[*]} (BLAS alternatives are put back afterwards)"
  local sudo=""
  [ "$(id -u)" -ne 0 ] && sudo="sudo"
  record_alternatives
  export DEBIAN_FRONTEND=noninteractive
  $sudo apt-get update -qq
  $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}" >"$work/apt.log" 2>&1 ||
    { tail -n 20 "$work/apt.log" >&2; exit 1; }
  restore_alternatives
}

# The directory holding OpenBLAS-OpenMP's libblas.so.3 (normally .../openblas-openmp).
openblas_dir() {
  local lib
  lib="$(dpkg -L libopenblas0-openmp | grep '/libblas\.so\.3$' | head -n 1)"
  if [ -z "$lib" ] || [ ! -e "$lib" ]; then
    echo "train_throughput: libopenblas0-openmp has no libblas.so.3 (dpkg -L)" >&2
    exit 1
  fi
  dirname "$lib"
}

# Builds nn_bench when it is missing; returns 1 (with a message) when it cannot.
ensure_nn_bench() {
  [ -x "$NN_BENCH" ] && return 0
  echo "train_throughput: $NN_BENCH missing, building it"
  local log="$work/build.log"
  if ! cmake --preset release -DMIRAGE_BUILD_TESTS=OFF >"$log" 2>&1; then
    tail -n 20 "$log"
    echo "train_throughput: cmake configure failed; PyTorch side only"
    return 1
  fi
  if ! cmake --build --preset release --target nn_bench >>"$log" 2>&1; then
    if grep -qiE "unknown target|no rule to make target" "$log"; then
      echo "train_throughput: there is no nn_bench target yet (bench/CMakeLists.txt);" \
        "PyTorch side only"
    else
      tail -n 20 "$log"
      echo "train_throughput: building nn_bench failed; PyTorch side only"
    fi
    return 1
  fi
}

# "BUSY STEAL": CPU seconds, all cores, the machine has been busy (user, nice, system, irq,
# softirq) and stolen by the hypervisor since boot.
cpu_seconds() {
  awk -v hz="$(getconf CLK_TCK)" \
    '/^cpu / {printf "%.2f %.2f\n", ($2 + $3 + $4 + $7 + $8) / hz, $9 / hz}' /proc/stat
}

# measured LABEL COMMAND...: runs COMMAND and appends "LABEL OTHER STEAL" to $work/cpu.txt:
# the shares of the machine's CPU capacity that other processes used and that the hypervisor
# stole meanwhile. Either spoils the figures (2 cores, OpenMP threads that wait on each other).
measured() {
  local label="$1" busy0 steal0 busy1 steal1 real user sys rc=0 TIMEFORMAT='%R %U %S'
  shift
  read -r busy0 steal0 <<<"$(cpu_seconds)"
  { time "$@" 2>&3; } 3>&2 2>"$work/time.txt" || rc=$?
  read -r busy1 steal1 <<<"$(cpu_seconds)"
  read -r real user sys <"$work/time.txt"
  awk -v label="$label" -v busy="$busy0 $busy1" -v steal="$steal0 $steal1" \
    -v own="$user $sys" -v real="$real" -v cores="$(nproc)" 'BEGIN {
      split(busy, b); split(steal, st); split(own, o)
      other = (b[2] - b[1]) - (o[1] + o[2])
      if (other < 0) other = 0
      printf "%s %.3f %.3f\n", label, other / (real * cores), (st[2] - st[1]) / (real * cores)
    }' >>"$work/cpu.txt"
  return "$rc"
}

run_pytorch() {  # run_pytorch LIBRARY_DIRS LABEL OUTPUT_JSONL
  local tunables="${GLIBC_TUNABLES:-}"
  [ "$stock_malloc" -eq 1 ] || tunables="$MALLOC_TUNABLES${tunables:+:$tunables}"
  LD_LIBRARY_PATH="$1${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}" OMP_NUM_THREADS=2 \
    GLIBC_TUNABLES="$tunables" "$PY" bench/pytorch_train_bench.py --batches 32,256 --threads 2 \
    --warmup 50 --min-time "$min_time" --repetitions "$repetitions" --label "$2" | tee -a "$3"
}

# --- machine ------------------------------------------------------------------------------
echo "== machine"
lscpu | grep -E "^Model name|^CPU\(s\)|^Thread\(s\) per core" || true
read -r busy0 _ <<<"$(cpu_seconds)"
sleep 1
read -r busy1 _ <<<"$(cpu_seconds)"
busy_pct="$(awk -v a="$busy0" -v b="$busy1" -v n="$(nproc)" \
  'BEGIN {printf "%.0f", 100 * (b - a) / n}')"
echo "CPU busy over the last second: $busy_pct% of $(nproc) cores"
if [ "$busy_pct" -gt 5 ]; then
  echo "WARNING: the machine is busy; both sides will measure low (see the shares below)"
fi

# --- setup --------------------------------------------------------------------------------
echo "== setup"
install_pytorch
ob_dir="$(openblas_dir)"
echo "PyTorch BLAS: LD_LIBRARY_PATH=$ob_dir (system libblas.so.3 ->" \
  "$(alt_state libblas.so.3-x86_64-linux-gnu | cut -d' ' -f2-))"

run_mirage=1
if [ "$pytorch_only" -eq 1 ]; then
  run_mirage=0
elif [ -z "$mirage_json" ] && ! ensure_nn_bench; then
  run_mirage=0
fi

# --- measure ------------------------------------------------------------------------------
mirage_files=()
for ((r = 1; r <= rounds; r++)); do
  echo "== round $r/$rounds: PyTorch, OpenBLAS (OpenMP)"
  measured pytorch-openblas run_pytorch "$ob_dir" openblas-openmp "$work/pytorch-openblas.jsonl" ||
    { echo "train_throughput: the PyTorch benchmark failed" >&2; exit 1; }
  if [ "$also_reference" -eq 1 ]; then
    echo "== round $r/$rounds: PyTorch, reference BLAS"
    measured pytorch-reference run_pytorch "$REFERENCE_DIRS" reference \
      "$work/pytorch-reference.jsonl" ||
      { echo "train_throughput: the PyTorch benchmark failed" >&2; exit 1; }
  fi
  [ "$run_mirage" -eq 1 ] || continue
  echo "== round $r/$rounds: Mirage nn_bench"
  if [ -n "$mirage_json" ]; then
    echo "(from $mirage_json)"
    mirage_files+=("$mirage_json")
  elif measured mirage "$NN_BENCH" --benchmark_filter='BM_TrainStep' --benchmark_format=json \
      --benchmark_repetitions="$repetitions" --benchmark_min_time="$min_time" \
      >"$work/mirage-$r.json"; then
    mirage_files+=("$work/mirage-$r.json")
  else
    echo "train_throughput: nn_bench failed (exit $?); no Mirage figures this round"
  fi
done

# --- report -------------------------------------------------------------------------------
echo "== versions"
commit="$(git rev-parse --short HEAD 2>/dev/null || echo '?')"
git diff --quiet HEAD 2>/dev/null || commit+=" + local changes"
echo "python3-torch $(dpkg-query -W -f='${Version}' python3-torch)," \
  "libopenblas0-openmp $(dpkg-query -W -f='${Version}' libopenblas0-openmp)," \
  "libbenchmark-dev $(dpkg-query -W -f='${Version}' libbenchmark-dev 2>/dev/null || echo none)," \
  "gcc $(gcc -dumpfullversion 2>/dev/null || echo none)," \
  "mirage $commit"

"$PY" - "$work" "$run_mirage" "$repetitions" "$rounds" "${mirage_files[@]}" <<'EOF'
import glob, json, os, re, statistics, sys

work, run_mirage, reps, rounds = sys.argv[1], sys.argv[2] == "1", sys.argv[3], int(sys.argv[4])
mirage_files = sys.argv[5:]
GOALS = {32: 2.0, 256: 1.5}

def pytorch(kind):
    """batch -> (median of the per-round medians, last JSON line)"""
    path = os.path.join(work, f"pytorch-{kind}.jsonl")
    rows = {}
    if os.path.exists(path):
        for line in open(path):
            if line.strip():
                d = json.loads(line)
                rows.setdefault(d["batch"], []).append(d)
    return {b: (statistics.median(r["samples_per_s"] for r in rs), rs[-1])
            for b, rs in rows.items()}

def mirage(files):
    """(batch, run name) -> median of the per-file median items_per_second; plus the context"""
    per_run, context = {}, {}
    for f in files:
        text = open(f).read()
        doc = json.loads(text[text.index("{"):])  # tolerate anything printed before the JSON
        context = doc.get("context", {})
        rows = [b for b in doc.get("benchmarks", [])
                if b.get("name", "").startswith("BM_TrainStep/")]
        medians = [b for b in rows if b.get("aggregate_name") == "median"]
        use = medians or [b for b in rows if b.get("run_type", "iteration") == "iteration"]
        seen = {}
        for b in use:
            m = re.match(r"BM_TrainStep/(\d+)", b["name"])
            if m and "items_per_second" in b:
                name = b.get("run_name") or re.sub(r"_median$", "", b["name"])
                seen.setdefault((int(m.group(1)), name), []).append(b["items_per_second"])
        for key, vals in seen.items():  # one value per file (the median row, or the reps' median)
            per_run.setdefault(key, []).append(statistics.median(vals))
    return {k: statistics.median(v) for k, v in per_run.items()}, context

pt, ref = pytorch("openblas"), pytorch("reference")
mi, ctx = mirage(mirage_files)

if pt:
    info = next(iter(pt.values()))[1]
    print(f"PyTorch {info['torch']}, {info['threads']} threads "
          f"(interop {info['interop_threads']}), "
          f"BLAS loaded: {info['blas']} ({', '.join(info['blas_libs'])})")
    print(f"PyTorch malloc: GLIBC_TUNABLES={info.get('glibc_tunables') or '(stock glibc)'}")
    if info["blas"] != "openblas-openmp":
        print("WARNING: PyTorch did not load OpenBLAS-OpenMP; the baseline is not the fast one")
if ctx:
    print(f"nn_bench: {ctx.get('num_cpus', '?')} CPUs, Google Benchmark library built as "
          f"{ctx.get('library_build_type', '?')}")
cpu_path = os.path.join(work, "cpu.txt")
busy = False
if os.path.exists(cpu_path):
    worst = {}
    for line in open(cpu_path):
        label, other, steal = line.split()
        o, s = worst.get(label, (0.0, 0.0))
        worst[label] = (max(o, float(other)), max(s, float(steal)))
    print("CPU capacity used by other processes / stolen by the hypervisor while timing: " +
          ", ".join(f"{l} {o:.0%} / {s:.0%}" for l, (o, s) in worst.items()))
    busy = any(o > 0.05 or s > 0.05 for o, s in worst.values())
    if busy:
        print("WARNING: the machine was not idle while timing, so the figures are not valid "
              "(two-thread runs that wait on each other collapse); rerun when it is idle")
if run_mirage and not mi:
    print("WARNING: no BM_TrainStep/<batch> rows with items_per_second in the nn_bench output")

def mirage_threads(name):
    """Threads of a BM_TrainStep/<batch>/<threads>/... or .../threads:<n> name; None if unnamed."""
    m = re.search(r"threads:(\d+)", name) or re.match(r"BM_TrainStep/\d+/(\d+)(/|$)", name)
    return int(m.group(1)) if m else None

def fmt(x):
    return f"{x:,.0f}" if x is not None else "n/a"

print()
head = "| batch | PyTorch samples/s |"
if ref:
    head += " PyTorch ref-BLAS samples/s |"
head += " Mirage samples/s | ratio (Mirage/PyTorch) | goal | result |"
names_per_batch = {}
for b, name in mi:
    names_per_batch.setdefault(b, []).append(name)
multi = any(len(n) > 1 for n in names_per_batch.values())  # several BM_TrainStep/<b>/... variants
if multi:
    head = head.replace("| batch |", "| batch | Mirage benchmark |")
print(head)
print("|" + " --- |" * (head.count("|") - 1))
batches = sorted(set(pt) | {b for b, _ in mi})
for b in batches:
    names = sorted(names_per_batch.get(b, [])) or [None]
    for name in names:
        p = pt.get(b, (None,))[0]
        m = mi.get((b, name))
        # The goals compare like with like: Mirage on 2 threads against PyTorch on 2 threads.
        goal = GOALS.get(b) if name is None or mirage_threads(name) in (None, 2) else None
        ratio = m / p if (m is not None and p) else None
        if ratio is None or goal is None:
            result = "-"
        else:
            result = "PASS" if ratio >= goal else "MISS"
            if busy:
                result += " (invalid: busy)"
        cells = [str(b)] + ([name or "-"] if multi else []) + [fmt(p)]
        if ref:
            cells.append(fmt(ref.get(b, (None,))[0]))
        cells += [fmt(m), f"{ratio:.2f}x" if ratio is not None else "n/a",
                  f">= {goal}" if goal else "-", result]
        print("| " + " | ".join(cells) + " |")
print()
how = f"median of {reps} repetition{'' if reps == '1' else 's'}"
if rounds > 1:
    how += f", median over {rounds} rounds"
print(f"samples/s: {how}. The machine changes speed about 1.6x at times: compare ratios from "
      "one run, and use --rounds 3 to interleave the two sides.")
EOF
