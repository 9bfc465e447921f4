"""Benchmarks for the population area (registered with berenson.bench.register)."""
