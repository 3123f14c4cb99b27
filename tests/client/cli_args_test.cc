// The `samp` tool's argument parsing: strict, and errors name the argument.
#include <cmath>

#include "absl/strings/match.h"
#include "client/cli/args.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace samp::cli {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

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

TEST(ParseCommandLineTest, DemoHasADefaultOutputFolderAndSeed) {
  const absl::StatusOr<Command> command = ParseCommandLine({"demo", "--server", "h:3"});
  ASSERT_TRUE(command.ok()) << command.status();
  EXPECT_EQ(std::get<DemoArgs>(*command).out_dir, "out/demo");
  const absl::StatusOr<Command> custom =
      ParseCommandLine({"demo", "--server", "h:3", "--out_dir=/tmp/x", "--seed", "42"});
  ASSERT_TRUE(custom.ok()) << custom.status();
  EXPECT_EQ(std::get<DemoArgs>(*custom).out_dir, "/tmp/x");
  EXPECT_EQ(std::get<DemoArgs>(*custom).seed, 42u);
  EXPECT_THAT(ParseCommandLine({"demo", "--server", "h:3", "--out_dir="}),
              IsInvalidArgumentWith("--out_dir is empty"));
  EXPECT_THAT(ParseCommandLine({"demo", "--server", "h:3", "--seed=-1"}),
              IsInvalidArgumentWith("--seed:"));
}

TEST(ParseUint64Test, AcceptsWholeNonNegativeNumbersOnly) {
  EXPECT_EQ(*ParseUint64("0"), 0u);
  EXPECT_EQ(*ParseUint64("18446744073709551615"), 18446744073709551615u);
  EXPECT_FALSE(ParseUint64("18446744073709551616").ok());
  EXPECT_FALSE(ParseUint64("-1").ok());
  EXPECT_FALSE(ParseUint64("1.0").ok());
  EXPECT_FALSE(ParseUint64("").ok());
  EXPECT_FALSE(ParseUint64(" 1").ok());
}

TEST(ParseStepCommandTest, ParsesEveryKind) {
  const StepCommandArg sit = *ParseStepCommand("sit:sofa");
  const auto& interact = std::get<client::Interact>(sit.command.kind);
  EXPECT_EQ(interact.object_id, "sofa");
  EXPECT_EQ(interact.action, client::Action::kSit);
  EXPECT_FALSE(interact.goal.has_value());
  EXPECT_FALSE(sit.frames.has_value());
  EXPECT_EQ(sit.text, "sit:sofa");

  const StepCommandArg lie = *ParseStepCommand("lie:bed@3000");
  EXPECT_EQ(std::get<client::Interact>(lie.command.kind).action, client::Action::kLieDown);
  EXPECT_EQ(lie.frames, 3000u);

  const auto walk = std::get<client::GoTo>(ParseStepCommand("walk-to:1.5,-2")->command.kind);
  EXPECT_FLOAT_EQ(walk.target.x, 1.5f);
  EXPECT_FLOAT_EQ(walk.target.y, 0.0f);
  EXPECT_FLOAT_EQ(walk.target.z, -2.0f);
  EXPECT_FALSE(walk.run);
  const auto run = std::get<client::GoTo>(ParseStepCommand("run-to:1,0.1,2")->command.kind);
  EXPECT_FLOAT_EQ(run.target.y, 0.1f);
  EXPECT_TRUE(run.run);

  const auto locomote =
      std::get<client::Locomote>(ParseStepCommand("locomote:1,-1,run")->command.kind);
  EXPECT_FLOAT_EQ(locomote.direction.x, 1.0f);
  EXPECT_FLOAT_EQ(locomote.direction.z, -1.0f);
  EXPECT_TRUE(locomote.run);
  EXPECT_FALSE(std::get<client::Locomote>(ParseStepCommand("locomote:0,1")->command.kind).run);

  EXPECT_TRUE(std::holds_alternative<client::StandUp>(ParseStepCommand("stand-up")->command.kind));
  EXPECT_TRUE(std::holds_alternative<client::Idle>(ParseStepCommand("idle@30")->command.kind));
  EXPECT_TRUE(std::holds_alternative<client::Continue>(ParseStepCommand("continue")->command.kind));
}

TEST(ParseStepCommandTest, RejectsMalformedCommandsNamingThePart) {
  EXPECT_THAT(ParseStepCommand("fly:x"), IsInvalidArgumentWith("unknown command 'fly'"));
  EXPECT_THAT(ParseStepCommand("sit"), IsInvalidArgumentWith("sit needs OBJECT"));
  EXPECT_THAT(ParseStepCommand("sit:"), IsInvalidArgumentWith("sit needs OBJECT"));
  EXPECT_THAT(ParseStepCommand("idle:now"), IsInvalidArgumentWith("idle takes no argument"));
  EXPECT_THAT(ParseStepCommand("walk-to:1"), IsInvalidArgumentWith("walk-to: '1' is not x,z"));
  EXPECT_THAT(ParseStepCommand("walk-to:a,1"), IsInvalidArgumentWith("walk-to: 'a'"));
  EXPECT_THAT(ParseStepCommand("locomote:0,0"), IsInvalidArgumentWith("has no heading"));
  EXPECT_THAT(ParseStepCommand("locomote:1,0,fast"), IsInvalidArgumentWith("locomote:"));
  EXPECT_THAT(ParseStepCommand("idle@0"), IsInvalidArgumentWith("@FRAMES: must be in [1, "));
  EXPECT_THAT(ParseStepCommand("idle@x"), IsInvalidArgumentWith("@FRAMES:"));
}

TEST(ParseCommandLineTest, ParsesStepWithEveryOption) {
  const absl::StatusOr<Command> command = ParseCommandLine(
      {"step", "--server", "h:3", "--command=sit:sofa", "--command", "stand-up@60", "--out=a.bvh",
       "--start=1,0,-2", "--heading_deg=90", "--seed=7", "--sigma=0.5", "--frames=300",
       "--time_budget=20", "--pacing=realtime", "--top_view=a.png", "--library=lib.sh3f"});
  ASSERT_TRUE(command.ok()) << command.status();
  const StepArgs& step = std::get<StepArgs>(*command);
  ASSERT_EQ(step.commands.size(), 2u);
  EXPECT_EQ(step.commands[0].text, "sit:sofa");
  EXPECT_EQ(step.commands[1].frames, 60u);
  EXPECT_FLOAT_EQ(step.commands[0].command.time_budget_seconds, 20.0f);
  EXPECT_EQ(step.out, "a.bvh");
  EXPECT_EQ(step.top_view, "a.png");
  EXPECT_EQ(step.library, "lib.sh3f");
  EXPECT_FLOAT_EQ(step.session.start_position.x, 1.0f);
  EXPECT_FLOAT_EQ(step.session.start_position.z, -2.0f);
  EXPECT_NEAR(step.session.start_heading, M_PI / 2, 1e-6);
  EXPECT_EQ(step.session.seed, 7u);
  EXPECT_FLOAT_EQ(*step.session.latent_sigma, 0.5f);
  EXPECT_EQ(step.frames, 300u);
  EXPECT_EQ(step.pacing, client::Pacing::kRealTime);
}

TEST(ParseCommandLineTest, StepDefaults) {
  const absl::StatusOr<Command> command =
      ParseCommandLine({"step", "--server", "h:3", "--command=idle", "--out=a.bvh"});
  ASSERT_TRUE(command.ok()) << command.status();
  const StepArgs& step = std::get<StepArgs>(*command);
  EXPECT_EQ(step.frames, 1800u);
  EXPECT_EQ(step.pacing, client::Pacing::kAsFastAsPossible);
  EXPECT_FALSE(step.session.latent_sigma.has_value());
  EXPECT_FLOAT_EQ(step.commands[0].command.time_budget_seconds, 0.0f);
  EXPECT_TRUE(step.top_view.empty());
  EXPECT_THAT(step.library, HasSubstr("BlendSwap-CC-0.sh3f"));
}

TEST(ParseCommandLineTest, StepUsageErrorsNameTheFlag) {
  const std::vector<std::string> base = {"step", "--server", "h:3"};
  const auto with = [&](std::vector<std::string> extra) {
    std::vector<std::string> args = base;
    args.insert(args.end(), extra.begin(), extra.end());
    return ParseCommandLine(args);
  };
  EXPECT_THAT(with({"--out=a.bvh"}), IsInvalidArgumentWith("--command is required"));
  EXPECT_THAT(with({"--command=idle"}), IsInvalidArgumentWith("--out is required"));
  EXPECT_THAT(with({"--command=idle", "--command=fly", "--out=a.bvh"}),
              IsInvalidArgumentWith("--command #2: unknown command 'fly'"));
  EXPECT_THAT(with({"--command=idle", "--out=a.bvh", "--start=1,2"}),
              IsInvalidArgumentWith("--start:"));
  EXPECT_THAT(with({"--command=idle", "--out=a.bvh", "--heading_deg=east"}),
              IsInvalidArgumentWith("--heading_deg:"));
  EXPECT_THAT(with({"--command=idle", "--out=a.bvh", "--seed=x"}),
              IsInvalidArgumentWith("--seed:"));
  EXPECT_THAT(with({"--command=idle", "--out=a.bvh", "--sigma=11"}),
              IsInvalidArgumentWith("--sigma: must be in [0, 10]"));
  EXPECT_THAT(with({"--command=idle", "--out=a.bvh", "--frames=0"}),
              IsInvalidArgumentWith("--frames: must be in [1, "));
  EXPECT_THAT(with({"--command=idle", "--out=a.bvh", "--frames=108001"}),
              IsInvalidArgumentWith("--frames: must be in [1, "));
  EXPECT_THAT(with({"--command=idle", "--out=a.bvh", "--time_budget=0"}),
              IsInvalidArgumentWith("--time_budget: must be in (0, 3600]"));
  EXPECT_THAT(with({"--command=idle", "--out=a.bvh", "--pacing=slow"}),
              IsInvalidArgumentWith("--pacing: 'slow' is not fast or realtime"));
  EXPECT_THAT(with({"--command=idle", "--out=a.bvh", "--out=b.bvh"}),
              IsInvalidArgumentWith("--out given more than once"));
  EXPECT_THAT(with({"--command=idle", "--out=a.bvh", "--scene=x"}),
              IsInvalidArgumentWith("unknown option --scene for 'step'"));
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

TEST(ParseConnectionTest, TakesTlsAndTokenOptionsOnEverySubcommand) {
  const absl::StatusOr<Command> command =
      ParseCommandLine({"plan", "--server=h:2", "--scene=s", "--from=0,0,0", "--to=1,0,1",
                        "--tls_ca_file=ca.pem", "--tls_server_name=samp", "--token_file=t"});
  ASSERT_TRUE(command.ok()) << command.status();
  const Connection& connection = std::get<PlanArgs>(*command).connection;
  EXPECT_EQ(connection.tls_ca_file, "ca.pem");
  EXPECT_EQ(connection.tls_server_name, "samp");
  EXPECT_EQ(connection.token_file, "t");
  for (const char* sub : {"set-scene", "demo", "step"}) {
    const absl::StatusOr<Command> other =
        ParseCommandLine({sub, "--server=h:2", "--tls_ca_file=system", "--token_file=t"});
    // Whatever else a subcommand misses, these options are known to it.
    if (!other.ok()) EXPECT_THAT(other.status().message(), Not(HasSubstr("tls_ca_file"))) << sub;
  }
}

TEST(ParseConnectionTest, AServerNameNeedsTls) {
  const absl::StatusOr<Command> command = ParseCommandLine(
      {"plan", "--server=h:2", "--scene=s", "--from=0,0,0", "--to=1,0,1", "--tls_server_name=x"});
  ASSERT_FALSE(command.ok());
  EXPECT_THAT(command.status().message(), HasSubstr("--tls_server_name needs --tls_ca_file"));
}

TEST(ToClientOptionsTest, PlaintextWithoutTlsAndUnreadableFilesAreNamed) {
  Connection connection;
  connection.server = "h:2";
  absl::StatusOr<client::ClientOptions> plain = ToClientOptions(connection);
  ASSERT_TRUE(plain.ok());
  EXPECT_FALSE(plain->tls.has_value());
  EXPECT_TRUE(plain->bearer_token.empty());
  connection.tls_ca_file = "system";
  absl::StatusOr<client::ClientOptions> system = ToClientOptions(connection);
  ASSERT_TRUE(system.ok());
  ASSERT_TRUE(system->tls.has_value());
  EXPECT_TRUE(system->tls->root_certificates_pem.empty());
  connection.tls_ca_file = "/no/such/ca.pem";
  EXPECT_THAT(ToClientOptions(connection).status().message(), HasSubstr("--tls_ca_file"));
}

}  // namespace
}  // namespace samp::cli
