// builtin:NAME?key=value parsing, typed getters and unknown-key rejection.
#include <gtest/gtest.h>

#include "kinvis/core/error.hpp"
#include "kinvis/data/builtin_meshes.hpp"
#include "kinvis/data/builtin_spec.hpp"

namespace kinvis {
namespace {

// Runs f and returns the InputError message (fails the test when nothing is thrown).
template <class F>
std::string inputErrorOf(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos);
    return e.what();
  }
  ADD_FAILURE() << "expected InputError";
  return "";
}

TEST(BuiltinSpec, ParsesNameAndParameters) {
  EXPECT_TRUE(isBuiltinSpec("builtin:torus"));
  EXPECT_FALSE(isBuiltinSpec("torus.obj"));
  EXPECT_FALSE(isBuiltinSpec("xbuiltin:torus"));
  const BuiltinSpec s = parseBuiltinSpec("builtin:torus?R=2&r=0.5&name=a=b");
  EXPECT_EQ(s.name, "torus");
  EXPECT_EQ(s.text, "builtin:torus?R=2&r=0.5&name=a=b");
  ASSERT_EQ(s.params.size(), 3u);
  EXPECT_EQ(s.params.at("R"), "2");
  EXPECT_EQ(s.params.at("name"), "a=b");
  EXPECT_DOUBLE_EQ(s.getDouble("R", 1.0), 2.0);
  EXPECT_DOUBLE_EQ(s.getDouble("r", 1.0), 0.5);
  EXPECT_DOUBLE_EQ(s.getDouble("missing", 7.5), 7.5);
  EXPECT_EQ(s.getString("name", ""), "a=b");
  const BuiltinSpec bare = parseBuiltinSpec("builtin:sphere");
  EXPECT_EQ(bare.name, "sphere");
  EXPECT_TRUE(bare.params.empty());
}

TEST(BuiltinSpec, MalformedSpecsAreInputErrors) {
  EXPECT_NE(inputErrorOf([] { parseBuiltinSpec("builtin:"); }).find("missing dataset name"), std::string::npos);
  EXPECT_NE(inputErrorOf([] { parseBuiltinSpec("builtin:?n=3"); }).find("missing dataset name"), std::string::npos);
  EXPECT_NE(inputErrorOf([] { parseBuiltinSpec("builtin:torus?R"); }).find("expected key=value"), std::string::npos);
  EXPECT_NE(inputErrorOf([] { parseBuiltinSpec("builtin:torus?=3"); }).find("expected key=value"), std::string::npos);
  EXPECT_NE(inputErrorOf([] { parseBuiltinSpec("builtin:torus?n=3&n=4"); }).find("key given twice"),
            std::string::npos);
}

TEST(BuiltinSpec, TypedGettersRejectBadValues) {
  const BuiltinSpec s = parseBuiltinSpec("builtin:x?d=abc&e=1e999&i=2.5&u=-1&b=maybe&big=20&nan=nan&ok=3");
  auto msg = inputErrorOf([&] { s.getDouble("d", 0); });
  EXPECT_NE(msg.find("builtin:x?"), std::string::npos) << msg;
  EXPECT_NE(msg.find("parameter d"), std::string::npos) << msg;
  EXPECT_NE(msg.find("'abc' is not a number"), std::string::npos) << msg;
  inputErrorOf([&] { s.getDouble("e", 0); });
  inputErrorOf([&] { s.getDouble("nan", 0); });
  EXPECT_NE(inputErrorOf([&] { s.getInt("i", 0); }).find("'2.5' is not an integer"), std::string::npos);
  EXPECT_NE(inputErrorOf([&] { s.getUint("u", 0); }).find("non-negative integer"), std::string::npos);
  EXPECT_NE(inputErrorOf([&] { s.getBool("b", false); }).find("not a boolean"), std::string::npos);
  EXPECT_NE(inputErrorOf([&] { s.getInt("big", 0, 1, 10); }).find("in [1, 10]"), std::string::npos);
  EXPECT_NE(inputErrorOf([&] { s.getDouble("big", 0, 0, 1); }).find("in [0, 1]"), std::string::npos);
  EXPECT_EQ(s.getInt("ok", 0, 1, 10), 3);
  EXPECT_EQ(s.getUint("ok", 0), 3u);
  EXPECT_EQ(parseBuiltinSpec("builtin:x?b=on").getBool("b", false), true);
  EXPECT_EQ(parseBuiltinSpec("builtin:x?b=0").getBool("b", true), false);
}

TEST(BuiltinSpec, RejectUnusedNamesTheKeyAndTheAcceptedKeys) {
  const BuiltinSpec s = parseBuiltinSpec("builtin:torus?RR=2");
  const std::string msg = inputErrorOf([&] { s.rejectUnused({"R", "r", "n"}); });
  EXPECT_NE(msg.find("parameter RR"), std::string::npos) << msg;
  EXPECT_NE(msg.find("accepted keys: R, r, n"), std::string::npos) << msg;
  EXPECT_NO_THROW(parseBuiltinSpec("builtin:torus?R=2").rejectUnused({"R", "r", "n"}));
}

TEST(BuiltinSpec, RejectUnreadUsesTheKeysTheGettersAskedFor) {
  const BuiltinSpec s = parseBuiltinSpec("builtin:vol?size=3&sise=4");
  s.getInt("size", 1);
  s.getDouble("iso", 0.5);
  const std::string msg = inputErrorOf([&] { s.rejectUnread(); });
  EXPECT_NE(msg.find("parameter sise"), std::string::npos) << msg;
  EXPECT_NE(msg.find("iso, size"), std::string::npos) << msg;
  const BuiltinSpec t = parseBuiltinSpec("builtin:vol?size=3");
  t.getInt("size", 1);
  EXPECT_NO_THROW(t.rejectUnread());
}

TEST(BuiltinSpec, BuiltinMeshesRejectUnknownKeysAndNames) {
  const std::string msg = inputErrorOf([] { makeBuiltinMesh(parseBuiltinSpec("builtin:torus?RR=2")); });
  EXPECT_NE(msg.find("RR"), std::string::npos) << msg;
  EXPECT_NE(msg.find("R, r, n, jitter, seed"), std::string::npos) << msg;
  for (const std::string& name : builtinMeshNames()) {
    EXPECT_TRUE(isBuiltinMeshName(name));
    inputErrorOf([&] { makeBuiltinMesh(parseBuiltinSpec("builtin:" + name + "?bogus=1")); });
  }
  EXPECT_FALSE(isBuiltinMeshName("teapot"));
  EXPECT_NE(inputErrorOf([] { makeBuiltinMesh(parseBuiltinSpec("builtin:teapot")); }).find("sphere, ellipsoid, capsule, torus"),
            std::string::npos);
  inputErrorOf([] { makeBuiltinMesh(parseBuiltinSpec("builtin:torus?R=1&r=1")); });
  inputErrorOf([] { makeBuiltinMesh(parseBuiltinSpec("builtin:torus?jitter=2")); });
  inputErrorOf([] { makeBuiltinMesh(parseBuiltinSpec("builtin:sphere?n=0")); });
  inputErrorOf([] { makeBuiltinMesh(parseBuiltinSpec("builtin:plane?size=-1")); });
}

}  // namespace
}  // namespace kinvis
