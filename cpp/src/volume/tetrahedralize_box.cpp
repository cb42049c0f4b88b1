#include <tetgen.h>

#include <sstream>
#include <string>

#include "meshloom/errors.hpp"
#include "meshloom/volume/tetrahedralize_box.hpp"

namespace meshloom::volume {

TetMesh tetrahedralize_box(const std::array<double, 3>& lo, const std::array<double, 3>& hi,
                           double max_volume) {
  for (int d = 0; d < 3; ++d)
    require(hi[d] > lo[d], "tetrahedralize_box: the box is empty along axis " + std::to_string(d));
  require(max_volume > 0, "tetrahedralize_box: max_volume must be positive");

  tetgenio in, out;
  in.firstnumber = 0;
  in.numberofpoints = 8;
  in.pointlist = new REAL[8 * 3];
  for (int c = 0; c < 8; ++c) {
    in.pointlist[3 * c + 0] = (c & 1) ? hi[0] : lo[0];
    in.pointlist[3 * c + 1] = (c & 2) ? hi[1] : lo[1];
    in.pointlist[3 * c + 2] = (c & 4) ? hi[2] : lo[2];
  }
  // Six quadrilateral facets of the box, corner numbering by the bits (x, y, z).
  static const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                                  {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  in.numberoffacets = 6;
  in.facetlist = new tetgenio::facet[6];
  in.facetmarkerlist = new int[6];
  for (int f = 0; f < 6; ++f) {
    tetgenio::facet& facet = in.facetlist[f];
    tetgenio::init(&facet);
    facet.numberofpolygons = 1;
    facet.polygonlist = new tetgenio::polygon[1];
    tetgenio::init(&facet.polygonlist[0]);
    facet.polygonlist[0].numberofvertices = 4;
    facet.polygonlist[0].vertexlist = new int[4];
    for (int v = 0; v < 4; ++v) facet.polygonlist[0].vertexlist[v] = quads[f][v];
    in.facetmarkerlist[f] = f + 1;
  }

  std::ostringstream switches;
  switches.precision(17);
  switches << "pq1.414a" << max_volume << "zQ";  // PLC, quality, volume bound, 0-based, quiet
  std::string sw = switches.str();
  try {
    tetrahedralize(sw.data(), &in, &out);
  } catch (int code) {  // TetGen reports failure by throwing an int
    throw MeshingError("TetGen failed on the box (error code " + std::to_string(code) + ")");
  }

  TetMesh mesh;
  mesh.points.resize(std::size_t(out.numberofpoints));
  for (int i = 0; i < out.numberofpoints; ++i)
    mesh.points[i] = {out.pointlist[3 * i], out.pointlist[3 * i + 1], out.pointlist[3 * i + 2]};
  mesh.tets.resize(std::size_t(out.numberoftetrahedra));
  const int corners = out.numberofcorners;
  for (int t = 0; t < out.numberoftetrahedra; ++t)
    for (int v = 0; v < 4; ++v) mesh.tets[t][v] = out.tetrahedronlist[corners * t + v];
  return mesh;
}

}  // namespace meshloom::volume
