// The `samp` tool's argument parsing: strict, and errors name the argument.
#include <cmath>

#include "absl/strings/match.h"
#include "client/cli/args.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace samp::cli {
namespace {

using ::testing::HasSubstr;

MATCHER_P(IsInvalidArgumentWith, text, "") {
  return arg.status().code() == absl::StatusCode::kInvalidArgument &&
         absl::StrContains(arg.status().message(), text);
}

TEST(ParseFloatTest, AcceptsWholeFiniteNumbers) {
  EXPECT_FLOAT_EQ(*ParseFloat("1.5"), 1.5f);
  EXPECT_FLOAT_EQ(*ParseFloat("-2e-3"), -2e-3f);
  EXPECT_FLOAT_EQ(*ParseFloat("0"), 0.0f);
}

TEST(ParseFloatTest, RejectsTrailingTextEmptyAndNonFinite) {
  for (const char* bad : {"", " 1", "1 ", "1.5m", "abc", "nan", "inf", "1e99"}) {
    EXPECT_FALSE(ParseFloat(bad).ok()) << "'" << bad << "'";
  }
}

TEST(ParseVec3Test, ParsesThreeComponents) {
  const absl::StatusOr<client::Vec3> v = ParseVec3("1,-2.5,3e1");
  ASSERT_TRUE(v.ok()) << v.status();
  EXPECT_FLOAT_EQ(v->x, 1);
  EXPECT_FLOAT_EQ(v->y, -2.5f);
  EXPECT_FLOAT_EQ(v->z, 30);
}

TEST(ParseVec3Test, RejectsWrongComponentCount) {
  EXPECT_THAT(ParseVec3("1,2"), IsInvalidArgumentWith("2 components"));
  EXPECT_THAT(ParseVec3("1,2,3,4"), IsInvalidArgumentWith("4 components"));
  EXPECT_THAT(ParseVec3("1,,3"), IsInvalidArgumentWith("not a number"));
}

TEST(ParseCategoryTest, RoundTripsEveryName) {
  for (const char* name : {"floor", "wall", "obstacle", "chair", "armchair", "stool", "bench",
                           "sofa", "l_shaped_sofa", "bed", "table"}) {
    const absl::StatusOr<client::ObjectCategory> category = ParseCategory(name);
    ASSERT_TRUE(category.ok()) << name;
    EXPECT_EQ(CategoryName(*category), name);
  }
  EXPECT_THAT(ParseCategory("Sofa"), IsInvalidArgumentWith("unknown category 'Sofa'"));
}

TEST(FormatFromFileNameTest, UsesTheExtensionCaseInsensitively) {
  EXPECT_EQ(*FormatFromFileName("a/b.obj"), client::MeshFormat::kObj);
  EXPECT_EQ(*FormatFromFileName("B.PLY"), client::MeshFormat::kPly);
  EXPECT_EQ(*FormatFromFileName("c.off"), client::MeshFormat::kOff);
  EXPECT_EQ(*FormatFromFileName("d.glb"), client::MeshFormat::kGlb);
  EXPECT_THAT(FormatFromFileName("e.stl"), IsInvalidArgumentWith("unknown extension '.stl'"));
  EXPECT_THAT(FormatFromFileName("dir.d/mesh"), IsInvalidArgumentWith("no extension"));
}

TEST(ParseObjectTest, ParsesEveryKeyIncludingVectorValues) {
  const absl::StatusOr<ObjectArg> object = ParseObject(
      "id=sofa_1,category=sofa,file=m/sofa.bin,format=ply,unit_scale=0.01,up=z,at=1,0,-2,"
      "yaw_deg=90,scale=1,2,3");
  ASSERT_TRUE(object.ok()) << object.status();
  EXPECT_EQ(object->id, "sofa_1");
  EXPECT_EQ(object->category, client::ObjectCategory::kSofa);
  EXPECT_EQ(object->file, "m/sofa.bin");
  EXPECT_EQ(object->format, client::MeshFormat::kPly);
  EXPECT_FLOAT_EQ(object->unit_scale, 0.01f);
  EXPECT_EQ(object->up_axis, client::UpAxis::kZ);
  EXPECT_FLOAT_EQ(object->at.x, 1);
  EXPECT_FLOAT_EQ(object->at.z, -2);
  EXPECT_FLOAT_EQ(object->yaw_deg, 90);
  EXPECT_FLOAT_EQ(object->scale.y, 2);
  EXPECT_FLOAT_EQ(object->scale.z, 3);
}

TEST(ParseObjectTest, DefaultsFormatFromExtensionAndPlacementToIdentity) {
  const absl::StatusOr<ObjectArg> object = ParseObject("id=a,category=floor,file=room.OBJ");
  ASSERT_TRUE(object.ok()) << object.status();
  EXPECT_EQ(object->format, client::MeshFormat::kObj);
  EXPECT_FLOAT_EQ(object->unit_scale, 1);
  EXPECT_EQ(object->up_axis, client::UpAxis::kY);
  EXPECT_FLOAT_EQ(object->at.x, 0);
  EXPECT_FLOAT_EQ(object->scale.x, 1);
}

TEST(ParseObjectTest, RejectsMissingUnknownRepeatedAndBadKeys) {
  EXPECT_THAT(ParseObject("category=sofa,file=a.obj"), IsInvalidArgumentWith("id is required"));
  EXPECT_THAT(ParseObject("id=a,file=a.obj"), IsInvalidArgumentWith("category is required"));
  EXPECT_THAT(ParseObject("id=a,category=sofa"), IsInvalidArgumentWith("file is required"));
  EXPECT_THAT(ParseObject("id=a,category=sofa,file=a.obj,colour=red"),
              IsInvalidArgumentWith("unknown key 'colour'"));
  EXPECT_THAT(ParseObject("id=a,id=b,category=sofa,file=a.obj"),
              IsInvalidArgumentWith("key 'id' given twice"));
  EXPECT_THAT(ParseObject("id=a,category=sofa,file=a.obj,at=1,2"), IsInvalidArgumentWith("at:"));
  EXPECT_THAT(ParseObject("id=a,category=sofa,file=a.obj,scale=1,0,1"),
              IsInvalidArgumentWith("scale: every component must be > 0"));
  EXPECT_THAT(ParseObject("id=a,category=sofa,file=a.obj,unit_scale=-1"),
              IsInvalidArgumentWith("unit_scale: must be > 0"));
  EXPECT_THAT(ParseObject("id=a,category=sofa,file=a.obj,up=x"),
              IsInvalidArgumentWith("up: 'x' is not y or z"));
  EXPECT_THAT(ParseObject("id=a,category=sofa,file=a.obj,format=stl"),
              IsInvalidArgumentWith("format: 'stl'"));
  EXPECT_THAT(ParseObject("id=a,category=sofa,file=a.stl"), IsInvalidArgumentWith("format:"));
  EXPECT_THAT(ParseObject("oops,id=a"), IsInvalidArgumentWith("'oops' is not key=value"));
}

TEST(YawQuaternionTest, RotatesAboutUp) {
  const client::Quaternion q = YawQuaternion(180);
  EXPECT_NEAR(q.x, 0, 1e-6);
  EXPECT_NEAR(q.y, 1, 1e-6);
  EXPECT_NEAR(q.z, 0, 1e-6);
  EXPECT_NEAR(q.w, 0, 1e-6);
}

TEST(ParseCommandLineTest, ParsesSetSceneWithRepeatedObjects) {
  const absl::StatusOr<Command> command = ParseCommandLine(
      {"set-scene", "--server", "localhost:1", "--object", "id=f,category=floor,file=f.obj",
       "--object=id=s,category=sofa,file=s.off", "--timeout=2.5"});
  ASSERT_TRUE(command.ok()) << command.status();
  const auto& args = std::get<SetSceneArgs>(*command);
  EXPECT_EQ(args.connection.server, "localhost:1");
  EXPECT_DOUBLE_EQ(args.connection.timeout_seconds, 2.5);
  ASSERT_EQ(args.objects.size(), 2u);
  EXPECT_EQ(args.objects[1].format, client::MeshFormat::kOff);
}

TEST(ParseCommandLineTest, ParsesPlanWithNegativeCoordinatesAndAgent) {
  const absl::StatusOr<Command> command =
      ParseCommandLine({"plan", "--server=h:2", "--scene", "abc", "--from", "-1,0,-2", "--to",
                        "3,0,4", "--radius", "0.3", "--height=1.6"});
  ASSERT_TRUE(command.ok()) << command.status();
  const auto& args = std::get<PlanArgs>(*command);
  EXPECT_EQ(args.scene_id, "abc");
  EXPECT_FLOAT_EQ(args.from.x, -1);
  EXPECT_FLOAT_EQ(args.to.z, 4);
  EXPECT_FLOAT_EQ(args.agent.radius, 0.3f);
  EXPECT_FLOAT_EQ(args.agent.height, 1.6f);
}

TEST(ParseCommandLineTest, PlanDefaultsTheAgent) {
  const absl::StatusOr<Command> command =
      ParseCommandLine({"plan", "--server=h:2", "--scene=s", "--from=0,0,0", "--to=1,0,1"});
  ASSERT_TRUE(command.ok()) << command.status();
  EXPECT_FLOAT_EQ(std::get<PlanArgs>(*command).agent.radius, 0.25f);
  EXPECT_FLOAT_EQ(std::get<PlanArgs>(*command).agent.height, 1.8f);
}

TEST(ParseCommandLineTest, DemoHasADefaultLibrary) {
  const absl::StatusOr<Command> command = ParseCommandLine({"demo", "--server", "h:3"});
  ASSERT_TRUE(command.ok()) << command.status();
  EXPECT_THAT(std::get<DemoArgs>(*command).library, HasSubstr("BlendSwap-CC-0.sh3f"));
}

TEST(ParseCommandLineTest, HelpTakesNoArguments) {
  EXPECT_TRUE(std::holds_alternative<HelpArgs>(*ParseCommandLine({"help"})));
  EXPECT_TRUE(std::holds_alternative<HelpArgs>(*ParseCommandLine({"--help"})));
  EXPECT_FALSE(ParseCommandLine({"help", "plan"}).ok());
}

TEST(ParseCommandLineTest, RejectsMalformedCommandLines) {
  EXPECT_THAT(ParseCommandLine({}), IsInvalidArgumentWith("no subcommand"));
  EXPECT_THAT(ParseCommandLine({"fly"}), IsInvalidArgumentWith("unknown subcommand 'fly'"));
  EXPECT_THAT(ParseCommandLine({"demo"}), IsInvalidArgumentWith("--server is required"));
  EXPECT_THAT(ParseCommandLine({"demo", "--server="}), IsInvalidArgumentWith("--server is empty"));
  EXPECT_THAT(ParseCommandLine({"demo", "--server"}), IsInvalidArgumentWith("needs a value"));
  EXPECT_THAT(ParseCommandLine({"demo", "--server", "a:1", "--server", "b:1"}),
              IsInvalidArgumentWith("given more than once"));
  EXPECT_THAT(ParseCommandLine({"demo", "--server", "a:1", "extra"}),
              IsInvalidArgumentWith("unexpected argument 'extra'"));
  EXPECT_THAT(ParseCommandLine({"demo", "--server", "a:1", "--scene", "x"}),
              IsInvalidArgumentWith("unknown option --scene for 'demo'"));
  EXPECT_THAT(ParseCommandLine({"set-scene", "--server", "a:1"}),
              IsInvalidArgumentWith("--object is required"));
  EXPECT_THAT(
      ParseCommandLine({"set-scene", "--server", "a:1", "--object", "id=a,category=sofa,file=a.obj",
                        "--object", "id=a,category=bed,file=b.obj"}),
      IsInvalidArgumentWith("--object #2: id 'a' used twice"));
  EXPECT_THAT(ParseCommandLine(
                  {"plan", "--server", "a:1", "--scene", "s", "--from", "0,0", "--to", "1,0,1"}),
              IsInvalidArgumentWith("--from:"));
  EXPECT_THAT(ParseCommandLine({"plan", "--server", "a:1", "--scene", "s", "--from", "0,0,0"}),
              IsInvalidArgumentWith("--to is required"));
  EXPECT_THAT(ParseCommandLine({"plan", "--server", "a:1", "--scene", "s", "--from", "0,0,0",
                                "--to", "1,0,1", "--radius", "0"}),
              IsInvalidArgumentWith("--radius: must be > 0"));
  EXPECT_THAT(ParseCommandLine({"demo", "--server", "a:1", "--timeout", "-1"}),
              IsInvalidArgumentWith("--timeout: must be > 0"));
}

}  // namespace
}  // namespace samp::cli
