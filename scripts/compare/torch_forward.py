#!/usr/bin/env python3
"""Per-call latency of the same MLPs in PyTorch (CPU, one thread, batch 1,
no_grad), the figure `agv bench runtime` is compared with in the README.
Needs Debian's python3-torch (scripts/setup-compare). Prints JSON lines."""
import json
import time

import torch

torch.set_num_threads(1)
torch.manual_seed(0)

for sizes in ([48, 64, 64, 4], [48, 128, 128, 4], [64, 256, 256, 4]):
    layers = []
    for i in range(3):
        layers.append(torch.nn.Linear(sizes[i], sizes[i + 1]))
        layers.append(torch.nn.ReLU() if i < 2 else torch.nn.Tanh())
    net = torch.nn.Sequential(*layers).eval()
    x = torch.full((1, sizes[0]), 0.25)
    samples = []
    with torch.no_grad():
        for _ in range(2000):
            net(x)
        for _ in range(20000):
            t0 = time.perf_counter_ns()
            net(x)
            samples.append((time.perf_counter_ns() - t0) / 1000.0)
    samples.sort()
    print(json.dumps({"name": "torch_forward/" + "-".join(map(str, sizes)), "p50_us": samples[len(samples) // 2],
                      "p99_us": samples[int(0.99 * (len(samples) - 1))], "torch": torch.__version__}))
