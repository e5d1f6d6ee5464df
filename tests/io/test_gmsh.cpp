// write_gmsh_pos / write_gmsh_msh on a hand-made TetMesh (a cube in six tets), read back
// token by token: the layout of the parsed view and of MSH 4.1, coordinates and values
// exact, bad input refused before any file appears. (Gmsh itself reads them in
// test_gmsh_binary.cpp.)
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "io/write_gmsh.hpp"
#include "metric/tensor.hpp"
#include "temp_dir.hpp"

using namespace octometric;
using octometric::testing::TempDir;

namespace {

// The cube [0,1]×[0,2]×[0,3] cut into the six tets around its 0–7 diagonal, positive.
octree::TetMesh cube_mesh() {
  octree::TetMesh m;
  for (int k = 0; k < 2; ++k)
    for (int j = 0; j < 2; ++j)
      for (int i = 0; i < 2; ++i) m.nodes.emplace_back(i * 1.0, j * 2.0, k * 3.0);
  const int perms[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
  for (const auto& p : perms) {
    std::array<Index, 4> t{};
    int at = 0;
    for (int s = 0; s < 3; ++s) {
      at |= 1 << p[s];
      t[size_t(s + 1)] = Index(at);
    }
    const Vec3 a = m.nodes[size_t(t[0])];
    const double v = (m.nodes[size_t(t[1])] - a)
                         .dot((m.nodes[size_t(t[2])] - a).cross(m.nodes[size_t(t[3])] - a));
    if (v < 0) std::swap(t[0], t[1]);
    m.tets.push_back(t);
    m.tet_leaf.push_back(0);
  }
  m.corner_nodes = 8;
  return m;
}

std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// An anisotropic metric per tet, different in every tet.
std::vector<metric::Metric> tet_metrics(size_t n) {
  std::vector<metric::Metric> ms;
  for (size_t t = 0; t < n; ++t) {
    const double a = 0.3 + 0.1 * double(t);
    const Mat3 R = Eigen::AngleAxisd(a, Vec3(1, 2, 3).normalized()).toRotationMatrix();
    ms.push_back(metric::Metric::from_sizes(R, 0.1 / 3 * (1 + double(t)), 0.2, 0.7));
  }
  return ms;
}

}  // namespace

TEST_CASE("write_gmsh_pos: one SS and one TS view, coordinates and values exact") {
  TempDir dir("io-gmsh-pos");
  const auto mesh = cube_mesh();
  const auto ms = tet_metrics(mesh.tets.size());
  io::GmshField size{"size", 1, {}}, tensor{"metric", 9, {}};
  for (const auto& m : ms) {
    size.values.push_back(m.h_min());
    double c[9];
    m.to_tensor9(c);
    tensor.values.insert(tensor.values.end(), c, c + 9);
  }
  const auto path = dir / "f.pos";
  io::write_gmsh_pos(path, mesh, {size, tensor});

  // Tokenise on the punctuation of the parsed format.
  std::string text = slurp(path);
  REQUIRE(text.rfind("View \"size\" {\n", 0) == 0);
  REQUIRE(text.find("View \"metric\" {\n") != std::string::npos);
  for (char& ch : text)
    if (ch == '(' || ch == ')' || ch == '{' || ch == '}' || ch == ',' || ch == ';') ch = ' ';
  std::istringstream in(text);
  std::string word, name;
  for (const auto* f : {&size, &tensor}) {
    in >> word >> name;
    CHECK(word == "View");
    CHECK(name == "\"" + f->name + "\"");
    for (size_t t = 0; t < mesh.tets.size(); ++t) {
      in >> word;
      CHECK(word == (f->components == 1 ? "SS" : "TS"));
      for (int k = 0; k < 4; ++k)
        for (int d = 0; d < 3; ++d) {
          double x;
          in >> x;
          CHECK(x == mesh.nodes[size_t(mesh.tets[t][size_t(k)])][d]);
        }
      for (int k = 0; k < 4; ++k)  // every node carries the tet's value
        for (int q = 0; q < f->components; ++q) {
          double v;
          in >> v;
          CHECK(v == f->values[size_t(f->components) * t + size_t(q)]);
        }
    }
  }
  REQUIRE(in);
  CHECK(!(in >> word));  // nothing after the second view
}

TEST_CASE("write_gmsh_msh: MSH 4.1 sections, one volume entity, node and element data") {
  TempDir dir("io-gmsh-msh");
  const auto mesh = cube_mesh();
  io::GmshField node_size{"size", 1, {}};
  for (size_t i = 0; i < mesh.nodes.size(); ++i) node_size.values.push_back(0.1 + 0.01 * double(i));
  io::GmshField tet_tensor{"metric", 9, {}};
  for (const auto& m : tet_metrics(mesh.tets.size())) {
    double c[9];
    m.to_tensor9(c);
    tet_tensor.values.insert(tet_tensor.values.end(), c, c + 9);
  }
  const auto path = dir / "f.msh";
  io::write_gmsh_msh(path, mesh, {node_size}, {tet_tensor});

  std::istringstream in(slurp(path));
  std::string w;
  auto expect = [&](const std::string& token) {
    in >> w;
    CHECK(w == token);
  };
  auto number = [&] {
    double x = -1;
    in >> x;
    return x;
  };
  expect("$MeshFormat");
  expect("4.1");
  expect("0");
  expect("8");
  expect("$EndMeshFormat");
  expect("$Entities");
  for (const double c : {0, 0, 0, 1}) CHECK(number() == c);
  CHECK(number() == 1);                                                        // volume tag
  for (const double c : {0.0, 0.0, 0.0, 1.0, 2.0, 3.0}) CHECK(number() == c);  // its box
  CHECK(number() == 0);                                                        // physical tags
  CHECK(number() == 0);                                                        // bounding surfaces
  expect("$EndEntities");
  expect("$Nodes");
  for (const double c : {1, 8, 1, 8}) CHECK(number() == c);  // blocks, nodes, min, max tag
  for (const double c : {3, 1, 0, 8}) CHECK(number() == c);  // dim, tag, parametric, count
  for (int i = 1; i <= 8; ++i) CHECK(number() == i);
  for (const auto& p : mesh.nodes)
    for (int d = 0; d < 3; ++d) CHECK(number() == p[d]);
  expect("$EndNodes");
  expect("$Elements");
  for (const double c : {1, 6, 1, 6}) CHECK(number() == c);
  for (const double c : {3, 1, 4, 6}) CHECK(number() == c);  // dim, tag, type 4 (tet), count
  for (size_t t = 0; t < mesh.tets.size(); ++t) {
    CHECK(number() == double(t + 1));
    for (const Index v : mesh.tets[t]) CHECK(number() == v + 1);
  }
  expect("$EndElements");
  for (const auto* f : {&node_size, &tet_tensor}) {
    const bool nodes = f == &node_size;
    const size_t n = nodes ? mesh.nodes.size() : mesh.tets.size();
    expect(nodes ? "$NodeData" : "$ElementData");
    expect("1");
    expect("\"" + f->name + "\"");
    expect("1");  // one real tag: time 0
    expect("0");
    expect("3");  // three integer tags: time step, components, entities
    expect("0");
    CHECK(number() == f->components);
    CHECK(number() == double(n));
    for (size_t e = 0; e < n; ++e) {
      CHECK(number() == double(e + 1));
      for (int q = 0; q < f->components; ++q)
        CHECK(number() == f->values[size_t(f->components) * e + size_t(q)]);
    }
    expect(nodes ? "$EndNodeData" : "$EndElementData");
  }
  CHECK(!(in >> w));
}

TEST_CASE("write_gmsh_*: bad sizes, component counts and node ids refused before writing") {
  TempDir dir("io-gmsh-bad");
  auto mesh = cube_mesh();
  const auto path = dir / "bad.msh";
  CHECK_THROWS_AS(io::write_gmsh_pos(path, mesh, {{"size", 1, std::vector<double>(5)}}),
                  InternalError);
  CHECK_THROWS_AS(io::write_gmsh_pos(path, mesh, {{"v", 3, std::vector<double>(18)}}),
                  InternalError);
  CHECK_THROWS_AS(io::write_gmsh_pos(path, mesh, {{"a\"b", 1, std::vector<double>(6)}}),
                  InternalError);
  CHECK_THROWS_AS(io::write_gmsh_msh(path, mesh, {{"size", 1, std::vector<double>(6)}}),
                  InternalError);
  mesh.tets[2][1] = 8;
  CHECK_THROWS_AS(io::write_gmsh_msh(path, mesh, {}), InternalError);
  CHECK(std::filesystem::is_empty(dir.path()));
}
