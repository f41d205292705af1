"""Scenarios, in-process simulation, launcher, MCAP recorder and reports for robcutt."""
