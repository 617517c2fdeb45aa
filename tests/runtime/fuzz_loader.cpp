// libFuzzer target for the scheme loader: any byte string must load or fail with a status and
// a message, never crash, leak or trip a sanitizer. A loaded scheme is exercised a little.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>

#include "entrain/entrain.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  entrain_scheme* s = nullptr;
  entrain_error e{};
  const entrain_status st =
      entrain_scheme_load_buffer(reinterpret_cast<const char*>(data), size, &s, &e);
  if (st != ENTRAIN_OK) {
    // A failure leaves no handle, a code that matches and a terminated message.
    if (s != nullptr || e.code != st || std::memchr(e.message, 0, sizeof e.message) == nullptr ||
        e.message[0] == '\0')
      __builtin_trap();
    return 0;
  }
  for (int m = 0; m < entrain_scheme_material_count(s); ++m) {
    double ut = 0, r = 0, u[4], v[4], w[4], us = 0.7, d = 2e-4;
    entrain_threshold(s, m, d, ENTRAIN_COHESION_SCHEME_DEFAULT, 0, nullptr, &ut, nullptr);
    if (std::isfinite(ut)) entrain_rate(s, m, d, us, ut, &r, nullptr);
    entrain_batch b{4, 1, 0, 1, 0};
    for (int t = 0; t < 2; ++t) {
      entrain_options o;
      entrain_options_init(&o);
      o.transform = t;
      entrain_sample_launch(s, m, &o, 1, 1, &b, {&us, 0, 0}, {&d, 0, 0}, {u, 1, 0}, {v, 1, 0},
                            {w, 1, 0}, nullptr, nullptr);
    }
  }
  entrain_scheme_free(s);
  return 0;
}
