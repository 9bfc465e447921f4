"""Benchmarks for the loop area (registered with berenson.bench.register)."""
