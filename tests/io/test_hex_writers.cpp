// write_hex_msh and write_hex_exodus on a slab of 2 × 2 × 1 unit cubes (18 nodes, 4 hexes,
// 16 outward boundary quads): the .msh parsed back here and read by Gmsh itself (the
// Debian `gmsh` binary: counts, corners and positive Jacobians in Gmsh's own view), the
// Exodus file read back by vtkExodusIIReader (HEX8 block, side set, element variables);
// bad input refused before any file appears, an unwritable path reported by name.
// The Gmsh test case is skipped (exit 77, CTest's SKIP_RETURN_CODE) when `gmsh` is not
// on PATH.
#define CATCH_CONFIG_EXTERNAL_INTERFACES
#include <sys/wait.h>
#include <vtkCellData.h>
#include <vtkCellType.h>
#include <vtkCompositeDataIterator.h>
#include <vtkCompositeDataSet.h>
#include <vtkDataArray.h>
#include <vtkExodusIIReader.h>
#include <vtkIdList.h>
#include <vtkInformation.h>
#include <vtkMultiBlockDataSet.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkSmartPointer.h>
#include <vtkUnstructuredGrid.h>

#include <algorithm>
#include <array>
#include <catch2/catch.hpp>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "io/write_hex_exodus.hpp"
#include "io/write_hex_msh.hpp"
#include "temp_dir.hpp"

using namespace octometric;
using octometric::testing::TempDir;

namespace {

int g_skipped = 0;

// A run made only of skipped test cases (CTest runs them one by one) exits 77.
struct HexWritersSkipListener : Catch::TestEventListenerBase {
  using TestEventListenerBase::TestEventListenerBase;
  void testRunEnded(const Catch::TestRunStats& stats) override {
    if (g_skipped > 0 && stats.totals.testCases.total() == std::uint64_t(g_skipped) &&
        stats.totals.assertions.failed == 0) {
      std::fflush(nullptr);
      std::exit(77);
    }
  }
};

// VTK_HEXAHEDRON's faces, counter-clockwise seen from outside.
constexpr int kFaces[6][4] = {{0, 4, 7, 3}, {1, 2, 6, 5}, {0, 1, 5, 4},
                              {3, 7, 6, 2}, {0, 3, 2, 1}, {4, 5, 6, 7}};

struct Slab {
  Points V;
  Hexes H;
  Quads Q;
  std::vector<io::CellField> fields;
  io::HexMeshData data() const { return {&V, &H, &Q, fields}; }
};

// 2 × 2 × 1 unit cubes, nodes x fastest; the boundary quads are the faces that occur once.
Slab slab() {
  Slab s;
  const auto id = [](int i, int j, int k) { return Index(i + 3 * (j + 3 * k)); };
  s.V.resize(18, 3);
  for (int k = 0; k < 2; ++k)
    for (int j = 0; j < 3; ++j)
      for (int i = 0; i < 3; ++i) s.V.row(id(i, j, k)) << i, j, k;
  s.H.resize(4, 8);
  for (int j = 0; j < 2; ++j)
    for (int i = 0; i < 2; ++i)
      s.H.row(i + 2 * j) << id(i, j, 0), id(i + 1, j, 0), id(i + 1, j + 1, 0), id(i, j + 1, 0),
          id(i, j, 1), id(i + 1, j, 1), id(i + 1, j + 1, 1), id(i, j + 1, 1);
  std::map<std::array<Index, 4>, std::vector<std::array<Index, 4>>> faces;
  for (Eigen::Index h = 0; h < s.H.rows(); ++h)
    for (const auto& f : kFaces) {
      std::array<Index, 4> q{s.H(h, f[0]), s.H(h, f[1]), s.H(h, f[2]), s.H(h, f[3])};
      auto key = q;
      std::sort(key.begin(), key.end());
      faces[key].push_back(q);
    }
  std::vector<std::array<Index, 4>> boundary;
  for (const auto& [key, qs] : faces)
    if (qs.size() == 1) boundary.push_back(qs[0]);
  s.Q.resize(Eigen::Index(boundary.size()), 4);
  for (size_t q = 0; q < boundary.size(); ++q)
    for (int c = 0; c < 4; ++c) s.Q(Eigen::Index(q), c) = boundary[q][size_t(c)];
  s.fields = {{"scaled_jacobian", 1, {1.0, 0.75, 0.5, 0.125}, false},
              {"level", 1, {0, 1, 2, 3}, true}};
  return s;
}

std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

size_t files_in(const std::filesystem::path& dir) {
  return size_t(std::distance(std::filesystem::directory_iterator(dir),
                              std::filesystem::directory_iterator{}));
}

struct Msh {
  std::string format;
  std::vector<std::string> physical_names;  // "dim tag "name""
  std::map<long long, Vec3> nodes;
  struct Block {
    int dim = 0, entity = 0, type = 0;
    std::vector<long long> tags;
    std::vector<std::vector<long long>> nodes;
  };
  std::vector<Block> blocks;
  std::map<std::string, std::map<long long, double>> element_data;
  std::map<std::string, std::string> element_data_text;  // the first value as written
};

// An MSH 4.1 ASCII file as written by write_hex_msh or by Gmsh (no parametric nodes).
Msh read_msh41(const std::filesystem::path& path) {
  std::ifstream in(path);
  Msh out;
  std::string line;
  const auto nodes_of = [](int type) { return type == 5 ? 8 : type == 3 ? 4 : type == 15 ? 1 : 0; };
  while (std::getline(in, line)) {
    if (line == "$MeshFormat") {
      std::getline(in, out.format);
    } else if (line == "$PhysicalNames") {
      int n = 0;
      in >> n;
      std::getline(in, line);
      for (int i = 0; i < n; ++i) {
        std::getline(in, line);
        out.physical_names.push_back(line);
      }
    } else if (line == "$Nodes") {
      long long blocks, n, lo, hi;
      in >> blocks >> n >> lo >> hi;
      for (long long b = 0; b < blocks; ++b) {
        int dim, tag, parametric;
        long long count;
        in >> dim >> tag >> parametric >> count;
        REQUIRE(parametric == 0);
        std::vector<long long> tags(static_cast<size_t>(count));
        for (auto& t : tags) in >> t;
        for (const auto t : tags) {
          Vec3 p;
          in >> p.x() >> p.y() >> p.z();
          out.nodes[t] = p;
        }
      }
    } else if (line == "$Elements") {
      long long blocks, n, lo, hi;
      in >> blocks >> n >> lo >> hi;
      for (long long b = 0; b < blocks; ++b) {
        Msh::Block block;
        long long count;
        in >> block.dim >> block.entity >> block.type >> count;
        const int k = nodes_of(block.type);
        REQUIRE(k > 0);
        for (long long e = 0; e < count; ++e) {
          long long tag;
          in >> tag;
          block.tags.push_back(tag);
          std::vector<long long> v(static_cast<size_t>(k));
          for (auto& x : v) in >> x;
          block.nodes.push_back(v);
        }
        out.blocks.push_back(block);
      }
    } else if (line == "$ElementData") {
      int strings = 0, reals = 0, ints = 0;
      in >> strings;
      std::getline(in, line);
      std::string name;
      std::getline(in, name);
      name = name.substr(1, name.size() - 2);
      in >> reals;
      double r;
      for (int i = 0; i < reals; ++i) in >> r;
      in >> ints;
      std::vector<long long> tags(static_cast<size_t>(ints));
      for (auto& t : tags) in >> t;
      REQUIRE(ints == 3);
      REQUIRE(tags[1] == 1);
      for (long long e = 0; e < tags[2]; ++e) {
        long long tag;
        std::string value;
        in >> tag >> value;
        if (e == 0) out.element_data_text[name] = value;
        out.element_data[name][tag] = std::stod(value);
      }
    }
  }
  REQUIRE(in.eof());
  return out;
}

// Runs gmsh without a display and with a time limit; its output goes to `log`. The exit
// status (124: timed out).
int run_gmsh(const std::string& args, const std::filesystem::path& log) {
  const std::string cmd =
      "env -u DISPLAY timeout 60 gmsh -nopopup " + args + " > '" + log.string() + "' 2>&1";
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// The one grid under the top-level block `group` ("Element Blocks", "Side Sets") of
// vtkExodusIIReader's output; null if there is not exactly one.
vtkUnstructuredGrid* exodus_grid(vtkMultiBlockDataSet* root, const std::string& group) {
  for (unsigned b = 0; b < root->GetNumberOfBlocks(); ++b) {
    const char* name = root->GetMetaData(b)->Get(vtkCompositeDataSet::NAME());
    if (name == nullptr || name != group) continue;
    auto* blocks = vtkMultiBlockDataSet::SafeDownCast(root->GetBlock(b));
    if (blocks == nullptr || blocks->GetNumberOfBlocks() != 1) return nullptr;
    return vtkUnstructuredGrid::SafeDownCast(blocks->GetBlock(0));
  }
  return nullptr;
}

}  // namespace

CATCH_REGISTER_LISTENER(HexWritersSkipListener)

TEST_CASE("the test slab: 16 outward boundary quads", "[hex_writers]") {
  const Slab s = slab();
  REQUIRE(s.Q.rows() == 16);
  const Vec3 centre(1, 1, 0.5);
  for (Eigen::Index q = 0; q < s.Q.rows(); ++q) {
    const Vec3 a = s.V.row(s.Q(q, 0)), b = s.V.row(s.Q(q, 1)), c = s.V.row(s.Q(q, 2));
    const Vec3 mid = 0.5 * (a + c);
    CHECK((b - a).cross(c - b).dot(mid - centre) > 0);
  }
}

TEST_CASE("write_hex_msh: the MSH 4.1 sections with their tags and data as written",
          "[hex_writers]") {
  TempDir t("io-hex-msh");
  const Slab s = slab();
  const auto path = t / "slab.msh";
  const auto bytes = io::write_hex_msh(path, s.data());
  CHECK(bytes == std::filesystem::file_size(path));
  CHECK(files_in(t.path()) == 1);

  const Msh m = read_msh41(path);
  CHECK(m.format == "4.1 0 8");
  CHECK(m.physical_names == std::vector<std::string>{"3 1 \"solid\"", "2 2 \"boundary\""});
  REQUIRE(m.nodes.size() == 18);
  CHECK(m.nodes.begin()->first == 1);
  CHECK(m.nodes.rbegin()->first == 18);
  for (const auto& [tag, p] : m.nodes) CHECK(p == Vec3(s.V.row(Eigen::Index(tag - 1))));
  REQUIRE(m.blocks.size() == 2);
  const auto& hexes = m.blocks[0];
  CHECK(hexes.dim == 3);
  CHECK(hexes.entity == 1);
  CHECK(hexes.type == 5);
  REQUIRE(hexes.tags.size() == 4);
  for (size_t h = 0; h < 4; ++h) {
    CHECK(hexes.tags[h] == (long long)h + 1);
    for (int c = 0; c < 8; ++c) CHECK(hexes.nodes[h][size_t(c)] == s.H(Eigen::Index(h), c) + 1);
  }
  const auto& quads = m.blocks[1];
  CHECK(quads.dim == 2);
  CHECK(quads.type == 3);
  REQUIRE(quads.tags.size() == 16);
  for (size_t q = 0; q < 16; ++q) {
    CHECK(quads.tags[q] == (long long)q + 5);
    for (int c = 0; c < 4; ++c) CHECK(quads.nodes[q][size_t(c)] == s.Q(Eigen::Index(q), c) + 1);
  }
  REQUIRE(m.element_data.size() == 2);
  const auto& sj = m.element_data.at("scaled_jacobian");
  REQUIRE(sj.size() == 4);
  for (long long e = 1; e <= 4; ++e) CHECK(sj.at(e) == s.fields[0].values[size_t(e - 1)]);
  CHECK(m.element_data.at("level").at(4) == 3);
  CHECK(m.element_data_text.at("level") == "0");  // an integer field is written as integers
  CHECK(m.element_data_text.at("scaled_jacobian") == "1");

  SECTION("without boundary quads: one physical group, hexes only") {
    io::HexMeshData d = s.data();
    d.boundary = nullptr;
    d.hex_fields.clear();
    io::write_hex_msh(t / "hexes.msh", d);
    const Msh h = read_msh41(t / "hexes.msh");
    CHECK(h.physical_names == std::vector<std::string>{"3 1 \"solid\""});
    REQUIRE(h.blocks.size() == 1);
    CHECK(h.blocks[0].tags.size() == 4);
    CHECK(h.element_data.empty());
  }
}

TEST_CASE("write_hex_msh: Gmsh reads the file back with the same hexes and positive Jacobians",
          "[hex_writers][gmsh]") {
  if (std::system("command -v gmsh > /dev/null 2>&1") != 0) {
    ++g_skipped;
    WARN("gmsh is not on PATH: skipped");
    return;
  }
  TempDir t("io-hex-msh-gmsh");
  const Slab s = slab();
  const auto path = t / "slab.msh";
  io::write_hex_msh(path, s.data());

  // Gmsh re-saves what it read (-0: no meshing; Mesh.SaveAll: every element, not only
  // those in physical groups, so nothing is dropped silently).
  const auto resaved = t / "resaved.msh";
  std::string args = "'";
  args += path.string();
  args += "' -0 -format msh41 -save_all -o '";
  args += resaved.string();
  args += "'";
  int rc = run_gmsh(args, t / "resave.log");
  std::string log = slurp(t / "resave.log");
  INFO(log.substr(0, 4000));
  REQUIRE(rc == 0);
  CHECK(log.find("Error") == std::string::npos);
  const Msh m = read_msh41(resaved);
  REQUIRE(m.nodes.size() == 18);
  size_t hexes = 0, quads = 0;
  for (const auto& b : m.blocks) {
    for (size_t e = 0; e < b.tags.size(); ++e) {
      if (b.type == 5) {
        // Gmsh keeps the element and node tags: the same corners in the same order.
        const auto h = Eigen::Index(b.tags[e] - 1);
        REQUIRE(h < 4);
        for (int c = 0; c < 8; ++c)
          CHECK(m.nodes.at(b.nodes[e][size_t(c)]) == Vec3(s.V.row(s.H(h, c))));
      }
    }
    (b.type == 5 ? hexes : quads) += b.tags.size();
  }
  CHECK(hexes == 4);
  CHECK(quads == 16);

  // Gmsh's own view of the elements: the Jacobian determinant of each hex at its sampling
  // points (AnalyseMeshQuality; a unit cube on Gmsh's [-1, 1]^3 reference hex has 1/8
  // everywhere, a hex in the wrong corner order -1/8), and -check's mesh coherence
  // (a warning per element of negative volume). The fields come in as views 0 and 1.
  const auto geo = t / "quality.geo";
  std::ofstream(geo) << "Merge \"" << path.string() << "\";\n"
                     << "Plugin(AnalyseMeshQuality).JacobianDeterminant = 1;\n"
                     << "Plugin(AnalyseMeshQuality).DimensionOfElements = 3;\n"
                     << "Plugin(AnalyseMeshQuality).Run;\n"
                     << "Printf(\"octometric views %g\", PostProcessing.NbViews);\n"
                     << "Printf(\"octometric view0 %.17g %.17g\", View[0].Min, View[0].Max);\n";
  rc = run_gmsh("'" + geo.string() + "' -0 -check", t / "quality.log");
  log = slurp(t / "quality.log");
  INFO(log.substr(0, 4000));
  REQUIRE(rc == 0);
  CHECK(log.find("Error") == std::string::npos);
  CHECK(log.find("Warning") == std::string::npos);
  CHECK(log.find("checking the Jacobian of 4 elements") != std::string::npos);
  const auto at = log.find("minJ ");
  REQUIRE(at != std::string::npos);
  std::string figures = log.substr(log.find('=', at) + 1, 80);
  std::replace(figures.begin(), figures.end(), ',', ' ');
  double min_j = 0, avg_j = 0, max_j = 0;
  std::istringstream(figures) >> min_j >> avg_j >> max_j;
  CHECK(min_j == Approx(0.125));
  CHECK(max_j == Approx(0.125));
  CHECK(log.find("octometric views 2") != std::string::npos);
  CHECK(log.find("octometric view0 0.125 1") != std::string::npos);  // scaled_jacobian
}

TEST_CASE("write_hex_exodus: read back by vtkExodusIIReader", "[hex_writers]") {
  TempDir t("io-hex-exodus");
  const Slab s = slab();
  const auto path = t / "slab.exo";
  const auto bytes = io::write_hex_exodus(path, s.data());
  CHECK(bytes == std::filesystem::file_size(path));
  CHECK(files_in(t.path()) == 1);

  vtkNew<vtkExodusIIReader> reader;
  reader->SetFileName(path.c_str());
  REQUIRE(reader->CanReadFile(path.c_str()) == 1);
  reader->UpdateInformation();
  CHECK(reader->GetNumberOfObjects(vtkExodusIIReader::ELEM_BLOCK) == 1);
  CHECK(reader->GetObjectId(vtkExodusIIReader::ELEM_BLOCK, 0) == 1);
  CHECK(std::string(reader->GetObjectName(vtkExodusIIReader::ELEM_BLOCK, 0)) == "solid");
  REQUIRE(reader->GetNumberOfObjects(vtkExodusIIReader::SIDE_SET) == 1);
  CHECK(reader->GetObjectId(vtkExodusIIReader::SIDE_SET, 0) == 1);
  CHECK(std::string(reader->GetObjectName(vtkExodusIIReader::SIDE_SET, 0)) == "boundary ID: 1");
  // The fields and nothing else (the block and global ids are not variables).
  CHECK(reader->GetNumberOfObjectArrays(vtkExodusIIReader::ELEM_BLOCK) == 2);
  reader->SetObjectStatus(vtkExodusIIReader::SIDE_SET, 0, 1);
  reader->SetAllArrayStatus(vtkExodusIIReader::ELEM_BLOCK, 1);
  reader->GenerateGlobalElementIdArrayOn();
  reader->GenerateGlobalNodeIdArrayOn();
  reader->Update();
  auto* root = vtkMultiBlockDataSet::SafeDownCast(reader->GetOutput());
  REQUIRE(root != nullptr);

  vtkUnstructuredGrid* grid = exodus_grid(root, "Element Blocks");
  REQUIRE(grid != nullptr);
  REQUIRE(grid->GetNumberOfPoints() == 18);
  REQUIRE(grid->GetNumberOfCells() == 4);
  for (vtkIdType c = 0; c < 4; ++c) {
    CHECK(grid->GetCellType(c) == VTK_HEXAHEDRON);
    vtkNew<vtkIdList> ids;
    grid->GetCellPoints(c, ids);
    REQUIRE(ids->GetNumberOfIds() == 8);
    for (int k = 0; k < 8; ++k) {
      double x[3];
      grid->GetPoint(ids->GetId(k), x);
      CHECK(Vec3(x[0], x[1], x[2]) == Vec3(s.V.row(s.H(c, k))));
    }
  }
  vtkDataArray* element_ids = grid->GetCellData()->GetGlobalIds();
  REQUIRE(element_ids != nullptr);
  for (vtkIdType c = 0; c < 4; ++c) CHECK(element_ids->GetTuple1(c) == double(c + 1));
  vtkDataArray* node_ids = grid->GetPointData()->GetGlobalIds();
  REQUIRE(node_ids != nullptr);
  for (vtkIdType p = 0; p < 18; ++p) {  // the reader orders the points its own way
    double x[3];
    grid->GetPoint(p, x);
    CHECK(Vec3(x[0], x[1], x[2]) == Vec3(s.V.row(Eigen::Index(node_ids->GetTuple1(p)) - 1)));
  }
  vtkDataArray* sj = grid->GetCellData()->GetArray("scaled_jacobian");
  REQUIRE(sj != nullptr);
  for (vtkIdType c = 0; c < 4; ++c) CHECK(sj->GetTuple1(c) == s.fields[0].values[size_t(c)]);
  vtkDataArray* level = grid->GetCellData()->GetArray("level");
  REQUIRE(level != nullptr);
  CHECK(level->GetTuple1(3) == 3);

  // The side set: 16 quads, each the face of its hex it was given as.
  vtkUnstructuredGrid* sides = exodus_grid(root, "Side Sets");
  REQUIRE(sides != nullptr);
  REQUIRE(sides->GetNumberOfCells() == 16);
  std::vector<std::array<Vec3, 4>> expected, read;
  for (Eigen::Index q = 0; q < 16; ++q)
    expected.push_back({Vec3(s.V.row(s.Q(q, 0))), Vec3(s.V.row(s.Q(q, 1))),
                        Vec3(s.V.row(s.Q(q, 2))), Vec3(s.V.row(s.Q(q, 3)))});
  for (vtkIdType c = 0; c < 16; ++c) {
    CHECK(sides->GetCellType(c) == VTK_QUAD);
    vtkNew<vtkIdList> ids;
    sides->GetCellPoints(c, ids);
    REQUIRE(ids->GetNumberOfIds() == 4);
    std::array<Vec3, 4> q;
    for (int k = 0; k < 4; ++k) sides->GetPoint(ids->GetId(k), q[size_t(k)].data());
    // Compare up to rotation of the corners (the side's first corner is the reader's).
    const auto first = std::min_element(q.begin(), q.end(), [](const Vec3& a, const Vec3& b) {
      return std::lexicographical_compare(a.data(), a.data() + 3, b.data(), b.data() + 3);
    });
    std::rotate(q.begin(), first, q.end());
    read.push_back(q);
  }
  for (auto& q : expected) {
    const auto first = std::min_element(q.begin(), q.end(), [](const Vec3& a, const Vec3& b) {
      return std::lexicographical_compare(a.data(), a.data() + 3, b.data(), b.data() + 3);
    });
    std::rotate(q.begin(), first, q.end());
  }
  const auto less = [](const std::array<Vec3, 4>& a, const std::array<Vec3, 4>& b) {
    return std::lexicographical_compare(a[0].data(), a[0].data() + 12, b[0].data(),
                                        b[0].data() + 12);
  };
  std::sort(expected.begin(), expected.end(), less);
  std::sort(read.begin(), read.end(), less);
  CHECK(read == expected);

  SECTION("a quad two hexes share is the side of the hex it runs round the same way") {
    // The face x = 1, y in [0, 1] between hex 0 and hex 1, seen from outside hex 1 (its
    // normal -x); hex 0's face runs the other way round.
    const auto id = [](int i, int j, int k) { return Index(i + 3 * (j + 3 * k)); };
    Quads shared(1, 4);
    shared << id(1, 0, 0), id(1, 0, 1), id(1, 1, 1), id(1, 1, 0);
    io::HexMeshData d = s.data();
    d.boundary = &shared;
    io::write_hex_exodus(t / "shared.exo", d);
    vtkNew<vtkExodusIIReader> r;
    r->SetFileName((t / "shared.exo").c_str());
    r->UpdateInformation();
    r->SetObjectStatus(vtkExodusIIReader::SIDE_SET, 0, 1);
    r->Update();
    vtkUnstructuredGrid* side =
        exodus_grid(vtkMultiBlockDataSet::SafeDownCast(r->GetOutput()), "Side Sets");
    REQUIRE(side != nullptr);
    REQUIRE(side->GetNumberOfCells() == 1);
    vtkNew<vtkIdList> ids;
    side->GetCellPoints(0, ids);
    REQUIRE(ids->GetNumberOfIds() == 4);
    Vec3 p[3];
    for (int k = 0; k < 3; ++k) side->GetPoint(ids->GetId(k), p[k].data());
    const Vec3 normal = (p[1] - p[0]).cross(p[2] - p[1]);
    CHECK(normal.x() < 0);
    CHECK(normal.y() == 0);
    CHECK(normal.z() == 0);
  }
}

TEST_CASE("hex writers: bad input throws before writing and an unwritable path is named",
          "[hex_writers]") {
  TempDir t("io-hex-writers-bad");
  const Slab s = slab();
  using Writer = std::uintmax_t (*)(const std::filesystem::path&, const io::HexMeshData&);
  for (const auto& [name, write] : {std::pair<const char*, Writer>{"msh", io::write_hex_msh},
                                    {"exodus", io::write_hex_exodus}}) {
    INFO(name);
    const auto path = t / "bad.out";
    Hexes out_of_range = s.H;
    out_of_range(2, 5) = 18;
    io::HexMeshData d = s.data();
    d.H = &out_of_range;
    CHECK_THROWS_AS(write(path, d), InternalError);
    Quads bad_quads = s.Q;
    bad_quads(3, 1) = -1;
    d = s.data();
    d.boundary = &bad_quads;
    CHECK_THROWS_AS(write(path, d), InternalError);
    d = s.data();
    d.hex_fields[0].values.pop_back();
    CHECK_THROWS_AS(write(path, d), InternalError);
    d = s.data();
    d.hex_fields[1].name = "scaled_jacobian";
    CHECK_THROWS_AS(write(path, d), InternalError);
    d = s.data();
    d.V = nullptr;
    CHECK_THROWS_AS(write(path, d), InternalError);
    CHECK(files_in(t.path()) == 0);

    const auto missing = t / "no-such-folder" / "slab.out";
    try {
      write(missing, s.data());
      FAIL("no exception");
    } catch (const InternalError& e) {
      FAIL(e.what());
    } catch (const Error& e) {
      CHECK(std::string(e.what()).find(missing.string()) != std::string::npos);
    }
    CHECK(files_in(t.path()) == 0);
  }

  SECTION("exodus: a boundary quad that is no hex face") {
    Quads not_a_face = s.Q;
    not_a_face.row(0) << 0, 1, 4, 13;
    io::HexMeshData d = s.data();
    d.boundary = &not_a_face;
    CHECK_THROWS_AS(io::write_hex_exodus(t / "bad.exo", d), InternalError);
    CHECK(files_in(t.path()) == 0);
  }
}

TEST_CASE("hex writers: an empty mesh gives a valid file with no elements", "[hex_writers]") {
  TempDir t("io-hex-empty");
  const Points V(0, 3);
  const Hexes H(0, 8);
  const Quads Q(0, 4);
  const io::HexMeshData d{&V, &H, &Q, {}};
  CHECK(io::write_hex_msh(t / "empty.msh", d) > 0);
  const Msh m = read_msh41(t / "empty.msh");
  CHECK(m.format == "4.1 0 8");
  CHECK(m.nodes.empty());
  CHECK(m.blocks.empty());
  CHECK(io::write_hex_exodus(t / "empty.exo", d) > 0);
  vtkNew<vtkExodusIIReader> reader;
  CHECK(reader->CanReadFile((t / "empty.exo").c_str()) == 1);
}
