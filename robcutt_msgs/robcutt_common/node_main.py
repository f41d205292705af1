"""The ``main()`` of every robcutt node: init, spin, clean shutdown, clear exit codes.

* Ctrl-C / SIGTERM / external shutdown: exit 0 after destroying the node.
* A ``ValueError`` while building the node (an invalid parameter): logged as fatal with
  its reason, exit 2.
* rclpy raises from a take that races with the shutdown of the context; once the
  context is shutting down that is part of a clean stop, not a failure.
"""
from __future__ import annotations

import signal
from typing import Callable

import rclpy
from rclpy.executors import ExternalShutdownException, SingleThreadedExecutor


def run_node(name: str, factory: Callable[[], object], args=None,
             spin: Callable[[object, SingleThreadedExecutor], None] | None = None) -> int:
    rclpy.init(args=args)
    # SIGTERM (what a supervisor sends) stops the node like Ctrl-C.
    signal.signal(signal.SIGTERM, lambda *_: rclpy.try_shutdown())
    node = None
    code = 0
    try:
        node = factory()
        executor = SingleThreadedExecutor()
        executor.add_node(node)
        if spin is None:
            executor.spin()
        else:
            spin(node, executor)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    except ValueError as exc:
        rclpy.logging.get_logger(name).fatal(f'invalid parameters: {exc}')
        code = 2
    except RuntimeError:
        if rclpy.ok():
            raise
    finally:
        if node is not None:
            node.destroy_node()
        rclpy.try_shutdown()
    return code
