"""The host's CPU steal (detector.hoststat), which the bench and the soak print beside their figures."""

from __future__ import annotations

import sys
import time

import pytest

from detector.hoststat import cpu_times, steal_share


def test_steal_share_is_the_stolen_part_of_the_time_between_two_readings():
    assert steal_share((10, 1000), (40, 1300)) == pytest.approx(0.1)
    assert steal_share((10, 1000), (10, 1000)) is None  # no time passed: nothing to say
    assert steal_share(None, (10, 1000)) is None and steal_share((10, 1000), None) is None


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="/proc/stat is Linux's")
def test_readings_from_proc_stat_advance_and_give_a_share_between_0_and_1():
    before = cpu_times()
    assert before is not None and 0 <= before[0] <= before[1]
    time.sleep(0.05)  # five ticks of the kernel's 100 Hz clock: the total (idle included) advances
    after = cpu_times()
    assert after[1] > before[1] and after[0] >= before[0]
    assert 0.0 <= steal_share(before, after) <= 1.0
