#pragma once
// MJCF scene of a task: table, lights, the `agentview` camera, the robot and the task's objects.
// Every object body is named after its ObjectDef; movable ones have a free joint "<name>_joint";
// a cabinet's drawer is body "<name>_drawer" with slide joint "<name>_slide"; a button's cap slides on
// joint "<name>_press".
#include <string>

#include "sim/task.h"

namespace rynn::sim {

// res: offscreen buffer size (square images up to res x res).
std::string scene_xml(const TaskDef& task, int res);

}  // namespace rynn::sim
