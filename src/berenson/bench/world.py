"""Benchmarks for the world area (registered with berenson.bench.register)."""
