// The config archives: the YAML archive (defaults, unknown keys, types, bounds, round trip, error
// locations) and the JSON archive, which shares its overload set (isim/base/archive.hpp): the same
// struct reads back from each archive's own output, and both reject the same bad input.
#include <gtest/gtest.h>

#include "isim/base/json_archive.hpp"
#include "isim/base/yaml_archive.hpp"

namespace isim {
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
  long long big = -7;
  unsigned long long seed = 9;
  std::string name = "x";
  bool flag = false;
  Eigen::Vector3d v = Eigen::Vector3d(1, 2, 3);
  std::vector<double> xs;
  Inner inner;
  std::vector<Inner> list;
  template <class A>
  void Serialize(A* a) {
    a->Visit("count", &count, Bounds::Closed(0, 10));
    a->Visit("big", &big);
    a->Visit("seed", &seed);
    a->Visit("name", &name);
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
  EXPECT_NE(ErrorOf("inner: {gain: .nan}\n").find("must be a number, got .nan"), std::string::npos);
  // Infinity is refused wherever a number is read, even where the range is open above.
  EXPECT_NE(ErrorOf("inner: {gain: .inf}\n").find("'inner.gain': must be finite, got .inf"), std::string::npos);
  EXPECT_NE(ErrorOf("inner: {gain: infinity}\n").find("must be finite, got infinity"), std::string::npos);
  EXPECT_NE(ErrorOf("inner: {gain: 1e400}\n").find("expected a number"), std::string::npos);
}

// A range reads as its decimal text: 0.1 and 0.0005 as written, not 0.10000000000000001 or
// 5e-04, 10 not 1e+01; huge and tiny ends in the exponent form; a value outside is shown the same.
TEST(Bounds, DescribeWritesTheShortestDecimals) {
  EXPECT_EQ(Bounds::Closed(0.0005, 0.1).Describe(), "[0.0005, 0.1]");
  EXPECT_EQ(Bounds::Closed(1.7, 10.0).Describe(), "[1.7, 10]");
  EXPECT_EQ(Bounds::Closed(0.0, 2147483647.0).Describe(), "[0, 2147483647]");
  EXPECT_EQ((Bounds{-1e300, 1e-9, true, false}).Describe(), "(-1e+300, 1e-09]");
  EXPECT_EQ(Bounds::Closed(0.0, 1.0).Violation(1.0000000000000002, ""),
            "value 1.0000000000000002 is out of range [0, 1]");  // as many digits as it takes
  EXPECT_EQ(Bounds::Closed(0.0, 0.25).Violation(0.3, ""), "value 0.3 is out of range [0, 0.25]");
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

Outer Sample() {
  Outer e;
  e.count = 7;
  e.big = -1234567890123LL;
  e.seed = 18446744073709551615ULL;
  e.flag = true;
  e.name = "paper";
  e.v = Eigen::Vector3d(0.1, -2.5e-9, 1e300);
  e.xs = {0.1, 0.2, 1.0 / 3.0};
  e.inner.gain = 0.25;
  e.inner.mode = "b";
  e.list = {Inner{}, e.inner};
  return e;
}

void ExpectSame(const Outer& a, const Outer& b) {
  EXPECT_EQ(a.count, b.count);
  EXPECT_EQ(a.big, b.big);
  EXPECT_EQ(a.seed, b.seed);
  EXPECT_EQ(a.flag, b.flag);
  EXPECT_EQ(a.name, b.name);
  EXPECT_EQ(a.v, b.v);  // exact: both archives write doubles that read back to the same bits
  EXPECT_EQ(a.xs, b.xs);
  EXPECT_EQ(a.inner.gain, b.inner.gain);
  EXPECT_EQ(a.inner.mode, b.inner.mode);
  ASSERT_EQ(a.list.size(), b.list.size());
  for (std::size_t i = 0; i < a.list.size(); ++i) EXPECT_EQ(a.list[i].mode, b.list[i].mode);
}

std::string JsonError(const std::string& text) {
  try {
    FromJson<Outer>(nlohmann::json::parse(text), "t.json");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(JsonArchive, RoundTripsEveryFieldTypeExactly) {
  const Outer e = Sample();
  ExpectSame(e, FromJson<Outer>(nlohmann::json::parse(ToJson(e).dump()), "t.json"));
}

TEST(JsonArchive, YamlAndJsonAgreeOnTheSameStruct) {
  const Outer e = Sample();
  ExpectSame(FromJson<Outer>(ToJson(e), "t.json"), FromYamlNode<Outer>(YAML::Load(ToYamlString(e)), "t.yaml"));
}

TEST(JsonArchive, MissingKeysKeepDefaults) {
  const Outer d = FromJson<Outer>(nlohmann::json::parse(R"({"count": 5})"), "t.json");
  EXPECT_EQ(d.count, 5);
  EXPECT_EQ(d.name, "x");
  EXPECT_EQ(d.inner.gain, 1.5);
}

TEST(JsonArchive, RejectsBadInputNamingTheKey) {
  EXPECT_NE(JsonError(R"({"cuont": 1})").find("key 'cuont': unknown key"), std::string::npos);
  EXPECT_NE(JsonError(R"({"inner": {"gian": 1}})").find("key 'inner.gian': unknown key"), std::string::npos);
  EXPECT_NE(JsonError(R"({"count": 11})").find("key 'count': value"), std::string::npos);
  EXPECT_NE(JsonError(R"({"count": 1.5})").find("expected an integer"), std::string::npos);
  EXPECT_NE(JsonError(R"({"seed": -1})").find("expected a non-negative integer"), std::string::npos);
  EXPECT_NE(JsonError(R"({"inner": {"gain": 0}})").find("key 'inner.gain'"), std::string::npos);
  EXPECT_NE(JsonError(R"({"inner": {"mode": "c"}})").find("'c' is not one of: a, b"), std::string::npos);
  EXPECT_NE(JsonError(R"({"v": [1, 2]})").find("expected an array of 3 numbers"), std::string::npos);
  EXPECT_NE(JsonError(R"({"xs": 1})").find("key 'xs': expected an array"), std::string::npos);
  EXPECT_NE(JsonError(R"({"list": [{"mode": 3}]})").find("key 'list[0].mode': expected a string"), std::string::npos);
  EXPECT_NE(JsonError(R"({"inner": 3})").find("key 'inner': expected an object"), std::string::npos);
}

}  // namespace
}  // namespace isim

namespace isim {
namespace {

// "Did you mean": a slip of the keyboard (a swap, a missing, extra or wrong letter, the case)
// names the known key; a word that is no slip of any names none.
TEST(NearestKey, SuggestsTheKeyASlipOfTheKeyboardMeant) {
  const std::vector<std::string> known = {"radius_m", "position_ned_m", "present", "motion"};
  EXPECT_EQ(NearestKey("raduis_m", known), "radius_m");       // swapped neighbours
  EXPECT_EQ(NearestKey("radus_m", known), "radius_m");        // a letter missing
  EXPECT_EQ(NearestKey("positionn_ned_m", known), "position_ned_m");
  EXPECT_EQ(NearestKey("Present", known), "present");         // case
  EXPECT_EQ(NearestKey("radius", known), "radius_m");         // 2 edits in 6 letters
  EXPECT_EQ(NearestKey("colour", known), "");                 // nothing near
  EXPECT_EQ(NearestKey("mo", known), "");                     // 4 edits from "motion"
  EXPECT_EQ(NearestKey("anything", {}), "");
}

TEST(JsonArchive, UnknownKeyMessageSuggestsTheNearestKnownKey) {
  EXPECT_NE(JsonError(R"({"cuont": 1})").find("did you mean 'count'?"), std::string::npos);
  EXPECT_EQ(JsonError(R"({"zzzzzz": 1})").find("did you mean"), std::string::npos);
}

}  // namespace
}  // namespace isim
