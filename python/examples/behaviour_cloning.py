"""Behaviour cloning of the robust navigator, with DAgger, in nfnav's vector environment.

A small MLP (numpy only: 14 observations -> 64 -> 64 -> 2 wheel speeds) learns the robust
navigator's wheel speeds from the environment's `expert_action`. Round 0 records the expert
driving; each later round lets the learned policy drive and records what the expert would have
done in the states it reached (DAgger), and the network is retrained on everything so far. After
each round the policy is measured on a held-out generated suite (clutter worlds of another seed
than the training ones) beside the `paper` and `robust` navigators on the same worlds.

    pip install ./python matplotlib
    python python/examples/behaviour_cloning.py --out docs/img/python-bc-learning-curve.png

Takes a few minutes on two cores with the release wheel. Not a test; docs/python.md gives its
result.
"""

from __future__ import annotations

import argparse
import json
import tempfile
import time
from pathlib import Path

import numpy as np

import nfnav

ROOT = Path(__file__).resolve().parents[2]
TRAIN_SUITE = ROOT / "worlds" / "suites" / "clutter.ron"  # clutter, seed 1, 100 worlds
SCALE = np.array([2.55] * 9 + [10.0, np.pi, 0.15, 0.15, 0.15], dtype=np.float32)


class MLP:
    """tanh MLP with a tanh output scaled to the wheel-speed bound, trained by Adam on MSE."""

    def __init__(self, sizes, seed=0):
        rng = np.random.default_rng(seed)
        self.params = []
        for a, b in zip(sizes[:-1], sizes[1:]):
            self.params += [rng.normal(0, 1 / np.sqrt(a), (a, b)).astype(np.float32), np.zeros(b, np.float32)]
        self.m = [np.zeros_like(p) for p in self.params]
        self.v = [np.zeros_like(p) for p in self.params]
        self.t = 0

    def forward(self, x):
        hs = [x]
        for i in range(0, len(self.params), 2):
            x = np.tanh(x @ self.params[i] + self.params[i + 1])
            hs.append(x)
        return x, hs

    def __call__(self, obs):
        return self.forward(obs / SCALE)[0] * nfnav.MAX_WHEEL_SPEED

    def train_step(self, x, y, lr=1e-3):
        out, hs = self.forward(x)
        err = out - y
        loss = float(np.mean(err**2))
        grad = 2 * err / err.size
        grads = []
        for i in reversed(range(0, len(self.params), 2)):
            grad = grad * (1 - hs[i // 2 + 1] ** 2)
            grads = [hs[i // 2].T @ grad, grad.sum(0)] + grads
            grad = grad @ self.params[i].T
        self.t += 1
        for k, (p, g) in enumerate(zip(self.params, grads)):
            self.m[k] = 0.9 * self.m[k] + 0.1 * g
            self.v[k] = 0.999 * self.v[k] + 0.001 * g * g
            mh = self.m[k] / (1 - 0.9**self.t)
            vh = self.v[k] / (1 - 0.999**self.t)
            p -= lr * mh / (np.sqrt(vh) + 1e-8)
        return loss

    def fit(self, obs, act, epochs, batch=256, seed=0):
        rng = np.random.default_rng(seed)
        x = obs / SCALE
        y = np.clip(act / nfnav.MAX_WHEEL_SPEED, -0.999, 0.999)
        losses = []
        for _ in range(epochs):
            order = rng.permutation(len(x))
            epoch = [self.train_step(x[order[i : i + batch]], y[order[i : i + batch]]) for i in range(0, len(x), batch)]
            losses.append(float(np.mean(epoch)))
        return losses


def collect(venv, learner, steps, seed):
    """`steps` vector steps: the expert drives (learner None) or the learner does; the expert's
    actions label every state."""
    obs, _ = venv.reset(seed=seed)
    xs, ys = [], []
    for _ in range(steps):
        expert = venv.expert_actions()
        xs.append(obs)
        ys.append(expert)
        action = expert if learner is None else learner(obs)
        obs, _, _, _, _ = venv.step(action)
    return np.concatenate(xs), np.concatenate(ys).astype(np.float32)


def evaluate(suite, act, n_worlds, max_steps=20000):
    """One episode in each of the suite's first `n_worlds` worlds: success rate, contacts, mean
    time of the reached. `act(venv, obs)` gives the actions."""
    venv = nfnav.VectorNavEnv(n_worlds, suite=suite, action="wheel_speeds")
    obs, _ = venv.reset(seed=0)  # environment i: seed i, world i
    done = np.zeros(n_worlds, dtype=bool)
    reached = np.zeros(n_worlds, dtype=bool)
    contact = np.zeros(n_worlds, dtype=bool)
    times = np.full(n_worlds, np.nan)
    for _ in range(max_steps):
        obs, _, term, trunc, info = venv.step(act(venv, obs))
        ended = (term | trunc) & ~done
        if ended.any():
            reached[ended] = info["reached"][ended]
            contact[ended] = info["collisions"][ended] > 0
            times[ended] = info["time_s"][ended]
            done |= ended
        if done.all():
            break
    ok = reached
    return {
        "success": float(ok.mean()),
        "contact": float(contact.mean()),
        "mean_time_s": float(np.nanmean(np.where(ok, times, np.nan))) if ok.any() else None,
    }


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--envs", type=int, default=32)
    parser.add_argument("--steps", type=int, default=1500, help="vector steps per round")
    parser.add_argument("--rounds", type=int, default=5, help="round 0 (the expert's) and DAgger rounds")
    parser.add_argument("--epochs", type=int, default=15)
    parser.add_argument("--heldout-seed", type=int, default=2027)
    parser.add_argument("--heldout", type=int, default=30, help="held-out worlds")
    parser.add_argument("--out", type=Path, help="the learning curve's PNG")
    parser.add_argument("--json", type=Path, help="the results as JSON")
    parser.add_argument("--replot", type=Path, help="only draw --out from a --json file written before")
    args = parser.parse_args()
    if args.replot:
        plot(json.loads(args.replot.read_text()), args.out)
        return

    with tempfile.TemporaryDirectory() as tmp:
        # The same worlds as `nfnav generate clutter --seed 2027 --count 30 -o DIR`.
        heldout = Path(tmp) / "heldout.ron"
        heldout.write_text(
            f'Suite(name: "clutter-heldout", worlds: [Generate(kind: Clutter(()), seed: {args.heldout_seed}, count: {args.heldout})])\n'
        )
        start = time.perf_counter()
        baselines = {}
        for name in ("paper", "robust"):
            pol = nfnav.policy(name)
            baselines[name] = evaluate(heldout, lambda venv, obs, pol=pol: pol(venv), args.heldout)
            print(f"{name:>8}: {baselines[name]}", flush=True)

        venv = nfnav.VectorNavEnv(args.envs, suite=TRAIN_SUITE, action="wheel_speeds", expert="robust")
        net = MLP([14, 64, 64, 2])
        data_x, data_y = [], []
        curve, losses = [], []
        for r in range(args.rounds):
            x, y = collect(venv, None if r == 0 else net, args.steps, seed=1000 * r)
            data_x.append(x)
            data_y.append(y)
            X, Y = np.concatenate(data_x), np.concatenate(data_y)
            losses += net.fit(X, Y, args.epochs, seed=r)
            result = evaluate(heldout, lambda venv, obs: net(obs), args.heldout)
            result.update(round=r, samples=len(X), loss=losses[-1])
            curve.append(result)
            print(f"round {r}: {len(X)} samples, loss {losses[-1]:.4f}, held-out {result}", flush=True)
        elapsed = time.perf_counter() - start

    out = {"baselines": baselines, "curve": curve, "losses": losses, "seconds": elapsed, "args": {
        k: (str(v) if isinstance(v, Path) else v) for k, v in vars(args).items()}}
    print(f"{elapsed:.0f} s")
    if args.json:
        args.json.write_text(json.dumps(out, indent=2))
    if args.out:
        plot(out, args.out)


def plot(out: dict, path: Path) -> None:
    """The learning curve: held-out success per round beside the navigators', and the loss."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    curve, baselines, losses, a_ = out["curve"], out["baselines"], out["losses"], out["args"]
    fig, (a, b) = plt.subplots(1, 2, figsize=(10, 3.8))
    samples = [c["samples"] / 1000 for c in curve]
    a.plot(samples, [100 * c["success"] for c in curve], "o-", label="learned MLP (BC, then DAgger)")
    for name, style, colour in (("robust", "--", "k"), ("paper", ":", "grey")):
        a.axhline(100 * baselines[name]["success"], linestyle=style, color=colour, label=name)
    a.set_xlabel("expert-labelled samples (thousands; round 0 the expert's, then DAgger)")
    a.set_ylabel(f"reached, % of {a_['heldout']} held-out worlds")
    a.set_ylim(0, 100)
    a.legend(loc="center right")
    a.set_title(f"Held-out clutter worlds (seed {a_['heldout_seed']})")
    b.plot(np.arange(1, len(losses) + 1), losses)
    b.set_yscale("log")
    b.set_xlabel(f"epoch ({a_['epochs']} per round, on all samples so far)")
    b.set_ylabel("training MSE (normalised wheel speeds)")
    b.set_title("Training loss")
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110)
    print(f"wrote {path}")

if __name__ == "__main__":
    main()
