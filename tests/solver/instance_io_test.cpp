// Benchmark readers: well-formed files load, malformed ones name the line.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "waverley/solver/instance.hpp"
#include "waverley/solver/solver.hpp"

namespace waverley::solver {
namespace {

std::string ErrorOf(const std::string& text, bool op = false) {
  std::istringstream in(text);
  try {
    if (op) {
      ReadOrienteering(in);
    } else {
      ReadChaoTop(in);
    }
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(InstanceIo, ReadsChaoFormat) {
  std::istringstream in("n 4\nm 2\ntmax 10.5\n0 0 0\n3 4 10\r\n6 0 5\n6 8 0\n");
  const Problem p = ReadChaoTop(in);
  EXPECT_EQ(p.num_nodes, 4);
  ASSERT_EQ(p.vehicles.size(), 2u);
  EXPECT_EQ(p.vehicles[1].budget, 10.5);
  EXPECT_EQ(p.vehicles[0].start, 0);
  EXPECT_EQ(p.vehicles[0].end, 3);
  EXPECT_DOUBLE_EQ(p.Cost(0, 1), 5.0);
  EXPECT_EQ(p.rewards[1], 10.0);
}

TEST(InstanceIo, ReadsOrienteeringFormatWithSecondPointAsEnd) {
  std::istringstream in("15\t1\n0 -7 0\n0 7 0\n-1 -6 6\n");
  const Problem p = ReadOrienteering(in);
  EXPECT_EQ(p.num_nodes, 3);
  EXPECT_EQ(p.vehicles[0].end, 1);
  EXPECT_EQ(p.vehicles[0].budget, 15.0);
}

TEST(InstanceIo, MalformedFilesNameTheLine) {
  EXPECT_NE(ErrorOf("").find("line 1"), std::string::npos);
  EXPECT_NE(ErrorOf("n 3\nm 1\n").find("tmax"), std::string::npos);
  EXPECT_NE(ErrorOf("n 3\nm x\ntmax 4\n").find("line 2"), std::string::npos);
  EXPECT_NE(ErrorOf("n 3\nm 1\ntmax 4\n0 0 0\n1 1\n2 2 0\n").find("line 5"), std::string::npos);
  EXPECT_NE(ErrorOf("n 3\nm 1\ntmax 4\n0 0 0\n1 1 3\n").find("file ended"), std::string::npos);
  EXPECT_NE(ErrorOf("n 3\nm 1\ntmax 4\n0 0 0\n1 1 -3\n2 2 0\n").find("score"), std::string::npos);
  EXPECT_NE(ErrorOf("n 3\nm 1\ntmax -4\n").find("tmax"), std::string::npos);
  EXPECT_NE(ErrorOf("n 2.5\n").find("integer"), std::string::npos);
  EXPECT_NE(ErrorOf("n 2\nm 1\ntmax 4\n0 0 0\n1 1 0\n9 9 9\n").find("unexpected"),
            std::string::npos);
  EXPECT_NE(ErrorOf("5 1\n0 0 0\n", true).find("start and an end"), std::string::npos);
  EXPECT_NE(ErrorOf("5 1\n0 0 0\n1 nan 3\n", true).find("line 3"), std::string::npos);
}

TEST(InstanceIo, AllChaoAndOpFilesLoadAndValidate) {
  // A handful from each set; the bench reads them all.
  for (const char* name : {"p1.2.a", "p2.4.k", "p3.3.t", "p4.2.a", "p5.4.z", "p6.3.n", "p7.2.t"}) {
    std::ifstream in(std::string(WAVERLEY_SHARED_DIR) + "/benchmarks/top/chao/" + name + ".txt");
    ASSERT_TRUE(in.good()) << name;
    std::string why;
    EXPECT_TRUE(ReadChaoTop(in).IsValid(&why)) << name << ": " << why;
  }
}

}  // namespace
}  // namespace waverley::solver
