#include "engine/predictors.h"

#include <cmath>

namespace hopperflow::engine {

namespace {

constexpr int kMaxDegree = 4;

double evaluate(const double* c, int degree, double t) {
  double f = c[degree];
  for (int k = degree - 1; k >= 0; --k) f = f * t + c[k];
  return f;
}

// Root of a function monotone on [a, b] with a sign change, to full precision.
double bisect(const double* c, int degree, double a, double b, double fa) {
  for (int it = 0; it < 200; ++it) {
    const double m = 0.5 * (a + b);
    if (m <= a || m >= b) break;
    const double fm = evaluate(c, degree, m);
    if ((fm <= 0.0) == (fa <= 0.0)) {
      a = m;
      fa = fm;
    } else {
      b = m;
    }
  }
  return b;
}

struct RootList {
  double t[kMaxDegree];
  int n = 0;
};

// All real roots of the polynomial in the open interval (lo, hi), ascending.
void real_roots(const double* c, int degree, double lo, double hi, RootList& out) {
  while (degree > 0 && c[degree] == 0.0) --degree;
  if (degree == 0) return;
  if (degree == 1) {
    const double t = -c[0] / c[1];
    if (t > lo && t < hi) out.t[out.n++] = t;
    return;
  }
  double dc[kMaxDegree] = {};
  for (int k = 1; k <= degree; ++k) dc[k - 1] = k * c[k];
  RootList crit;
  real_roots(dc, degree - 1, lo, hi, crit);
  double a = lo, fa = evaluate(c, degree, lo);
  for (int k = 0; k <= crit.n; ++k) {
    const double b = k < crit.n ? crit.t[k] : hi;
    const double fb = evaluate(c, degree, b);
    if ((fa < 0.0 && fb > 0.0) || (fa > 0.0 && fb < 0.0)) {
      out.t[out.n++] = bisect(c, degree, a, b, fa);
    } else if (fb == 0.0 && b < hi) {
      out.t[out.n++] = b;
    }
    a = b;
    fa = fb;
  }
}

}  // namespace

double first_contact_polynomial(const double* c, int degree, double t_max) {
  while (degree > 0 && c[degree] == 0.0) --degree;
  if (!(t_max > 0.0)) t_max = 0.0;
  double dc[kMaxDegree] = {};
  for (int k = 1; k <= degree; ++k) dc[k - 1] = k * c[k];
  RootList crit;  // f is monotone between consecutive critical points
  if (degree >= 1) real_roots(dc, degree - 1, 0.0, t_max, crit);
  double a = 0.0, fa = evaluate(c, degree, 0.0);
  if (degree >= 1 && fa <= 0.0 && dc[0] < 0.0) return 0.0;  // overlapping and approaching
  for (int k = 0; k <= crit.n; ++k) {
    const double b = k < crit.n ? crit.t[k] : t_max;
    const double fb = evaluate(c, degree, b);
    if (fb < fa) {                  // decreasing piece
      if (fa <= 0.0) return a;      // overlapping by round-off and turning inwards here
      if (fb <= 0.0) return bisect(c, degree, a, b, fa);
    }
    a = b;
    fa = fb;
  }
  return kNever;
}

double corner_time(Vec2 d, Vec2 v, Vec2 g, double r, double t_max) {
  const double c[5] = {norm2(d) - r * r, 2.0 * dot(d, v), norm2(v) + dot(d, g), dot(v, g),
                       0.25 * norm2(g)};
  return first_contact_polynomial(c, 4, t_max);
}

}  // namespace hopperflow::engine
