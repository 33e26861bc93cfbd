// SPDX-License-Identifier: MIT
#pragma once
/// Axis tick placement and labels: "nice" linear ticks at 1-2-5 multiples of a power of ten, log
/// ticks at powers of ten, and labels without floating-point noise (0.3, not 0.30000000000000004).
#include <string>
#include <vector>

namespace dem::plot {

/// The step 1, 2 or 5 x 10^k nearest to span / target_count (ratio-wise), for span > 0.
[[nodiscard]] double nice_step(double span, int target_count);

/// Ticks k * step (k an integer, step from nice_step) from the largest multiple <= lo to the
/// smallest multiple >= hi, so they cover [lo, hi]. lo > hi is swapped; lo == hi (or a span under
/// 1e-300) is widened by 10% of the magnitude (by 1 when that is zero or denormal). Empty when lo
/// or hi is not finite. target_count < 1 acts as 1.
[[nodiscard]] std::vector<double> nice_ticks(double lo, double hi, int target_count = 6);

/// Ticks as nice_ticks, but at whole numbers only: the step is nice_step rounded up to at least 1,
/// so an axis of counts never shows 1.5. Empty when lo or hi is not finite or beyond +-1e15.
[[nodiscard]] std::vector<double> integer_ticks(double lo, double hi, int target_count = 6);

/// Powers of ten from 10^floor(log10 lo) to 10^ceil(log10 hi), every n-th decade when there are
/// more than max_count of them; exponents are kept within [-307, 308]. Empty unless
/// 0 < lo <= hi and both are finite.
[[nodiscard]] std::vector<double> log_ticks(double lo, double hi, int max_count = 12);

/// Label for a linear tick that is a multiple of `step` (from nice_step): as many decimals as the
/// step needs, "-0" printed as "0". Compact scientific notation ("2.5e6", "1e-5") when the step is
/// >= 1e5 or < 1e-4, so that all labels of one axis use the same notation.
[[nodiscard]] std::string format_tick(double value, double step);

/// Label for a log tick: plain for 1e-4 <= v < 1e6 ("0.001", "1000"), else "1e-5"-style.
[[nodiscard]] std::string format_log_tick(double value);

}  // namespace dem::plot
