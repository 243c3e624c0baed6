#!/usr/bin/env python3
"""The same DDPG update as `agv bench learner` in PyTorch (CPU, one thread):
critic step, actor step through the critic, Polyak update of both targets,
batch 256 sampled from a 100k replay, state 52, action 4, hidden 128x128.
Prints one JSON line with updates_per_s."""
import argparse
import copy
import json
import time

import torch

p = argparse.ArgumentParser()
p.add_argument("--hidden", type=int, default=128)
p.add_argument("--batch", type=int, default=256)
p.add_argument("--seconds", type=float, default=10.0)
args = p.parse_args()
torch.set_num_threads(1)
torch.manual_seed(0)
S, A, H, B = 52, 4, args.hidden, args.batch


def mlp(i, o, out_act):
    layers = [torch.nn.Linear(i, H), torch.nn.ReLU(), torch.nn.Linear(H, H), torch.nn.ReLU(), torch.nn.Linear(H, o)]
    if out_act:
        layers.append(out_act)
    return torch.nn.Sequential(*layers)


actor, critic = mlp(S, A, torch.nn.Tanh()), mlp(S + A, 1, None)
actor_t, critic_t = copy.deepcopy(actor), copy.deepcopy(critic)
opt_a = torch.optim.Adam(actor.parameters(), lr=1e-3)
opt_c = torch.optim.Adam(critic.parameters(), lr=1e-3)
N = 100000
rs, ra, rr, rs2, rd = torch.rand(N, S), torch.rand(N, A) * 2 - 1, torch.rand(N, 1), torch.rand(N, S), (torch.rand(N, 1) < 0.02).float()


def update():
    idx = torch.randint(0, N, (B,))
    s, a, r, s2, d = rs[idx], ra[idx], rr[idx], rs2[idx], rd[idx]
    with torch.no_grad():
        y = r + 0.99 * (1 - d) * critic_t(torch.cat([s2, actor_t(s2)], 1))
    loss_c = ((critic(torch.cat([s, a], 1)) - y) ** 2).mean()
    opt_c.zero_grad()
    loss_c.backward()
    opt_c.step()
    loss_a = -critic(torch.cat([s, actor(s)], 1)).mean()
    opt_a.zero_grad()
    loss_a.backward()
    opt_a.step()
    with torch.no_grad():
        for net, tgt in ((actor, actor_t), (critic, critic_t)):
            for p_, pt in zip(net.parameters(), tgt.parameters()):
                pt.mul_(0.995).add_(0.005 * p_)


for _ in range(50):
    update()
n, t0 = 0, time.perf_counter()
while time.perf_counter() - t0 < args.seconds:
    update()
    n += 1
print(json.dumps({"name": f"torch_ddpg/{H}x{B}", "updates_per_s": n / (time.perf_counter() - t0), "torch": torch.__version__}))
