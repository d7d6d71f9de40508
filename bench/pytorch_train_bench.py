#!/usr/bin/python3
"""PyTorch CPU baseline for Mirage's trainer: training throughput of the LfH planner MLP.

Network 722 -> 256 -> 256 -> 2 (LeakyReLU 0.01 after each hidden layer, linear output),
MSELoss (mean), Adam lr 3e-4, float32. One step = zero_grad, forward, loss, backward,
optimizer.step on one mini-batch of pre-generated random data (generation is not timed).

Each repetition runs steps until at least --min-time seconds have passed; repetitions go
round-robin over the batch sizes so that a change of machine speed hits all of them alike.
Prints one JSON line per batch size with the median samples/s over the repetitions.

Run it with Debian's Python (/usr/bin/python3, package python3-torch). Which BLAS torch uses is
decided by the dynamic loader (libblas.so.3 alternative or LD_LIBRARY_PATH); the script reports
the BLAS/LAPACK libraries actually mapped into the process. Normally started by
bench/train_throughput.sh.
"""
import argparse
import json
import os
import statistics
import sys
import time

IN_DIM, HIDDEN, OUT_DIM = 722, 256, 2
DATA_BATCHES = 16  # distinct pre-generated mini-batches, cycled


def parse_args():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--batches", default="32,256", help="comma-separated batch sizes")
    p.add_argument("--threads", type=int, default=2, help="torch.set_num_threads")
    p.add_argument("--warmup", type=int, default=50, help="untimed steps per batch size")
    p.add_argument("--min-time", type=float, default=3.0, help="seconds per repetition")
    p.add_argument("--repetitions", type=int, default=5)
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--grads", choices=("none", "zero"), default="none",
                   help="zero_grad(set_to_none=True) frees the gradients each step (none) or "
                   "set_to_none=False zeroes them in place (zero)")
    p.add_argument("--label", default="", help="free text copied into the output (e.g. BLAS)")
    return p.parse_args()


def loaded_blas_libs():
    """Real paths of the BLAS/LAPACK/OpenMP libraries mapped into this process."""
    keys = ("blas", "lapack", "mkl", "blis", "gomp", "omp.so")
    found = []
    with open("/proc/self/maps") as maps:
        for line in maps:
            parts = line.split()
            if len(parts) < 6 or not parts[5].startswith("/"):
                continue
            path = parts[5]
            if any(k in os.path.basename(path).lower() for k in keys):
                real = os.path.realpath(path)
                if real not in found:
                    found.append(real)
    return found


def blas_from_libs(libs):
    """A short name for the BLAS that libblas.so.3 resolved to."""
    names = " ".join(libs)
    if "openblas-openmp" in names:
        return "openblas-openmp"
    if "openblas-pthread" in names:
        return "openblas-pthread"
    if "openblas-serial" in names:
        return "openblas-serial"
    if "openblas" in names:
        return "openblas"
    if "mkl" in names:
        return "mkl"
    if "blis" in names:
        return "blis"
    if "/blas/libblas.so" in names:
        return "reference"
    return "unknown"


def build_config_blas(torch):
    """BLAS_INFO / LAPACK_INFO from torch's build configuration, if it prints them."""
    info = {}
    try:
        for item in torch.__config__.show().replace("\n", ",").split(","):
            key, sep, value = item.strip().partition("=")
            if sep and key in ("BLAS_INFO", "LAPACK_INFO", "USE_MKLDNN", "USE_OPENMP"):
                info[key] = value.strip()
    except Exception:  # informational only
        pass
    return info


def main():
    args = parse_args()
    batches = [int(b) for b in args.batches.split(",") if b]

    import torch
    from torch import nn

    # Thread settings must come before any parallel work.
    torch.set_num_threads(args.threads)
    torch.set_num_interop_threads(1)
    torch.manual_seed(args.seed)

    def make_trainer():
        model = nn.Sequential(
            nn.Linear(IN_DIM, HIDDEN), nn.LeakyReLU(0.01),
            nn.Linear(HIDDEN, HIDDEN), nn.LeakyReLU(0.01),
            nn.Linear(HIDDEN, OUT_DIM))
        optimizer = torch.optim.Adam(model.parameters(), lr=3e-4)
        return model, optimizer, nn.MSELoss()

    set_to_none = args.grads == "none"
    runs = {}
    for b in batches:
        model, optimizer, loss_fn = make_trainer()
        xs = [torch.randn(b, IN_DIM, dtype=torch.float32) for _ in range(DATA_BATCHES)]
        ys = [torch.randn(b, OUT_DIM, dtype=torch.float32) for _ in range(DATA_BATCHES)]
        runs[b] = {"model": model, "opt": optimizer, "loss": loss_fn, "xs": xs, "ys": ys,
                   "next": 0, "reps": []}

    def steps(run, n=None, min_time=None):
        """n steps, or steps until min_time seconds; returns (steps, seconds)."""
        model, opt, loss_fn, xs, ys = run["model"], run["opt"], run["loss"], run["xs"], run["ys"]
        i, done = run["next"], 0
        start = time.perf_counter()
        while True:
            opt.zero_grad(set_to_none=set_to_none)
            loss = loss_fn(model(xs[i]), ys[i])
            loss.backward()
            opt.step()
            i = (i + 1) % DATA_BATCHES
            done += 1
            if n is not None and done >= n:
                break
            if min_time is not None and time.perf_counter() - start >= min_time:
                break
        run["next"] = i
        if not torch.isfinite(loss):
            sys.exit("pytorch_train_bench: loss is not finite")
        return done, time.perf_counter() - start

    for b in batches:
        steps(runs[b], n=args.warmup)
    for _ in range(args.repetitions):
        for b in batches:
            steps(runs[b], n=5)  # re-touch this batch size's buffers after the others ran
            n, secs = steps(runs[b], min_time=args.min_time)
            runs[b]["reps"].append(n * b / secs)

    libs = loaded_blas_libs()
    common = {
        "impl": "pytorch",
        "threads": torch.get_num_threads(),
        "interop_threads": torch.get_num_interop_threads(),
        "torch": torch.__version__,
        "blas": blas_from_libs(libs),
        "blas_libs": libs,
        "build_config": build_config_blas(torch),
        "ld_library_path": os.environ.get("LD_LIBRARY_PATH", ""),
        "glibc_tunables": os.environ.get("GLIBC_TUNABLES", ""),
        "min_time_s": args.min_time,
        "grads": args.grads,
        "label": args.label,
    }
    for b in batches:
        reps = runs[b]["reps"]
        line = {"impl": "pytorch", "batch": b, "samples_per_s": round(statistics.median(reps), 1)}
        line.update({k: v for k, v in common.items() if k != "impl"})
        line["reps"] = [round(r, 1) for r in reps]
        print(json.dumps(line), flush=True)


if __name__ == "__main__":
    main()
