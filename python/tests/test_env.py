"""What must hold of the Python package (issue 37): Gymnasium's checker, determinism, the vector
environment against single ones, the paper policy against `nfnav run`, errors as exceptions."""

import json
import math
import os
import subprocess
from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import nfnav

ROOT = Path(__file__).resolve().parents[2]
U_TRAP = ROOT / "worlds" / "u_trap.ron"
MOVING = ROOT / "worlds" / "moving_obstacles.ron"
PAPER_SUITE = ROOT / "worlds" / "suites" / "paper.ron"


def nfnav_run_json(world: Path) -> dict:
    """`nfnav run WORLD --json`: the binary NFNAV_BIN names, else the repository's through cargo."""
    binary = os.environ.get("NFNAV_BIN")
    args = ["run", str(world), "--json"]
    if binary:
        cmd = [binary, *args]
    else:
        cmd = ["cargo", "run", "--quiet", "--bin", "nfnav", "--", *args]
    out = subprocess.run(cmd, cwd=ROOT, check=True, capture_output=True, text=True, timeout=3600)
    return json.loads(out.stdout)


@pytest.mark.parametrize("action", ["accelerations", "wheel_speeds"])
def test_check_env_passes(action):
    env = nfnav.NavEnv(world=U_TRAP, action=action)
    check_env(env, skip_render_check=True)
    env = nfnav.NavEnv(world=U_TRAP, action=action, render_mode="rgb_array")
    check_env(env.unwrapped)


def test_spaces_are_the_documented_ones():
    env = nfnav.NavEnv(world=U_TRAP)
    assert env.observation_space.shape == (14,) and env.observation_space.dtype == np.float32
    assert env.action_space.shape == (2,) and env.action_space.dtype == np.float32
    assert np.allclose(env.action_space.high, 1.5)
    assert np.allclose(nfnav.NavEnv(world=U_TRAP, action="wheel_speeds").action_space.high, 0.15)
    obs, info = env.reset(seed=0)
    assert obs.dtype == np.float32 and obs.shape == (14,)
    assert obs in env.observation_space
    # u_trap: the target 4 m or so ahead of the robot, which stands still.
    assert obs[9] > 1.0 and obs[11] == 0.0
    assert len(nfnav.OBSERVATION_NAMES) == 14


def test_same_seed_same_actions_same_observations():
    def episode(seed):
        env = nfnav.NavEnv(suite=PAPER_SUITE, noise="typical", time_limit=20.0)
        obs, _ = env.reset(seed=seed)
        rng = np.random.default_rng(7)
        trace = [obs]
        for _ in range(150):
            obs, reward, terminated, truncated, _ = env.step(rng.uniform(-1.5, 1.5, 2))
            trace.append(obs)
            trace.append(np.array([reward], dtype=np.float32))
            if terminated or truncated:
                obs, _ = env.reset()
                trace.append(obs)
        return np.concatenate(trace)

    a, b = episode(3), episode(3)
    assert np.array_equal(a, b)
    assert not np.array_equal(a, episode(4))


def test_seed_picks_the_world():
    env = nfnav.NavEnv(suite=PAPER_SUITE)
    n = env.num_worlds
    assert n > 1
    worlds = {env.reset(seed=s)[1]["world"] for s in range(n)}
    assert len(worlds) == n
    assert env.reset(seed=1)[1]["world"] == env.reset(seed=1 + n)[1]["world"]
    assert env.reset(seed=0, options={"world": 1})[1]["world"] == env.reset(seed=1)[1]["world"]


def test_vector_env_equals_single_envs_step_for_step():
    n, seed = 5, 11
    kw = dict(suite=PAPER_SUITE, noise="typical", time_limit=4.0)
    venv = nfnav.VectorNavEnv(n, **kw)
    assert venv.metadata["autoreset_mode"] == gym.vector.AutoresetMode.NEXT_STEP
    singles = [nfnav.NavEnv(**kw) for _ in range(n)]
    vobs, _ = venv.reset(seed=seed)
    sobs = np.array([e.reset(seed=seed + i)[0] for i, e in enumerate(singles)])
    assert np.array_equal(vobs, sobs)
    rng = np.random.default_rng(0)
    ended = np.zeros(n, dtype=bool)
    resets = 0
    for _ in range(120):  # three episodes of 40 periods each, and their autoresets
        actions = rng.uniform(-1.5, 1.5, (n, 2))
        vobs, vrew, vterm, vtrunc, vinfo = venv.step(actions)
        for i, e in enumerate(singles):
            if ended[i]:
                obs, _ = e.reset()  # the seed after the last, as the autoreset takes
                resets += 1
                rew, term, trunc = 0.0, False, False
            else:
                obs, rew, term, trunc, info = e.step(actions[i])
                if term or trunc:
                    assert vinfo["_time_s"][i] and vinfo["time_s"][i] == info["time_s"]
            assert np.array_equal(vobs[i], obs), (i, vobs[i], obs)
            assert vrew[i] == rew and vterm[i] == term and vtrunc[i] == trunc
            ended[i] = term or trunc
    assert resets >= n


def test_paper_policy_reaches_u_trap_as_nfnav_run_does():
    expected = nfnav_run_json(U_TRAP)
    assert expected["reached"]
    env = nfnav.NavEnv(world=U_TRAP, action="wheel_speeds")
    paper = nfnav.policy("paper")
    env.reset(seed=0)
    while True:
        _, _, terminated, truncated, info = env.step(paper(env))
        if terminated or truncated:
            break
    assert terminated and info["reached"]
    for key in ("time_s", "path_length_m", "final_distance_m", "collisions"):
        assert info[key] == expected[key], (key, info[key], expected[key])  # to the bit


def test_expert_action_in_info_is_the_policys():
    env = nfnav.NavEnv(world=U_TRAP, action="wheel_speeds", expert="robust")
    twin = nfnav.NavEnv(world=U_TRAP, action="wheel_speeds")
    robust = nfnav.policy("robust")
    env.reset(seed=0)
    twin.reset(seed=0)
    expert = env.expert_action()
    for _ in range(50):
        action = robust(twin)
        assert np.array_equal(expert, action)
        _, _, _, _, info = env.step(action)
        twin.step(action)
        expert = info["expert_action"]
    assert np.isnan(nfnav.NavEnv(world=U_TRAP).expert_action()).all()


def test_vector_policy_and_expert():
    venv = nfnav.VectorNavEnv(3, world=MOVING, expert="paper")
    venv.reset(seed=0)
    paper = nfnav.policy("paper")
    for _ in range(20):
        actions = paper(venv)
        assert actions.shape == (3, 2)
        assert np.array_equal(actions, venv.expert_actions())
        _, _, _, _, info = venv.step(actions)
        assert np.array_equal(info["expert_action"], venv.expert_actions())


def test_reward_is_progress_time_and_bonuses():
    env = nfnav.NavEnv(world=U_TRAP, action="wheel_speeds")
    _, info = env.reset(seed=0)
    start = info["distance_m"]
    paper = nfnav.policy("paper")
    total = 0.0
    while True:
        _, reward, terminated, truncated, info = env.step(paper(env))
        total += reward
        if terminated or truncated:
            break
    # 10 per metre of progress, 0.1 per second, +10 on reaching.
    expected = 10.0 * (start - info["final_distance_m"]) - 0.1 * info["time_s"] + 10.0
    assert math.isclose(total, expected, rel_tol=1e-9, abs_tol=1e-6)


def test_rgb_array_render():
    env = nfnav.NavEnv(world=U_TRAP, render_mode="rgb_array", render_size=200)
    env.reset(seed=0)
    for _ in range(10):
        env.step(np.array([1.0, 1.0]))
    frame = env.render()
    assert frame.dtype == np.uint8 and frame.ndim == 3 and frame.shape[2] == 3
    assert max(frame.shape[:2]) == 200
    colours = {tuple(c) for c in frame.reshape(-1, 3)}
    assert (31, 119, 180) in colours and (90, 90, 90) in colours  # the robot, the walls


def test_rerun_mode_needs_the_build(tmp_path):
    if nfnav.has_rerun():
        env = nfnav.NavEnv(world=U_TRAP, render_mode="rerun", rrd=tmp_path / "run.rrd")
        env.reset(seed=0)
        env.step(np.zeros(2))
        env.close()
        assert (tmp_path / "run.rrd").stat().st_size > 0
    else:
        with pytest.raises(ValueError, match="Rerun"):
            nfnav.NavEnv(world=U_TRAP, render_mode="rerun", rrd=tmp_path / "run.rrd")


def test_unknown_world_file_raises():
    with pytest.raises(FileNotFoundError, match="no_such_world.ron"):
        nfnav.NavEnv(world="no_such_world.ron")
    with pytest.raises(FileNotFoundError):
        nfnav.VectorNavEnv(2, suite="no_such_dir")


def test_a_world_of_several_robots_is_refused_naming_it():
    with pytest.raises(ValueError, match="swap8.*has 8 robots; the environment drives one"):
        nfnav.NavEnv(world=ROOT / "worlds" / "swap8.ron")


def test_world_with_a_syntax_error_names_line_and_column(tmp_path):
    text = U_TRAP.read_text().splitlines()
    # Line 3 loses a comma-separated field's colon.
    bad = tmp_path / "bad.ron"
    good_lines = list(text)
    for i, line in enumerate(good_lines):
        if "time_limit" in line:
            good_lines[i] = line.replace("time_limit:", "time_limit")
            where = i + 1
            break
    else:
        pytest.fail("u_trap.ron has no time_limit line")
    bad.write_text("\n".join(good_lines) + "\n")
    with pytest.raises(ValueError) as e:
        nfnav.NavEnv(world=bad)
    message = str(e.value)
    assert f"bad.ron:{where}:" in message, message


def test_bad_actions_raise():
    env = nfnav.NavEnv(world=U_TRAP)
    with pytest.raises(RuntimeError, match="reset"):
        env.step(np.zeros(2))
    env.reset(seed=0)
    with pytest.raises(ValueError, match="finite"):
        env.step(np.array([np.nan, 0.0]))
    with pytest.raises(ValueError, match="finite"):
        env.step(np.array([0.0, np.inf]))
    with pytest.raises(ValueError, match=r"shape \(2,\)"):
        env.step(np.zeros(3))
    with pytest.raises(ValueError):
        env.step(np.zeros((2, 2)))
    with pytest.raises(ValueError):
        env.step("fast")
    env.step(np.zeros(2))  # still usable
    venv = nfnav.VectorNavEnv(2, world=U_TRAP)
    venv.reset(seed=0)
    with pytest.raises(ValueError, match=r"shape \(2, 2\)"):
        venv.step(np.zeros((3, 2)))
    with pytest.raises(ValueError, match="environment 1"):
        venv.step(np.array([[0.0, 0.0], [np.nan, 0.0]]))


def test_bad_options_raise():
    with pytest.raises(ValueError, match="no controller"):
        nfnav.policy("nonesuch")
    with pytest.raises(ValueError, match="no controller"):
        nfnav.NavEnv(world=U_TRAP, expert="nonesuch")
    with pytest.raises(ValueError, match="wheel_speeds"):
        nfnav.NavEnv(world=U_TRAP, action="jerks")
    with pytest.raises(ValueError, match="exactly one"):
        nfnav.NavEnv(world=U_TRAP, suite=PAPER_SUITE)
    with pytest.raises(ValueError, match="noise"):
        nfnav.NavEnv(world=U_TRAP, noise="no_such_noise.ron")
    with pytest.raises(ValueError, match="time_limit"):
        nfnav.NavEnv(world=U_TRAP, time_limit=float("nan"))
    with pytest.raises(ValueError, match="physics step"):
        nfnav.NavEnv(world=U_TRAP, physics_dt=0.0)
    with pytest.raises(ValueError, match="tolerance"):
        nfnav.VectorNavEnv(2, world=U_TRAP, wheel_axes_tolerance=-1.0)
    with pytest.raises(ValueError, match="world 9"):
        nfnav.NavEnv(world=U_TRAP).reset(seed=0, options={"world": 9})
    with pytest.raises(TypeError):
        nfnav.policy("paper")(object())


def test_episode_ends_and_must_be_reset():
    env = nfnav.NavEnv(world=U_TRAP, time_limit=1.0)
    env.reset(seed=0)
    for k in range(10):
        _, _, terminated, truncated, info = env.step(np.zeros(2))
    assert truncated and not terminated and k == 9
    assert info["time_s"] == pytest.approx(1.0) and not info["reached"]
    assert env.outcome()["world"]
    with pytest.raises(RuntimeError, match="reset"):
        env.step(np.zeros(2))
