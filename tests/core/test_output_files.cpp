#include <catch2/catch.hpp>
#include <fstream>

#include "core/error.hpp"
#include "core/output_files.hpp"
#include "temp_dir.hpp"

using namespace octometric;

TEST_CASE("an atomic write leaves the old file or the whole new one, never a part") {
  testing::TempDir t("atomic");
  const auto path = t / "out.txt";
  write_file_atomically(path, [](std::ostream& o) { o << "first"; });
  CHECK_THROWS_AS(write_file_atomically(path,
                                        [](std::ostream& o) {
                                          o << "partial";
                                          throw Error("disk on fire");
                                        }),
                  Error);
  std::ifstream in(path);
  std::string text;
  in >> text;
  CHECK(text == "first");
  int entries = 0;
  for (const auto& e : std::filesystem::directory_iterator(t.path())) {
    (void)e;
    ++entries;
  }
  CHECK(entries == 1);  // no temporary left behind
}

TEST_CASE("an output folder that is not committed is removed with what it holds") {
  testing::TempDir t("outdir");
  const auto dir = t / "a" / "b";
  {
    OutputDirectory out(dir);
    out.create();
    std::ofstream(out.file("x.vtp")) << "data";
    CHECK(std::filesystem::exists(dir / "x.vtp"));
  }
  CHECK_FALSE(std::filesystem::exists(t / "a"));
  {
    OutputDirectory out(dir);
    out.create();
    std::ofstream(out.file("x.vtp")) << "data";
    out.commit();
  }
  CHECK(std::filesystem::exists(dir / "x.vtp"));
  // A folder that existed before keeps its other files.
  std::ofstream(dir / "keep.txt") << "mine";
  {
    OutputDirectory out(dir);
    out.create();
    std::ofstream(out.file("y.vtp")) << "data";
  }
  CHECK(std::filesystem::exists(dir / "keep.txt"));
  CHECK_FALSE(std::filesystem::exists(dir / "y.vtp"));
  // A file in the way of the folder is a clear error.
  std::ofstream(t / "file") << "x";
  OutputDirectory blocked(t / "file");
  CHECK_THROWS_WITH(blocked.create(), Catch::Contains("cannot create output folder"));
}
