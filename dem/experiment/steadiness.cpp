#include "dem/experiment/steadiness.hpp"

#include <algorithm>
#include <cmath>

namespace entrain::dem::experiment {

namespace {

// Q(a, x) for x < a + 1: 1 - P(a, x) from the series of P.
double gamma_q_series(double a, double x, double lg) {
  double sum = 1.0 / a, term = sum;
  for (int n = 1; n < 1000; ++n) {
    term *= x / (a + n);
    sum += term;
    if (std::fabs(term) < 1e-15 * std::fabs(sum)) break;
  }
  return std::max(0.0, 1.0 - sum * std::exp(-x + a * std::log(x) - lg));
}

// Q(a, x) for x >= a + 1: Lentz's continued fraction.
double gamma_q_fraction(double a, double x, double lg) {
  const double tiny = 1e-300;
  double b = x + 1.0 - a, c = 1.0 / tiny, dd = 1.0 / b, h = dd;
  for (int i = 1; i < 1000; ++i) {
    const double an = -i * (i - a);
    b += 2.0;
    dd = an * dd + b;
    if (std::fabs(dd) < tiny) dd = tiny;
    c = b + an / c;
    if (std::fabs(c) < tiny) c = tiny;
    dd = 1.0 / dd;
    const double del = dd * c;
    h *= del;
    if (std::fabs(del - 1.0) < 1e-15) break;
  }
  return std::exp(-x + a * std::log(x) - lg) * h;
}

bool in_window(const TakeoffEvent& ev, double start, double end) {
  return !(ev.time_s < start || ev.time_s > end);
}

}  // namespace

double regularized_gamma_q(double a, double x) {
  if (x <= 0.0) return 1.0;
  const double lg = std::lgamma(a);
  return x < a + 1.0 ? gamma_q_series(a, x, lg) : gamma_q_fraction(a, x, lg);
}

Steadiness steadiness_of(const std::vector<TakeoffEvent>& events, double start, double end,
                         int blocks) {
  Steadiness st;
  st.block_counts.assign(static_cast<std::size_t>(blocks), 0);
  const double T = end - start;
  for (const TakeoffEvent& ev : events) {
    if (!in_window(ev, start, end)) continue;
    ++st.count;
    const int b = std::min(blocks - 1, static_cast<int>((ev.time_s - start) / T * blocks));
    ++st.block_counts[static_cast<std::size_t>(b)];
  }
  // Chi-square of the block counts against their mean.
  const double n = static_cast<double>(st.count);
  const double mean = n / blocks;
  double chi2 = 0.0;
  for (auto c : st.block_counts) chi2 += mean > 0.0 ? (c - mean) * (c - mean) / mean : 0.0;
  st.p_value = mean > 0.0 ? regularized_gamma_q(0.5 * (blocks - 1), 0.5 * chi2) : 0.0;
  // The halves compared.
  double first = 0.0, second = 0.0;
  for (const TakeoffEvent& ev : events) {
    if (!in_window(ev, start, end)) continue;
    (ev.time_s < start + 0.5 * T ? first : second) += 1.0;
  }
  const bool halves_agree =
      std::fabs(first - second) <= 3.0 * std::sqrt(std::max(first + second, 1.0));
  st.steady = n >= blocks && st.p_value >= 0.01 && halves_agree;
  return st;
}

}  // namespace entrain::dem::experiment
