# benchmarks are added by each module
