# benchmarks are added by their own folders
