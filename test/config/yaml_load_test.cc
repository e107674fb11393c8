// Reading YAML files: strict numbers, wrong-typed nodes, duplicate keys, and only regular files
// of bounded size. Every error names the file, the line, the dotted field, the value and the rule.
#include <filesystem>
#include <fstream>
#include <string>

#include <sys/stat.h>

#include <gtest/gtest.h>

#include "common/temp_file.h"

#include "steerfeel/config/yaml_util.h"

namespace steerfeel::config {
namespace {

std::string Write(const std::string& name, const std::string& text) {
  return steerfeel::testing::WriteTestFile(name, text);
}

// Reads `a.x` of the file as a `T` through a MapReader, finishing both maps.
template <typename T>
T ReadX(const std::string& path) {
  const YAML::Node root = LoadYamlFile(path);
  MapReader r(root, path, "");
  MapReader a = r.Sub("a");
  T v{};
  a.Read("x", v);
  a.Finish();
  r.Finish();
  return v;
}

template <typename T>
std::string ErrorOf(const std::string& path) {
  try {
    (void)ReadX<T>(path);
  } catch (const ConfigError& e) {
    return e.what();
  } catch (const std::exception& e) {
    return std::string("NOT A ConfigError: ") + e.what();
  }
  return "no error";
}

void ExpectHas(const std::string& m, std::initializer_list<std::string> parts) {
  for (const auto& p : parts) EXPECT_NE(m.find(p), std::string::npos) << m << "  lacks  " << p;
}

TEST(StrictNumbers, DoublesMustBeWholeFiniteDecimalNumbers) {
  for (const std::string bad : {"0.05abc", "1e", "0x10", "yes", "no", "'1 '", "1_000", "1,5",
                                "'0.05 x'", ".inf", "-.inf", ".nan", "nan", "inf", "1e400", "~",
                                "''"}) {
    const std::string m = ErrorOf<double>(Write("d.yaml", "# one number\na:\n  x: " + bad + "\n"));
    ExpectHas(m, {"d.yaml:3", "a.x", "number"});
    EXPECT_EQ(m.find("NOT A"), std::string::npos) << m;
    EXPECT_EQ(m.find("bad conversion"), std::string::npos) << m;
  }
  EXPECT_EQ(ReadX<double>(Write("ok.yaml", "a: {x: 0.05}\n")), 0.05);
  EXPECT_EQ(ReadX<double>(Write("ok2.yaml", "a: {x: -2e-3}\n")), -2e-3);
  EXPECT_EQ(ReadX<double>(Write("ok3.yaml", "a: {x: +3}\n")), 3.0);
  EXPECT_EQ(ReadX<double>(Write("ok4.yaml", "a: {x: 7}\n")), 7.0);
}

TEST(StrictNumbers, IntegersMustBeWholeDecimalIntegers) {
  for (const std::string bad : {"3.5", "0x10", "yes", "1e3", "12abc", "99999999999", "'4 '", "~"}) {
    const std::string m = ErrorOf<int>(Write("i.yaml", "a:\n  x: " + bad + "\n"));
    ExpectHas(m, {"i.yaml:2", "a.x", "integer"});
    EXPECT_EQ(m.find("NOT A"), std::string::npos) << m;
  }
  EXPECT_EQ(ReadX<int>(Write("ok.yaml", "a: {x: 12}\n")), 12);
  EXPECT_EQ(ReadX<int>(Write("ok2.yaml", "a: {x: -4}\n")), -4);
}

TEST(StrictNumbers, ListsOfNumbersAreStrictToo) {
  const std::string m = ErrorOf<std::vector<double>>(Write("l.yaml", "a:\n  x: [1, 2,\n      0.5abc]\n"));
  ExpectHas(m, {"l.yaml:3", "a.x", "0.5abc", "number"});
  const std::string m2 = ErrorOf<std::vector<double>>(Write("l2.yaml", "a:\n  x: [1, [2]]\n"));
  ExpectHas(m2, {"l2.yaml:2", "a.x", "number"});
  EXPECT_EQ(m2.find("NOT A"), std::string::npos) << m2;
}

TEST(WrongTypes, AMapOrListWhereANumberGoesNamesTheField) {
  ExpectHas(ErrorOf<double>(Write("m.yaml", "a:\n  x: {y: 1}\n")), {"m.yaml:2", "a.x", "number"});
  ExpectHas(ErrorOf<int>(Write("m2.yaml", "a:\n  x: [1]\n")), {"m2.yaml:2", "a.x", "integer"});
  ExpectHas(ErrorOf<bool>(Write("m3.yaml", "a:\n  x: {y: 1}\n")), {"m3.yaml:2", "a.x", "true or false"});
  ExpectHas(ErrorOf<std::string>(Write("m4.yaml", "a:\n  x: [1]\n")), {"m4.yaml:2", "a.x", "string"});
  ExpectHas(ErrorOf<double>(Write("m5.yaml", "a: 3\n")), {"m5.yaml:1", "a", "map"});
}

TEST(WrongTypes, AKeyThatIsNotANameIsAnErrorNotABadConversion) {
  const std::string m = ErrorOf<double>(Write("k.yaml", "a:\n  x: 1\n  [p, q]: 2\n"));
  ExpectHas(m, {"k.yaml:3", "a:", "key"});
  EXPECT_EQ(m.find("NOT A"), std::string::npos) << m;
}


std::string LoadError(const std::string& path) {
  try {
    (void)LoadYamlFile(path);
  } catch (const ConfigError& e) {
    return e.what();
  } catch (const std::exception& e) {
    return std::string("NOT A ConfigError: ") + e.what();
  }
  return "no error";
}

TEST(DuplicateKeys, ARepeatedKeyNamesTheFileBothLinesAndTheKey) {
  ExpectHas(LoadError(Write("dup.yaml", "a: 1\nb: 2\na: 3\n")),
            {"dup.yaml:3", "'a'", "line 1", "twice"});
  ExpectHas(LoadError(Write("dup2.yaml", "top:\n  inner:\n    x: 1\n    y: 2\n    x: 3\n")),
            {"dup2.yaml:5", "top.inner.x", "line 3"});
  ExpectHas(LoadError(Write("dup3.yaml", "list:\n  - {k: 1, k: 2}\n")),
            {"dup3.yaml:2", "list[0].k", "line 2"});
  EXPECT_EQ(LoadError(Write("ok.yaml", "a: {x: 1}\nb: {x: 1}\nc: [{x: 1}, {x: 2}]\n")), "no error");
}

TEST(OnlyRegularFiles, AFolderADeviceOrAFifoIsRefusedWithoutReading) {
  const std::string dir = steerfeel::testing::TestTempDir();
  ExpectHas(LoadError(dir), {dir, "is a folder, not a file"});
  ExpectHas(LoadError("/dev/zero"), {"/dev/zero", "not a regular file"});
  const std::string fifo = dir + "/pipe.yaml";
  std::filesystem::remove(fifo);
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  ExpectHas(LoadError(fifo), {fifo, "not a regular file"});
  ExpectHas(LoadError(dir + "/missing.yaml"), {"missing.yaml", "cannot open"});
  // A symlink loop is a ConfigError naming it (a regression test: it already was one).
  const std::string loop = dir + "/loop.yaml";
  std::filesystem::remove(loop);
  std::filesystem::create_symlink(loop, loop);
  ExpectHas(LoadError(loop), {loop, "cannot open"});
}

TEST(OnlyRegularFiles, AYamlFileLargerThan64MiBIsRefusedWithTheLimit) {
  const std::string big = steerfeel::testing::TestTempDir() + "/big.yaml";
  {
    std::ofstream f(big);
    f << "a: 1\n";
  }
  std::filesystem::resize_file(big, 64 * 1024 * 1024 + 1);  // sparse: no 64 MiB written
  ExpectHas(LoadError(big), {"big.yaml", "67108865 bytes", "64 MiB"});
}

}  // namespace
}  // namespace steerfeel::config
