"""How often legged_gym's terrain curriculum would demote a body that tracks every command
exactly, under configs/quad_loco_small.toml's commands (README, "The locomotion curriculum").

The rule: up a level past 0.8 x half the 10 m subfield walked from the start (an episode ends
4.5 m out), down a level below 0.5 x the commanded path length |v| T. Commands (v_x, v_y, w_z)
are uniform in [-1, 1] m/s, [-0.5, 0.5] m/s, [-1, 1] rad/s, planar parts under 0.2 m/s zeroed,
resampled every 10 s of a 20 s episode; `--heading` draws legged_gym's heading commands
instead (w_z = clip(0.5 x heading error, -1, 1)). Plain Python, no dependencies:

    python3 tools/curriculum_bias.py [--heading] [--episodes 3000]
"""

import argparse
import math
import random


def episode(rng, heading, seconds=20.0, resample=10.0, dt=0.02):
    """(distance from the start, commanded path length) of one perfectly tracked episode."""
    x = y = yaw = path = 0.0
    for _ in range(int(seconds / resample)):
        vx, vy = rng.uniform(-1, 1), rng.uniform(-0.5, 0.5)
        wz, target = rng.uniform(-1, 1), rng.uniform(-math.pi, math.pi)
        if math.hypot(vx, vy) < 0.2:
            vx = vy = 0.0
        for _ in range(int(resample / dt)):
            if heading:
                error = (target - yaw + math.pi) % (2 * math.pi) - math.pi
                wz = max(-1.0, min(1.0, 0.5 * error))
            yaw += wz * dt
            x += (math.cos(yaw) * vx - math.sin(yaw) * vy) * dt
            y += (math.sin(yaw) * vx + math.cos(yaw) * vy) * dt
            path += math.hypot(vx, vy) * dt
            if math.hypot(x, y) > 4.5:
                return math.hypot(x, y), path
    return math.hypot(x, y), path


def main():
    a = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    a.add_argument("--heading", action="store_true", help="legged_gym's heading commands")
    a.add_argument("--episodes", type=int, default=3000)
    a.add_argument("--seed", type=int, default=0)
    args = a.parse_args()
    rng = random.Random(args.seed)
    up = down = 0
    for _ in range(args.episodes):
        walked, path = episode(rng, args.heading)
        if walked > 0.8 * 5.0:
            up += 1
        elif walked < 0.5 * path:
            down += 1
    n = args.episodes
    print(f"promoted {100 * up / n:.1f} %, demoted {100 * down / n:.1f} % of {n} episodes")


if __name__ == "__main__":
    main()
