#include "grft/dem/stats.hpp"

#include <cmath>
#include <limits>
#include <string>

#include "grft/error.hpp"

namespace grft::dem {

std::size_t mser_truncation(const std::vector<double>& x, std::size_t batch) {
  require(batch >= 1, "mser_truncation: batch must be >= 1");
  const std::size_t nb = x.size() / batch;
  require(nb >= 4, "mser_truncation: need at least 4 batches of " + std::to_string(batch) + " samples, got " +
                       std::to_string(x.size()) + " samples");
  std::vector<double> b(nb, 0.0);
  for (std::size_t i = 0; i < nb; ++i) {
    for (std::size_t k = 0; k < batch; ++k) b[i] += x[i * batch + k];
    b[i] /= static_cast<double>(batch);
  }
  // Suffix sums give var(b[d..)) for every d in O(n).
  std::vector<double> s1(nb + 1, 0.0), s2(nb + 1, 0.0);
  for (std::size_t i = nb; i-- > 0;) {
    s1[i] = s1[i + 1] + b[i];
    s2[i] = s2[i + 1] + b[i] * b[i];
  }
  std::size_t best_d = 0;
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t d = 0; d < nb / 2; ++d) {
    const double m = static_cast<double>(nb - d);
    const double mean = s1[d] / m;
    const double ss = std::max(0.0, s2[d] - m * mean * mean);
    const double stat = ss / (m * m);
    if (stat < best) {
      best = stat;
      best_d = d;
    }
  }
  return best_d * batch;
}

BlockMean block_mean(const std::vector<double>& x, std::size_t from, std::size_t blocks) {
  require(blocks >= 2, "block_mean: need at least 2 blocks");
  require(from < x.size() && x.size() - from >= blocks, "block_mean: the window has fewer samples than blocks (" +
                                                            std::to_string(x.size() - std::min(from, x.size())) +
                                                            " < " + std::to_string(blocks) + ")");
  const std::size_t n = x.size() - from, len = n / blocks;
  double sum = 0.0, sum2 = 0.0;
  for (std::size_t b = 0; b < blocks; ++b) {
    double m = 0.0;
    for (std::size_t k = 0; k < len; ++k) m += x[from + b * len + k];
    m /= static_cast<double>(len);
    sum += m;
    sum2 += m * m;
  }
  const double nb = static_cast<double>(blocks);
  const double mean = sum / nb;
  const double var = std::max(0.0, (sum2 - nb * mean * mean) / (nb - 1.0));
  return {mean, std::sqrt(var / nb), blocks, len * blocks};
}

double relative_drift(const std::vector<double>& x, std::size_t from) {
  require(from + 2 <= x.size(), "relative_drift: need at least 2 samples in the window");
  const std::size_t n = x.size() - from;
  double st = 0, sx = 0, stt = 0, stx = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double t = static_cast<double>(i), v = x[from + i];
    st += t; sx += v; stt += t * t; stx += t * v;
  }
  const double dn = static_cast<double>(n);
  const double slope = (dn * stx - st * sx) / (dn * stt - st * st);
  const double mean = sx / dn;
  return mean != 0.0 ? slope * (dn - 1.0) / std::abs(mean) : 0.0;
}

LineFit block_line_fit(const std::vector<double>& x, const std::vector<double>& y, std::size_t from, std::size_t to,
                       std::size_t blocks) {
  require(blocks >= 3, "block_line_fit: need at least 3 blocks");
  require(x.size() == y.size() && from <= to && to <= x.size(), "block_line_fit: bad window or column lengths");
  require(to - from >= blocks, "block_line_fit: the window has fewer samples (" + std::to_string(to - from) +
                                   ") than blocks (" + std::to_string(blocks) + ")");
  const std::size_t len = (to - from) / blocks;
  std::vector<double> bx(blocks, 0.0), by(blocks, 0.0);
  for (std::size_t b = 0; b < blocks; ++b) {
    for (std::size_t k = 0; k < len; ++k) {
      bx[b] += x[from + b * len + k];
      by[b] += y[from + b * len + k];
    }
    bx[b] /= static_cast<double>(len);
    by[b] /= static_cast<double>(len);
  }
  const double nb = static_cast<double>(blocks);
  double mx = 0, my = 0;
  for (std::size_t b = 0; b < blocks; ++b) { mx += bx[b]; my += by[b]; }
  mx /= nb;
  my /= nb;
  double sxx = 0, sxy = 0;
  for (std::size_t b = 0; b < blocks; ++b) {
    sxx += (bx[b] - mx) * (bx[b] - mx);
    sxy += (bx[b] - mx) * (by[b] - my);
  }
  require(sxx > 0.0, "block_line_fit: the block means of x do not vary");
  LineFit f;
  f.slope = sxy / sxx;
  f.intercept = my - f.slope * mx;
  double rss = 0;
  for (std::size_t b = 0; b < blocks; ++b) {
    const double r = by[b] - f.intercept - f.slope * bx[b];
    rss += r * r;
  }
  const double s2 = rss / (nb - 2.0);
  f.slope_err = std::sqrt(s2 / sxx);
  f.intercept_err = std::sqrt(s2 * (1.0 / nb + mx * mx / sxx));
  f.blocks = blocks;
  f.samples = len * blocks;
  return f;
}

}  // namespace grft::dem
