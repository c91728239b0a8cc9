#!/usr/bin/env python3
"""CD-1 training throughput of a CRBM in PyTorch on the CPU: the reference for
bench/crbm_benchmark.cpp (`motionlab_bench_crbm cd1`).

The same model and update as core/rbm/crbm.cpp's trainCrbmModelSpace with CD-1: order 3,
150 hidden units, D = 59, mini-batches of 100 shuffled usable frames; dynamic biases
b* = b + p A, c* = c + p B; positive phase with hidden probabilities, one Bernoulli sample,
mean-field visible reconstruction, negative hidden probabilities; gradients for W, A, B, b, c;
momentum, weight decay on W, A, B. Double precision, one thread. Prints "torch cd1 frames/s X".
"""
import argparse
import math
import time

import torch


def synthetic_sequences(frames, dim, gen):
    """Smooth random sequences of 500 frames (sums of sinusoids plus noise)."""
    seqs = []
    done = 0
    while done < frames:
        n = min(500, frames - done)
        t = torch.arange(n, dtype=torch.float64).unsqueeze(1)
        f = 0.02 + 0.01 * (torch.arange(dim) % 7).to(torch.float64)
        phase = torch.randn(dim, generator=gen, dtype=torch.float64)
        seqs.append(torch.sin(f * t + phase) + 0.1 * torch.randn(n, dim, generator=gen, dtype=torch.float64))
        done += n
    return seqs


def usable_frames(seqs, order):
    vis, hist = [], []
    for s in seqs:
        for t in range(order, s.shape[0]):
            vis.append(s[t])
            hist.append(torch.cat([s[t - k] for k in range(1, order + 1)]))
    return torch.stack(vis), torch.stack(hist)


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--frames", type=int, default=20000)
    parser.add_argument("--epochs", type=int, default=10)
    parser.add_argument("--threads", type=int, default=1)
    args = parser.parse_args()
    torch.set_num_threads(args.threads)
    dtype = torch.float64
    order, hidden, dim, batch = 3, 150, 59, 100
    gen = torch.Generator().manual_seed(7)
    V_all, P_all = usable_frames(synthetic_sequences(args.frames, dim, gen), order)
    n = V_all.shape[0]
    batches = n // batch

    W = 0.01 * torch.randn(dim, hidden, generator=gen, dtype=dtype)
    A = 0.01 * torch.randn(order * dim, dim, generator=gen, dtype=dtype)
    B = 0.01 * torch.randn(order * dim, hidden, generator=gen, dtype=dtype)
    b = torch.zeros(dim, dtype=dtype)
    c = torch.zeros(hidden, dtype=dtype)
    incW, incA, incB = torch.zeros_like(W), torch.zeros_like(A), torch.zeros_like(B)
    incb, incc = torch.zeros_like(b), torch.zeros_like(c)
    lr, decay = 1e-3, 2e-4

    def epoch(index):
        nonlocal incW, incA, incB, incb, incc
        momentum = 0.5 if index < 5 else 0.9
        perm = torch.randperm(n, generator=gen)
        recon = 0.0
        for bi in range(batches):
            idx = perm[bi * batch:(bi + 1) * batch]
            V = V_all[idx]
            P = P_all[idx]
            VB = torch.addmm(b, P, A)
            HB = torch.addmm(c, P, B)
            hpos = torch.sigmoid(torch.addmm(HB, V, W))
            hs = (torch.rand(hpos.shape, generator=gen, dtype=dtype) < hpos).to(dtype)
            vneg = torch.addmm(VB, hs, W.t())
            recon += float(((V - vneg) ** 2).sum()) / batch
            hneg = torch.sigmoid(torch.addmm(HB, vneg, W))
            dV = V - vneg
            dH = hpos - hneg
            gW = V.t() @ hpos - vneg.t() @ hneg
            gA = P.t() @ dV
            gB = P.t() @ dH
            incW.mul_(momentum).add_(gW, alpha=lr / batch).add_(W, alpha=-lr * decay)
            W.add_(incW)
            incA.mul_(momentum).add_(gA, alpha=lr / batch).add_(A, alpha=-lr * decay)
            A.add_(incA)
            incB.mul_(momentum).add_(gB, alpha=lr / batch).add_(B, alpha=-lr * decay)
            B.add_(incB)
            incb.mul_(momentum).add_(dV.sum(0), alpha=lr / batch)
            b.add_(incb)
            incc.mul_(momentum).add_(dH.sum(0), alpha=lr / batch)
            c.add_(incc)
        return recon / batches

    with torch.no_grad():
        epoch(0)  # warm-up
        start = time.perf_counter()
        for e in range(args.epochs):
            recon = epoch(e + 1)
        elapsed = time.perf_counter() - start
    frames = batches * batch * args.epochs
    assert math.isfinite(recon)
    print(f"torch {torch.__version__} threads {torch.get_num_threads()} float64: "
          f"{frames} frames in {elapsed:.3f} s (final reconstruction {recon:.4f})")
    print(f"torch cd1 frames/s {frames / elapsed:.0f}")


if __name__ == "__main__":
    main()
