#include "fem/mesh.hpp"

#include <gmsh.h>

#include <algorithm>
#include <filesystem>
#include <set>
#include <unordered_map>

#include "core/error.hpp"
#include "fem/gmsh_session.hpp"

namespace mpsfem::fem {

template <int dim>
Mesh<dim> mesh_from_gmsh_model(const std::string& source) {
  std::lock_guard lock(GmshSession::mutex());
  Mesh<dim> mesh;
  mesh.source = source;

  std::vector<int> types;
  std::vector<std::vector<std::size_t>> etags, enodes;
  gmsh::model::mesh::getElements(types, etags, enodes, dim, -1);

  // Only nodes that carry elements of dimension dim become unknowns: gmsh also lists nodes of
  // lower-dimensional entities that no element uses, which would give singular rows.
  std::unordered_map<std::size_t, int> index_of;
  std::vector<std::size_t> all_tags;
  std::vector<double> coords, param;
  gmsh::model::mesh::getNodes(all_tags, coords, param, -1, -1, true, false);
  std::unordered_map<std::size_t, std::size_t> pos_of;
  for (std::size_t i = 0; i < all_tags.size(); ++i) pos_of[all_tags[i]] = i;

  for (std::size_t b = 0; b < types.size(); ++b) {
    std::string name;
    int edim, order, nn, npn;
    std::vector<double> lc;
    gmsh::model::mesh::getElementProperties(types[b], name, edim, order, nn, lc, npn);
    for (std::size_t e = 0; e < etags[b].size(); ++e) {
      std::vector<int> conn(nn);
      for (int i = 0; i < nn; ++i) {
        const std::size_t tag = enodes[b][e * nn + i];
        auto [it, inserted] = index_of.try_emplace(tag, static_cast<int>(mesh.nodes.size()));
        if (inserted) {
          const std::size_t p = pos_of.at(tag);
          Vec<dim> X;
          for (int d = 0; d < dim; ++d) X[d] = coords[3 * p + d];
          mesh.nodes.push_back(X);
          mesh.node_tags.push_back(tag);
        }
        conn[i] = it->second;
      }
      mesh.element_types.push_back(types[b]);
      mesh.element_nodes.push_back(std::move(conn));
      mesh.element_tags.push_back(etags[b][e]);
    }
  }
  if (mesh.element_nodes.empty())
    throw InputError(source, "", "the mesh has no elements of dimension " + std::to_string(dim));

  // node -> elements, to find the element each boundary facet bounds
  std::vector<std::vector<int>> elements_of(mesh.nodes.size());
  for (int e = 0; e < mesh.num_elements(); ++e)
    for (int n : mesh.element_nodes[e]) elements_of[n].push_back(e);

  gmsh::vectorpair groups;
  gmsh::model::getPhysicalGroups(groups, -1);
  for (auto [gdim, gtag] : groups) {
    std::string name;
    gmsh::model::getPhysicalName(gdim, gtag, name);
    if (name.empty()) name = std::to_string(gdim) + ":" + std::to_string(gtag);
    std::set<int> node_set;
    std::vector<int> entities;
    gmsh::model::getEntitiesForPhysicalGroup(gdim, gtag, entities);
    auto& facets = mesh.facet_groups[name];
    for (int ent : entities) {
      std::vector<int> ftypes;
      std::vector<std::vector<std::size_t>> ftags, fnodes;
      gmsh::model::mesh::getElements(ftypes, ftags, fnodes, gdim, ent);
      for (std::size_t b = 0; b < ftypes.size(); ++b) {
        const std::size_t nn = ftags[b].empty() ? 0 : fnodes[b].size() / ftags[b].size();
        for (std::size_t f = 0; f < ftags[b].size(); ++f) {
          BoundaryFacet facet;
          facet.gmsh_type = ftypes[b];
          bool known = true;
          for (std::size_t i = 0; i < nn; ++i) {
            auto it = index_of.find(fnodes[b][f * nn + i]);
            if (it == index_of.end()) { known = false; break; }
            facet.nodes.push_back(it->second);
          }
          if (!known) continue;  // e.g. a point or curve not on any element
          node_set.insert(facet.nodes.begin(), facet.nodes.end());
          if (gdim != dim - 1) continue;
          // The parent is the element holding every node of the facet.
          for (int cand : elements_of[facet.nodes[0]]) {
            const auto& en = mesh.element_nodes[cand];
            if (std::all_of(facet.nodes.begin(), facet.nodes.end(),
                            [&](int n) { return std::find(en.begin(), en.end(), n) != en.end(); })) {
              facet.parent_element = cand;
              break;
            }
          }
          // gmsh can leave the surface mesh non-conforming to the volume mesh (e.g. transfinite
          // volumes split into tetrahedra): the coupling could not bind to such a facet.
          if (facet.parent_element < 0)
            throw InputError(source, "", "a facet of physical group '" + name + "' (gmsh tag " +
                                             std::to_string(ftags[b][f]) + ") is not a face of any element: non-conforming mesh");
          facets.push_back(std::move(facet));
        }
      }
    }
    if (facets.empty()) mesh.facet_groups.erase(name);
    mesh.node_groups[name].assign(node_set.begin(), node_set.end());
  }
  return mesh;
}

template <int dim>
Mesh<dim> mesh_from_geo(const std::string& geo_path, const MeshOptions& options) {
  if (!std::filesystem::is_regular_file(geo_path))
    throw InputError(geo_path, "", "geometry file not found");
  if (options.order != 1 && options.order != 2)
    throw InputError(geo_path, "order", "element order must be 1 or 2");
  if (!(options.element_size > 0))
    throw InputError(geo_path, "element_size", "element size must be positive");

  const OmpThreadKeeper keep(1);  // mesh on one thread; opening and meshing apply gmsh's General.NumThreads
  auto session = GmshSession::acquire(options.verbose);
  std::lock_guard lock(GmshSession::mutex());
  gmsh::clear();
  // ONELAB values outlive a model: clear them so that one mesh's parameters never leak into the next.
  gmsh::onelab::clear();
  gmsh::onelab::setNumber("Parameters/lc", {options.element_size});
  for (const auto& [name, value] : options.parameters) gmsh::onelab::setNumber(name, {value});
  gmsh::option::setNumber("Mesh.ElementOrder", options.order);
  gmsh::option::setNumber("Mesh.SecondOrderIncomplete", options.serendipity ? 1 : 0);
  gmsh::option::setNumber("Mesh.RecombineAll", options.recombine ? 1 : 0);
  gmsh::option::setNumber("Mesh.Recombine3DAll", options.recombine && dim == 3 ? 1 : 0);
  gmsh::logger::start();
  auto last_error = [] {
    std::string e;
    gmsh::logger::getLastError(e);
    return e;
  };
  try {
    gmsh::open(geo_path);
  } catch (...) {
    const std::string e = last_error();
    gmsh::logger::stop();
    throw InputError(geo_path, "", "gmsh cannot read it: " + (e.empty() ? std::string("unknown error") : e));
  }
  try {
    gmsh::model::mesh::generate(dim);
  } catch (...) {
    const std::string e = last_error();
    gmsh::logger::stop();
    throw InputError(geo_path, "", "gmsh cannot mesh it: " + e);
  }
  gmsh::logger::stop();
  Mesh<dim> mesh = mesh_from_gmsh_model<dim>(geo_path);
  gmsh::clear();
  return mesh;
}

template Mesh<2> mesh_from_geo<2>(const std::string&, const MeshOptions&);
template Mesh<3> mesh_from_geo<3>(const std::string&, const MeshOptions&);
template Mesh<2> mesh_from_gmsh_model<2>(const std::string&);
template Mesh<3> mesh_from_gmsh_model<3>(const std::string&);

}  // namespace mpsfem::fem
