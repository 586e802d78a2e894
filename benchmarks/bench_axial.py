"""Throughput of the compiled axial FE kernel (aotdrag.dynamics.axial.advance_period).

Run:  NUMBA_NUM_THREADS=1 PYTHONPATH=src .venv/bin/python benchmarks/bench_axial.py

Measures node-steps per second of the transient kernel (exact Coulomb projection,
``mode=0``, ``full=False``: what runs for all periods but the last) and of the
full-statistics kernel, next to two references measured in the same run:

* a *streaming* numba kernel with the same memory traffic per node-step (same arrays
  read and written, trivial arithmetic) — the memory/cache-bound limit;
* a *flop* kernel (independent multiply/add chains on an L1-resident array, no FMA
  contraction as fastmath=False) giving the core's sustained vector flop rate; the
  compute-bound limit of the FE kernel is its flop count per node-step divided by it.

Counts per node-step (mode 0, transient kernel; 8-byte doubles):

* element loop: N = ke (u[e+1] - u[e])            2 flops; reads u, ke, writes Np: 24 B
* node loop:    V* = rop + v + cf (Np[i+1] - Np[i] + fext) + dvs      6 flops
                projection V* - min(max(V*, -b), b)                   3 (+1 neg)
                v = (V - rop) free; u += dt v                         4
                umin, umax, usum                                      3
  reads v, Np, fext, cf, dvs, bs, free, u, umin, umax, usum (88 B), writes v, u,
  umin, umax, usum (40 B).
* total ~19 flops and ~152 B of traffic per node-step (+2 flops, +24 B for the full kernel's
  vmin/vmax/fsum/wsum: 4 more arrays read and written, 64 B, 8 flops).

Results on this machine (Intel Xeon Sapphire Rapids, KVM, 1 core, numba 0.68 emitting
256-bit AVX2 code; one run, machine shared with other jobs — expect +-20 %):

    sustained vector flop rate (mul+add, no FMA), 1 core: 25.9 Gflop/s
    compute-bound limit of the FE kernel: 0.73 ns/node-step (transient), 1.04 ns (full)
        nodes  kernel ns  Mnode-st/s  full ns  stream ns  stream GB/s  limit ns  kernel/limit
         1001       1.34         748     1.92       1.17        129.4      1.17          1.14
        10001       1.24         808     1.71       1.19        127.6      1.19          1.04
       100001       3.92         255     5.09       3.90         38.9      3.90          1.00
      1000001       4.60         218     7.23       4.52         33.6      4.52          1.02

The kernel runs at the speed of a trivial kernel moving the same bytes (ratio 1.0-1.14):
it is bound by load/store traffic (L1/L2 for <= 1e4 nodes, ~130 GB/s; L3/DRAM beyond),
not by arithmetic (compute limit 0.73 ns).  Going faster means moving fewer bytes
(fewer per-node arrays, statistics every k steps), not fewer flops.
"""

from __future__ import annotations

import math
import os
import time

os.environ.setdefault("NUMBA_NUM_THREADS", "1")

import numpy as np
from numba import njit

from aotdrag.dynamics.axial import advance_period

FLOPS_LITE = 19
BYTES_LITE = 152
FLOPS_FULL = 27
BYTES_FULL = 216


@njit(cache=True, error_model="numpy", fastmath=False)
def stream_reference(u, v, ke, cf, free, dvs, bs, fext, umin, umax, usum, nsteps):
    """Same arrays and access pattern as the FE kernel, trivial arithmetic."""
    nn = u.shape[0]
    ne = ke.shape[0]
    Np = np.zeros(ne + 2)
    for _ in range(nsteps):
        for e in range(ne):
            Np[e + 1] = ke[e] * (u[e + 1] - u[e])
        for i in range(nn):
            vn = v[i] + Np[i + 1] + fext[i] + cf[i] + dvs[i] + bs[i] + free[i]
            v[i] = vn * 1e-30
            un = u[i] + vn * 1e-30
            u[i] = un
            umin[i] = umin[i] + un
            umax[i] = umax[i] + un
            usum[i] = usum[i] + un
    return Np[1]


@njit(cache=True, error_model="numpy", fastmath=False)
def flop_reference(a, reps):
    """32 dependent mul/add per element, many elements in flight: 32 flops per element."""
    c1, c2 = 0.999999, 1e-7
    for _ in range(reps):
        for i in range(a.shape[0]):
            x = a[i]
            for _k in range(16):
                x = x * c1 + c2
            a[i] = x
    return a[0]


def _setup(n_nodes):
    n = n_nodes - 1
    rng = np.random.default_rng(0)
    h = 1.0
    ea, rho_a = 210e9 * 6.283e-3, 7850 * 6.283e-3
    c = math.sqrt(ea / rho_a)
    dt = 0.9 * h / c
    m = np.full(n_nodes, rho_a * h)
    m[[0, -1]] /= 2
    cf = dt / m
    fn = rho_a * 9.80665 * 0.5
    bs = cf * 0.3 * fn * h
    arrays = {
        "u": rng.normal(0, 1e-5, n_nodes), "v": rng.normal(0, 1e-2, n_nodes),
        "ke": np.full(n, ea / h), "cf": cf, "free": np.r_[0.0, np.ones(n)], "dvs": np.zeros(n_nodes),
        "bs": bs, "bd": bs.copy(), "bx": np.zeros(n_nodes), "iv0": np.ones(n_nodes)}
    return arrays, dt


def _stats(n):
    return (np.full(n, np.inf), np.full(n, -np.inf), np.zeros(n), np.full(n, np.inf),
            np.full(n, -np.inf), np.zeros(n), np.zeros(n), np.zeros(n))


def bench_kernel(n_nodes, node_steps=2e8, full=False):
    a, dt = _setup(n_nodes)
    steps = max(10, int(node_steps / n_nodes))
    st = _stats(n_nodes)
    state = (a["u"], a["v"])
    nodes = (a["cf"], a["free"], a["dvs"], a["bs"], a["bd"], a["bx"], a["iv0"],
             np.zeros(n_nodes), np.zeros(0))
    tools = (np.array([n_nodes // 2]), np.array([1e4]), np.array([400.0]), np.zeros(1))
    advance_period(0, full, state, nodes, a["ke"], tools, 0.0, 0.0, 0.0, dt, 2, st)  # warm
    best = math.inf
    for _ in range(3):
        t0 = time.perf_counter()
        advance_period(0, full, state, nodes, a["ke"], tools, 0.0, 0.0, 0.0, dt, steps, st)
        best = min(best, time.perf_counter() - t0)
    return best / (steps * n_nodes)


def bench_stream(n_nodes, node_steps=2e8):
    a, _ = _setup(n_nodes)
    steps = max(10, int(node_steps / n_nodes))
    fext = np.zeros(n_nodes)
    st = _stats(n_nodes)
    stream_reference(a["u"], a["v"], a["ke"], a["cf"], a["free"], a["dvs"], a["bs"], fext,
                     st[0], st[1], st[2], 2)
    best = math.inf
    for _ in range(3):
        t0 = time.perf_counter()
        stream_reference(a["u"], a["v"], a["ke"], a["cf"], a["free"], a["dvs"], a["bs"], fext,
                         st[0], st[1], st[2], steps)
        best = min(best, time.perf_counter() - t0)
    return best / (steps * n_nodes)


def bench_flops(total=3e9):
    a = np.full(1024, 0.5)
    reps = int(total / (32 * a.size))
    flop_reference(a, 2)
    best = math.inf
    for _ in range(3):
        t0 = time.perf_counter()
        flop_reference(a, reps)
        best = min(best, time.perf_counter() - t0)
    return reps * a.size * 32 / best      # flop/s


def main():
    peak = bench_flops()
    print(f"sustained vector flop rate (mul+add, no FMA), 1 core: {peak / 1e9:.1f} Gflop/s")
    print(f"compute-bound limit of the FE kernel: {FLOPS_LITE / peak * 1e9:.2f} ns/node-step "
          f"(transient, {FLOPS_LITE} flops), {FLOPS_FULL / peak * 1e9:.2f} ns (full)")
    print(f"{'nodes':>9} {'kernel ns':>10} {'Mnode-st/s':>11} {'full ns':>8} "
          f"{'stream ns':>10} {'stream GB/s':>12} {'limit ns':>9} {'kernel/limit':>13}")
    for n in (1_001, 10_001, 100_001, 1_000_001):
        ns = node_steps = 1e8 if n < 1e6 else 3e7
        k = bench_kernel(n, node_steps)
        kf = bench_kernel(n, node_steps, full=True)
        s = bench_stream(n, ns)
        limit = max(s, FLOPS_LITE / peak)
        print(f"{n:>9} {k * 1e9:>10.2f} {1 / k / 1e6:>11.0f} {kf * 1e9:>8.2f} "
              f"{s * 1e9:>10.2f} {BYTES_LITE / s / 1e9:>12.1f} {limit * 1e9:>9.2f} "
              f"{k / limit:>13.2f}")


if __name__ == "__main__":
    main()
