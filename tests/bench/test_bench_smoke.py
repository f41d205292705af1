"""Smoke test of the benchmarks: they run and return finite figures (speed is not tested)."""
import math

import pytest

from robcutt_bringup.bench import latency, resources


def test_analyse_synthetic_records_gives_latency_hops_and_jitter():
    period = latency.PERIOD_NS
    records = {}
    for k in range(100):
        s = 1_000_000_000 + k * period
        records[s] = {'pose': (s + 100_000, s + 200_000),
                      'setpoint': (s + 400_000, s + 500_000),
                      'surge': (s + 700_000, s + 800_000),
                      'heading': (s + 700_000, s + 800_000),
                      'depth': (s + 900_000, s + 1_000_000),
                      'fin': (s + 1_200_000, s + 1_300_000 + (k % 2) * 100_000)}
    res = latency.analyse(records, skip=0)
    assert res['cycles'] == 100
    assert res['latency']['p50_ms'] == pytest.approx(1.3, abs=0.11)
    assert res['latency']['max_ms'] == pytest.approx(1.4)
    assert res['hops']['guidance']['mean_ms'] == pytest.approx(0.2)
    assert res['hops']['controllers (slowest)']['mean_ms'] == pytest.approx(0.4)
    assert res['jitter']['n'] == 99 and res['jitter']['gaps'] == 0
    assert res['jitter']['max_dev_ms'] == pytest.approx(0.1)


@pytest.mark.graph
def test_latency_bench_100_cycles_gives_finite_figures():
    args = latency.build_parser().parse_args(['--cycles', '100', '--scenario', 'paper_n1'])
    records, _, _ = latency.run_graph(args)
    res = latency.analyse(records)
    assert res['cycles'] >= 50
    for key in ('p50_ms', 'p99_ms', 'max_ms'):
        assert math.isfinite(res['latency'][key]) and res['latency'][key] > 0
    assert math.isfinite(res['jitter']['std_ms'])


def test_cpu_and_memory_of_this_process_are_read_from_proc():
    import os
    user, system = resources.cpu_seconds(os.getpid())
    assert user > 0 and system >= 0
    assert resources.memory_kib(os.getpid())['VmRSS'] > 0
    assert resources.machine()['cores'] >= 1
