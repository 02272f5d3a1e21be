#!/usr/bin/env python3
"""The PyTorch anchor of `dammp bench learn`: the same networks, batches, optimizers and
step counts on the CPU, timed the same way, so the two can be run one after the other on
one machine and compared row by row.

    pip install torch            # from PyPI
    python3 scripts/bench-learn-torch.py --threads 2 --json
    dammp bench learn --ae-rows 9000 --fm-steps 100 --json

Networks (the DA-MMP paper's section IV-A, as `server::learning` builds them):
- autoencoder 193 -> 256 -> 512 -> 256 -> 64 -> 256 -> 512 -> 256 -> 193, LeakyReLU 0.01,
  MSE, Adam lr 1e-4 with coupled L2 1e-5, batch 256, one epoch over the rows;
- velocity network (64 + 1 + 2 + 1) -> 256 -> 512 -> 1024 -> 1024 -> 512 -> 256 -> 64,
  SiLU, flow-matching loss with condition dropout 0.1, Adam lr 3e-4 with L2 1e-6,
  batch 450; seconds per 1000 steps;
- sampling: midpoint steps of the velocity network without gradients at batch 1 and 64,
  unguided (one pass per evaluation) and guided (conditional and null rows in one pass).
Three warm-up steps precede every training timing, and each figure is the median of
`--repeats` timed runs (default 3), as in `dammp bench learn`.
"""

import argparse
import json
import os
import time

import torch
from torch import nn


def mlp(dims, act):
    layers = []
    for i in range(len(dims) - 1):
        layers.append(nn.Linear(dims[i], dims[i + 1]))
        if i + 2 < len(dims):
            layers.append(act())
    return nn.Sequential(*layers)


REPEATS = 3


def median_of(f):
    runs = sorted(f() for _ in range(REPEATS))
    return runs[len(runs) // 2]


def time_steps(step, steps):
    for k in range(3):
        step(k)

    def run():
        t0 = time.perf_counter()
        for k in range(steps):
            step(k)
        return time.perf_counter() - t0

    return median_of(run)


def bench_ae(rows):
    dims = [193, 256, 512, 256, 64]
    enc = mlp(dims, lambda: nn.LeakyReLU(0.01))
    dec = mlp(dims[::-1], lambda: nn.LeakyReLU(0.01))
    params = list(enc.parameters()) + list(dec.parameters())
    opt = torch.optim.Adam(params, lr=1e-4, weight_decay=1e-5)
    data = torch.randn(rows, 193)
    batch = 256

    def step(k):
        start = (k * batch) % rows
        x = data[start : min(start + batch, rows)]
        opt.zero_grad(set_to_none=True)
        loss = ((dec(enc(x)) - x) ** 2).mean()
        loss.backward()
        opt.step()

    return time_steps(step, (rows + batch - 1) // batch)


def velocity_net():
    return mlp([64 + 1 + 2 + 1, 256, 512, 1024, 1024, 512, 256, 64], nn.SiLU)


def bench_fm(steps):
    net = velocity_net()
    opt = torch.optim.Adam(net.parameters(), lr=3e-4, weight_decay=1e-6)
    latents = torch.randn(450, 64)
    cond = torch.randn(450, 2)

    def step(_k):
        n = latents.shape[0]
        z0 = torch.randn(n, 64)
        u = torch.rand(n, 1)
        keep = (torch.rand(n, 1) >= 0.1).float()
        cm = torch.cat([cond * keep, keep], 1)
        zu = z0 * (1 - u) + latents * u
        opt.zero_grad(set_to_none=True)
        v = net(torch.cat([zu, u, cm], 1))
        loss = ((v - (latents - z0)) ** 2).mean()
        loss.backward()
        opt.step()

    return time_steps(step, steps) * 1000.0 / steps


@torch.no_grad()
def bench_sampling(batch, steps, w):
    net = velocity_net()
    n, h = batch, 1.0 / steps
    z = torch.randn(n, 64)
    c_cond = torch.cat([torch.full((n, 2), 0.1), torch.ones(n, 1)], 1)
    c_null = torch.zeros(n, 3)
    c_both = torch.cat([c_cond, c_null], 0)
    guided = w != 1.0

    def velocity(z, u):
        if guided:
            ut = torch.full((2 * n, 1), u)
            v = net(torch.cat([torch.cat([z, z], 0), ut, c_both], 1))
            vc, vn = v[:n], v[n:]
            return vn + w * (vc - vn)
        ut = torch.full((n, 1), u)
        return net(torch.cat([z, ut, c_cond], 1))

    def run():
        zk = z
        t0 = time.perf_counter()
        for k in range(steps):
            u = k * h
            v1 = velocity(zk, u)
            v2 = velocity(zk + 0.5 * h * v1, u + 0.5 * h)
            zk = zk + h * v2
        return time.perf_counter() - t0

    return median_of(run)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--threads", type=int, default=os.cpu_count())
    ap.add_argument("--ae-rows", default="9000")
    ap.add_argument("--fm-steps", type=int, default=100)
    ap.add_argument("--sample-steps", type=int, default=1000)
    ap.add_argument("--sample-batches", default="1,64")
    ap.add_argument("--guidance", type=float, default=1.5)
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--json", action="store_true")
    a = ap.parse_args()
    global REPEATS
    REPEATS = a.repeats
    torch.set_num_threads(a.threads)
    torch.manual_seed(0)
    ae = [{"rows": int(r), "seconds_per_epoch": bench_ae(int(r))} for r in a.ae_rows.split(",")]
    fm = bench_fm(a.fm_steps)
    sampling = []
    for b in [int(x) for x in a.sample_batches.split(",")]:
        for w in [1.0, a.guidance]:
            sampling.append({"batch": b, "guidance_weight": w, "guided": w != 1.0,
                             "steps": a.sample_steps, "seconds": bench_sampling(b, a.sample_steps, w)})
    out = {"torch": torch.__version__, "threads": torch.get_num_threads(), "autoencoder": ae,
           "flow_seconds_per_1000_steps": fm, "fm_steps_timed": a.fm_steps, "repeats": a.repeats, "sampling": sampling}
    if a.json:
        print(json.dumps(out))
        return
    print(f"PyTorch {torch.__version__} CPU, {torch.get_num_threads()} threads")
    for e in ae:
        print(f"autoencoder epoch at {e['rows']} rows: {e['seconds_per_epoch']:.3f} s")
    print(f"flow matching at batch 450: {fm:.1f} s per 1000 steps (timed over {a.fm_steps})")
    for s in sampling:
        kind = "guided" if s["guided"] else "unguided"
        print(f"sampling {s['steps']} midpoint steps, batch {s['batch']}, {kind}: {s['seconds']:.3f} s")


if __name__ == "__main__":
    main()
