"""Analysis tools on top of the simulator: step responses (the paper's Table 2), the robust tuner, Dask
sweeps and the fuzzer."""
