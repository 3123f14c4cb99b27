#include "client/cli/step.h"

#include <memory>
#include <string>
#include <vector>

#include "absl/strings/str_format.h"
#include "client/cli/motion.h"
#include "client/cli/motion_bvh.h"
#include "client/cli/print.h"
#include "client/cli/scene_spec.h"
#include "client/cli/top_view.h"
#include "core/furniture/catalog.h"
#include "core/furniture/demo_room.h"

namespace samp::cli {

int RunStep(client::Client& client, const StepArgs& args, std::ostream& out, std::ostream& err) {
  absl::StatusOr<std::unique_ptr<furniture::Catalog>> catalog =
      furniture::Catalog::Open(args.library);
  if (!catalog.ok()) {
    err << "samp step: cannot open the furniture library: " << catalog.status().message() << "\n";
    return 1;
  }
  absl::StatusOr<std::vector<furniture::PlacedObject>> room = furniture::BuildDemoRoom(**catalog);
  if (!room.ok()) {
    err << "samp step: cannot build the demo room: " << room.status().message() << "\n";
    return 1;
  }
  const client::SceneSpec scene = ToSceneSpec(*room);
  const client::Result<client::SceneInfo> info = client.SetScene(scene);
  if (!info.ok()) {
    PrintError(info.error(), err);
    return 1;
  }
  out << "scene_id: " << info.value().scene_id << "\n";
  const client::Result<client::SessionInfo> session =
      client.CreateSession(info.value().scene_id, args.session);
  if (!session.ok()) {
    PrintError(session.error(), err);
    return 1;
  }
  out << "session_id: " << session.value().session_id << "\n"
      << "start: " << FormatVec3(session.value().start_position)
      << absl::StrFormat(", heading %.1f deg, seed %u\n", args.session.start_heading * 180.0 / M_PI,
                         args.session.seed);

  Recording recording;
  int status = 0;
  for (size_t i = 0; i < args.commands.size(); ++i) {
    const StepCommandArg& command = args.commands[i];
    const uint32_t frames = command.frames.value_or(args.frames);
    out << absl::StrFormat("\n== command %d: %s (up to %u frames)\n", i + 1, command.text, frames);
    const client::Result<std::monostate> ran =
        RunCommand(client, session.value().session_id, command.text, command.command, frames,
                   args.pacing, &recording);
    const CommandRun& run = recording.runs.back();
    if (run.plan) PrintPlan(*run.plan, "  ", out);
    if (!ran.ok()) {
      out << absl::StrFormat("  motion: %u frames before the error\n", run.frames);
      PrintError(ran.error(), err);
      status = 1;
      break;
    }
    PrintRun(run, "  ", out);
  }
  // Best effort: an expired session is closed already.
  const client::Result<std::monostate> closed = client.CloseSession(session.value().session_id);
  if (!closed.ok() && status == 0) {
    PrintError(closed.error(), err);
    status = 1;
  }

  if (!recording.skeleton || recording.frames.empty()) {
    err << "samp step: no frames were streamed; nothing written to " << args.out << "\n";
    return 1;
  }
  if (absl::Status written = WriteMotionBvh(*recording.skeleton, recording.frames, args.out);
      !written.ok()) {
    err << "samp step: " << written.message() << "\n";
    return 1;
  }
  out << absl::StrFormat("\nbvh: %s (%d frames, %.2f s at 30 fps)\n", args.out,
                         recording.frames.size(), recording.frames.size() / 30.0);
  if (!args.top_view.empty()) {
    TopView view;
    view.title = "samp step";
    view.objects = FootprintsOf(scene);
    AddRecording(recording, &view);
    if (absl::Status drawn = WriteTopViewPng(view, {}, args.top_view); !drawn.ok()) {
      err << "samp step: " << drawn.message() << "\n";
      return 1;
    }
    out << "top_view: " << args.top_view << "\n";
  }
  return status;
}

}  // namespace samp::cli
