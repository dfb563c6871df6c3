"""One rsl_rl-style PPO epoch in PyTorch, the same work as `xnav bench learner`, for comparing
the two on one machine. Not part of the project's build; run it from a scratch venv:

    python3 -m venv /tmp/torchvenv
    /tmp/torchvenv/bin/pip install torch --index-url https://download.pytorch.org/whl/cpu
    /tmp/torchvenv/bin/python benches/ppo_epoch.py --obs 456 --hidden 64 64 64 --threads 2

The epoch: `samples` random rows in `minibatches` shuffled minibatches; each minibatch runs the
actor and the critic MLPs forward, the clipped surrogate, the clipped value loss and the entropy
bonus, backward, a clip of the global gradient norm to 1.0, and an Adam step (rsl_rl's `ppo.py`).
It prints samples per second of the fastest of `epochs` timed epochs.
"""

import argparse
import json
import math
import time

import torch
from torch import nn


def mlp(inp, hidden, out, act):
    layers, width = [], inp
    for h in hidden:
        layers += [nn.Linear(width, h), act()]
        width = h
    layers.append(nn.Linear(width, out))
    return nn.Sequential(*layers)


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--obs", type=int, default=456)
    p.add_argument("--actions", type=int, default=2)
    p.add_argument("--hidden", type=int, nargs="+", default=[64, 64, 64])
    p.add_argument("--activation", choices=["relu", "elu"], default="relu")
    p.add_argument("--samples", type=int, default=24576)
    p.add_argument("--minibatches", type=int, default=4)
    p.add_argument("--epochs", type=int, default=5)
    p.add_argument("--threads", type=int, default=2)
    a = p.parse_args()
    torch.set_num_threads(a.threads)
    torch.manual_seed(0)
    act = nn.ReLU if a.activation == "relu" else nn.ELU
    actor = mlp(a.obs, a.hidden, a.actions, act)
    critic = mlp(a.obs, a.hidden, 1, act)
    log_std = nn.Parameter(torch.zeros(a.actions))
    params = list(actor.parameters()) + list(critic.parameters()) + [log_std]
    opt = torch.optim.Adam(params, lr=1e-3)

    n = a.samples
    obs = torch.rand(n, a.obs) * 2 - 1
    actions = torch.rand(n, a.actions) * 2 - 1
    old_lp = torch.full((n,), -2.0)
    adv = torch.randn(n)
    old_v = torch.zeros(n)
    ret = torch.randn(n)
    half_ln_2pi = 0.5 * math.log(2 * math.pi)

    def epoch():
        order = torch.randperm(n)
        batch = n // a.minibatches
        for k in range(a.minibatches):
            idx = order[k * batch:(k + 1) * batch]
            o, ac = obs[idx], actions[idx]
            mean = actor(o)
            z = (ac - mean) / log_std.exp()
            lp = (-0.5 * z * z - log_std - half_ln_2pi).sum(-1)
            ratio = (lp - old_lp[idx]).exp()
            surr = torch.max(-adv[idx] * ratio, -adv[idx] * ratio.clamp(0.8, 1.2)).mean()
            v = critic(o).squeeze(-1)
            v_clip = old_v[idx] + (v - old_v[idx]).clamp(-0.2, 0.2)
            vl = torch.max((v - ret[idx]) ** 2, (v_clip - ret[idx]) ** 2).mean()
            ent = (log_std + 0.5 + half_ln_2pi).sum()
            loss = surr + vl - 0.01 * ent
            opt.zero_grad()
            loss.backward()
            nn.utils.clip_grad_norm_(params, 1.0)
            opt.step()

    epoch()
    times = []
    for _ in range(a.epochs):
        t = time.perf_counter()
        epoch()
        times.append(time.perf_counter() - t)
    print(json.dumps({
        "bench": "pytorch_ppo_epoch",
        "torch": torch.__version__,
        "observation": a.obs,
        "hidden": a.hidden,
        "activation": a.activation,
        "samples": n,
        "minibatches": a.minibatches,
        "threads": a.threads,
        "epoch_s": times,
        "samples_per_s": n / min(times),
    }))


if __name__ == "__main__":
    main()
