"""Resumable sweeps (robcutt_bringup.bench.case_cache): a run is computed once per code."""
import json

import pytest

from robcutt_bringup.bench import case_cache


def _fake_run_many(calls):
    """Return a run_many recording its cases, a result per case, progress included."""
    def run_many(cases, jobs=None, engine='processes', scheduler=None, progress=None):
        cases = list(cases)
        calls.append(cases)
        out = []
        for i, case in enumerate(cases):
            result = {'scenario': case[0], 'seed': case[1], 'value': 10 * case[1]}
            if progress is not None:
                progress(i + 1, len(cases), i, result)
            out.append(result)
        return out
    return run_many


def test_a_second_call_takes_every_run_from_the_cache(tmp_path, monkeypatch):
    calls = []
    monkeypatch.setattr(case_cache, 'run_many', _fake_run_many(calls))
    path = tmp_path / 'sub' / 'c.jsonl'
    cases = [('paper_n1', 1, ('guidance.lookahead=0.3',)),
             ('paper_n1', 2, ('guidance.lookahead=0.3',)),
             ('paper_n1', 1, ('guidance.lookahead=0.3',))]
    first = case_cache.run_cached(cases, case_cache.CaseCache(str(path)))
    assert [r['value'] for r in first] == [10, 20, 10]
    assert len(calls) == 1 and len(calls[0]) == 2          # the repeated case ran once
    again = case_cache.run_cached(cases + [('paper_n2', 3, ())],
                                  case_cache.CaseCache(str(path)))
    assert [r['value'] for r in again] == [10, 20, 10, 30]
    assert calls[1] == [('paper_n2', 3, ())]                # only the new one ran
    lines = [json.loads(line) for line in path.read_text().splitlines()]
    assert len(lines) == 3 and {line['code'] for line in lines} == {case_cache.fingerprint()}


def test_the_key_holds_the_parameters_the_case_runs_with():
    # a default written out is the same case; a value that reaches the run is not
    same = case_cache.case_key(('paper_n1', 1, ('guidance.lookahead=0.3',)))
    assert same.split(', "')[-1] == case_cache.case_key(('paper_n1', 1, ())).split(', "')[-1]
    assert case_cache.case_key(('paper_n1', 1, ('guidance.lookahead=0.4',))) != same
    assert case_cache.case_key(('paper_n1', 1, (), None, 'tracking_conservative')) != \
        case_cache.case_key(('paper_n1', 1, ()))


def test_lines_of_other_code_or_cut_short_are_ignored(tmp_path, monkeypatch):
    calls = []
    monkeypatch.setattr(case_cache, 'run_many', _fake_run_many(calls))
    path = tmp_path / 'c.jsonl'
    case = ('paper_n1', 1, ())
    path.write_text(json.dumps({'code': 'other', 'key': case_cache.case_key(case),
                                'result': {'value': -1}}) + '\n' + '{"code": "tru')
    results = case_cache.run_cached([case], case_cache.CaseCache(str(path)))
    assert results[0]['value'] == 10 and len(calls) == 1


def test_fingerprint_is_stable_and_names_the_installed_code():
    fp = case_cache.fingerprint()
    assert fp == case_cache.fingerprint() and len(fp) == 16
    int(fp, 16)


def test_open_cache_checks_the_path_and_fresh_removes_it(tmp_path):
    parser = __import__('argparse').ArgumentParser()
    case_cache.add_options(parser, 'demo')
    path = tmp_path / 'c.jsonl'
    path.write_text('x\n')
    args = parser.parse_args(['--cache', str(path), '--fresh'])
    cache = case_cache.open_cache(args, 'demo')
    assert not path.exists() and cache.runs == {}
    with pytest.raises(ValueError, match='--cache'):
        case_cache.open_cache(parser.parse_args(['--cache', str(tmp_path)]), 'demo')
    with pytest.raises(ValueError, match='--scheduler'):
        case_cache.open_cache(parser.parse_args(['--scheduler', 'tcp://h:1']), 'demo')
