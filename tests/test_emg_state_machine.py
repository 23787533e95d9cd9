"""Tests of prosthesis_grasp.emg.state_machine: every command in every state, both modes."""

from __future__ import annotations

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from prosthesis_grasp.emg.commands import Command
from prosthesis_grasp.emg.state_machine import TriggerState, TriggerStateMachine
from prosthesis_grasp.errors import ConfigError, UnknownNameError

S = TriggerState
C = Command


def _machine_in(state: TriggerState, mode: str) -> TriggerStateMachine:
    """A machine driven into ``state`` through legal inputs (time 1 s per step)."""
    m = TriggerStateMachine(mode, release_time_s=0.5)
    paths = {
        S.IDLE: [],
        S.ENGAGED: [C.COCONTRACT],
        S.CLOSING: [C.COCONTRACT, C.FLEX],
        S.HOLDING: [C.COCONTRACT, C.FLEX, "grasp"],
        S.RELEASING: [C.COCONTRACT, C.EXTEND],
    }
    for i, step in enumerate(paths[state]):
        if step == "grasp":
            m.grasp_closed(float(i + 1))
        else:
            m.handle(step, float(i + 1))
    assert m.state is state
    return m


# Expected (state, command) -> next state; absent pairs leave the state unchanged.
EXPECTED = {
    (S.IDLE, C.COCONTRACT): S.ENGAGED,
    (S.ENGAGED, C.FLEX): S.CLOSING,
    (S.ENGAGED, C.EXTEND): S.RELEASING,
    (S.CLOSING, C.EXTEND): S.RELEASING,
    (S.HOLDING, C.EXTEND): S.RELEASING,
}


@pytest.mark.parametrize("mode", ["confirm", "autonomous"])
@pytest.mark.parametrize("state", list(S))
@pytest.mark.parametrize("command", [C.REST, C.FLEX, C.EXTEND, C.COCONTRACT])
def test_every_command_in_every_state(mode: str, state: TriggerState, command: Command) -> None:
    m = _machine_in(state, mode)
    n_events = len(m.events)
    t = m.time_s + 0.1  # inside the release time, so RELEASING does not time out
    event = m.handle(command, t)
    expected = EXPECTED.get((state, command), state)
    assert m.state is expected
    if expected is state:
        assert event is None and len(m.events) == n_events
    else:
        assert event is not None and event.time_s == pytest.approx(t)
        assert (event.source, event.target) == (state, expected)
        assert m.events[-1] == event


@pytest.mark.parametrize("mode", ["confirm", "autonomous"])
@pytest.mark.parametrize("state", [S.ENGAGED, S.CLOSING, S.HOLDING])
def test_extension_cancels_or_releases_and_opens(mode: str, state: TriggerState) -> None:
    m = _machine_in(state, mode)
    m.handle(C.EXTEND, m.time_s + 0.1)
    assert m.opening_requested and not m.closing_allowed
    assert m.events[-1].cause == ("release" if state is S.HOLDING else "cancel")
    assert m.cancelled is (state is not S.HOLDING)
    t_ext = m.events[-1].time_s
    assert m.advance_time(t_ext + 0.49) is None and m.state is S.RELEASING
    back = m.advance_time(t_ext + 2.0)
    assert back is not None and back.cause == "released"
    assert back.time_s == pytest.approx(t_ext + 0.5)  # stamped at the end of the release time
    assert m.state is S.IDLE and not m.opening_requested


def test_closing_allowed_per_mode() -> None:
    allowed = {
        "confirm": {S.IDLE: False, S.ENGAGED: False, S.CLOSING: True, S.HOLDING: True},
        "autonomous": {S.IDLE: False, S.ENGAGED: True, S.CLOSING: True, S.HOLDING: True},
    }
    for mode, table in allowed.items():
        for state, value in table.items():
            assert _machine_in(state, mode).closing_allowed is value
        assert _machine_in(S.RELEASING, mode).closing_allowed is False


def test_grasp_closed_only_counts_when_closing_was_allowed() -> None:
    confirm = _machine_in(S.ENGAGED, "confirm")
    assert confirm.grasp_closed(5.0) is None and confirm.state is S.ENGAGED
    auto = _machine_in(S.ENGAGED, "autonomous")
    assert auto.grasp_closed(5.0).target is S.HOLDING
    idle = TriggerStateMachine("autonomous")
    assert idle.grasp_closed(1.0) is None and idle.state is S.IDLE


@settings(max_examples=200, deadline=None)
@given(
    mode=st.sampled_from(["confirm", "autonomous"]),
    inputs=st.lists(
        st.tuples(st.sampled_from([C.FLEX, C.EXTEND, C.COCONTRACT, "grasp"]), st.floats(0.0, 2.0)),
        max_size=40,
    ),
)
def test_never_closes_without_initiation(mode: str, inputs: list) -> None:
    m = TriggerStateMachine(mode)
    t = 0.0
    for key, dt in inputs:
        t += dt
        if key == "grasp":
            m.grasp_closed(t)
        else:
            m.handle(key, t)
        if m.closing_allowed:
            # The last time the machine left IDLE was an initiation by co-contraction.
            leaving = [e for e in m.events if e.source is S.IDLE]
            assert leaving and leaving[-1].cause == "initiate"
            assert all(e.source is not S.IDLE or e.cause == "initiate" for e in m.events)
    times = [e.time_s for e in m.events]
    assert times == sorted(times)


def test_bad_inputs() -> None:
    with pytest.raises(
        UnknownNameError, match="no autonomy mode 'manual'; autonomy modes are: autonomous, confirm"
    ):
        TriggerStateMachine("manual")
    m = TriggerStateMachine()
    m.handle(C.COCONTRACT, 2.0)
    with pytest.raises(ConfigError, match=r"time must not go back: at 2.0 s, got 1.0 s"):
        m.handle(C.FLEX, 1.0)
    with pytest.raises(ConfigError, match=r"release time must be finite and positive; got 0\.0 s"):
        TriggerStateMachine(release_time_s=0.0)
