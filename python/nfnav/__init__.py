"""Zhu & Yang's neurofuzzy robot navigation as Gymnasium environments stepped in Rust.

>>> import nfnav
>>> env = nfnav.NavEnv(world="worlds/u_trap.ron")          # doctest: +SKIP
>>> obs, info = env.reset(seed=0)                           # doctest: +SKIP
>>> paper = nfnav.policy("paper")                           # doctest: +SKIP
>>> obs, reward, terminated, truncated, info = env.step(paper(env))  # doctest: +SKIP

Observation (float32, 14): the nine sonar ranges (m, right at -80 deg to left at +80 deg), the
target's distance (m) and bearing (rad, counter-clockwise positive), the robot's speed (m/s) and
its two measured wheel speeds (left, right, m/s). One step is one 0.1 s control period. See
docs/python.md in the repository for the reward, the seeds and the speed.
"""

from __future__ import annotations

import os
from typing import Any, Optional, Sequence, Union

import gymnasium as gym
import numpy as np
from gymnasium import spaces
from gymnasium.vector import AutoresetMode, VectorEnv
from gymnasium.vector.utils import batch_space

from . import _nfnav
from ._nfnav import MAX_ACCELERATION, MAX_WHEEL_SPEED, OBS_LEN, has_rerun, next_seed, policy_names

__all__ = [
    "NavEnv",
    "VectorNavEnv",
    "Policy",
    "policy",
    "policy_names",
    "has_rerun",
    "next_seed",
    "observation_space",
    "action_space",
    "OBSERVATION_NAMES",
    "MAX_ACCELERATION",
    "MAX_WHEEL_SPEED",
]
__version__ = _nfnav.__version__

#: What each component of an observation is.
OBSERVATION_NAMES = tuple(
    [f"sonar_{i}_m" for i in range(9)]
    + ["target_distance_m", "target_bearing_rad", "speed_m_s", "left_wheel_m_s", "right_wheel_m_s"]
)

_SONAR_MAX = 2.55


def observation_space() -> spaces.Box:
    """The observation space: sonar ranges within [0, 2.55] m, the target's distance within
    [0, 1000] m, its bearing within [-pi, pi] rad, speeds within +-1 m/s (the motors hold
    +-0.15 m/s)."""
    low = np.array([0.0] * 9 + [0.0, -np.pi, -1.0, -1.0, -1.0], dtype=np.float32)
    high = np.array([_SONAR_MAX] * 9 + [1000.0, np.pi, 1.0, 1.0, 1.0], dtype=np.float32)
    return spaces.Box(low, high, dtype=np.float32)


def action_space(action: str = "accelerations") -> spaces.Box:
    """The action space: two wheel accelerations within +-1.5 m/s^2, or two wheel speeds within
    +-0.15 m/s (left, right)."""
    if action == "accelerations":
        bound = MAX_ACCELERATION
    elif action == "wheel_speeds":
        bound = MAX_WHEEL_SPEED
    else:
        raise ValueError(f'action must be "accelerations" or "wheel_speeds", got {action!r}')
    return spaces.Box(-bound, bound, shape=(2,), dtype=np.float32)


def _path(p: Optional[Union[str, os.PathLike]]) -> Optional[str]:
    return None if p is None else os.fspath(p)


class NavEnv(gym.Env):
    """One robot in a world of the crate (or one world of a suite per episode).

    Args:
        world: a world file (``.ron``).
        suite: a suite instead: a directory of worlds, or a suite manifest.
        noise: ``"off"``, ``"typical"``, a noise RON file, or None for each world's own section.
        action: ``"accelerations"`` (m/s^2, the paper's outputs) or ``"wheel_speeds"`` (m/s).
        expert: a controller's name (``"robust"``...): ``info["expert_action"]`` is then what it
            would do in the state the step ends in.
        time_limit: overrides the worlds' time limits, s (``truncated`` at the limit).
        physics_dt: the physics step, s (0.01: ten per 0.1 s period, as every figure of the
            crate; larger is faster and coarser).
        wheel_axes_tolerance: re-anchor the wheel joints only when they lag the heading by more
            than this, rad (``nfnav run --wheel-axes-tolerance``); 0 re-anchors every step
            (exact axes, slower, slightly different trajectories).
        reward_progress, reward_contact, reward_reach, reward_time: the reward's weights.
        render_mode: ``"rgb_array"`` (a raster of the world) or ``"rerun"`` (records each
            episode to ``rrd``, where nfnav is built with Rerun).
        rrd: the recording's file for ``render_mode="rerun"``.
    """

    metadata = {"render_modes": ["rgb_array", "rerun"], "render_fps": 10}

    def __init__(
        self,
        world: Optional[Union[str, os.PathLike]] = None,
        suite: Optional[Union[str, os.PathLike]] = None,
        noise: Optional[str] = None,
        action: str = "accelerations",
        expert: Optional[str] = None,
        time_limit: Optional[float] = None,
        physics_dt: float = 0.01,
        wheel_axes_tolerance: float = 0.001,
        reward_progress: float = 10.0,
        reward_contact: float = 10.0,
        reward_reach: float = 10.0,
        reward_time: float = 0.1,
        render_mode: Optional[str] = None,
        render_size: int = 400,
        rrd: Optional[Union[str, os.PathLike]] = None,
    ):
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(f"render_mode must be one of {self.metadata['render_modes']}, got {render_mode!r}")
        if render_mode == "rerun":
            if rrd is None:
                raise ValueError('render_mode="rerun" records to a file: give rrd="OUT.rrd"')
        elif rrd is not None:
            raise ValueError('rrd= is for render_mode="rerun"')
        self._core = _nfnav.CoreEnv(
            world=_path(world),
            suite=_path(suite),
            noise=None if noise is None else os.fspath(noise),
            action=action,
            expert=expert,
            time_limit=time_limit,
            physics_dt=physics_dt,
            wheel_axes_tolerance=wheel_axes_tolerance,
            reward_progress=reward_progress,
            reward_contact=reward_contact,
            reward_reach=reward_reach,
            reward_time=reward_time,
            keep_trail=render_mode == "rgb_array",
            rrd=_path(rrd),
        )
        self.action_mode = action
        self.render_mode = render_mode
        self.render_size = render_size
        self.observation_space = observation_space()
        self.action_space = action_space(action)
        self._seed: Optional[int] = None

    @property
    def num_worlds(self) -> int:
        """The number of worlds the episodes are drawn from."""
        return self._core.num_worlds

    @property
    def world_id(self) -> Optional[str]:
        """The episode's world (its file, or a generated world's name)."""
        return self._core.world_id

    @property
    def time(self) -> float:
        """Simulated time of the episode, s."""
        return self._core.time

    def reset(self, *, seed: Optional[int] = None, options: Optional[dict] = None):
        """Starts an episode. ``seed`` picks the world (seed modulo the number of worlds) and
        draws the sensor noise; without one, the seed after the last one (``next_seed``), or a
        random one for the first episode. ``options={"world": i}`` chooses world i instead."""
        super().reset(seed=seed)
        if seed is not None:
            episode_seed = int(seed)
        elif self._seed is not None:
            episode_seed = next_seed(self._seed)
        else:
            episode_seed = int(self.np_random.integers(0, 2**63))
        world = None
        if options:
            unknown = set(options) - {"world"}
            if unknown:
                raise ValueError(f"unknown reset options {sorted(unknown)} (there is: world)")
            world = options.get("world")
        obs = self._core.reset(episode_seed, world)
        self._seed = episode_seed
        return obs, {"seed": episode_seed, "world": self._core.world_id, "distance_m": self._core.distance}

    def step(self, action):
        obs, reward, terminated, truncated, info = self._core.step(np.asarray(action, dtype=np.float64))
        return obs, reward, terminated, truncated, info

    def expert_action(self) -> np.ndarray:
        """The expert's action for this period (NaN without an expert)."""
        return self._core.expert_action()

    def outcome(self) -> Optional[dict]:
        """The episode's outcome fields once it has ended, else None."""
        return self._core.outcome()

    def render(self):
        if self.render_mode == "rgb_array":
            return self._core.render(self.render_size)
        return None

    def close(self):
        self._core.close()


class VectorNavEnv(VectorEnv):
    """``num_envs`` environments stepped together in Rust, in parallel on every core: one call per
    step for all of them, numpy arrays in and out.

    Takes NavEnv's settings (not its render modes). Autoreset: the next-step mode
    (``metadata["autoreset_mode"]``): the step after an environment's episode ended resets it,
    with the seed after its last (``next_seed``), ignores its action and returns its first
    observation, reward 0. ``info`` has ``seed``, ``expert_action`` (with an expert) and, for the
    environments whose episode ended in this step, the outcome fields (masks ``_reached``...).
    """

    metadata = {"autoreset_mode": AutoresetMode.NEXT_STEP, "render_modes": []}

    def __init__(
        self,
        num_envs: int,
        world: Optional[Union[str, os.PathLike]] = None,
        suite: Optional[Union[str, os.PathLike]] = None,
        noise: Optional[str] = None,
        action: str = "accelerations",
        expert: Optional[str] = None,
        time_limit: Optional[float] = None,
        physics_dt: float = 0.01,
        wheel_axes_tolerance: float = 0.001,
        reward_progress: float = 10.0,
        reward_contact: float = 10.0,
        reward_reach: float = 10.0,
        reward_time: float = 0.1,
    ):
        self._core = _nfnav.CoreVecEnv(
            num_envs,
            world=_path(world),
            suite=_path(suite),
            noise=None if noise is None else os.fspath(noise),
            action=action,
            expert=expert,
            time_limit=time_limit,
            physics_dt=physics_dt,
            wheel_axes_tolerance=wheel_axes_tolerance,
            reward_progress=reward_progress,
            reward_contact=reward_contact,
            reward_reach=reward_reach,
            reward_time=reward_time,
        )
        self.num_envs = num_envs
        self.action_mode = action
        self.render_mode = None
        self.single_observation_space = observation_space()
        self.single_action_space = action_space(action)
        self.observation_space = batch_space(self.single_observation_space, num_envs)
        self.action_space = batch_space(self.single_action_space, num_envs)

    def reset(self, *, seed: Optional[Union[int, Sequence[int]]] = None, options: Optional[dict] = None):
        """Starts an episode everywhere: environment i with ``seed + i`` (or ``seed[i]``)."""
        if options:
            raise ValueError("VectorNavEnv.reset takes no options")
        if seed is None:
            super().reset(seed=None)
            seeds = [int(s) for s in self.np_random.integers(0, 2**63, size=self.num_envs)]
        elif isinstance(seed, (int, np.integer)):
            super().reset(seed=int(seed))
            seeds = [int(seed) + i for i in range(self.num_envs)]
        else:
            seeds = [int(s) for s in seed]
            super().reset(seed=seeds[0] if seeds else None)
        obs = self._core.reset(seeds)
        return obs, {"seed": np.array(seeds, dtype=np.uint64)}

    def step(self, actions):
        obs, reward, terminated, truncated, info = self._core.step(np.asarray(actions, dtype=np.float64))
        ended = info.pop("ended")
        if ended.any():
            for key in ("reached", "collisions", "time_s", "path_length_m", "final_distance_m", "min_clearance_m"):
                info["_" + key] = ended
        return obs, reward, terminated, truncated, info

    def expert_actions(self) -> np.ndarray:
        """The experts' actions for this period, one row per environment."""
        return self._core.expert_actions()


class Policy:
    """A controller of the crate as a policy: ``policy(env)`` is the action it takes on the
    environment's robot now, in the environment's action mode; ``policy(vector_env)`` one row
    per environment. It reads the environment's state at full precision (this period's readings,
    the previous command, the time) — what the simulator's driver plugin hands the controller —
    not the float32 observation, so the ``paper`` policy drives an episode exactly as
    ``nfnav run`` does. Each environment's episode gets a fresh controller."""

    def __init__(self, name: str, config_file: Optional[Union[str, os.PathLike]] = None):
        self._core = _nfnav.CorePolicy(name, config_file=_path(config_file))
        self.name = name

    def __call__(self, env) -> np.ndarray:
        inner = getattr(env, "unwrapped", env)
        if isinstance(inner, NavEnv):
            return self._core.act(inner._core)
        if isinstance(inner, VectorNavEnv):
            return self._core.act_vector(inner._core)
        raise TypeError(f"a policy acts on a NavEnv or a VectorNavEnv, not {type(env).__name__}")

    def __repr__(self) -> str:
        return f"nfnav.policy({self.name!r})"


def policy(name: str, config_file: Optional[Union[str, os.PathLike]] = None) -> Policy:
    """The crate's controller ``name`` (see ``policy_names()``: paper, robust, bug2, vfh, dwa,
    apf) as a policy; ``config_file`` holds its settings as RON (robust and the baselines)."""
    return Policy(name, config_file)
