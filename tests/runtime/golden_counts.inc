// Generated once by running the sampler (seed 2026, step 17, cells 99..106, sand, u* = 0.6, d = 200 um, A = 2e-5 m^2, dt = 1 ms).
    13.0, 6.0, 13.0, 13.0, 13.0, 15.0, 14.0, 8.0,
