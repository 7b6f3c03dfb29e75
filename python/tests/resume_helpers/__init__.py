"""Helpers of the resume tests: a deterministic NumPy agent and a self-resuming run."""
