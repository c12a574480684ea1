#include "tenon/geometry/convex_hull.h"

extern "C" {
#include <libqhull_r/qhull_ra.h>
}

#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "tenon/core/error.h"

namespace tenon::geometry {
namespace {

// qhull's own state for one hull, freed however the computation ends.
class Qhull {
 public:
  Qhull() {
    errors_ = open_memstream(&error_text_, &error_size_);
    qh_zero(&qh_, errors_);
  }
  ~Qhull() {
    qh_freeqhull(&qh_, !qh_ALL);
    int still_long = 0, total_long = 0;
    qh_memfreeshort(&qh_, &still_long, &total_long);
    if (errors_ != nullptr) std::fclose(errors_);
    std::free(error_text_);
  }
  Qhull(const Qhull&) = delete;
  Qhull& operator=(const Qhull&) = delete;

  // Computes the hull; false on failure, with the reason in error().
  bool run(std::vector<coordT>& points) {
    char options[] = "qhull";  // merged facets; triangulated here, so no zero-area triangles
    const int exit_code = qh_new_qhull(&qh_, 3, static_cast<int>(points.size() / 3), points.data(),
                                       False, options, nullptr, errors_);
    return exit_code == 0;
  }
  std::string error() {
    if (errors_ != nullptr) std::fflush(errors_);
    std::string text = error_text_ != nullptr ? std::string(error_text_, error_size_) : "";
    const std::size_t end = text.find('\n');
    return end == std::string::npos ? text : text.substr(0, end);
  }
  qhT* get() { return &qh_; }

 private:
  qhT qh_{};
  FILE* errors_ = nullptr;
  char* error_text_ = nullptr;
  std::size_t error_size_ = 0;
};

}  // namespace

std::shared_ptr<const TriangleMesh> convex_hull(const TriangleMesh& mesh) {
  const std::string name = mesh.source.empty() ? "a mesh" : "mesh '" + mesh.source + "'";
  if (mesh.vertices.size() < 4) {
    throw Error("convex hull of " + name + ": " + std::to_string(mesh.vertices.size()) +
                    " vertices span no solid",
                ErrorKind::kInput);
  }
  std::vector<coordT> points;
  points.reserve(3 * mesh.vertices.size());
  for (const Vec3& v : mesh.vertices) points.insert(points.end(), {v.x(), v.y(), v.z()});
  Qhull hull;
  if (!hull.run(points)) {
    throw Error("convex hull of " + name + " failed (qhull: " + hull.error() +
                    "); its vertices may all lie in one plane",
                ErrorKind::kInput);
  }
  qhT* qh = hull.get();
  auto out = std::make_shared<TriangleMesh>();
  out->source = mesh.source + " (convex hull)";
  std::map<int, int> index_of;  // input vertex -> hull vertex
  const auto hull_index = [&](vertexT* vertex) {
    const int input = qh_pointid(qh, vertex->point);
    const auto [at, added] = index_of.emplace(input, static_cast<int>(out->vertices.size()));
    if (added) out->vertices.push_back(mesh.vertices[static_cast<std::size_t>(input)]);
    return at->second;
  };
  facetT* facet = nullptr;
  FORALLfacets {
    // The facet's vertices in order around it, fanned from the first; each triangle turned to
    // face along the facet's outward normal.
    setT* ring = qh_facet3vertex(qh, facet);
    std::vector<int> corners;
    vertexT* vertex = nullptr;
    vertexT** vertexp = nullptr;
    FOREACHvertex_(ring) corners.push_back(hull_index(vertex));
    qh_settempfree(qh, &ring);
    const Vec3 outward(facet->normal[0], facet->normal[1], facet->normal[2]);
    for (std::size_t k = 1; k + 1 < corners.size(); ++k) {
      Eigen::Vector3i t(corners[0], corners[k], corners[k + 1]);
      const auto& p = out->vertices;
      const Vec3 n =
          (p[static_cast<std::size_t>(t[1])] - p[static_cast<std::size_t>(t[0])])
              .cross(p[static_cast<std::size_t>(t[2])] - p[static_cast<std::size_t>(t[0])]);
      if (n.dot(outward) < 0) std::swap(t[1], t[2]);
      out->triangles.push_back(t);
    }
  }
  return out;
}

}  // namespace tenon::geometry
