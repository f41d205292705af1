"""Fixtures of the graph tests."""
from graph_tools import Probe
import pytest


@pytest.fixture
def probe():
    """Give the test a node in this process that subscribes, publishes and calls services."""
    p = Probe('test_probe')
    yield p
    p.close()
