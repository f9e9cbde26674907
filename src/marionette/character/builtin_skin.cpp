#include "marionette/character/builtin_skin.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>

#include "marionette/skeleton/local_to_model.hpp"

namespace marionette {
namespace {

// Polynomial smooth minimum (Quilez): equal to min(a, b) once they differ by more than k.
double smooth_min(double a, double b, double k) {
  const double h = std::max(k - std::abs(a - b), 0.0) / k;
  return std::min(a, b) - h * h * k * 0.25;
}
constexpr double kBlend = 2.5;  // how far (model units) the union rounds the creases between segments

// Distance from p to the segment's axis and the fraction t along it.
double axis_distance(const FleshSegment& s, const Eigen::Vector3d& p, double& t) {
  const Eigen::Vector3d ab = s.b - s.a;
  const double len2 = ab.squaredNorm();
  t = len2 > 0.0 ? std::clamp((p - s.a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (p - (s.a + t * ab)).norm();
}

double segment_distance(const FleshSegment& s, const Eigen::Vector3d& p) {
  double t = 0.0;
  const double d = axis_distance(s, p, t);
  return d - (s.r0 + t * (s.r1 - s.r0));
}

double field(const std::vector<FleshSegment>& flesh, const Eigen::Vector3d& p) {
  double f = 1e30;
  for (const FleshSegment& s : flesh) f = smooth_min(f, segment_distance(s, p), kBlend);
  return f;
}

// The segments that shape the field within `reach` of p: the others are farther than the blend distance
// from the surface there and leave the smooth minimum unchanged.
std::vector<FleshSegment> near(const std::vector<FleshSegment>& flesh, const Eigen::Vector3d& p, double reach) {
  std::vector<FleshSegment> out;
  for (const FleshSegment& s : flesh)
    if (segment_distance(s, p) < reach) out.push_back(s);
  return out.empty() ? flesh : out;
}

Eigen::Vector3d gradient(const std::vector<FleshSegment>& flesh, const Eigen::Vector3d& p, double h) {
  Eigen::Vector3d g;
  for (int a = 0; a < 3; ++a) {
    const Eigen::Vector3d d = Eigen::Vector3d::Unit(a) * h;
    g[a] = (field(flesh, p + d) - field(flesh, p - d)) / (2 * h);
  }
  return g;
}

struct Grid {
  Eigen::Vector3d origin;
  double cell;
  Eigen::Vector3i n;  // points per axis
  std::vector<float> values;
  std::size_t index(int i, int j, int k) const { return (static_cast<std::size_t>(k) * n.y() + j) * n.x() + i; }
  Eigen::Vector3d point(int i, int j, int k) const { return origin + cell * Eigen::Vector3d(i, j, k); }
};

// The field on a grid, segment by segment over each segment's own box only.
Grid sample_field(const std::vector<FleshSegment>& flesh, double cell) {
  Eigen::AlignedBox3d bounds;
  for (const FleshSegment& s : flesh) {
    const double r = std::max(s.r0, s.r1);
    bounds.extend(s.a - Eigen::Vector3d::Constant(r));
    bounds.extend(s.a + Eigen::Vector3d::Constant(r));
    bounds.extend(s.b - Eigen::Vector3d::Constant(r));
    bounds.extend(s.b + Eigen::Vector3d::Constant(r));
  }
  Grid g;
  g.cell = cell;
  g.origin = bounds.min() - Eigen::Vector3d::Constant(3 * cell);
  g.n = ((bounds.sizes() / cell).array().ceil().cast<int>() + 7).matrix();
  g.values.assign(static_cast<std::size_t>(g.n.x()) * g.n.y() * g.n.z(), 1e30f);
  for (const FleshSegment& s : flesh) {
    const double margin = std::max(s.r0, s.r1) + kBlend + 2 * cell;
    const Eigen::Vector3d lo = s.a.cwiseMin(s.b) - Eigen::Vector3d::Constant(margin);
    const Eigen::Vector3d hi = s.a.cwiseMax(s.b) + Eigen::Vector3d::Constant(margin);
    const Eigen::Vector3i first = ((lo - g.origin) / cell).array().floor().cast<int>().max(0).matrix();
    const Eigen::Vector3i last = ((hi - g.origin) / cell).array().ceil().cast<int>().min((g.n.array() - 1)).matrix();
    for (int k = first.z(); k <= last.z(); ++k)
      for (int j = first.y(); j <= last.y(); ++j)
        for (int i = first.x(); i <= last.x(); ++i) {
          float& v = g.values[g.index(i, j, k)];
          v = static_cast<float>(smooth_min(v, segment_distance(s, g.point(i, j, k)), kBlend));
        }
  }
  return g;
}

// Naive surface nets: a vertex in every cell the surface crosses (the mean of its edge crossings), a quad
// across every grid edge the surface crosses.
void surface_nets(const Grid& g, SkinnedMesh& out) {
  const Eigen::Vector3i cells = g.n.array() - 1;
  std::vector<std::int32_t> vertex_of(static_cast<std::size_t>(cells.x()) * cells.y() * cells.z(), -1);
  const auto cell_index = [&](int i, int j, int k) {
    return (static_cast<std::size_t>(k) * cells.y() + j) * cells.x() + i;
  };
  static const int kEdges[12][2] = {{0, 1}, {2, 3}, {4, 5}, {6, 7}, {0, 2}, {1, 3},
                                    {4, 6}, {5, 7}, {0, 4}, {1, 5}, {2, 6}, {3, 7}};
  for (int k = 0; k < cells.z(); ++k)
    for (int j = 0; j < cells.y(); ++j)
      for (int i = 0; i < cells.x(); ++i) {
        float v[8];
        int inside = 0;
        for (int c = 0; c < 8; ++c) {
          v[c] = g.values[g.index(i + (c & 1), j + ((c >> 1) & 1), k + ((c >> 2) & 1))];
          inside += v[c] < 0.0f;
        }
        if (inside == 0 || inside == 8) continue;
        Eigen::Vector3d sum = Eigen::Vector3d::Zero();
        int crossings = 0;
        for (const auto& e : kEdges) {
          const float a = v[e[0]], b = v[e[1]];
          if ((a < 0.0f) == (b < 0.0f)) continue;
          const double t = a / (a - b);
          const Eigen::Vector3d pa((e[0] & 1), (e[0] >> 1) & 1, (e[0] >> 2) & 1);
          const Eigen::Vector3d pb((e[1] & 1), (e[1] >> 1) & 1, (e[1] >> 2) & 1);
          sum += pa + t * (pb - pa);
          ++crossings;
        }
        vertex_of[cell_index(i, j, k)] = static_cast<std::int32_t>(out.positions.size());
        out.positions.push_back((g.point(i, j, k) + g.cell * sum / crossings).cast<float>());
      }
  // A grid edge along axis a from point p: the four cells around it, counter-clockwise about +a.
  for (int k = 1; k < g.n.z() - 1; ++k)
    for (int j = 1; j < g.n.y() - 1; ++j)
      for (int i = 1; i < g.n.x() - 1; ++i) {
        const float here = g.values[g.index(i, j, k)];
        const Eigen::Vector3i p(i, j, k);
        for (int a = 0; a < 3; ++a) {
          const Eigen::Vector3i next = p + Eigen::Vector3i::Unit(a);
          const float there = g.values[g.index(next.x(), next.y(), next.z())];
          if ((here < 0.0f) == (there < 0.0f)) continue;
          const Eigen::Vector3i u = Eigen::Vector3i::Unit((a + 1) % 3), w = Eigen::Vector3i::Unit((a + 2) % 3);
          const Eigen::Vector3i corner[4] = {p - u - w, p - w, p, p - u};
          std::int32_t q[4];
          for (int c = 0; c < 4; ++c) q[c] = vertex_of[cell_index(corner[c].x(), corner[c].y(), corner[c].z())];
          if (here > 0.0f) std::swap(q[1], q[3]);  // outside first: the outward normal points to -a
          const auto d02 = (out.positions[q[0]] - out.positions[q[2]]).squaredNorm();
          const auto d13 = (out.positions[q[1]] - out.positions[q[3]]).squaredNorm();
          const int tris[2][3] = {{0, 1, 2}, {0, 2, 3}}, alt[2][3] = {{0, 1, 3}, {1, 2, 3}};
          for (const auto& t : (d02 <= d13 ? tris : alt))
            out.triangles.push_back({static_cast<std::uint32_t>(q[t[0]]), static_cast<std::uint32_t>(q[t[1]]),
                                     static_cast<std::uint32_t>(q[t[2]])});
        }
      }
}

// Weights: each segment's pull falls off with the distance to its axis measured in its own radii, so that a
// vertex follows the bone it lies on and blends only where bones meet; then smoothed over the surface.
constexpr int kInfluences = 4;

void compute_weights(const Skeleton& skeleton, const std::vector<FleshSegment>& flesh, SkinnedMesh& out) {
  const std::size_t nv = out.positions.size();
  const int nj = skeleton.joint_count();
  std::vector<float> w(nv * nj, 0.0f);
  for (std::size_t v = 0; v < nv; ++v) {
    const Eigen::Vector3d p = out.positions[v].cast<double>();
    for (const FleshSegment& s : flesh) {
      double t = 0.0;
      const double d = axis_distance(s, p, t) / (s.r0 + t * (s.r1 - s.r0));
      float& slot = w[v * nj + s.joint];
      slot = std::max(slot, static_cast<float>(std::exp(-10.0 * (d - 1.0))));
    }
  }
  // Neighbours from the triangles, then a few rounds of averaging.
  std::vector<std::vector<std::uint32_t>> neighbours(nv);
  for (const auto& triangle : out.triangles)
    for (int e = 0; e < 3; ++e) {
      const std::uint32_t a = triangle[e], b = triangle[(e + 1) % 3];
      neighbours[a].push_back(b);
      neighbours[b].push_back(a);
    }
  for (int round = 0; round < 6; ++round) {
    std::vector<float> next(w.size());
    for (std::size_t v = 0; v < nv; ++v) {
      float total = 0.0f;
      for (int j = 0; j < nj; ++j) total += w[v * nj + j];
      for (int j = 0; j < nj; ++j) {
        float around = 0.0f;
        for (std::uint32_t u : neighbours[v]) around += w[u * nj + j];
        const float own = total > 0.0f ? w[v * nj + j] / total : 0.0f;
        next[v * nj + j] =
            0.5f * own + (neighbours[v].empty() ? own : 0.5f * around / static_cast<float>(neighbours[v].size()));
      }
    }
    w.swap(next);
  }
  // The four heaviest, renormalised.
  out.influences_per_vertex = kInfluences;
  out.joints.resize(nv * kInfluences);
  out.weights.resize(nv * kInfluences);
  std::vector<int> order(nj);
  for (std::size_t v = 0; v < nv; ++v) {
    std::iota(order.begin(), order.end(), 0);
    std::partial_sort(order.begin(), order.begin() + kInfluences, order.end(),
                      [&](int a, int b) { return w[v * nj + a] > w[v * nj + b]; });
    float sum = 0.0f;
    for (int i = 0; i < kInfluences; ++i) sum += w[v * nj + order[i]];
    for (int i = 0; i < kInfluences; ++i) {
      out.joints[v * kInfluences + i] = static_cast<std::uint16_t>(order[i]);
      out.weights[v * kInfluences + i] = sum > 0.0f ? w[v * nj + order[i]] / sum : (i == 0 ? 1.0f : 0.0f);
    }
  }
}

}  // namespace

std::vector<FleshSegment> builtin_flesh(const Skeleton& skeleton) {
  const Pose rest = rest_pose(skeleton);
  std::vector<Transform> model(skeleton.joint_count());
  LocalToModelJob{&skeleton, &rest, Transform::Identity(), model}.run();
  std::vector<Eigen::Vector3d> tips(skeleton.end_sites().size());
  end_site_positions(skeleton, model, tips);
  const auto position = [&](const std::string& name) -> Eigen::Vector3d {
    if (auto j = skeleton.find(name)) return model[*j].translation();
    for (std::size_t s = 0; s < tips.size(); ++s)
      if (end_site_name(skeleton, static_cast<int>(s)) == name) return tips[s];
    return Eigen::Vector3d::Zero();
  };
  struct Spec {
    const char* from;
    const char* to;
    double r0, r1, f0 = 0.0, f1 = 1.0;
  };
  // Radii in centimetres; the head is a capsule in the middle of its bone.
  const Spec specs[] = {
      {"Hips", "Spine", 13, 13.5},
      {"LeftUpLeg", "RightUpLeg", 9.5, 9.5},
      {"Spine", "Spine1", 13.5, 13.5},
      {"Spine1", "Spine2", 13.5, 14.5},
      {"Spine2", "Neck", 14.5, 7},
      {"Neck", "Head", 5.5, 5.5},
      {"Head", "Head_End", 9.5, 9.5, 0.35, 0.55},
  };
  const Spec limbs[] = {
      {"Shoulder", "Arm", 6, 5.5},   {"Arm", "ForeArm", 5.5, 4.2},
      {"ForeArm", "Hand", 4.2, 3.2}, {"Hand", "Hand_End", 3.4, 2.2, 0.0, 0.8},
      {"UpLeg", "Leg", 8.5, 5.5},    {"Leg", "Foot", 5.5, 4},
      {"Foot", "ToeBase", 4, 2.8},   {"ToeBase", "ToeBase_End", 2.8, 2.4, 0.0, 0.8},
  };
  std::vector<FleshSegment> flesh;
  const auto add = [&](const std::string& from, const std::string& to, const Spec& s) {
    const auto owner = skeleton.find(from);
    if (!owner) return;
    const Eigen::Vector3d a = position(from), b = position(to);
    flesh.push_back(
        {from == "LeftUpLeg" ? *skeleton.find("Hips") : *owner, a + s.f0 * (b - a), a + s.f1 * (b - a), s.r0, s.r1});
  };
  for (const Spec& s : specs) add(s.from, s.to, s);
  for (const char* side : {"Left", "Right"})
    for (const Spec& s : limbs) add(std::string(side) + s.from, std::string(side) + s.to, s);
  return flesh;
}

SkinnedMesh build_skin(const Skeleton& skeleton, const std::vector<FleshSegment>& flesh, double cell) {
  SkinnedMesh out;
  out.name = "skin";
  surface_nets(sample_field(flesh, cell), out);
  // Onto the exact isosurface along the gradient, and the exact normal there.
  out.normals.resize(out.positions.size());
  for (std::size_t v = 0; v < out.positions.size(); ++v) {
    Eigen::Vector3d p = out.positions[v].cast<double>();
    const std::vector<FleshSegment> local = near(flesh, p, 2 * cell + 2 * kBlend);
    Eigen::Vector3d g = gradient(local, p, 0.05 * cell);
    for (int step = 0; step < 3 && g.squaredNorm() > 1e-12; ++step) {
      p -= field(local, p) * g / g.squaredNorm();
      g = gradient(local, p, 0.05 * cell);
    }
    out.positions[v] = p.cast<float>();
    out.normals[v] = g.normalized().cast<float>();
  }
  compute_weights(skeleton, flesh, out);
  // Bound in the rest pose: B_i^-1 = (joint-to-model at rest)^-1.
  const Pose rest = rest_pose(skeleton);
  std::vector<Transform> model(skeleton.joint_count());
  LocalToModelJob{&skeleton, &rest, Transform::Identity(), model}.run();
  for (const Transform& t : model) out.inverse_bind.push_back(t.inverse());
  return out;
}

}  // namespace marionette
