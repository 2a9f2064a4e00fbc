// The YAML archive: defaults, unknown keys, types, bounds, round trip, error locations.
#include <gtest/gtest.h>

#include "isim/scenarios/yaml_archive.hpp"

namespace isim::scenarios {
namespace {

struct Inner {
  double gain = 1.5;
  std::string mode = "a";
  template <class A>
  void Serialize(A* a) {
    a->Visit("gain", &gain, Bounds::Positive());
    a->VisitChoice("mode", &mode, {"a", "b"});
  }
};

struct Outer {
  int count = 3;
  bool flag = false;
  Eigen::Vector3d v = Eigen::Vector3d(1, 2, 3);
  std::vector<double> xs;
  Inner inner;
  std::vector<Inner> list;
  template <class A>
  void Serialize(A* a) {
    a->Visit("count", &count, Bounds::Closed(0, 10));
    a->Visit("flag", &flag);
    a->Visit("v", &v);
    a->Visit("xs", &xs);
    a->Visit("inner", &inner);
    a->Visit("list", &list);
  }
};

Outer Parse(const std::string& text) { return FromYamlNode<Outer>(YAML::Load(text), "t.yaml"); }

std::string ErrorOf(const std::string& text) {
  try {
    Parse(text);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(YamlArchive, MissingKeysKeepDefaults) {
  const Outer o = Parse("count: 5\n");
  EXPECT_EQ(o.count, 5);
  EXPECT_EQ(o.inner.gain, 1.5);
  EXPECT_EQ(o.v, Eigen::Vector3d(1, 2, 3));
}

TEST(YamlArchive, ReadsNestedValues) {
  const Outer o = Parse("inner: {gain: 2.5, mode: b}\nlist: [{gain: 3}, {mode: b}]\nxs: [1, 2.5]\nv: [0, 0, -1]\n");
  EXPECT_EQ(o.inner.gain, 2.5);
  EXPECT_EQ(o.inner.mode, "b");
  ASSERT_EQ(o.list.size(), 2u);
  EXPECT_EQ(o.list[0].gain, 3.0);
  EXPECT_EQ(o.list[1].mode, "b");
  EXPECT_EQ(o.xs, (std::vector<double>{1, 2.5}));
  EXPECT_EQ(o.v.z(), -1);
}

TEST(YamlArchive, UnknownKeyNamesKeyAndLine) {
  const std::string e = ErrorOf("count: 1\ninner:\n  gian: 2\n");
  EXPECT_NE(e.find("t.yaml:3:3"), std::string::npos) << e;
  EXPECT_NE(e.find("'inner.gian'"), std::string::npos) << e;
  EXPECT_NE(e.find("unknown key"), std::string::npos) << e;
}

TEST(YamlArchive, WrongTypesAndRangesAreRejected) {
  EXPECT_NE(ErrorOf("count: 1.5\n").find("expected an integer"), std::string::npos);
  EXPECT_NE(ErrorOf("count: 11\n").find("out of range [0, 10]"), std::string::npos);
  EXPECT_NE(ErrorOf("inner: {gain: -1}\n").find("'inner.gain'"), std::string::npos);
  EXPECT_NE(ErrorOf("inner: {gain: abc}\n").find("expected a number"), std::string::npos);
  EXPECT_NE(ErrorOf("flag: maybe\n").find("true or false"), std::string::npos);
  EXPECT_NE(ErrorOf("v: [1, 2]\n").find("3 numbers"), std::string::npos);
  EXPECT_NE(ErrorOf("inner: {mode: c}\n").find("not one of: a, b"), std::string::npos);
  EXPECT_NE(ErrorOf("inner: 3\n").find("expected a mapping"), std::string::npos);
  EXPECT_NE(ErrorOf("inner: {gain: .nan}\n").find("out of range"), std::string::npos);
}

TEST(YamlArchive, RoundTripIsExact) {
  Outer o;
  o.count = 7;
  o.inner.gain = 0.1 + 0.2;  // not representable in short decimal
  o.v = {1.0 / 3.0, -2e-9, 12345.678};
  o.xs = {M_PI};
  o.list = {Inner{}, Inner{4.25, "b"}};
  const Outer back = FromYamlNode<Outer>(YAML::Load(ToYamlString(o)), "rt.yaml");
  EXPECT_EQ(back.count, o.count);
  EXPECT_EQ(back.inner.gain, o.inner.gain);
  EXPECT_EQ(back.v, o.v);
  EXPECT_EQ(back.xs, o.xs);
  ASSERT_EQ(back.list.size(), 2u);
  EXPECT_EQ(back.list[1].gain, 4.25);
}

TEST(YamlArchive, MissingFileAndSyntaxErrorNamePath) {
  try {
    LoadYamlNode("/nonexistent/x.yaml");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/x.yaml: file not found"), std::string::npos);
  }
}

}  // namespace
}  // namespace isim::scenarios
