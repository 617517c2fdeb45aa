// Generated once by running the sampler (seed 2026, step 17, ids 123456789..+2, snow, u* = 0.5, d = 200 um).
    {0, {0x1.ab9777d947033p-2, 0x1.a2c4a197cd14p-2, 0x1.9d905c39113e6p-1}, {0x1.c6cc7b4806871p-8, 0x1.c440465024082p-6, 0x1.cc7db682e2631p-4}, {0x1.85a44d0a6d8a7p-5, 0x1.1a1f2a109f5efp-2, 0x1.023c9e2b174f7p-2}},
    {1, {0x1.446c5bf10e8f8p-1, 0x1.d8fec780259ep-2, 0x1.23ecc9fff3c76p-1}, {-0x1.f73c5b5e4e2bcp-6, -0x1.1446770dd25bdp-6, 0x1.fad3df961b718p-5}, {0x1.ebe688ed92edp-3, 0x1.36763465ae744p-2, 0x1.75567b6f6117fp-3}},
