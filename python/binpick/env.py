"""PickEnv: a Gymnasium-style bin-picking environment (no gymnasium dependency)."""
import numpy as np

from ._binpick import Cell


class PickEnv:
    """Top-down two-finger picks from a settled pile, seen by the scenario's depth camera.

    ``reset(seed=S)`` settles the pile of trial ``index`` (default 0, or
    ``options={"index": I}``) of a ``binpick trials --seed S`` run and returns
    ``(observation, info)``. ``step(action)`` executes one grasp, ``action = (x, y, z,
    theta, opening)`` in the world frame (metres, radians): the fingertips' centre at the
    end of the descent, the closing direction ``(-sin theta, cos theta, 0)`` and the
    part's width across the grasp; it returns ``(observation, reward, terminated,
    truncated, info)`` with reward 1.0 on success.

    mode "pick": one pick per episode. mode "clear": pick until the bin is empty,
    ``max_failures`` picks in a row fail, or physics fails (parts that leave the bin are
    parked far away between picks); ``max_steps`` truncates.

    The observation is a dict: depth (H x W float32, metres, 0 = no return),
    intrinsics (width, height, fx, fy, cx, cy), camera_pose (4 x 4, camera to world,
    OpenCV axes), and with ``laser=True`` also laser, a function measuring an N x 2 array
    of (x, y) with the laser sensor (returning points N x 3, valid, time_s).
    reset's info holds the pile's status, the parts in the bin, and the scenario's bin
    and gripper sections. Everything is deterministic for a seed.
    """

    metadata = {"render_modes": ["rgb_array"]}

    def __init__(self, scenario=None, mode="pick", max_failures=5, max_steps=50, laser=False,
                 render_mode=None):
        if mode not in ("pick", "clear"):
            raise ValueError(f"mode: expected 'pick' or 'clear', got {mode!r}")
        self.cell = Cell(scenario)
        self.mode = mode
        self.max_failures = int(max_failures)
        self.max_steps = int(max_steps)
        self.laser = bool(laser)
        self.render_mode = render_mode
        self.pile = None
        scenario_dict = self.cell.scenario.to_dict()
        self._bin = scenario_dict["bin"]  # inner_size, height, ... (floor at z = 0)
        self._gripper = scenario_dict["gripper"]
        self._seed = 0
        self._steps = 0
        self._failures = 0

    def _observe(self):
        seed = None if self._steps == 0 else self._stream() + 3
        frame = self.pile.capture(seed=seed)
        obs = {"depth": frame["depth"], "intrinsics": frame["intrinsics"],
               "camera_pose": frame["camera_pose"]}
        if self.laser:
            sensor = self.pile.laser(seed=None if self._steps == 0 else self._stream() + 1)
            obs["laser"] = lambda xy: sensor.measure(np.asarray(xy, dtype=float))
        return obs

    def _stream(self):
        # Every pick's random streams come from (seed, index, step) alone.
        return (self._seed * 1000003 + self._index * 1009 + self._steps) % (1 << 63)

    def _parts_in_bin(self):
        return int(np.count_nonzero(self.pile.truth["in_bin"]))

    def reset(self, seed=None, options=None):
        """Settles a new pile; returns (observation, info)."""
        self._seed = self._seed + 1 if seed is None else int(seed)
        self._index = int((options or {}).get("index", 0))
        self._steps = 0
        self._failures = 0
        self.pile = self.cell.settle(self._seed, self._index)
        info = {"pile_status": self.pile.status, "parts_in_bin": self._parts_in_bin(),
                "seed": self._seed, "index": self._index, "bin": self._bin,
                "gripper": self._gripper}
        return self._observe(), info

    def step(self, action):
        """Executes one grasp (x, y, z, theta, opening)."""
        if self.pile is None:
            raise RuntimeError("PickEnv.step before reset")
        action = np.asarray(action, dtype=float).reshape(5)
        record = self.pile.execute(grasp=action, stream_seed=self._stream())
        self._steps += 1
        outcome = record["outcome"]
        success = outcome == "success"
        self._failures = 0 if success else self._failures + 1
        if self.mode == "clear":
            self.pile.park_out_of_bin()
        left = self._parts_in_bin()
        if self.mode == "pick":
            terminated = True
        else:
            terminated = (left == 0 or self._failures >= self.max_failures
                          or outcome == "physics_failure")
        truncated = not terminated and self._steps >= self.max_steps
        info = {"outcome": outcome, "slip_mm": record["slip_mm"], "slip_deg": record["slip_deg"],
                "points": record["points"], "detail": record["detail"],
                "parts_in_bin": left, "record": record}
        return self._observe(), (1.0 if success else 0.0), terminated, truncated, info

    def render(self):
        """An RGB snapshot (H x W x 3 uint8) of the current state."""
        return None if self.pile is None else self.pile.render(view="oblique")

    def close(self):
        self.pile = None
