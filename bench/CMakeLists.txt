# Google Benchmark targets (engine owner adds them here).
