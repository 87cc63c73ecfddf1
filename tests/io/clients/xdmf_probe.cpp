// xdmf_probe FILE.xdmf: loads an XDMF file with the XDMF library's own reader
// (Debian's libxdmf) and prints, as JSON, what a visualisation client sees:
// every temporal collection, its grids (time, points, elements, rectilinear
// dimensions) and every attribute's values read from the heavy data.
#include <XdmfAttribute.hpp>
#include <XdmfDomain.hpp>
#include <XdmfGeometry.hpp>
#include <XdmfGridCollection.hpp>
#include <XdmfReader.hpp>
#include <XdmfRectilinearGrid.hpp>
#include <XdmfTime.hpp>
#include <XdmfTopology.hpp>
#include <XdmfUnstructuredGrid.hpp>

#include <cstdio>
#include <exception>
#include <string>

namespace {

void print_values(const shared_ptr<XdmfArray>& a) {
  if (!a->isInitialized()) a->read();
  std::printf("[");
  for (unsigned k = 0; k < a->getSize(); ++k) std::printf("%s%.9g", k ? "," : "", a->getValue<double>(k));
  std::printf("]");
}

template <class Grid>
void print_attributes(const shared_ptr<Grid>& g) {
  std::printf("\"attributes\":{");
  for (unsigned k = 0; k < g->getNumberAttributes(); ++k) {
    auto a = g->getAttribute(k);
    std::printf("%s\"%s\":{\"center\":\"%s\",\"values\":", k ? "," : "", a->getName().c_str(),
                a->getCenter() == XdmfAttributeCenter::Cell() ? "Cell" : a->getCenter() == XdmfAttributeCenter::Node() ? "Node" : "other");
    print_values(a);
    std::printf("}");
  }
  std::printf("}");
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: xdmf_probe FILE.xdmf\n");
    return 2;
  }
  try {
    shared_ptr<XdmfReader> reader = XdmfReader::New();
    shared_ptr<XdmfDomain> domain = shared_dynamic_cast<XdmfDomain>(reader->read(argv[1]));
    if (!domain) throw std::runtime_error("no domain");
    std::printf("{\"collections\":[");
    for (unsigned c = 0; c < domain->getNumberGridCollections(); ++c) {
      auto col = domain->getGridCollection(c);
      std::printf("%s{\"name\":\"%s\",\"type\":\"%s\",\"grids\":[", c ? "," : "", col->getName().c_str(),
                  col->getType() == XdmfGridCollectionType::Temporal() ? "Temporal" : "other");
      bool first = true;
      for (unsigned k = 0; k < col->getNumberUnstructuredGrids(); ++k, first = false) {
        auto g = col->getUnstructuredGrid(k);
        auto geo = g->getGeometry();
        if (!geo->isInitialized()) geo->read();
        if (!g->getTopology()->isInitialized()) g->getTopology()->read();
        std::printf("%s{\"kind\":\"unstructured\",\"name\":\"%s\",\"time\":%.17g,\"topology\":\"%s\",\"elements\":%u,"
                    "\"geometry\":\"%s\",\"points\":%u,\"xy\":",
                    first ? "" : ",", g->getName().c_str(), g->getTime() ? g->getTime()->getValue() : -1.0,
                    g->getTopology()->getType()->getName().c_str(), g->getTopology()->getNumberElements(),
                    geo->getType()->getName().c_str(), geo->getNumberPoints());
        print_values(geo);
        std::printf(",");
        print_attributes(g);
        std::printf("}");
      }
      for (unsigned k = 0; k < col->getNumberRectilinearGrids(); ++k, first = false) {
        auto g = col->getRectilinearGrid(k);
        std::printf("%s{\"kind\":\"rectilinear\",\"name\":\"%s\",\"time\":%.17g,\"dimensions\":", first ? "" : ",",
                    g->getName().c_str(), g->getTime() ? g->getTime()->getValue() : -1.0);
        print_values(g->getDimensions());
        std::printf(",\"x\":");
        print_values(g->getCoordinates(0));
        std::printf(",\"y\":");
        print_values(g->getCoordinates(1));
        std::printf(",\"cells\":%u,", g->getTopology()->getNumberElements());
        print_attributes(g);
        std::printf("}");
      }
      std::printf("]}");
    }
    std::printf("]}\n");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "xdmf_probe: %s: %s\n", argv[1], e.what());
    return 1;
  }
  return 0;
}
