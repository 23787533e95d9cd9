"""Unit tests of the grasp environment's parts: the approach registry and protocol, the trigger
gate's states, the episode judge's outcomes on hand-made contact sequences, the contact reader
and the observation builder's extra parts."""

from __future__ import annotations

import re
from types import SimpleNamespace
from typing import Any

import numpy as np
import pytest
from gymnasium import spaces

from prosthesis_grasp.emg import EpisodeEvent, TriggerState
from prosthesis_grasp.envs import MiaGraspEnv
from prosthesis_grasp.envs.approach import (
    APPROACHES,
    DEFAULT_TRAJECTORY,
    Approach,
    ApproachContext,
    ApproachPlan,
    Seed004Approach,
    make_approach,
)
from prosthesis_grasp.envs.approach_v2 import GraspSynthesisApproach
from prosthesis_grasp.envs.contacts import ContactReader, Contacts
from prosthesis_grasp.envs.gate import TriggerGate
from prosthesis_grasp.envs.observation import ObservationBuilder, ObservationFrame
from prosthesis_grasp.envs.outcome import EpisodeJudge
from prosthesis_grasp.envs.rewards import (
    REWARDS,
    Outcome,
    RewardConfig,
    SuccessConfig,
    reward_config,
)
from prosthesis_grasp.envs.scene import GEOM_CODES
from prosthesis_grasp.errors import ConfigError, UnknownNameError
from prosthesis_grasp.hands import MotorModel, get_hand

DT = 0.05


def _motors() -> MotorModel:
    motors = MotorModel(get_hand("mia_right"))
    motors.reset("open")
    return motors


# --------------------------------------------------------------------------- approach
def test_make_approach_names_the_approaches_and_rejects_others() -> None:
    assert sorted(APPROACHES) == ["seed004", "v2", "v2_dense", "v2_grip", "v2_sweep"]
    grip = make_approach("v2_grip", None, 20.0)
    assert isinstance(grip, GraspSynthesisApproach) and grip.precision is not None
    v2 = make_approach("v2", None, 25.0)
    assert isinstance(v2, GraspSynthesisApproach) and v2.name == "v2"
    assert v2.config.control_rate == 25.0 and v2.config.pregrasp_distance == (0.06, 0.08)
    approach = make_approach("seed004", None, 25.0)
    assert isinstance(approach, Seed004Approach) and approach.name == "seed004"
    assert approach.config.control_rate == 25.0
    assert approach.config.aim_height == DEFAULT_TRAJECTORY.aim_height
    with pytest.raises(
        UnknownNameError,
        match=re.escape(
            "approach must be one of: seed004, v2, v2_dense, v2_grip, v2_sweep; got 'x'"
        ),
    ):
        make_approach("x", None, 20.0)
    with pytest.raises(
        ConfigError,
        match=re.escape(
            "approach must be one of: seed004, v2, v2_dense, v2_grip, v2_sweep, or an object "
            "with a name and sample(ctx, rng) -> ApproachPlan; got 42"
        ),
    ):
        make_approach(42, None, 20.0)  # type: ignore[arg-type]


def test_env_refuses_an_unknown_approach() -> None:
    with pytest.raises(
        UnknownNameError,
        match=re.escape(
            "approach must be one of: seed004, v2, v2_dense, v2_grip, v2_sweep; got 'v9'"
        ),
    ):
        MiaGraspEnv(objects=["can_00"], approach="v9")


class _Tagged:
    """An approach of its own: seed 004's trajectories, with one more info key."""

    name = "tagged"

    def __init__(self) -> None:
        self.inner = Seed004Approach(None, 20.0)
        self.contexts: list[ApproachContext] = []

    def sample(self, ctx: ApproachContext, rng: np.random.Generator) -> ApproachPlan:
        self.contexts.append(ctx)
        plan = self.inner.sample(ctx, rng)
        return ApproachPlan(plan.trajectory, {**plan.info, "tagged": True})


def test_an_approach_object_replaces_the_default_and_its_info_reaches_reset_and_the_end() -> None:
    tagged = _Tagged()
    assert isinstance(tagged, Approach)
    custom = MiaGraspEnv(objects=["can_00"], approach=tagged)
    default = MiaGraspEnv(objects=["can_00"], approach="seed004")
    try:
        assert custom.approach is tagged and custom.trajectory_config is None
        _, info = custom.reset(seed=3)
        _, default_info = default.reset(seed=3)
        assert info["tagged"] is True
        assert info["approach_clearance"] == pytest.approx(default_info["approach_clearance"])
        np.testing.assert_allclose(custom.trajectory.positions, default.trajectory.positions)
        ctx = tagged.contexts[-1]
        assert ctx.key == ("can_00", info["scale"]) and ctx.object_spec.name == "can_00"
        assert ctx.control_rate == pytest.approx(20.0)
        assert ctx.table_height == pytest.approx(-0.0005)
        done, final = False, {}
        while not done:
            _, _, terminated, truncated, final = custom.step(np.zeros(3, dtype=np.float32))
            done = terminated or truncated
        assert final["tagged"] is True and "outcome" in final
    finally:
        custom.close()
        default.close()


# --------------------------------------------------------------------------- gate
class _FakeTrigger:
    def __init__(self, state: TriggerState, opening: bool = False, closing: bool = True) -> None:
        self.state = state
        self.opening_requested = opening
        self.closing_allowed = closing


CLOSE = np.array([1.0, 1.0, -1.0])


def test_gate_without_emg_is_engaged_and_passes_the_action() -> None:
    motors = _motors()
    gate = TriggerGate(motors, None, "autonomous", 0.35)
    gate.reset(np.random.default_rng(0))
    assert gate.trigger is None and gate.state == TriggerState.ENGAGED
    reference = _motors()
    reference.advance_velocity(CLOSE, DT)
    gate.drive(CLOSE, DT)
    np.testing.assert_allclose(motors.positions, reference.positions)
    assert np.any(np.abs(motors.positions) > 0.1)


def test_gate_idle_moves_nothing() -> None:
    motors = _motors()
    gate = TriggerGate(motors, "simulated", "autonomous", 0.35)
    gate.trigger = _FakeTrigger(TriggerState.IDLE)  # type: ignore[assignment]
    before = motors.positions.copy()
    for _ in range(5):
        gate.drive(CLOSE, DT)
    np.testing.assert_allclose(motors.positions, before)


def test_gate_limits_to_the_preshape_until_closing_is_allowed() -> None:
    motors = _motors()
    gate = TriggerGate(motors, "simulated", "confirm", 0.35)
    gate.trigger = _FakeTrigger(TriggerState.ENGAGED, closing=False)  # type: ignore[assignment]
    for _ in range(40):
        gate.drive(CLOSE, DT)
    limit = gate.preshape_span
    assert np.all(np.abs(motors.positions) <= limit + 1e-12)
    assert np.any(np.abs(motors.positions) >= limit - 1e-9)  # it reached the limit


def test_gate_opens_the_hand_when_opening_is_requested() -> None:
    motors = _motors()
    gate = TriggerGate(motors, "simulated", "autonomous", 0.35)
    gate.trigger = _FakeTrigger(TriggerState.ENGAGED)  # type: ignore[assignment]
    for _ in range(10):
        gate.drive(CLOSE, DT)
    closed = np.abs(motors.positions).sum()
    gate.trigger = _FakeTrigger(TriggerState.RELEASING, opening=True)  # type: ignore[assignment]
    for _ in range(40):
        gate.drive(CLOSE, DT)  # the action is ignored
    opened = np.abs(motors.positions - motors.preset_positions("open")).sum()
    assert closed > 0.5 and opened < 1e-6


def test_gate_makes_and_resets_the_simulated_trigger() -> None:
    gate = TriggerGate(_motors(), "simulated", "autonomous", 0.35)
    gate.reset(np.random.default_rng(1))
    trigger = gate.trigger
    assert trigger is not None and gate.state == trigger.state
    gate.reset(np.random.default_rng(2))
    assert gate.trigger is trigger  # made once


def test_gate_rejects_bad_arguments() -> None:
    with pytest.raises(
        UnknownNameError, match=re.escape("no emg source 'surface'; emg sources are: simulated")
    ):
        TriggerGate(_motors(), "surface", "autonomous", 0.35)
    with pytest.raises(UnknownNameError, match=re.escape("no autonomy mode 'manual'")):
        TriggerGate(_motors(), None, "manual", 0.35)
    with pytest.raises(ConfigError, match="pre-shape limit"):
        TriggerGate(_motors(), None, "autonomous", 1.5)


# --------------------------------------------------------------------------- judge
class _Recorder:
    def __init__(self) -> None:
        self.events: list[EpisodeEvent] = []
        self.cancelled = False

    def notify(self, event: EpisodeEvent) -> None:
        self.events.append(event)


class _World:
    """A stand-in for the scene and data the judge reads: the object's pose and the tips."""

    def __init__(self) -> None:
        self.scene: Any = SimpleNamespace(object_body=1, tip_sites=np.array([0, 1]))
        self.data: Any = SimpleNamespace(
            xpos=np.array([[0.0, 0.0, 0.0], [0.0, 0.0, 0.8]]),
            xmat=np.array([np.eye(3).ravel(), np.eye(3).ravel()]),
            xipos=np.array([[0.0, 0.0, 0.0], [0.0, 0.0, 0.8]]),
            site_xpos=np.array([[0.0, 0.05, 0.8], [0.0, -0.05, 0.8]]),
            cvel=np.zeros((2, 6)),
        )

    def lift(self, dz: float) -> None:
        self.data.xpos[1, 2] = 0.8 + dz
        self.data.xipos[1, 2] = 0.8 + dz


NONE = Contacts(set(), False, False, 0.0)
GRASP = Contacts({"thumb", "index"}, True, True, 0.0)


def _judge(
    world: _World, trigger: Any = None, sparse: bool = False, reward: str = "v1"
) -> EpisodeJudge:
    """A judge of ``world`` with reward ``reward`` (v1 by default: its terms are the simpler
    to write down; v2's differences have their own tests)."""
    judge = EpisodeJudge(_motors(), REWARDS[reward], SuccessConfig(), sparse, DT)
    judge.reset(world.scene, world.data, trigger, t_goal=1.0, t_end=2.0)
    return judge


def _run(judge: EpisodeJudge, steps: list[tuple[Contacts, float]], world: _World, start: int = 1):
    result = None
    for k, (contacts, lift) in enumerate(steps, start=start):
        world.lift(lift)
        result = judge.update(contacts, np.zeros(3), k * DT)
        if result[2] is not None:
            return result, k
    return result, None


def test_judge_miss_when_nothing_touches_until_the_end() -> None:
    world = _World()
    judge = _judge(world)
    (reward, terms, outcome), k = _run(judge, [(NONE, 0.0)] * 40, world)
    assert outcome == Outcome.MISS and k == 40
    assert terms["failure"] == 0.0 and terms["success"] == 0.0
    assert reward == pytest.approx(terms["reach"])  # only the reach term, late in the approach
    assert terms["reach"] == pytest.approx(-0.5 * 0.05)


def test_judge_success_after_the_hold_time_lifted_and_gripped() -> None:
    world = _World()
    judge = _judge(world)
    steps = [(GRASP, 0.0)] * 4 + [(GRASP, 0.12)] * 20
    (reward, terms, outcome), k = _run(judge, steps, world)
    # Lifted from step 5 on; 0.5 s of hold at 0.05 s per step: ten steps.
    assert outcome == Outcome.SUCCESS and k == 14
    assert judge.grasp_time == pytest.approx(DT) and judge.held
    assert terms["success"] == 10.0 and terms["lift"] == 1.0
    assert reward == pytest.approx(sum(terms.values()))


def test_judge_sparse_reward_pays_only_the_success() -> None:
    world = _World()
    judge = _judge(world, sparse=True)
    rewards = []
    for k in range(1, 30):
        world.lift(0.12 if k > 2 else 0.0)
        reward, _, outcome = judge.update(GRASP, np.ones(3), k * DT)
        rewards.append(reward)
        if outcome is not None:
            break
    assert outcome == Outcome.SUCCESS and rewards[-1] == 1.0 and set(rewards[:-1]) == {0.0}


def test_judge_table_collision_ends_with_the_failure_penalty() -> None:
    world = _World()
    judge = _judge(world)
    (_, terms, outcome), k = _run(
        judge, [(NONE, 0.0), (Contacts(set(), False, False, 25.0), 0.0)], world
    )
    assert outcome == Outcome.TABLE_COLLISION and k == 2 and terms["failure"] == -1.0


def test_judge_push_before_the_grasp_is_the_end_outcome() -> None:
    world = _World()
    judge = _judge(world)
    touch = Contacts({"index"}, False, False, 0.0)
    world.data.xpos[1, 0] = 0.06  # shoved 6 cm (push distance 5 cm)
    (_, terms, outcome), k = _run(judge, [(touch, 0.0)] * 40, world)
    assert judge.pushed and outcome == Outcome.PUSH and k == 40 and terms["failure"] == -1.0


def test_judge_tilt_counts_as_a_push() -> None:
    world = _World()
    judge = _judge(world)
    angle = 0.6  # beyond the 0.5 rad push tilt
    c, s = np.cos(angle), np.sin(angle)
    world.data.xmat[1] = np.array([[1, 0, 0], [0, c, -s], [0, s, c]]).ravel()
    judge.update(Contacts({"index"}, False, False, 0.0), np.zeros(3), DT)
    assert judge.pushed


def test_judge_drop_after_holding() -> None:
    world = _World()
    judge = _judge(world)
    steps = [(GRASP, 0.05)] * 3 + [(NONE, 0.0)]
    (_, _, outcome), k = _run(judge, steps, world)
    assert judge.held and outcome == Outcome.DROP and k == 4


def test_judge_early_close_when_the_fingers_close_before_touching() -> None:
    world = _World()
    judge = _judge(world)
    motors = judge.motors
    low = np.array([m.range[0] for m in motors.spec.motors])
    high = np.array([m.range[1] for m in motors.spec.motors])
    motors.positions = np.where(np.abs(high) >= np.abs(low), high, low)  # fully closed
    assert judge.closure() > 0.6
    (_, _, outcome), _ = _run(judge, [(NONE, 0.0)] * 40, world)
    assert judge.closed_early and outcome == Outcome.EARLY_CLOSE


def test_judge_timeout_when_touched_but_never_lifted() -> None:
    world = _World()
    judge = _judge(world)
    (_, _, outcome), k = _run(judge, [(GRASP, 0.0)] * 40, world)
    assert outcome == Outcome.TIMEOUT and k == 40


def test_judge_tells_the_trigger_near_goal_and_grasp_once_and_ends_on_cancel() -> None:
    world = _World()
    trigger = _Recorder()
    judge = _judge(world, trigger=trigger)
    for k in range(1, 16):  # phase 0.05 .. 0.75
        judge.update(NONE, np.zeros(3), k * DT)
    assert trigger.events == []
    judge.update(NONE, np.zeros(3), 16 * DT)  # phase 0.8
    judge.update(GRASP, np.zeros(3), 17 * DT)
    judge.update(GRASP, np.zeros(3), 18 * DT)
    assert trigger.events == [EpisodeEvent.NEAR_GOAL, EpisodeEvent.GRASP_CLOSED]
    trigger.cancelled = True
    assert judge.update(GRASP, np.zeros(3), 19 * DT)[2] == Outcome.CANCELLED


def test_judge_unstable_pays_the_failure() -> None:
    world = _World()
    assert _judge(world).unstable() == (-1.0, {"failure": -1.0})
    assert _judge(world, sparse=True).unstable() == (0.0, {"failure": -1.0})


def test_reward_v2_success_pays_the_best_step_reward_for_every_step_it_leaves() -> None:
    world = _World()
    judge = _judge(world, reward="v2")
    steps = [(GRASP, 0.0)] * 4 + [(GRASP, 0.12)] * 20
    (reward, terms, outcome), k = _run(judge, steps, world)
    assert outcome == Outcome.SUCCESS and k == 14
    best = REWARDS["v2"].max_step_reward
    assert best == pytest.approx(1.5)  # contact (thumb and another digit) 0.5 + lift 1
    # 40 steps in the episode (t_end 2 s at 0.05 s), the success at step 14: 26 left.
    assert terms["success"] == pytest.approx(10.0 + 26 * best)
    assert reward == pytest.approx(sum(terms.values()))


def test_reward_v2_a_push_ends_the_episode_at_once_with_the_success_sized_penalty() -> None:
    world = _World()
    judge = _judge(world, reward="v2")
    touch = Contacts({"index"}, False, False, 0.0)
    assert judge.update(touch, np.zeros(3), DT)[2] is None
    world.data.xpos[1, 0] = 0.06  # shoved 6 cm (push distance 5 cm)
    (_, terms, outcome), k = _run(judge, [(touch, 0.0)] * 40, world, start=2)
    assert outcome == Outcome.PUSH and k == 2
    assert terms["failure"] == -10.0 == -REWARDS["v2"].success


def test_reward_v2_pays_contact_only_for_a_grasp() -> None:
    world = _World()
    palm_and_index = Contacts({"index"}, True, False, 0.0)
    v2, v1 = _judge(world, reward="v2"), _judge(world)
    assert v2.update(palm_and_index, np.zeros(3), DT)[1]["contact"] == 0.0
    assert v1.update(palm_and_index, np.zeros(3), DT)[1]["contact"] == pytest.approx(0.1)
    assert v2.update(GRASP, np.zeros(3), 2 * DT)[1]["contact"] == pytest.approx(0.5)


def test_reward_v2_reach_is_paid_from_the_goal_on() -> None:
    world = _World()
    judge = _judge(world, reward="v2")
    assert judge.update(NONE, np.zeros(3), 0.9)[1]["reach"] == 0.0  # phase 0.9
    assert judge.update(NONE, np.zeros(3), 1.0)[1]["reach"] == pytest.approx(-0.5 * 0.05)


def test_reward_v2_disturbance_costs_the_loose_objects_motion_and_tilt() -> None:
    world = _World()
    judge = _judge(world, reward="v2")
    world.data.cvel[1] = [0.0, 0.0, 1.0, 0.1, 0.0, 0.0]  # 1 rad/s spin, 0.1 m/s
    angle = 0.2
    c, s = np.cos(angle), np.sin(angle)
    world.data.xmat[1] = np.array([[1, 0, 0], [0, c, -s], [0, s, c]]).ravel()
    terms = judge.update(Contacts({"index"}, False, False, 0.0), np.zeros(3), DT)[1]
    assert terms["disturbance"] == pytest.approx(-(2.0 * 0.1 + 0.2 * 1.0 + 1.0 * angle))
    # Held by a grasp, its motion is the grasp's: no cost.
    assert judge.update(GRASP, np.zeros(3), 2 * DT)[1]["disturbance"] == 0.0
    # One step's cost is clipped.
    world.data.cvel[1] = [0.0, 0.0, 0.0, 3.0, 0.0, 0.0]
    fresh = _judge(world, reward="v2")
    assert fresh.update(NONE, np.zeros(3), DT)[1]["disturbance"] == pytest.approx(-1.0)
    # v1 has no such term.
    assert _judge(world).update(NONE, np.zeros(3), DT)[1]["disturbance"] == 0.0


def test_reward_versions_by_name_and_bad_values_refused() -> None:
    assert reward_config(None) == reward_config("v2") == RewardConfig()
    assert reward_config("v1").contact_any == pytest.approx(0.1)
    assert not reward_config("v1").end_on_push
    custom = RewardConfig(success=20.0)
    assert reward_config(custom) is custom
    with pytest.raises(
        UnknownNameError, match=re.escape("no reward version 'v3'; reward versions are: v1, v2")
    ):
        reward_config("v3")
    with pytest.raises(ConfigError, match=re.escape("got dict {'success': 1.0}")):
        reward_config({"success": 1.0})  # type: ignore[arg-type]
    with pytest.raises(ConfigError, match=re.escape("reward weight push must be finite and")):
        RewardConfig(push=-1.0)
    with pytest.raises(ConfigError, match=re.escape("approach phase in [0, 1]; got 1.5")):
        RewardConfig(reach_phase=1.5)


# --------------------------------------------------------------------------- contacts
def test_contact_reader_names_the_groups_on_the_object() -> None:
    palm, obj, table = GEOM_CODES["palm"], GEOM_CODES["object"], GEOM_CODES["table"]
    # geoms: 0 palm, 1 object, 2 table, 3 thumb (code 4), 4 index (code 5)
    scene: Any = SimpleNamespace(
        geom_code=np.array([palm, obj, table, 4, 5]), group_codes={"thumb": 4, "index": 5}
    )
    reader = ContactReader()
    reader.reset(scene)

    def data(pairs: list[tuple[int, int]]) -> Any:
        return SimpleNamespace(
            ncon=len(pairs), contact=SimpleNamespace(geom=np.array(pairs).reshape(-1, 2))
        )

    assert reader.read(data([])) == Contacts(set(), False, False, 0.0)
    assert reader.read(data([(1, 3)])) == Contacts({"thumb"}, False, False, 0.0)
    assert reader.read(data([(3, 1), (1, 4), (2, 1)])) == Contacts(
        {"thumb", "index"}, False, True, 0.0
    )
    assert reader.read(data([(0, 1)])) == Contacts(set(), True, False, 0.0)


# --------------------------------------------------------------------------- observation
class _Privileged:
    key = "object_height"
    space: spaces.Space[Any] = spaces.Box(-np.inf, np.inf, (1,), dtype=np.float32)

    def observe(self, frame: ObservationFrame) -> Any:
        return np.array([frame.data.xpos[1, 2]], dtype=np.float32)


def _frame(builder: ObservationBuilder) -> ObservationFrame:
    n = builder.space["points"].shape[0]
    scene: Any = SimpleNamespace(
        model=None, motor_joint_qpos=np.array([0, 1, 2]), motor_joint_dof=np.array([0, 1, 2])
    )
    data: Any = SimpleNamespace(
        qpos=np.zeros(3), qvel=np.zeros(3), xpos=np.array([[0, 0, 0], [0, 0, 0.83]])
    )
    pipeline: Any = SimpleNamespace(observe=lambda model, data: np.zeros((n, 5)))
    return ObservationFrame(
        scene, data, pipeline, NONE, 0.5, 1.0, TriggerState.ENGAGED, np.random.default_rng(0)
    )


def test_observation_builder_adds_a_part_to_the_space_and_the_observation() -> None:
    builder = ObservationBuilder(_motors(), 8, 4, 0.0, None, (64, 48), parts=[_Privileged()])
    assert sorted(builder.space.spaces) == ["object_height", "points", "proprio", "task"]
    obs = builder.observe(_frame(builder))
    assert obs["points"].shape == (12, 5) and obs["proprio"].shape == (6,)
    np.testing.assert_allclose(obs["task"], [0.5, 0.5, 0, 1, 0, 0, 0])
    np.testing.assert_allclose(obs["object_height"], [0.83])
    assert builder.space.contains(obs)


def test_observation_builder_refuses_a_taken_key() -> None:
    part = _Privileged()
    part.key = "task"
    with pytest.raises(
        ConfigError,
        match=re.escape(
            "observation part key 'task' is taken; the observation has: points, proprio, task"
        ),
    ):
        ObservationBuilder(_motors(), 8, 4, 0.0, None, (64, 48), parts=[part])


def test_gate_holds_position_targets_to_the_preshape_until_closing_is_allowed() -> None:
    motors = _motors()
    gate = TriggerGate(motors, "simulated", "confirm", 0.35)
    gate.trigger = _FakeTrigger(TriggerState.ENGAGED, closing=False)  # type: ignore[assignment]
    closed = np.array([m.range[1] for m in motors.spec.motors])
    for _ in range(40):
        gate.drive_to(closed, DT)
    np.testing.assert_allclose(np.abs(motors.positions), np.minimum(gate.preshape_span, closed))
    gate.trigger = _FakeTrigger(TriggerState.ENGAGED)  # type: ignore[assignment]
    for _ in range(40):
        gate.drive_to(closed, DT)
    np.testing.assert_allclose(motors.positions, closed)
    gate.trigger = _FakeTrigger(TriggerState.IDLE)  # type: ignore[assignment]
    gate.drive_to(np.zeros(3), DT)
    np.testing.assert_allclose(motors.positions, closed)  # idle: nothing moves
