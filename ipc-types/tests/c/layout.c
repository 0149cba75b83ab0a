/* Prints the layout table of ipc_types::layout (see its module docs) from replan.h, so the
 * test c_header.rs can compare it with the Rust one line by line. */
#include <inttypes.h>
#include <stdio.h>
#include <string.h>

#include "replan.h"

#define STRUCT(N, TN)                                                                      \
    printf("struct %s size %zu align %zu type %s\n", #N, sizeof(Replan##N),                \
           (size_t)REPLAN_ALIGNOF(Replan##N), TN)
#define FIELD(N, f)                                                                        \
    printf("field %s %s %zu %zu\n", #N, #f, offsetof(Replan##N, f),                        \
           sizeof(((Replan##N *)0)->f))
#define CONST(n) printf("const %s %" PRIu64 "\n", #n, (uint64_t)(REPLAN_##n))
#define FLOAT(n) print_float(#n, REPLAN_##n)
#define STRING(n) printf("string %s %s\n", #n, REPLAN_##n)

static void print_float(const char *name, double value) {
    uint64_t bits;
    memcpy(&bits, &value, sizeof bits);
    printf("float %s 0x%016" PRIx64 "\n", name, bits);
}

int main(void) {
    STRUCT(Header, REPLAN_TYPE_NAME_HEADER);
    FIELD(Header, seq); FIELD(Header, stamp_ns);
    STRUCT(ObstacleWire, REPLAN_TYPE_NAME_OBSTACLE_WIRE);
    FIELD(ObstacleWire, x); FIELD(ObstacleWire, y); FIELD(ObstacleWire, r);
    FIELD(ObstacleWire, vx); FIELD(ObstacleWire, vy);
    STRUCT(ObstacleSnapshot, REPLAN_TYPE_NAME_OBSTACLE_SNAPSHOT);
    FIELD(ObstacleSnapshot, header); FIELD(ObstacleSnapshot, count);
    FIELD(ObstacleSnapshot, flags); FIELD(ObstacleSnapshot, period_s);
    FIELD(ObstacleSnapshot, speed_bound_mps); FIELD(ObstacleSnapshot, obstacles);
    STRUCT(PoseWire, REPLAN_TYPE_NAME_POSE_WIRE);
    FIELD(PoseWire, x); FIELD(PoseWire, y); FIELD(PoseWire, theta);
    STRUCT(RobotState, REPLAN_TYPE_NAME_ROBOT_STATE);
    FIELD(RobotState, header); FIELD(RobotState, odom); FIELD(RobotState, truth);
    FIELD(RobotState, v_mps); FIELD(RobotState, omega_radps); FIELD(RobotState, distance_m);
    FIELD(RobotState, goal_x); FIELD(RobotState, goal_y); FIELD(RobotState, goal_seq);
    FIELD(RobotState, path_seq); FIELD(RobotState, status); FIELD(RobotState, collisions);
    FIELD(RobotState, min_clearance_m);
    STRUCT(Goal, REPLAN_TYPE_NAME_GOAL);
    FIELD(Goal, header); FIELD(Goal, x); FIELD(Goal, y);
    STRUCT(PlannedPath, REPLAN_TYPE_NAME_PLANNED_PATH);
    FIELD(PlannedPath, header); FIELD(PlannedPath, obstacles_seq);
    FIELD(PlannedPath, obstacles_stamp_ns); FIELD(PlannedPath, state_seq);
    FIELD(PlannedPath, state_stamp_ns); FIELD(PlannedPath, goal_seq); FIELD(PlannedPath, cost);
    FIELD(PlannedPath, length_m); FIELD(PlannedPath, duration_s);
    FIELD(PlannedPath, min_clearance_m); FIELD(PlannedPath, planning_ns);
    FIELD(PlannedPath, budget_ns); FIELD(PlannedPath, evals); FIELD(PlannedPath, iterations);
    FIELD(PlannedPath, status); FIELD(PlannedPath, algorithm); FIELD(PlannedPath, count);
    FIELD(PlannedPath, phase); FIELD(PlannedPath, reason); FIELD(PlannedPath, _pad);
    FIELD(PlannedPath, waypoints);

    CONST(FUTURE_TOLERANCE_NS);
    CONST(MAX_OBSTACLES); CONST(OBSTACLES_DYNAMIC); CONST(OBSTACLES_KNOWN_FLAGS);
    FLOAT(MAX_SPEED_BOUND_MPS);
    CONST(NO_SEQ); CONST(ROBOT_REACHED); CONST(ROBOT_STOPPED_STALE);
    CONST(ROBOT_STOPPED_UNSAFE); CONST(ROBOT_STOPPED_NO_PATH); CONST(ROBOT_COLLIDING);
    CONST(ROBOT_WAITING); CONST(ROBOT_SAFETY_SLOW); CONST(ROBOT_SAFETY_STOP);
    CONST(ROBOT_EVADING); CONST(ROBOT_KNOWN_STATUS);
    CONST(MAX_WAYPOINTS); CONST(PATH_OK); CONST(PATH_UNSAFE); CONST(PATH_NO_PATH);
    CONST(PATH_STALE); CONST(PATH_STANDOFF); CONST(PATH_EVADE);
    CONST(PATH_PHASE_FINAL); CONST(PATH_PHASE_EARLY);
    CONST(PATH_REASON_NONE); CONST(PATH_REASON_GOAL_COVERED); CONST(PATH_REASON_GOAL_WALLED_IN);
    CONST(PATH_REASON_START_COVERED); CONST(PATH_REASON_NOT_FOUND); CONST(PATH_REASON_STALE);
    CONST(PATH_REASON_THREATENED); CONST(PATH_REASON_HELD);
    CONST(ALGORITHM_NONE); CONST(ALGORITHM_HHO_AVOA); CONST(ALGORITHM_HHO);
    CONST(ALGORITHM_AVOA); CONST(ALGORITHM_WOA); CONST(ALGORITHM_GWO); CONST(ALGORITHM_SCA);
    CONST(ALGORITHM_EXACT);
    STRING(TOPIC_OBSTACLES); STRING(TOPIC_ROBOT_STATE); STRING(TOPIC_PATH); STRING(TOPIC_GOAL);
    STRING(DEFAULT_NAMESPACE);
    CONST(MAX_NAMESPACE_LEN); CONST(HISTORY_SIZE); CONST(SUBSCRIBER_BUFFER);
    CONST(ENABLE_SAFE_OVERFLOW); CONST(MAX_PUBLISHERS); CONST(MAX_SUBSCRIBERS);
    CONST(MAX_NODES); CONST(EVENT_NEW_SAMPLE); CONST(EVENT_PUBLISHER_DEAD);
    return 0;
}
