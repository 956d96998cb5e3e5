#include "analysis/network/jammed_clusters.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <numeric>
#include <stdexcept>
#include <tuple>

namespace jam::network {
namespace {

// Node numbering of one frame's graph: particles 0..n-1 in increasing id
// order (so every tie-break by node number is a tie-break by id), then the
// two terminals.
struct Graph {
  std::vector<std::int64_t> ids;  // node -> particle id
  std::size_t blade = 0;          // terminal nodes
  std::size_t base = 0;

  struct Edge {
    std::size_t u = 0, v = 0;  // u < v
    double force = 0.0;        // [N]
    std::size_t contact = 0;   // index into frame.contacts
  };
  std::vector<Edge> edges;  // one per node pair, the pair's strongest contact
};

class DisjointSets {
 public:
  explicit DisjointSets(std::size_t n) : parent_(n) {
    std::iota(parent_.begin(), parent_.end(), 0);
  }
  std::size_t find(std::size_t i) {
    while (parent_[i] != i) {
      parent_[i] = parent_[parent_[i]];
      i = parent_[i];
    }
    return i;
  }
  // The smaller root wins, so roots (and everything built on them) do not
  // depend on the order of the unions.
  void unite(std::size_t a, std::size_t b) {
    a = find(a);
    b = find(b);
    if (a == b) return;
    if (b < a) std::swap(a, b);
    parent_[b] = a;
  }

 private:
  std::vector<std::size_t> parent_;
};

void check_params(const GapGeometry& g, const JamClusterParams& p) {
  const auto bad = [](double v) { return !std::isfinite(v); };
  if (bad(g.gap_height) || !(g.gap_height > 0.0))
    throw std::invalid_argument("jammed clusters: gap_height must be > 0");
  if (bad(g.blade_front_x) || bad(g.blade_bottom_z) || bad(g.blade_thickness) ||
      g.blade_thickness < 0.0)
    throw std::invalid_argument("jammed clusters: blade geometry must be finite, thickness >= 0");
  if (bad(p.strong_factor) || p.strong_factor < 0.0)
    throw std::invalid_argument("jammed clusters: strong_factor must be >= 0");
  if (p.strong_force && (bad(*p.strong_force) || *p.strong_force < 0.0))
    throw std::invalid_argument("jammed clusters: strong_force must be >= 0");
  if (p.length_scale && (bad(*p.length_scale) || !(*p.length_scale > 0.0)))
    throw std::invalid_argument("jammed clusters: length_scale must be > 0");
  if (bad(p.x_margin) || bad(p.z_margin) || p.x_margin < 0.0 || p.z_margin < 0.0)
    throw std::invalid_argument("jammed clusters: margins must be >= 0");
  if (p.blade_id >= 0 || p.base_id >= 0 || p.blade_id == p.base_id)
    throw std::invalid_argument(
        "jammed clusters: blade_id and base_id must be distinct walls (< 0)");
}

JamClusterSettings resolve_settings(const ContactFrame& frame, const GapGeometry& g,
                                    const JamClusterParams& p) {
  JamClusterSettings s;
  double sum = 0.0, sum_all = 0.0;
  std::size_t count = 0;
  for (const Contact& c : frame.contacts) {
    const double f = force_magnitude(c);
    sum_all += f;
    if (!c.with_wall()) {
      sum += f;
      ++count;
    }
  }
  if (count > 0) {
    s.mean_contact_force = sum / static_cast<double>(count);
  } else if (!frame.contacts.empty()) {
    s.mean_contact_force = sum_all / static_cast<double>(frame.contacts.size());
  }
  s.strong_threshold = p.strong_force ? *p.strong_force : p.strong_factor * s.mean_contact_force;

  double d_max = 0.0;
  for (const Particle& q : frame.particles) d_max = std::max(d_max, 2.0 * q.radius);
  s.length_scale = p.length_scale ? *p.length_scale : d_max;

  const double mx = p.x_margin * s.length_scale;
  const double mz = p.z_margin * s.length_scale;
  s.x_min = g.blade_front_x - g.blade_thickness - mx;
  s.x_max = g.blade_front_x + mx;
  s.z_min = g.base_z() - mz;
  s.z_max = g.blade_bottom_z + mz;
  return s;
}

bool in_region(const Particle& q, const JamClusterSettings& s) {
  const Vec3& x = q.position;
  return x[0] >= s.x_min && x[0] <= s.x_max && x[2] >= s.z_min && x[2] <= s.z_max;
}

Graph build_graph(const ContactFrame& frame, const ParticleLookup& lookup,
                  const JamClusterSettings& s, const JamClusterParams& p) {
  struct Strong {
    std::int64_t a, b;  // b may be a wall id
    double force;
    std::size_t contact;
  };
  std::vector<Strong> strong;
  for (std::size_t i = 0; i < frame.contacts.size(); ++i) {
    const Contact& c = frame.contacts[i];
    // Every contact is looked up, so a frame whose table lacks a particle is
    // reported rather than analysed with a hole in it.
    const Particle& a = lookup.at(c.id_a);
    const Particle* b = c.with_wall() ? nullptr : &lookup.at(c.id_b);
    const double f = force_magnitude(c);
    if (!(f > s.strong_threshold)) continue;
    if (!in_region(a, s)) continue;
    if (b != nullptr && !in_region(*b, s)) continue;
    if (b == nullptr && c.id_b != p.blade_id && c.id_b != p.base_id) continue;
    strong.push_back({c.id_a, c.id_b, f, i});
  }

  Graph g;
  for (const Strong& e : strong) {
    g.ids.push_back(e.a);
    if (e.b >= 0) g.ids.push_back(e.b);
  }
  std::sort(g.ids.begin(), g.ids.end());
  g.ids.erase(std::unique(g.ids.begin(), g.ids.end()), g.ids.end());
  g.blade = g.ids.size();
  g.base = g.ids.size() + 1;

  const auto node = [&](std::int64_t id) {
    if (id == p.blade_id) return g.blade;
    if (id == p.base_id) return g.base;
    return static_cast<std::size_t>(std::lower_bound(g.ids.begin(), g.ids.end(), id) -
                                    g.ids.begin());
  };
  for (const Strong& e : strong) {
    std::size_t u = node(e.a), v = node(e.b);
    if (u == v) continue;  // a contact of a particle with itself: corrupt, not a link
    if (v < u) std::swap(u, v);
    g.edges.push_back({u, v, e.force, e.contact});
  }
  // One edge per pair, its strongest contact (the first in input order on a
  // tie, which only matters for the reported contact point).
  std::sort(g.edges.begin(), g.edges.end(), [](const Graph::Edge& x, const Graph::Edge& y) {
    return std::tie(x.u, x.v, y.force, x.contact) < std::tie(y.u, y.v, x.force, y.contact);
  });
  g.edges.erase(std::unique(g.edges.begin(), g.edges.end(),
                            [](const Graph::Edge& x, const Graph::Edge& y) {
                              return x.u == y.u && x.v == y.v;
                            }),
                g.edges.end());
  return g;
}

// Widest blade -> base path through the edges in `edges` (those of one
// cluster, terminal edges included). Returns the node sequence blade, ...,
// base, or empty when the terminals are not connected.
std::vector<std::size_t> widest_path(const Graph& g, const std::vector<Graph::Edge>& edges) {
  const std::size_t n = g.ids.size() + 2;

  // Bottleneck width: add edges strongest first until the terminals connect
  // (Kruskal on the maximum spanning forest); the last edge added is the
  // widest possible bottleneck.
  std::vector<std::size_t> order(edges.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](std::size_t i, std::size_t j) {
    return std::tie(edges[j].force, edges[i].u, edges[i].v) <
           std::tie(edges[i].force, edges[j].u, edges[j].v);
  });
  DisjointSets sets(n);
  double width = -1.0;
  for (std::size_t i : order) {
    sets.unite(edges[i].u, edges[i].v);
    if (sets.find(g.blade) == sets.find(g.base)) {
      width = edges[i].force;
      break;
    }
  }
  if (width < 0.0) return {};

  // Fewest particles among the paths of that width: breadth-first search on
  // the edges at least that strong, neighbours in increasing id order, the
  // first discovery kept, which yields the lexicographically smallest
  // shortest path. The base is a target only, never a way through.
  std::vector<std::vector<std::size_t>> adj(n);
  for (const Graph::Edge& e : edges) {
    if (e.force < width) continue;
    adj[e.u].push_back(e.v);
    adj[e.v].push_back(e.u);
  }
  for (auto& a : adj) std::sort(a.begin(), a.end());
  constexpr std::size_t none = std::numeric_limits<std::size_t>::max();
  std::vector<std::size_t> from(n, none);
  std::vector<std::size_t> queue{g.blade};
  from[g.blade] = g.blade;
  for (std::size_t head = 0; head < queue.size() && from[g.base] == none; ++head) {
    const std::size_t u = queue[head];
    for (std::size_t v : adj[u]) {
      if (from[v] != none) continue;
      from[v] = u;
      if (v != g.base) queue.push_back(v);
    }
  }
  std::vector<std::size_t> path;
  for (std::size_t v = g.base; v != g.blade; v = from[v]) path.push_back(v);
  path.push_back(g.blade);
  std::reverse(path.begin(), path.end());
  return path;
}

JammedCluster describe_chain(const ContactFrame& frame, const ParticleLookup& lookup,
                             const GapGeometry& geometry, const Graph& g,
                             const std::vector<Graph::Edge>& edges,
                             const std::vector<std::size_t>& path) {
  const auto edge_of = [&](std::size_t u, std::size_t v) -> const Graph::Edge& {
    if (v < u) std::swap(u, v);
    return *std::find_if(edges.begin(), edges.end(),
                         [&](const Graph::Edge& e) { return e.u == u && e.v == v; });
  };

  JammedCluster c;
  c.time = frame.time;
  double d_min = std::numeric_limits<double>::infinity(), d_max = 0.0;
  for (std::size_t k = 1; k + 1 < path.size(); ++k) {
    const std::int64_t id = g.ids[path[k]];
    const double d = 2.0 * lookup.at(id).radius;
    c.particle_ids.push_back(id);
    c.diameters.push_back(d);
    d_min = std::min(d_min, d);
    d_max = std::max(d_max, d);
  }
  c.size_ratio = d_min > 0.0 ? d_max / d_min : std::numeric_limits<double>::infinity();
  c.largest_to_gap = d_max / geometry.gap_height;

  c.min_contact_force = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k + 1 < path.size(); ++k) {
    const double f = edge_of(path[k], path[k + 1]).force;
    c.max_contact_force = std::max(c.max_contact_force, f);
    c.min_contact_force = std::min(c.min_contact_force, f);
  }
  c.blade_point = frame.contacts[edge_of(path[0], path[1]).contact].point;
  c.base_point = frame.contacts[edge_of(path[path.size() - 2], path.back()).contact].point;

  const Vec3 v = minimum_image(frame, sub(c.blade_point, c.base_point));
  c.angle_from_vertical_deg = std::atan2(std::hypot(v[0], v[1]), v[2]) * 180.0 / std::numbers::pi;
  return c;
}

std::vector<std::int64_t> sorted_set(std::vector<std::int64_t> v) {
  std::sort(v.begin(), v.end());
  v.erase(std::unique(v.begin(), v.end()), v.end());
  return v;
}

}  // namespace

bool primary_first(const JammedCluster& a, const JammedCluster& b) {
  if (a.min_contact_force != b.min_contact_force) return a.min_contact_force > b.min_contact_force;
  if (a.particle_ids.size() != b.particle_ids.size()) return a.particle_ids.size() < b.particle_ids.size();
  return a.particle_ids < b.particle_ids;
}

double jaccard(std::vector<std::int64_t> a, std::vector<std::int64_t> b) {
  a = sorted_set(std::move(a));
  b = sorted_set(std::move(b));
  if (a.empty() && b.empty()) return 1.0;
  std::vector<std::int64_t> common;
  std::set_intersection(a.begin(), a.end(), b.begin(), b.end(), std::back_inserter(common));
  const std::size_t united = a.size() + b.size() - common.size();
  return static_cast<double>(common.size()) / static_cast<double>(united);
}

bool follow_jams(std::vector<JammedCluster>& clusters, std::vector<bool>& following, const FrameJams& frame,
                 bool before, const JamClusterParams& params) {
  if (following.size() != clusters.size()) throw std::invalid_argument("follow_jams: one flag per jam is needed");
  constexpr double tolerance = 1e-12;  // as in group_event_clusters
  bool any = false;
  for (std::size_t k = 0; k < clusters.size(); ++k) {
    if (!following[k]) continue;
    bool seen = false;
    for (const JammedCluster& c : frame.clusters)
      if (jaccard(c.particle_ids, clusters[k].particle_ids) >= params.min_jaccard - tolerance) {
        seen = true;
        break;
      }
    JammedCluster& jam = clusters[k];
    if (seen) {
      (before ? jam.first_seen : jam.last_seen) = frame.time;
      any = true;
    } else {
      (before ? jam.formed_after : jam.gone_by) = frame.time;
      following[k] = false;
    }
  }
  return any;
}

FrameJams find_jammed_clusters(const ContactFrame& frame, const GapGeometry& geometry,
                               const JamClusterParams& params) {
  check_params(geometry, params);
  FrameJams out;
  out.time = frame.time;
  out.settings = resolve_settings(frame, geometry, params);
  const ParticleLookup lookup(frame.particles);
  if (frame.contacts.empty()) return out;
  if (!(out.settings.length_scale > 0.0))
    throw std::invalid_argument("jammed clusters: length scale must be > 0 (no particle radii?)");

  const Graph g = build_graph(frame, lookup, out.settings, params);
  const std::size_t n = g.ids.size();

  // Clusters: components of the particle-particle edges alone; through the
  // terminals everything touching the blade would be one cluster.
  DisjointSets sets(n);
  for (const Graph::Edge& e : g.edges)
    if (e.v < n) sets.unite(e.u, e.v);
  std::vector<std::vector<Graph::Edge>> edges_of(n);  // by root
  for (const Graph::Edge& e : g.edges) edges_of[sets.find(e.u)].push_back(e);
  std::vector<std::vector<std::int64_t>> members(n);  // by root, increasing id
  for (std::size_t i = 0; i < n; ++i) members[sets.find(i)].push_back(g.ids[i]);
  std::vector<bool> touches_blade(n, false), touches_base(n, false);
  for (const Graph::Edge& e : g.edges) {
    if (e.v == g.blade) touches_blade[sets.find(e.u)] = true;
    if (e.v == g.base) touches_base[sets.find(e.u)] = true;
  }

  for (std::size_t root = 0; root < n; ++root) {
    if (sets.find(root) != root || !touches_blade[root] || !touches_base[root]) continue;
    const std::vector<std::size_t> path = widest_path(g, edges_of[root]);
    if (path.empty()) continue;  // cannot happen: the cluster touches both
    JammedCluster c = describe_chain(frame, lookup, geometry, g, edges_of[root], path);
    c.cluster_ids = std::move(members[root]);
    out.clusters.push_back(std::move(c));
  }
  std::stable_sort(out.clusters.begin(), out.clusters.end(), primary_first);
  return out;
}

namespace {

void check_grouping_params(const JamClusterParams& params) {
  if (!(params.min_jaccard > 0.0 && params.min_jaccard <= 1.0))
    throw std::invalid_argument("jammed clusters: min_jaccard must be in (0, 1]");
  if (!(params.persistent_fraction >= 0.0 && params.persistent_fraction <= 1.0))
    throw std::invalid_argument("jammed clusters: persistent_fraction must be in [0, 1]");
}

}  // namespace

EventJams find_event_clusters(std::span<const ContactFrame> frames,
                              std::span<const GapGeometry> geometry,
                              const JamClusterParams& params) {
  if (frames.size() != geometry.size())
    throw std::invalid_argument("jammed clusters: one blade geometry per frame is needed");
  check_grouping_params(params);
  std::vector<FrameJams> found;
  found.reserve(frames.size());
  for (std::size_t f = 0; f < frames.size(); ++f) found.push_back(find_jammed_clusters(frames[f], geometry[f], params));
  return group_event_clusters(std::move(found), params);
}

EventJams group_event_clusters(std::vector<FrameJams> frames, const JamClusterParams& params) {
  check_grouping_params(params);
  EventJams out;
  out.frames = std::move(frames);

  struct Group {
    std::vector<std::int64_t> reference;  // sorted id set of the first chain
    std::vector<std::size_t> frames;      // distinct, increasing
    std::size_t best_frame = 0, best_cluster = 0;
  };
  std::vector<Group> groups;
  // Rounding must not decide whether exactly 2/3 passes a 2/3 threshold.
  constexpr double tolerance = 1e-12;
  out.sighting.resize(out.frames.size());
  for (std::size_t f = 0; f < out.frames.size(); ++f) {
    const auto& clusters = out.frames[f].clusters;
    for (std::size_t k = 0; k < clusters.size(); ++k) {
      const std::vector<std::int64_t> ids = sorted_set(clusters[k].particle_ids);
      std::size_t best = groups.size();
      double best_j = 0.0;
      for (std::size_t gi = 0; gi < groups.size(); ++gi) {
        const double j = jaccard(ids, groups[gi].reference);
        if (j >= params.min_jaccard - tolerance && j > best_j) {
          best = gi;
          best_j = j;
        }
      }
      if (best == groups.size()) groups.push_back({ids, {}, f, k});
      out.sighting[f].push_back(best);
      Group& grp = groups[best];
      if (grp.frames.empty() || grp.frames.back() != f) grp.frames.push_back(f);
      // The sighting reported is the one whose weakest link bore the most:
      // the jam at its tightest, by the same measure that ranks the chains.
      const JammedCluster& current = out.frames[grp.best_frame].clusters[grp.best_cluster];
      if (clusters[k].min_contact_force > current.min_contact_force) {
        grp.best_frame = f;
        grp.best_cluster = k;
      }
    }
  }

  const std::size_t total = out.frames.size();
  for (const Group& grp : groups) {
    JammedCluster c = out.frames[grp.best_frame].clusters[grp.best_cluster];
    c.frames_jammed = grp.frames.size();
    c.event_frames = total;
    c.first_seen = out.frames[grp.frames.front()].time;
    c.last_seen = out.frames[grp.frames.back()].time;
    if (grp.frames.front() > 0) c.formed_after = out.frames[grp.frames.front() - 1].time;
    if (grp.frames.back() + 1 < total) c.gone_by = out.frames[grp.frames.back() + 1].time;
    c.persistent = total >= params.min_persistent_frames &&
                   static_cast<double>(c.frames_jammed) >=
                       params.persistent_fraction * static_cast<double>(total) - tolerance;
    out.clusters.push_back(std::move(c));
  }
  std::vector<std::size_t> order(out.clusters.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return primary_first(out.clusters[a], out.clusters[b]); });
  std::vector<std::size_t> rank(order.size());
  std::vector<JammedCluster> sorted;
  sorted.reserve(order.size());
  for (std::size_t r = 0; r < order.size(); ++r) {
    rank[order[r]] = r;
    sorted.push_back(std::move(out.clusters[order[r]]));
  }
  out.clusters = std::move(sorted);
  for (auto& seen : out.sighting)
    for (std::size_t& jam : seen) jam = rank[jam];
  return out;
}

std::optional<std::size_t> chain_nearest(const EventJams& jams, double t) {
  std::optional<std::size_t> best;
  double best_d = 0.0;
  for (std::size_t f = 0; f < jams.frames.size() && f < jams.sighting.size(); ++f) {
    if (jams.sighting[f].empty()) continue;
    const double d = std::abs(jams.frames[f].time - t);
    if (!best || d < best_d) {
      best = jams.sighting[f].front();
      best_d = d;
    }
  }
  return best;
}

}  // namespace jam::network
