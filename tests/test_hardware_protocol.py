"""Tests of the Mia serial protocol and the transmissions: round trips, fuzzing, exact errors."""

from __future__ import annotations

import contextlib

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from prosthesis_grasp.errors import ConfigError, ProtocolError, UnknownNameError
from prosthesis_grasp.hardware.serial_protocol import (
    AnalogReply,
    CurrentReply,
    ForceCommand,
    GraspCommand,
    KeepAliveCommand,
    LineFramer,
    PluggedReply,
    PositionCommand,
    PositionReply,
    SpeedCommand,
    SpeedReply,
    StreamCommand,
    encode_command,
    encode_reply,
    parse_command,
    parse_reply,
)
from prosthesis_grasp.hardware.transmission import (
    JOINT_LIMITS_RAD,
    UNITS_PER_S_PER_SPEED,
    rad_s_to_speed_units,
    rad_to_units,
    speed_units_to_rad_s,
    units_to_rad,
)

motors = st.sampled_from(["thumb", "mrl", "index"])
commands = st.one_of(
    st.builds(
        lambda m, p: PositionCommand(m, p if m == "index" else abs(p)),
        motors,
        st.integers(-255, 255),
    ),
    st.builds(SpeedCommand, motors, st.integers(-90, 90)),
    st.builds(ForceCommand, motors, st.integers(0, 99)),
    st.builds(
        GraspCommand,
        st.sampled_from(["cylindrical", "lateral", "pinch", "spherical", "tridigital"]),
        st.just("partial"),
        st.integers(0, 100),
    ),
    st.builds(
        GraspCommand,
        st.sampled_from(["cylindrical", "pinch"]),
        st.sampled_from(["open", "close"]),
    ),
    st.builds(
        StreamCommand, st.sampled_from(["positions", "speeds", "analog", "currents"]), st.booleans()
    ),
    st.just(KeepAliveCommand()),
)
replies = st.one_of(
    st.builds(PositionReply, *[st.integers(-255, 255)] * 3),
    st.builds(SpeedReply, *[st.integers(-99, 99)] * 3),
    st.builds(CurrentReply, *[st.integers(-1024, 1024)] * 3),
    st.builds(AnalogReply, *[st.integers(-9999, 9999)] * 6),
    st.just(PluggedReply()),
)


@given(commands)
def test_every_command_round_trips_and_is_18_bytes(command):
    data = encode_command(command)
    assert len(data) == 18 and data.endswith(b"*\r")
    assert parse_command(data) == command


@given(replies)
def test_every_reply_round_trips(reply):
    assert parse_reply(encode_reply(reply)) == reply


@settings(max_examples=300)
@given(st.binary(max_size=80))
def test_parsers_never_crash_on_random_bytes(data):
    for parse in (parse_command, parse_reply):
        with contextlib.suppress(ProtocolError):
            parse(data)


def test_layouts_match_the_prensilia_driver_byte_positions():
    assert encode_command(PositionCommand("mrl", 128)) == b"@2P+012840......*\r"
    assert encode_command(SpeedCommand("index", -45)) == b"@3S-....4550....*\r"
    assert encode_command(GraspCommand("pinch", "close")) == b"@AGPA10050......*\r"
    assert encode_command(StreamCommand("currents", True)) == b"@ADC1...........*\r"
    line = encode_reply(PositionReply(12, -200, 255)).decode()
    # serial_port.cpp reads thumb at 6 / 9-11, mrl at 15 / 18-20, index at 24 / 27-29.
    assert (line[6], line[9:12], line[15], line[18:21], line[24], line[27:30]) == (
        "+",
        "012",
        "-",
        "200",
        "+",
        "255",
    )


def test_malformed_lines_raise_protocol_errors_with_the_fault():
    with pytest.raises(ProtocolError, match=r"command must be 16 characters before '\*'; got 3"):
        parse_command(b"@1P*\r")
    with pytest.raises(ProtocolError, match="unknown motor id '7'"):
        parse_command(b"@7P+012840......*\r")
    with pytest.raises(
        ProtocolError, match=r"position must lie in \[0, 255\] motor units; got 300"
    ):
        parse_command(b"@1P+030040......*\r")
    with pytest.raises(ProtocolError, match="unknown reply tag 'x'"):
        parse_reply(b"x     +00001   +00002   +00003\n")
    with pytest.raises(ProtocolError, match="'e' reply must be 30 characters; got 29"):
        parse_reply(b"e     +00001   +00002   +0000\n")
    with pytest.raises(
        ProtocolError, match=r"'e' reply thumb must lie in \[-255, 255\]  ?; got 999"
    ):
        parse_reply(b"e     +00999   +00002   +00003\n")


def test_command_constructors_validate():
    with pytest.raises(ConfigError, match=r"index position must lie in \[-255, 255\] motor units"):
        PositionCommand("index", 256)
    with pytest.raises(UnknownNameError, match="no motor 'ring'; motors are: index, mrl, thumb"):
        SpeedCommand("ring", 1)
    with pytest.raises(ConfigError, match="grasp percent applies to action 'partial' only"):
        GraspCommand("pinch", "close", 50)


def test_framer_splits_lines_across_chunks_and_drops_overlong_ones():
    framer = LineFramer(b"\n", max_length=10)
    assert framer.feed(b"abc\nde") == [b"abc"]
    assert framer.feed(b"f\n" + b"x" * 30) == [b"def"]
    assert framer.feed(b"yy\nok\n") == [b"ok"]
    assert framer.overflows == 1


@given(st.lists(st.floats(-1.0, 1.0), min_size=3, max_size=3))
def test_rad_units_round_trip(fraction):
    q = np.abs(fraction) * JOINT_LIMITS_RAD[:, 1]
    q[2] = fraction[2] * 1.37  # the index map covers -1.376 .. 1.436 rad
    np.testing.assert_allclose(units_to_rad(rad_to_units(q)), q, atol=1e-9)


def test_transmissions_match_the_published_figures():
    full = units_to_rad([255, 255, 0])
    # docs/MIA_HAND.md: MRL 1.396 rad and thumb 1.1345 rad at 255.
    assert full[0] == pytest.approx(1.1345, abs=1e-3) and full[1] == pytest.approx(1.396, abs=1e-3)
    w = speed_units_to_rad_s([90, 90, 90], [100, 100, 100])
    assert w[0] == pytest.approx(2.3, abs=0.01) and w[1] == pytest.approx(4.6, abs=0.01)
    # Index angle increases with units and is signed.
    idx = units_to_rad(np.stack([np.zeros(11), np.zeros(11), np.linspace(-255, 255, 11)], 1))[:, 2]
    assert np.all(np.diff(idx) > 0) and idx[0] < -1.3 and idx[-1] > 1.3
    np.testing.assert_allclose(rad_s_to_speed_units(w, [100, 100, 100]), 90.0)
    assert 255 / (UNITS_PER_S_PER_SPEED[1] * 90) == pytest.approx(0.30, abs=0.01)
