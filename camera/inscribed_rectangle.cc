#include "camera/inscribed_rectangle.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace vfg::cam {

namespace {

using Score = std::array<double, 3>;

// A rectangle [x0, x1] x [y0, y1] in a frame turned by the orientation's angle.
struct Box {
  double x0 = 0, x1 = 0, y0 = 0, y1 = 0;
};

// The region turned so that the orientation's axis is x.
struct Turned {
  Eigen::Vector2d axis, perp;
  std::vector<Triangle2d> shape;
  std::vector<Segment2d> boundary;
};

Turned Turn(const PlanarRegion& region, double angle) {
  Turned t;
  t.axis = Eigen::Vector2d(std::cos(angle), std::sin(angle));
  t.perp = Eigen::Vector2d(-t.axis.y(), t.axis.x());
  const auto turn = [&](const Eigen::Vector2d& p) {
    return Eigen::Vector2d(p.dot(t.axis), p.dot(t.perp));
  };
  for (const Triangle2d& tri : region.shape)
    t.shape.push_back({turn(tri[0]), turn(tri[1]), turn(tri[2])});
  for (const Segment2d& s : region.boundary) t.boundary.push_back({turn(s[0]), turn(s[1])});
  return t;
}

// The orientations searched: boundary directions modulo 90 deg (longest edges first), then 5 deg
// steps; duplicates within 0.05 deg dropped.
std::vector<double> Orientations(const PlanarRegion& region) {
  std::vector<Segment2d> edges = region.boundary;
  std::sort(edges.begin(), edges.end(), [](const Segment2d& a, const Segment2d& b) {
    return (a[1] - a[0]).squaredNorm() > (b[1] - b[0]).squaredNorm();
  });
  std::vector<double> angles;
  const auto add = [&](double a) {
    a = std::fmod(std::fmod(a, M_PI / 2) + M_PI / 2, M_PI / 2);
    for (double b : angles)
      if (std::abs(a - b) < 0.05 * M_PI / 180 || std::abs(a - b) > M_PI / 2 - 0.05 * M_PI / 180)
        return;
    angles.push_back(a);
  };
  for (std::size_t i = 0; i < edges.size() && i < 32; ++i) {
    const Eigen::Vector2d d = edges[i][1] - edges[i][0];
    add(std::atan2(d.y(), d.x()));
  }
  for (int k = 0; k < 18; ++k) add(k * 5.0 * M_PI / 180);
  return angles;
}

// The free cells of the turned region: centre inside a triangle, no boundary edge touching.
struct Grid {
  double x0 = 0, y0 = 0, h = 1;
  int nx = 0, ny = 0;
  std::vector<char> free;  // row-major, ny rows of nx
};

bool InTriangle(const Eigen::Vector2d& p, const Triangle2d& t) {
  const auto side = [](const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                       const Eigen::Vector2d& q) {
    return (b.x() - a.x()) * (q.y() - a.y()) - (b.y() - a.y()) * (q.x() - a.x());
  };
  const double d0 = side(t[0], t[1], p), d1 = side(t[1], t[2], p), d2 = side(t[2], t[0], p);
  return (d0 >= 0 && d1 >= 0 && d2 >= 0) || (d0 <= 0 && d1 <= 0 && d2 <= 0);
}

void MarkTriangle(Grid& g, const Triangle2d& t) {
  const double lo_x = std::min({t[0].x(), t[1].x(), t[2].x()}),
               hi_x = std::max({t[0].x(), t[1].x(), t[2].x()});
  const double lo_y = std::min({t[0].y(), t[1].y(), t[2].y()}),
               hi_y = std::max({t[0].y(), t[1].y(), t[2].y()});
  const int i0 = std::max(0, static_cast<int>((lo_x - g.x0) / g.h) - 1);
  const int i1 = std::min(g.nx - 1, static_cast<int>((hi_x - g.x0) / g.h) + 1);
  const int j0 = std::max(0, static_cast<int>((lo_y - g.y0) / g.h) - 1);
  const int j1 = std::min(g.ny - 1, static_cast<int>((hi_y - g.y0) / g.h) + 1);
  for (int j = j0; j <= j1; ++j)
    for (int i = i0; i <= i1; ++i)
      if (InTriangle({g.x0 + (i + 0.5) * g.h, g.y0 + (j + 0.5) * g.h}, t)) g.free[j * g.nx + i] = 1;
}

// Blocks every cell within h/2 of a sample taken every h/2 along the edge (all it touches).
void BlockSegment(Grid& g, const Segment2d& s) {
  const int steps = 1 + static_cast<int>(2.0 * (s[1] - s[0]).norm() / g.h);
  for (int k = 0; k <= steps; ++k) {
    const Eigen::Vector2d p = s[0] + (s[1] - s[0]) * (static_cast<double>(k) / steps);
    const int i0 = static_cast<int>(std::floor((p.x() - 0.5 * g.h - g.x0) / g.h));
    const int j0 = static_cast<int>(std::floor((p.y() - 0.5 * g.h - g.y0) / g.h));
    for (int j = std::max(0, j0); j <= std::min(g.ny - 1, j0 + 1); ++j)
      for (int i = std::max(0, i0); i <= std::min(g.nx - 1, i0 + 1); ++i) g.free[j * g.nx + i] = 0;
  }
}

Grid Rasterise(const Turned& t, int cells) {
  Grid g;
  double x1 = -std::numeric_limits<double>::infinity(), y1 = x1;
  g.x0 = g.y0 = std::numeric_limits<double>::infinity();
  for (const Triangle2d& tri : t.shape)
    for (const Eigen::Vector2d& p : tri)
      g.x0 = std::min(g.x0, p.x()), g.y0 = std::min(g.y0, p.y()), x1 = std::max(x1, p.x()),
      y1 = std::max(y1, p.y());
  g.h = std::max(x1 - g.x0, y1 - g.y0) / cells;
  g.nx = std::max(1, static_cast<int>(std::ceil((x1 - g.x0) / g.h)));
  g.ny = std::max(1, static_cast<int>(std::ceil((y1 - g.y0) / g.h)));
  g.free.assign(static_cast<std::size_t>(g.nx) * g.ny, 0);
  for (const Triangle2d& tri : t.shape) MarkTriangle(g, tri);
  for (const Segment2d& s : t.boundary) BlockSegment(g, s);
  return g;
}

Score Evaluate(const RectangleScore& score, const Box& b) {
  const double w = b.x1 - b.x0, h = b.y1 - b.y0;
  if (!score) return {w * h, 0, 0};
  return score(std::max(w, h), std::min(w, h));
}

// The best maximal rectangle of free cells (histogram of free runs per row, with a stack).
std::optional<Box> BestCells(const Grid& g, const RectangleScore& score) {
  std::optional<Box> best;
  Score best_score{};
  std::vector<int> heights(g.nx + 1, 0), stack;
  for (int j = 0; j < g.ny; ++j) {
    for (int i = 0; i < g.nx; ++i) heights[i] = g.free[j * g.nx + i] ? heights[i] + 1 : 0;
    stack.clear();
    for (int i = 0; i <= g.nx; ++i) {
      while (!stack.empty() && heights[stack.back()] >= heights[i]) {
        const int height = heights[stack.back()];
        stack.pop_back();
        const int left = stack.empty() ? 0 : stack.back() + 1;
        if (height == 0) continue;
        const Box b{g.x0 + left * g.h, g.x0 + i * g.h, g.y0 + (j + 1 - height) * g.h,
                    g.y0 + (j + 1) * g.h};
        const Score s = Evaluate(score, b);
        if (!best || s > best_score) best = b, best_score = s;
      }
      stack.push_back(i);
    }
  }
  return best;
}

// How far the side of `b` facing `dir` (0: +x, 1: +y, 2: -x, 3: -y) can move out before it meets
// a boundary edge crossing the open strip the side spans.
double SideLimit(const Box& b, const std::vector<Segment2d>& boundary, int dir, double eps) {
  const int k = dir % 2;  // coordinate the side moves along
  const double sign = dir < 2 ? 1 : -1;
  const double lo = (k == 0 ? b.y0 : b.x0) + eps, hi = (k == 0 ? b.y1 : b.x1) - eps;
  const double side = sign * (dir == 0 ? b.x1 : dir == 1 ? b.y1 : dir == 2 ? b.x0 : b.y0);
  double limit = std::numeric_limits<double>::infinity();
  for (const Segment2d& s : boundary) {
    const double a_other = s[0][1 - k], d_other = s[1][1 - k] - s[0][1 - k];
    double t0 = 0, t1 = 1;
    if (d_other == 0.0) {
      if (a_other <= lo || a_other >= hi) continue;
    } else {
      double ta = (lo - a_other) / d_other, tb = (hi - a_other) / d_other;
      if (ta > tb) std::swap(ta, tb);
      t0 = std::max(t0, ta), t1 = std::min(t1, tb);
      if (t0 >= t1) continue;
    }
    const double fa = sign * (s[0][k] + t0 * (s[1][k] - s[0][k]));
    const double fb = sign * (s[0][k] + t1 * (s[1][k] - s[0][k]));
    const double fmin = std::min(fa, fb), fmax = std::max(fa, fb);
    if (fmin >= side - eps)
      limit = std::min(limit, fmin);
    else if (fmax > side + eps)
      limit = std::min(limit, side);  // already touching across the side: it stays
  }
  return std::isfinite(limit) ? std::max(limit, side) : side;
}

// Grows each side of `b` out to the nearest boundary edge, until no side moves.
Box Grow(Box b, const std::vector<Segment2d>& boundary, double eps) {
  for (int pass = 0; pass < 8; ++pass) {
    const Box before = b;
    b.x1 = SideLimit(b, boundary, 0, eps);
    b.y1 = SideLimit(b, boundary, 1, eps);
    b.x0 = -SideLimit(b, boundary, 2, eps);
    b.y0 = -SideLimit(b, boundary, 3, eps);
    if (std::abs(b.x0 - before.x0) + std::abs(b.x1 - before.x1) + std::abs(b.y0 - before.y0) +
            std::abs(b.y1 - before.y1) <=
        eps)
      break;
  }
  return b;
}

InscribedRectangle ToRectangle(const Turned& t, const Box& b) {
  InscribedRectangle r;
  r.centre = 0.5 * (b.x0 + b.x1) * t.axis + 0.5 * (b.y0 + b.y1) * t.perp;
  const double w = b.x1 - b.x0, h = b.y1 - b.y0;
  r.axis = w >= h ? t.axis : t.perp;
  r.length = std::max(w, h);
  r.width = std::min(w, h);
  return r;
}

}  // namespace

std::optional<InscribedRectangle> BestInscribedRectangle(const PlanarRegion& region,
                                                         const RectangleScore& score, int cells) {
  if (region.shape.empty() || region.area <= 0.0) return std::nullopt;
  std::optional<InscribedRectangle> best;
  Score best_score{};
  for (double angle : Orientations(region)) {
    const Turned t = Turn(region, angle);
    const Grid g = Rasterise(t, cells);
    const std::optional<Box> cells_box = BestCells(g, score);
    if (!cells_box) continue;
    const Box grown = Grow(*cells_box, t.boundary, 1e-9 * g.h * cells);
    const Score s = Evaluate(score, grown);
    if (!best || s > best_score) best = ToRectangle(t, grown), best_score = s;
  }
  return best;
}

}  // namespace vfg::cam
