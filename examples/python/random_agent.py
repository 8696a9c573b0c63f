#!/usr/bin/env python3
"""A random-grasp agent on binpick.PickEnv.

Each episode settles a pile and looks at it with the depth camera; the agent picks a
random pixel among the highest 2% of returns inside the bin's walls, turns it into a world
point with the camera's intrinsics and pose, and grasps there with a random closing
angle and opening. Run from the repository root:

    PYTHONPATH=build/python /usr/bin/python3 examples/python/random_agent.py --episodes 10
"""
import argparse

import numpy as np

import binpick


def random_grasp(obs, bin_, rng):
    depth, k, pose = obs["depth"], obs["intrinsics"], obs["camera_pose"]
    v, u = np.nonzero(depth > 0)
    z = depth[v, u].astype(float)
    # Back-project the returns (OpenCV pinhole) and move them into the world frame.
    cam = np.stack([(u - k["cx"]) / k["fx"] * z, (v - k["cy"]) / k["fy"] * z, z], axis=1)
    world = cam @ pose[:3, :3].T + pose[:3, 3]
    half = np.array(bin_["inner_size"]) / 2 - 0.01  # inside the walls
    world = world[(np.abs(world[:, 0]) < half[0]) & (np.abs(world[:, 1]) < half[1])]
    high = world[world[:, 2] >= np.quantile(world[:, 2], 0.98)]
    x, y, top = high[rng.integers(len(high))]
    return (x, y, top - 0.01, rng.uniform(0, np.pi), rng.uniform(0.02, 0.06))


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--scenario", default=None, help="scenario file (default paper.json)")
    parser.add_argument("--episodes", type=int, default=10)
    parser.add_argument("--seed", type=int, default=1)
    args = parser.parse_args()
    env = binpick.PickEnv(args.scenario)
    rng = np.random.default_rng(args.seed)
    successes = 0
    for episode in range(args.episodes):
        obs, info = env.reset(seed=args.seed + episode)
        action = random_grasp(obs, info["bin"], rng)
        obs, reward, terminated, truncated, info = env.step(action)
        successes += reward
        print(f"episode {episode}: {info['outcome']:<20} reward {reward:.0f}")
    print(f"{successes:.0f} of {args.episodes} random grasps succeeded")


if __name__ == "__main__":
    main()
