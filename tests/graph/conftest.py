"""Fixtures of the graph tests."""
import pytest

from graph_tools import Probe


@pytest.fixture
def probe():
    """A node in this test process that subscribes, publishes and calls services."""
    p = Probe('test_probe')
    yield p
    p.close()
