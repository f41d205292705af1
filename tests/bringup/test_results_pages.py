"""The committed generated pages hold what their scripts compute today.

The deterministic in-process tables are recomputed and compared with the body of the
committed ``doc/results`` page (everything below its body mark): a change of the code that
moves a figure fails here until the page is regenerated with the command the page names.
"""
from pathlib import Path

import pytest

from robcutt_bringup.bench import paper_experiments, results_page

RESULTS = Path(__file__).resolve().parents[2] / 'doc' / 'results'


def committed_body(name: str) -> str:
    path = RESULTS / f'{name}.md'
    assert path.is_file(), f'{path} is missing: run the command named in its test'
    return results_page.page_body(path.read_text(encoding='utf-8'))


@pytest.mark.slow
@pytest.mark.timeout(1800)   # 12 whole runs: about a minute on an idle 2-core machine
def test_the_paper_experiments_page_is_what_the_code_gives():
    """paper_n1 and paper_n2, seeds 1-3, Table I and the tuned set (bench_paper_experiments)."""
    body, runs, _ = paper_experiments.body([1, 2, 3], jobs=2)
    assert len(runs) == 12
    assert body == committed_body(paper_experiments.NAME), \
        'doc/results/paper_experiments.md is stale: run bench_paper_experiments'


@pytest.mark.parametrize('scenario', ['paper_n1', 'paper_n2'])
def test_the_stability_pages_are_what_the_code_gives(scenario, capsys):
    """``stability --scenario S``: the linear margins of the package defaults."""
    from robcutt_bringup.analysis import stability
    assert stability.main(['--scenario', scenario]) == 0
    assert 'depth loop with the defaults needs b/b0' in capsys.readouterr().out
    generated = Path(results_page.results_dir()) / f'stability_{scenario}.md'
    assert results_page.page_body(generated.read_text()) == \
        committed_body(f'stability_{scenario}'), \
        f'doc/results/stability_{scenario}.md is stale: run stability --scenario {scenario}'
