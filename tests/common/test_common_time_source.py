"""The stamp clock of ``node.time_source`` stamps: the newest input stamp, never back."""
import pytest
from robcutt_ros.time_source import (check_time_source, CLOCK, PARAMETER, StampClock, STAMPS,
                                     TIME_SOURCES)


def test_the_stamp_clock_follows_the_newest_stamp_and_never_goes_back():
    c = StampClock()
    assert c.now_ns is None
    assert c.observe(100) is True and c.now_ns == 100
    assert c.observe(250) is True and c.now_ns == 250
    assert c.observe(200) is False and c.now_ns == 250     # late message: time stays
    assert c.observe(250) is False and c.now_ns == 250     # a repeat: neither back nor on
    assert c.behind == 1                                   # only the older one counted
    assert c.observe(10 ** 18) is True and c.now_ns == 10 ** 18
    c.reset()
    assert c.now_ns is None and c.behind == 0
    assert c.observe(0) is True and c.now_ns == 0          # a new run starts at 0 again


def test_only_the_two_time_sources_are_accepted():
    assert TIME_SOURCES == (CLOCK, STAMPS) == ('clock', 'stamps')
    assert check_time_source('stamps') == 'stamps'
    for bad in ('sim', 'Clock', '', None, 3):
        with pytest.raises(ValueError, match=f'^{PARAMETER} = .*: must be one of clock, stamps'):
            check_time_source(bad)
