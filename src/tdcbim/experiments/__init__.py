"""The experiments: evolution, learning tests, behaviour traces, the jobs that run them, and the benchmark."""
