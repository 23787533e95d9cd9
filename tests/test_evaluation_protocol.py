"""Tests of evaluation protocol v2: the plan's seeds, the paired statistics against hand-computed
cases, parallel against serial runs, and ``prosthesis-grasp eval --compare``."""

from __future__ import annotations

import io
import json
import math
import re
import sys
import zlib
from pathlib import Path

import numpy as np
import pytest

from prosthesis_grasp.cli import main
from prosthesis_grasp.errors import ConfigError, DataFormatError, UnknownNameError
from prosthesis_grasp.objects import Catalog
from prosthesis_grasp.training.evaluation import (
    NOT_IN_VIEW,
    EpisodeRecord,
    compare_records,
    evaluate,
    load_records,
    make_plan,
    pair_records,
    parse_agent_spec,
    plan_seed,
    run_episodes,
    summarize,
    write_eval_outputs,
)
from prosthesis_grasp.training.report import wilson_interval
from prosthesis_grasp.training.stats import (
    bootstrap_object_mean,
    mcnemar_exact_p,
    newcombe_paired_interval,
    paired_comparison,
)


def _seen(n: int) -> list[str]:
    """The first ``n`` objects of the seen instance split."""
    return [o.name for o in Catalog.load().split("instance", "seen")[:n]]


# ------------------------------------------------------------------------------ the plan
def test_plan_seed_is_the_documented_seed_sequence() -> None:
    expected = np.random.SeedSequence([7, zlib.crc32(b"mug_00"), 3]).generate_state(1)[0]
    assert plan_seed(7, "mug_00", 3) == int(expected)
    assert plan_seed(7, "mug_00", 3) != plan_seed(8, "mug_00", 3)
    assert plan_seed(7, "mug_00", 3) != plan_seed(7, "mug_01", 3)
    assert plan_seed(7, "mug_00", 3) != plan_seed(7, "mug_00", 4)


def test_plan_rounds_the_target_up_to_whole_episodes_per_object() -> None:
    names = [f"obj_{i:02d}" for i in range(27)]
    plan = make_plan(names, episodes=300)
    # 300 / 27 = 11.1: 12 per object, 324 in all.
    assert len(plan) == 324
    assert {name: sum(p.object == name for p in plan) for name in names} == dict.fromkeys(names, 12)
    assert len({p.reset_seed for p in plan}) == 324
    assert len(make_plan(names, episodes_per_object=2)) == 54
    # Seed groups: k 0..K-1 in group 0, K..2K-1 in group 1; episodes numbered within a group.
    grouped = make_plan(["a", "b"], episodes_per_object=2, seeds=2)
    assert [(p.object, p.k, p.seed_index, p.episode) for p in grouped] == [
        ("a", 0, 0, 0), ("b", 0, 0, 1), ("a", 1, 0, 2), ("b", 1, 0, 3),
        ("a", 2, 1, 0), ("b", 2, 1, 1), ("a", 3, 1, 2), ("b", 3, 1, 3),
    ]  # fmt: skip


def test_plan_seeds_do_not_depend_on_the_object_order_or_the_other_objects() -> None:
    def seeds(plan: list) -> dict[tuple[str, int], int]:
        return {(p.object, p.k): p.reset_seed for p in plan}

    names = ["mug_00", "box_00", "can_01"]
    forward = make_plan(names, 5, episodes_per_object=3)
    backward = make_plan(names[::-1], 5, episodes_per_object=3)
    assert seeds(forward) == seeds(backward)
    assert [p.object for p in backward[:3]] == names[::-1]
    # One object alone, or a longer plan: the same seed for the same (object, k).
    alone = seeds(make_plan(["box_00"], 5, episodes_per_object=2))
    assert alone.items() <= seeds(forward).items()
    assert seeds(forward).items() <= seeds(make_plan(names, 5, episodes_per_object=6)).items()
    # The plan takes no agent: every agent evaluated with these arguments meets these seeds
    # (checked end to end in test_compare_command_prints_the_verdict).


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"episodes": 0}, "episodes must be a positive integer; got 0"),
        ({"episodes_per_object": 0}, "episodes per object must be a positive integer; got 0"),
        ({"seeds": 0}, "seeds must be a positive integer; got 0"),
        (
            {"episodes": 10, "episodes_per_object": 2},
            "give episodes (a target per split) or episodes per object, not both; got 10 and 2",
        ),
    ],
)
def test_plan_refuses_bad_counts(kwargs: dict, message: str) -> None:
    with pytest.raises(ConfigError, match=re.escape(message)):
        make_plan(["mug_00"], **kwargs)


def test_plan_refuses_no_or_repeated_objects() -> None:
    with pytest.raises(
        ConfigError, match=re.escape("an evaluation plan needs at least one object; got none")
    ):
        make_plan([], episodes=1)
    with pytest.raises(
        ConfigError,
        match=re.escape("an evaluation plan lists each object once; repeated: ['mug_00']"),
    ):
        make_plan(["mug_00", "box_00", "mug_00"], episodes=1)


# ------------------------------------------------------------------------------ statistics
def test_paired_statistics_of_a_hand_computed_case() -> None:
    # 10 pairs: both succeed 4, only A 3, only B 1, neither 2.
    # Rates: A 7/10, B 5/10, difference +0.2.
    # McNemar exact: 4 discordant pairs, 3 one way; two-sided binomial(4, 1/2):
    #   p = 2 * P(X <= 1) = 2 * (1 + 4) / 16 = 0.625.
    # Wilson (z 1.96) of 7/10: centre (0.7 + 1.9208 / 10) / 1.38416 = 0.64449, half width
    #   1.96 * sqrt(0.021 + 0.009604) / 1.38416 = 0.24772 -> 0.39677-0.89221.
    #   Of 5/10: 0.23659-0.76341.
    # Newcombe method 10: ad - bc = 4 * 2 - 3 * 1 = 5 <= n / 2 = 5, so phi = 0 and
    #   delta = sqrt((0.7 - 0.39677)^2 + (0.76341 - 0.5)^2) = sqrt(0.091948 + 0.069385)
    #         = 0.40166 -> lower 0.2 - 0.40166 = -0.20166;
    #   epsilon = sqrt((0.89221 - 0.7)^2 + (0.5 - 0.23659)^2) = sqrt(0.036945 + 0.069385)
    #         = 0.32608 -> upper 0.2 + 0.32608 = 0.52608.
    #   The interval holds 0: a tie.
    assert mcnemar_exact_p(3, 1) == pytest.approx(0.625, abs=1e-12)
    assert wilson_interval(7, 10) == pytest.approx((0.39677, 0.89221), abs=1e-5)
    assert newcombe_paired_interval(4, 3, 1, 2) == pytest.approx((-0.20166, 0.52608), abs=1e-4)
    a = [True] * 4 + [True] * 3 + [False] * 1 + [False] * 2
    b = [True] * 4 + [False] * 3 + [True] * 1 + [False] * 2
    comparison = paired_comparison(["mug"] * 10, a, b)
    assert (comparison.both, comparison.only_a, comparison.only_b, comparison.neither) == (
        4, 3, 1, 2,
    )  # fmt: skip
    assert comparison.difference == pytest.approx(0.2)
    assert comparison.interval == pytest.approx((-0.20166, 0.52608), abs=1e-4)
    assert comparison.mcnemar_p == pytest.approx(0.625)
    assert comparison.verdict == "tie"
    # One object: the bootstrap over objects cannot vary.
    assert comparison.object_interval == pytest.approx((0.2, 0.2))


def test_newcombe_phi_with_its_correction() -> None:
    # both 6, only A 3, only B 1, neither 10 (n 20): ad - bc = 57 > n / 2, so
    # phi = (57 - 10) / sqrt(9 * 11 * 7 * 13) = 47 / 94.916 = 0.49518. p1 = 0.45, p2 = 0.35;
    # Wilson of 9/20: 0.25820-0.65792; of 7/20: 0.18119-0.56715.
    #   delta = sqrt(0.19180^2 - 2 * 0.49518 * 0.19180 * 0.21715 + 0.21715^2) = 0.20663
    #   epsilon = sqrt(0.20792^2 - 2 * 0.49518 * 0.20792 * 0.16881 + 0.16881^2) = 0.19227
    # -> 0.1 - 0.20663 .. 0.1 + 0.19227 = -0.10663 .. 0.29227.
    assert wilson_interval(9, 20) == pytest.approx((0.25820, 0.65792), abs=1e-5)
    assert wilson_interval(7, 20) == pytest.approx((0.18119, 0.56715), abs=1e-5)
    assert newcombe_paired_interval(6, 3, 1, 10) == pytest.approx((-0.10663, 0.29227), abs=1e-4)
    # A clear difference excludes 0: 30 pairs, A alone succeeds in 12, B alone in none.
    low, high = newcombe_paired_interval(10, 12, 0, 8)
    assert 0.0 < low < 0.4 < high < 1.0
    assert mcnemar_exact_p(12, 0) == pytest.approx(2 * 0.5**12)
    assert mcnemar_exact_p(0, 0) == 1.0


def test_bootstrap_over_objects() -> None:
    # Two objects at 0 and 1: a resample of two objects has mean 0 (1/4), 0.5 (1/2) or 1
    # (1/4), so the 2.5 and 97.5 percentiles of 2,000 resamples are 0 and 1.
    names = ["a", "a", "b", "b"]
    mean, (low, high) = bootstrap_object_mean(names, [False, False, True, True])
    assert mean == pytest.approx(0.5) and (low, high) == pytest.approx((0.0, 1.0))
    # Seeded: the same records give the same interval; another seed may move it.
    rng = np.random.default_rng(3)
    many = [f"o{i}" for i in range(12) for _ in range(5)]
    outcomes = list(rng.random(60) < 0.7)
    first = bootstrap_object_mean(many, outcomes)
    assert bootstrap_object_mean(many, outcomes) == first
    assert first[1][0] < first[0] < first[1][1]
    with pytest.raises(
        ConfigError, match=re.escape("bootstrap resamples must be a positive integer; got 0")
    ):
        bootstrap_object_mean(names, [True] * 4, resamples=0)


def test_verdict_names_the_better_agent_or_a_tie() -> None:
    from prosthesis_grasp.training.report import verdict_text

    objects = [f"o{i}" for i in range(30)]
    better = paired_comparison(objects, [True] * 22 + [False] * 8, [True] * 10 + [False] * 20)
    assert better.verdict == "A" and better.interval[0] > 0.0
    text = verdict_text(("policy", "baseline"), better)
    assert text.startswith(
        "verdict: policy better than baseline (policy - baseline = +40.0 points, 95 % interval ["
    )
    assert f"McNemar p = {better.mcnemar_p:.3g})" in text
    worse = paired_comparison(objects, [True] * 10 + [False] * 20, [True] * 22 + [False] * 8)
    assert verdict_text(("policy", "baseline"), worse).startswith(
        "verdict: baseline better than policy (policy - baseline = -40.0 points"
    )
    tie = paired_comparison(objects[:2], [True, False], [False, True])
    assert verdict_text(("a", "b"), tie).startswith(
        "verdict: tie (a - b = +0.0 points, 95 % interval ["
    )
    assert "contains 0; McNemar p = 1)" in verdict_text(("a", "b"), tie)


class _ActionEnv:
    """A stand-in env whose episodes end after two steps and keep the actions they got."""

    class _Space:
        shape = (3,)

        def seed(self, seed: int) -> None:
            pass

    action_space = _Space()

    def __init__(self) -> None:
        self.actions: dict[str, list[list[float]]] = {}
        self.object = ""

    def reset(self, seed: int | None = None, options: dict | None = None) -> tuple[dict, dict]:
        self.object = (options or {})["object"]
        self.actions[self.object] = []
        return {}, {}

    def step(self, action: np.ndarray) -> tuple[dict, float, bool, bool, dict]:
        self.actions[self.object].append(action.tolist())
        done = len(self.actions[self.object]) == 2
        info = {
            "outcome": "miss",
            "is_success": False,
            "object": self.object,
            "category": "x",
            "time_to_grasp": None,
        }
        return {}, 0.0, done, False, info


def test_random_baseline_draws_from_the_episode_seed() -> None:
    from prosthesis_grasp.policies.baselines import RandomBaseline
    from prosthesis_grasp.training.evaluation import run_episodes

    # The random baseline's actions in an episode do not depend on the episodes run before it
    # in the same process (as they would in a worker of a parallel run).
    both, alone = _ActionEnv(), _ActionEnv()
    run_episodes(both, RandomBaseline(both), make_plan(["a_0", "b_0"], episodes_per_object=1))
    run_episodes(alone, RandomBaseline(alone), make_plan(["b_0"], episodes_per_object=1))
    assert both.actions["b_0"] == alone.actions["b_0"]
    assert both.actions["a_0"] != both.actions["b_0"]


def _record(obj: str, k: int, seed: int, ok: bool, visible: float = math.nan) -> EpisodeRecord:
    return EpisodeRecord(
        seed_index=0,
        episode=k,
        k=k,
        reset_seed=seed,
        object=obj,
        category=obj.split("_")[0],
        outcome="success" if ok else "miss",
        is_success=ok,
        time_to_grasp=1.0 if ok else math.nan,
        steps=10,
        episode_return=0.0,
        visible_fraction=visible,
    )


# ------------------------------------------------------------------------------ visibility
def _visibility_records() -> list[EpisodeRecord]:
    """Eight episodes: one pair on each boundary of the bins, one unmeasured."""
    cases = [
        (0.0, False),
        (0.2499, True),
        (0.25, True),
        (0.4999, False),
        (0.5, True),
        (0.75, True),
        (1.0, False),
        (math.nan, True),
    ]
    return [_record("mug_a", k, k, ok, visible) for k, (visible, ok) in enumerate(cases)]


def test_success_by_visible_fraction_bin() -> None:
    table = summarize(_visibility_records())["by_visibility"]
    assert list(table) == ["0-25 %", "25-50 %", "50-75 %", "75-100 %", NOT_IN_VIEW]
    counts = {label: (row["episodes"], row["successes"]) for label, row in table.items()}
    assert counts == {
        "0-25 %": (2, 1),  # 0.0 and 0.2499: [0, 0.25)
        "25-50 %": (2, 1),  # 0.25 and 0.4999
        "50-75 %": (1, 1),  # 0.5
        "75-100 %": (2, 1),  # 0.75 and 1.0: [0.75, 1], closed
        NOT_IN_VIEW: (1, 1),
    }
    assert table["0-25 %"]["bounds"] == [0.0, 0.25] and table[NOT_IN_VIEW]["bounds"] is None
    assert table["0-25 %"]["success_rate"] == 0.5
    assert table["0-25 %"]["wilson_95"] == pytest.approx(list(wilson_interval(1, 2)))
    assert table["50-75 %"]["wilson_95"] == pytest.approx(list(wilson_interval(1, 1)))
    # An empty bin has no rate.
    empty = summarize([_record("mug_a", 0, 0, True, 0.9)])["by_visibility"]["0-25 %"]
    assert empty == {
        "bounds": [0.0, 0.25],
        "episodes": 0,
        "successes": 0,
        "success_rate": None,
        "wilson_95": None,
    }
    stats = summarize(_visibility_records())["visible_fraction"]
    assert stats["mean"] == pytest.approx((0.2499 + 0.25 + 0.4999 + 0.5 + 0.75 + 1.0) / 7)


def test_visible_fraction_in_the_outputs_and_old_records_load_with_nan(tmp_path: Path) -> None:
    records = _visibility_records()
    meta = {
        "policy": "p",
        "split": "seen",
        "env_id": "x",
        "env_kwargs": {},
        "base_seed": 0,
        "protocol": {"version": 2, "episodes_per_object": 8},
    }
    write_eval_outputs(tmp_path, meta, records, summarize(records))
    table = (tmp_path / "eval.md").read_text()
    assert "## By visible fraction" in table
    assert "| 0-25 % | 2 | 50.0 % | 9.5-90.5 % |" in table
    assert f"| {NOT_IN_VIEW} | 1 | 100.0 % | 20.7-100.0 % |" in table
    lines = (tmp_path / "episodes.csv").read_text().splitlines()
    assert lines[0].split(",")[-1] == "visible_fraction"
    assert lines[2].split(",")[-1] == "0.2499" and lines[8].split(",")[-1] == ""
    _, loaded = load_records(tmp_path / "eval.json")
    assert [r.to_dict() for r in loaded] == [r.to_dict() for r in records]
    # An eval.json saved before the field existed: its records load, with NaN.
    data = json.loads((tmp_path / "eval.json").read_text())
    for row in data["episodes"]:
        del row["visible_fraction"]
    old = tmp_path / "old.json"
    old.write_text(json.dumps(data))
    _, loaded = load_records(old)
    assert all(math.isnan(r.visible_fraction) for r in loaded)
    assert summarize(loaded)["by_visibility"][NOT_IN_VIEW]["episodes"] == 8
    # A fraction outside [0, 1] is refused, in a saved record as in a new one.
    data["episodes"][0]["visible_fraction"] = 1.5
    old.write_text(json.dumps(data))
    with pytest.raises(DataFormatError, match=r"visible fraction must lie in \[0, 1\]"):
        load_records(old)
    with pytest.raises(DataFormatError, match=r"visible fraction must lie in \[0, 1\]"):
        _record("mug_a", 0, 0, True, -0.1)


def test_end_info_visible_fraction_is_optional_and_checked() -> None:
    from prosthesis_grasp.policies.baselines import RandomBaseline

    # The stand-in env reports no visible fraction: its records hold NaN.
    env = _ActionEnv()
    plan = make_plan(["a_0"], episodes_per_object=1)
    (record,) = run_episodes(env, RandomBaseline(env), plan)
    assert math.isnan(record.visible_fraction)

    class _Visible(_ActionEnv):
        value: object = 0.25

        def step(self, action: np.ndarray) -> tuple[dict, float, bool, bool, dict]:
            obs, reward, done, truncated, info = super().step(action)
            return obs, reward, done, truncated, {**info, "visible_fraction": self.value}

    visible = _Visible()
    (record,) = run_episodes(visible, RandomBaseline(visible), plan)
    assert record.visible_fraction == 0.25
    visible.value = 2.0
    with pytest.raises(DataFormatError, match=r"has visible fraction 2.0; it must lie in"):
        run_episodes(visible, RandomBaseline(visible), plan)


def test_unpaired_records_are_refused_naming_the_episode() -> None:
    a = [_record("mug_a", 0, 1, True), _record("mug_a", 1, 2, False)]
    with pytest.raises(
        ConfigError,
        match=re.escape(
            "the evaluations are not paired: episode k=1 of 'mug_a' was reset with seed 2 in A "
            "and 9 in B; evaluate both with the same base seed"
        ),
    ):
        pair_records(a, [_record("mug_a", 0, 1, True), _record("mug_a", 1, 9, True)])
    with pytest.raises(
        ConfigError,
        match=re.escape(
            "the evaluations are not paired: A ran episode k=1 of 'mug_a', which the other did "
            "not (1 such episodes)"
        ),
    ):
        pair_records(a, a[:1])
    # Paired in another order: matched by (object, k).
    comparison = compare_records(a, a[::-1])
    assert comparison.pairs == 2 and comparison.difference == 0.0


def test_agent_specs() -> None:
    assert parse_agent_spec("close_at_goal").kind == "baseline"
    assert parse_agent_spec("shipped").source is None
    with pytest.raises(
        UnknownNameError,
        match=re.escape(
            "no agent 'nope': an agent spec is 'shipped', a baseline (close_at_goal, random, "
            "rule_based), an existing run directory or model .zip, or (for --compare) a saved "
            "eval.json"
        ),
    ):
        parse_agent_spec("nope")


# ------------------------------------------------------------------------------ runs
class _Terminal(io.StringIO):
    """A stderr that says it is a terminal, so that ``tqdm(disable=None)`` draws."""

    def isatty(self) -> bool:
        return True


def test_parallel_and_serial_runs_give_identical_records_and_tables(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    objects = _seen(1)
    terminal = _Terminal()
    monkeypatch.setattr(sys, "stderr", terminal)
    runs = {
        workers: evaluate(
            tmp_path / f"w{workers}",
            baseline="close_at_goal",
            objects=objects,
            episodes_per_object=2,
            base_seed=4,
            workers=workers,
        )
        for workers in (1, 2)
    }
    serial, parallel = runs[1].records, runs[2].records
    assert [r.to_dict() for r in serial] == [r.to_dict() for r in parallel]
    assert [(r.object, r.k) for r in serial] == [(objects[0], 0), (objects[0], 1)]
    # The same seeds give the same table.
    assert (tmp_path / "w1" / "eval.md").read_text() == (tmp_path / "w2" / "eval.md").read_text()
    # One bar per run, counting episodes as they end, in the serial and the parallel run.
    assert terminal.getvalue().count("2/2") >= 2, terminal.getvalue()


def test_eval_refuses_bad_input(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = ["--out", str(tmp_path)]
    cases = [
        (
            ["--compare", "nope", "close_at_goal"],
            "no agent 'nope': an agent spec is 'shipped', a baseline",
        ),
        (
            ["--baseline", "close_at_goal", "--workers", "0"],
            "workers must be a positive integer; got 0",
        ),
        (
            ["--baseline", "close_at_goal", "--episodes", "0"],
            "episodes must be a positive integer; got 0",
        ),
        (
            ["--baseline", "close_at_goal", "--episodes", "5", "--episodes-per-object", "1"],
            "give episodes (a target per split) or episodes per object, not both; got 5 and 1",
        ),
        (
            ["--compare", "close_at_goal", "rule_based", "--baseline", "random"],
            "give --compare A B or one agent (--policy / --baseline), not both; got --compare "
            "close_at_goal rule_based and --baseline random",
        ),
        (
            ["--compare", str(tmp_path / "none.json"), "rule_based"],
            f"no saved evaluation {str(tmp_path / 'none.json')!r}: the file does not exist",
        ),
        (
            ["--baseline", "close_at_goal", "--objects", "nope_00"],
            "no object 'nope_00' in the seen split; its objects are: ",
        ),
    ]
    for argv, message in cases:
        assert main(["eval", *argv, *out]) == 2, argv
        assert f"prosthesis-grasp: error: {message}" in capsys.readouterr().err


def test_compare_command_prints_the_verdict(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    (obj,) = _seen(1)
    argv = ["eval", "--compare", "close_at_goal", "rule_based", "--objects", obj]
    argv += ["--episodes-per-object", "2", "--workers", "1", "--seed", "3"]
    assert main([*argv, "--out", str(tmp_path / "run")]) == 0
    printed = capsys.readouterr().out
    assert "# Paired comparison: close_at_goal against rule_based on seen objects" in printed
    assert "| close_at_goal - rule_based | seen | 2 |" in printed
    # Two pairs can never exclude 0 (Newcombe's interval at n = 2 is wider than 1).
    assert "verdict: tie (close_at_goal - rule_based = " in printed
    for name in ("compare.json", "compare.md", "close_at_goal/eval.json", "rule_based/eval.md"):
        assert (tmp_path / "run" / name).is_file(), name
    report = json.loads((tmp_path / "run" / "compare.json").read_text())
    assert report["comparison"]["pairs"] == 2 and report["comparison"]["verdict"] == "tie"
    # Both agents met the plan's seeds.
    seeds = [
        [
            e["reset_seed"]
            for e in json.loads((tmp_path / "run" / a / "eval.json").read_text())["episodes"]
        ]
        for a in ("close_at_goal", "rule_based")
    ]
    assert seeds[0] == seeds[1] == [plan_seed(3, obj, k) for k in range(2)]
    # The saved records are reused: the same table without running an episode.
    saved = [str(tmp_path / "run" / a / "eval.json") for a in ("close_at_goal", "rule_based")]
    assert main(["eval", "--compare", *saved, "--out", str(tmp_path / "again")]) == 0
    again = capsys.readouterr().out
    table = [line for line in printed.splitlines() if line.startswith("|")]
    assert [line for line in again.splitlines() if line.startswith("|")] == table
    # One saved, one run: the run follows the saved evaluation's plan (objects, counts, seed).
    half_argv = ["eval", "--compare", saved[0], "rule_based", "--workers", "1"]
    assert main([*half_argv, "--out", str(tmp_path / "half")]) == 0
    half = capsys.readouterr().out
    assert [line for line in half.splitlines() if line.startswith("|")] == table


def test_compare_refuses_saved_records_of_another_plan(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    paths = []
    for name, seed in (("a", 1), ("b", 2)):
        records = [_record("mug_a", 0, seed, True)]
        meta = {
            "policy": name,
            "split": "seen",
            "env_id": "x",
            "env_kwargs": {},
            "base_seed": seed,
            "protocol": {
                "version": 2,
                "objects": ["mug_a"],
                "episodes_per_object": 1,
                "seeds": 1,
                "base_seed": seed,
            },
        }
        from prosthesis_grasp.training.evaluation import summarize

        write_eval_outputs(tmp_path / name, meta, records, summarize(records))
        paths.append(str(tmp_path / name / "eval.json"))
    assert main(["eval", "--compare", *paths, "--out", str(tmp_path / "cmp")]) == 2
    assert (
        "prosthesis-grasp: error: the evaluations are not paired: episode k=0 of 'mug_a' was "
        "reset with seed 1 in A and 2 in B"
    ) in capsys.readouterr().err


def test_compare_tells_one_agent_apart_by_its_env_settings(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """A baseline against itself under two approaches: each label names its approach (the
    table would read ``close_at_goal - close_at_goal`` otherwise); the winner is the sweep."""
    from prosthesis_grasp.training.evaluation import summarize

    paths = []
    for approach, wins in (("v2_sweep", 6), ("v2", 0)):
        records = [_record("mug_a", k, 100 + k, k < wins) for k in range(6)]
        meta = {
            "policy": "close_at_goal",
            "split": "seen",
            "env_id": "x",
            "env_kwargs": {"approach": approach, "n_points": 256},
            "base_seed": 0,
            "protocol": {
                "version": 2,
                "objects": ["mug_a"],
                "episodes_per_object": 6,
                "seeds": 1,
                "base_seed": 0,
            },
        }
        write_eval_outputs(tmp_path / approach, meta, records, summarize(records))
        paths.append(str(tmp_path / approach / "eval.json"))
    assert main(["eval", "--compare", *paths, "--out", str(tmp_path / "cmp")]) == 0
    printed = capsys.readouterr().out
    pair = "close_at_goal (approach=v2_sweep) - close_at_goal (approach=v2)"
    assert f"| {pair} | seen | 6 |" in printed
    report = json.loads((tmp_path / "cmp" / "compare.json").read_text())
    assert [a["label"] for a in report["agents"]] == [
        "close_at_goal (approach=v2_sweep)",
        "close_at_goal (approach=v2)",
    ]
    # The same settings on both sides: A and B.
    assert main(["eval", "--compare", paths[0], paths[0], "--out", str(tmp_path / "same")]) == 0
    assert "| close_at_goal (A) - close_at_goal (B) | seen | 6 |" in capsys.readouterr().out
