"""Fuzzy allocation of (tau_u, tau_r, tau_w) to the five fin wave parameters (Sec. III-B)."""
from robcutt_control.allocation.allocator import AllocationParams, FinAllocator

__all__ = ['AllocationParams', 'FinAllocator']
