"""Helpers of benches/compare.py: the cross-tool packing benchmark, one module per concern."""
