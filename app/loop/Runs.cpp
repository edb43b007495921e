#include "Runs.h"

#include <sstream>

#include "FrameWriter.h"
#include "ImageSource.h"
#include "OutputFolder.h"
#include "PrimitiveKind.h"
#include "RecordedFrames.h"
#include "RenderedFrames.h"
#include "RunLog.h"
#include "ServoLoop.h"
#include "ServoSession.h"
#include "Task.h"

namespace primservo {
namespace {

void checkSimulatable(const Task &task) {
  if (!task.cMo) throw ConfigError(task.source, "pose.initial", "missing key (simulate starts the camera there)");
  for (size_t k = 0; k < task.scene.size(); ++k) {
    const auto &p = task.scene[k];
    kindOf(p).checkSimulated(p, task.source, "scene[" + std::to_string(k) + "]");
  }
}

/// Where the saved frames and the video went, one note each.
void sayWhereFramesWent(const FrameWriter &frames, RunMessages &messages) {
  std::ostringstream where;
  frames.printWhere(where);
  std::string line;
  std::istringstream lines(where.str());
  while (std::getline(lines, line)) messages.note(line);
}

void checkRunnable(const Task &task) {
  for (size_t k = 0; k < task.scene.size(); ++k) {
    const auto &p = task.scene[k];
    if (!kindOf(p).tracked())
      throw ConfigError(task.source, "scene[" + std::to_string(k) + "].type",
                        primitiveTypeName(p) + " cannot be tracked in run (use " + trackedKindNames() + ")");
  }
}

}  // namespace

RunOutcome simulateTask(const SimulateOptions &options, RunMessages &messages) {
  Task task = loadTask(options.task_path);
  if (options.iterations) task.control.iterations = *options.iterations;
  checkSimulatable(task);

  ServoSession session(task);
  session.setMotionKnown(true);
  RenderedFrames source(task, session, options.geometric);

  prepareOutputFolder(options.out_dir, options.force);
  RunLog log(options.out_dir, session.s_d().size(), true);
  copyTaskFile(options.task_path, options.out_dir);
  FrameWriter frames(options.out_dir, options.save_frames, options.video, 1.0 / task.control.dt);
  source.setFrameWriter(frames);
  RunOutcome outcome = runServoLoop(source, {task, session, log, messages, "simulate", options.task_path, options.out_dir});
  sayWhereFramesWent(frames, messages);
  return outcome;
}

RunOutcome runOnImages(const RunOptions &options, RunMessages &messages) {
  const Task task = loadTask(options.task_path);
  checkRunnable(task);
  ImageSource images({options.images, options.first, options.last, options.step, options.skip_missing,
                      task.camera.width, task.camera.height, task.source});
  ServoSession session(task);
  session.setMotionKnown(false);  // open loop: jumps are measured against the previous frame

  prepareOutputFolder(options.out_dir, options.force);
  RunLog log(options.out_dir, session.s_d().size(), false);
  copyTaskFile(options.task_path, options.out_dir);
  FrameWriter frames(options.out_dir, options.save_frames, options.video, 1.0 / task.control.dt);
  RecordedFrames source(task, session, images, options, frames, messages);
  RunOutcome outcome = runServoLoop(source, {task, session, log, messages, "run", options.task_path, options.out_dir});
  sayWhereFramesWent(frames, messages);
  return outcome;
}

}  // namespace primservo
